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

/// Why the files an MJCF names cannot be staged.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum AssetsError {
    /// `<include>`s nested deeper than 32 (a cycle, most likely).
    #[error("{}: <include> nested more than 32 deep (a cycle?)", file.display())]
    TooDeep { file: PathBuf },
    /// A file that cannot be read.
    #[error("cannot read {}: {message}", file.display())]
    Read { file: PathBuf, message: String },
    /// A file that is not XML.
    #[error("{} is not well-formed XML: {message}", file.display())]
    Xml { file: PathBuf, message: String },
    /// An element naming a file outside the main MJCF's folder.
    #[error(
        "<{tag} {attribute}=\"{value}\"> ({}, line {line}) names a file outside the model's folder: the FMU keeps the \
         folder layout below the main MJCF in resources/, so every file it names must lie inside that folder (use a \
         relative path without leading ..)",
        file.display()
    )]
    Outside { tag: String, attribute: String, value: String, file: PathBuf, line: u32 },
}

impl From<AssetsError> for String {
    fn from(e: AssetsError) -> String {
        e.to_string()
    }
}

#[derive(Debug, Default, Clone)]
struct Dirs {
    mesh: Option<String>,
    texture: Option<String>,
}

/// Every file `mjcf` names, as paths relative to its folder (sorted, without `mjcf` itself).
pub fn referenced_files(mjcf: &Path) -> Result<Vec<PathBuf>, AssetsError> {
    let root = mjcf.parent().unwrap_or(Path::new("."));
    let mut files = BTreeSet::new();
    let mut dirs = Dirs::default();
    collect(mjcf, root, &mut dirs, &mut files, 0)?;
    Ok(files.into_iter().collect())
}

fn collect(
    file: &Path,
    root: &Path,
    dirs: &mut Dirs,
    out: &mut BTreeSet<PathBuf>,
    depth: usize,
) -> Result<(), AssetsError> {
    if depth > 32 {
        return Err(AssetsError::TooDeep { file: file.to_path_buf() });
    }
    let text = std::fs::read_to_string(file)
        .map_err(|e| AssetsError::Read { file: file.to_path_buf(), message: e.to_string() })?;
    let doc = roxmltree::Document::parse(&text)
        .map_err(|e| AssetsError::Xml { file: file.to_path_buf(), message: e.to_string() })?;
    for node in doc.descendants().filter(|n| n.is_element()) {
        let line = doc.text_pos_at(node.range().start).row;
        let tag = node.tag_name().name();
        let here = |attr: &str, value: &str| AssetsError::Outside {
            tag: tag.to_string(),
            attribute: attr.to_string(),
            value: value.to_string(),
            file: file.to_path_buf(),
            line,
        };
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
                    let rel = inside(f, None).ok_or_else(|| here("file", f))?;
                    collect(&root.join(&rel), root, dirs, out, depth + 1)?;
                    out.insert(rel);
                }
            }
            "mesh" | "hfield" | "skin" | "texture" => {
                let (attrs, dir) =
                    if tag == "texture" { (TEXTURE_FILES, &dirs.texture) } else { (&["file"][..], &dirs.mesh) };
                for attr in attrs {
                    if let Some(f) = node.attribute(*attr) {
                        let rel = inside(f, dir.as_deref()).ok_or_else(|| here(attr, f))?;
                        out.insert(rel);
                    }
                }
            }
            _ => {}
        }
    }
    Ok(())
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
