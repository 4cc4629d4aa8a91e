//! The files an MJCF model needs besides itself (meshes, textures, height fields, skins, included MJCF),
//! found by reading the XML as MuJoCo resolves them: `<include file>` relative to the main file's folder,
//! meshes/height fields/skins under `compiler/@meshdir`, textures under `compiler/@texturedir` (both
//! default to `compiler/@assetdir`). The FMU keeps the folder layout below the main file's folder, so every
//! file must lie inside it; the packager then compiles the staged copy with MuJoCo, which catches any file
//! this reading missed.

use std::collections::BTreeSet;
use std::path::{Component, Path, PathBuf};

/// Attributes naming a texture file (a cube texture may use six).
const TEXTURE_FILES: &[&str] = &["file", "fileright", "fileleft", "fileup", "filedown", "filefront", "fileback"];

#[derive(Debug, Default, Clone)]
struct Dirs {
    mesh: Option<String>,
    texture: Option<String>,
}

/// Every file `mjcf` names, as paths relative to its folder (sorted, without `mjcf` itself).
pub fn referenced_files(mjcf: &Path) -> Result<Vec<PathBuf>, String> {
    let root = mjcf.parent().unwrap_or(Path::new("."));
    let mut files = BTreeSet::new();
    let mut dirs = Dirs::default();
    collect(mjcf, root, &mut dirs, &mut files, 0)?;
    Ok(files.into_iter().collect())
}

fn collect(file: &Path, root: &Path, dirs: &mut Dirs, out: &mut BTreeSet<PathBuf>, depth: usize) -> Result<(), String> {
    if depth > 32 {
        return Err(format!("{}: <include> nested more than 32 deep (a cycle?)", file.display()));
    }
    let text = std::fs::read_to_string(file).map_err(|e| format!("cannot read {}: {e}", file.display()))?;
    let doc =
        roxmltree::Document::parse(&text).map_err(|e| format!("{} is not well-formed XML: {e}", file.display()))?;
    for node in doc.descendants().filter(|n| n.is_element()) {
        let line = doc.text_pos_at(node.range().start).row;
        let tag = node.tag_name().name();
        let here = |attr: &str, value: &str| format!("<{tag} {attr}=\"{value}\"> ({}, line {line})", file.display());
        match tag {
            "compiler" => {
                if let Some(d) = node.attribute("assetdir") {
                    dirs.mesh.get_or_insert_with(|| d.to_string());
                    dirs.texture.get_or_insert_with(|| d.to_string());
                }
                if let Some(d) = node.attribute("meshdir") {
                    dirs.mesh = Some(d.to_string());
                }
                if let Some(d) = node.attribute("texturedir") {
                    dirs.texture = Some(d.to_string());
                }
            }
            "include" => {
                if let Some(f) = node.attribute("file") {
                    let rel = inside(f, None).ok_or_else(|| outside_message(&here("file", f)))?;
                    collect(&root.join(&rel), root, dirs, out, depth + 1)?;
                    out.insert(rel);
                }
            }
            "mesh" | "hfield" | "skin" | "texture" => {
                let (attrs, dir) =
                    if tag == "texture" { (TEXTURE_FILES, &dirs.texture) } else { (&["file"][..], &dirs.mesh) };
                for attr in attrs {
                    if let Some(f) = node.attribute(*attr) {
                        let rel = inside(f, dir.as_deref()).ok_or_else(|| outside_message(&here(attr, f)))?;
                        out.insert(rel);
                    }
                }
            }
            _ => {}
        }
    }
    Ok(())
}

fn outside_message(what: &str) -> String {
    format!(
        "{what} names a file outside the model's folder: the FMU keeps the folder layout below the main MJCF in \
         resources/, so every file it names must lie inside that folder (use a relative path without leading ..)"
    )
}

/// `dir/file` as a normalised relative path, if it stays inside the model's folder.
fn inside(file: &str, dir: Option<&str>) -> Option<PathBuf> {
    let joined = match dir {
        Some(d) if !Path::new(file).is_absolute() => Path::new(d).join(file),
        _ => PathBuf::from(file),
    };
    let mut out = PathBuf::new();
    for c in joined.components() {
        match c {
            Component::Normal(p) => out.push(p),
            Component::CurDir => {}
            Component::ParentDir => {
                if !out.pop() {
                    return None;
                }
            }
            Component::RootDir | Component::Prefix(_) => return None,
        }
    }
    (!out.as_os_str().is_empty()).then_some(out)
}
