//! The files an MJCF model needs besides itself (meshes, textures, height fields, skins, included MJCF),
//! found by reading the XML as MuJoCo 3 resolves them, and where they go inside an FMU.
//!
//! **How MuJoCo resolves them** (measured with the pinned MuJoCo on synthetic models, and on the Franka
//! kitchen of gymnasium-robotics):
//! - `<include file>` is relative to the *main* file's folder, also inside an included file elsewhere;
//!   the included elements take the `<include>`'s place, so the document order below is that of the
//!   expanded model.
//! - meshes, height fields and skins are under `compiler/@meshdir`, textures under `compiler/@texturedir`,
//!   both relative to the main file's folder. `compiler` elements apply in document order, each one's
//!   `assetdir` setting both folders before its own `meshdir` and `texturedir`; whatever is set last holds
//!   for *every* file, those named before it too (the kitchen names the Panda's meshes in an included
//!   file whose `meshdir` a later `<compiler>` of the main file replaces).
//! - an absolute path is opened as it is.
//!
//! **Where they go.** A model whose files all lie in its folder is staged with that folder's layout; a
//! model that also names files in sibling folders (`../franka_assets/...`) is staged with the layout of
//! the nearest folder above that holds them all, and loaded from its place inside it ([`ModelFiles`]).
//! An absolute path cannot be staged (MuJoCo would open it on the machine that runs the FMU, not the copy
//! inside), nor a file that does not exist: both are refused, naming the element. The packager then
//! compiles the staged copy with MuJoCo, which catches any file this reading missed.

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
    /// An element naming a file (or a folder for files) by an absolute path.
    #[error(
        "{element} is an absolute path: MuJoCo would open it as it is on the machine that runs the FMU, not the copy \
         in the FMU's resources/ (expected a path relative to the main MJCF's folder)"
    )]
    Absolute { element: Box<Element> },
    /// An element whose path names a folder, not a file (empty, or ending in `..`).
    #[error("{element} names no file (expected a file's path)")]
    NotAFile { element: Box<Element> },
    /// Files named more folders above the main MJCF's than there are.
    #[error(
        "{} names files {up} folders above its own, which lies only {depth} below the filesystem's root (expected \
         paths that stay inside the file system)",
        mjcf.display()
    )]
    AboveRoot { mjcf: PathBuf, up: usize, depth: usize },
    /// An element naming a file that does not exist.
    #[error(
        "{element} names {}, which does not exist (MuJoCo resolves it relative to the main MJCF's folder{})",
        missing.display(),
        if element.tag == "include" { "" } else { " and the compiler's meshdir / texturedir" }
    )]
    Missing { element: Box<Element>, missing: PathBuf },
}

/// An element's attribute that names a file or a folder, and where it is.
#[derive(Debug, Clone, PartialEq)]
pub struct Element {
    pub tag: String,
    pub attribute: String,
    pub value: String,
    /// The MJCF file that holds it, and the line.
    pub file: PathBuf,
    pub line: u32,
}

impl std::fmt::Display for Element {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "<{} {}=\"{}\"> ({}, line {})", self.tag, self.attribute, self.value, self.file.display(), self.line)
    }
}

impl Element {
    fn absolute(&self) -> AssetsError {
        AssetsError::Absolute { element: Box::new(self.clone()) }
    }

    fn not_a_file(&self) -> AssetsError {
        AssetsError::NotAFile { element: Box::new(self.clone()) }
    }

    fn missing(&self, missing: PathBuf) -> AssetsError {
        AssetsError::Missing { element: Box::new(self.clone()), missing }
    }
}

impl From<AssetsError> for String {
    fn from(e: AssetsError) -> String {
        e.to_string()
    }
}

/// The compiler's folders, as the `compiler` elements read so far set them.
#[derive(Debug, Default, Clone)]
struct Dirs {
    mesh: Option<Element>,
    texture: Option<Element>,
}

/// Which compiler folder a file is under.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Under {
    Mesh,
    Texture,
}

/// Every file `mjcf` names, as normalised paths relative to its folder (sorted, without `mjcf` itself): a
/// file outside that folder starts with `..`.
pub fn referenced_files(mjcf: &Path) -> Result<Vec<PathBuf>, AssetsError> {
    Ok(model_files(mjcf)?.named)
}

/// The files of one MJCF model and their layout inside an FMU.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelFiles {
    /// Every file the model names, relative to the main MJCF's folder, normalised (sorted; a file outside
    /// that folder starts with `..`).
    pub named: Vec<PathBuf>,
    /// How many folders above the main MJCF's the common folder of every file is (0: they all lie in
    /// the main MJCF's folder).
    pub up: usize,
    /// The main MJCF relative to the common folder (its own name when `up` is 0).
    pub main: PathBuf,
    /// Every named file: its path relative to the common folder, and the path it is read from.
    pub files: Vec<(PathBuf, PathBuf)>,
}

/// The files `mjcf` names and the layout they keep inside an FMU ([`ModelFiles`]).
pub fn model_files(mjcf: &Path) -> Result<ModelFiles, AssetsError> {
    let root = mjcf.parent().unwrap_or(Path::new("."));
    let mut includes = Vec::new();
    let mut assets = Vec::new();
    let mut dirs = Dirs::default();
    collect(mjcf, root, &mut dirs, &mut includes, &mut assets, 0)?;
    let mut named: BTreeSet<PathBuf> = BTreeSet::new();
    let mut read_from = Vec::new();
    for (rel, raw) in includes {
        if named.insert(rel.clone()) {
            read_from.push((rel, root.join(raw)));
        }
    }
    // Each asset under the folder in effect at the end of the model (see the module's notes).
    for (element, under) in assets {
        let dir = match under {
            Under::Mesh => &dirs.mesh,
            Under::Texture => &dirs.texture,
        };
        if Path::new(&element.value).is_absolute() {
            return Err(element.absolute());
        }
        let raw = match dir {
            Some(d) if Path::new(&d.value).is_absolute() => return Err(d.absolute()),
            Some(d) => Path::new(&d.value).join(&element.value),
            None => PathBuf::from(&element.value),
        };
        let rel = normalised(&raw).ok_or_else(|| element.not_a_file())?;
        let from = root.join(&raw);
        if !from.is_file() {
            return Err(element.missing(from));
        }
        if named.insert(rel.clone()) {
            read_from.push((rel, from));
        }
    }
    let up = named.iter().map(|p| p.components().take_while(|c| *c == Component::ParentDir).count()).max().unwrap_or(0);
    // The names of the folders between the common folder and the main MJCF's, as the file system has
    // them (`..` goes up from where the folder really is).
    let base: Vec<_> = if up == 0 {
        Vec::new()
    } else {
        // A bare file name has the empty path as its folder: the working directory.
        let folder = if root.as_os_str().is_empty() { Path::new(".") } else { root };
        let real = std::fs::canonicalize(folder)
            .map_err(|e| AssetsError::Read { file: folder.to_path_buf(), message: e.to_string() })?;
        let names: Vec<_> = real.components().filter(|c| matches!(c, Component::Normal(_))).collect();
        if names.len() < up {
            return Err(AssetsError::AboveRoot { mjcf: mjcf.to_path_buf(), up, depth: names.len() });
        }
        names[names.len() - up..].iter().map(|c| c.as_os_str().to_os_string()).collect()
    };
    let below = |rel: &Path| -> PathBuf {
        let mut p: PathBuf = base.iter().collect();
        p.push(rel);
        normalised(&p).unwrap_or(p)
    };
    let file_name = mjcf.file_name().map(PathBuf::from).unwrap_or_default();
    let mut files: Vec<(PathBuf, PathBuf)> = read_from.into_iter().map(|(rel, from)| (below(&rel), from)).collect();
    files.sort();
    Ok(ModelFiles { named: named.into_iter().collect(), up, main: below(&file_name), files })
}

fn collect(
    file: &Path,
    root: &Path,
    dirs: &mut Dirs,
    includes: &mut Vec<(PathBuf, PathBuf)>,
    assets: &mut Vec<(Element, Under)>,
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
        let named = |attribute: &str, value: &str| Element {
            value: value.to_string(),
            tag: tag.to_string(),
            attribute: attribute.to_string(),
            file: file.to_path_buf(),
            line,
        };
        match tag {
            "compiler" => {
                if let Some(d) = node.attribute("assetdir") {
                    dirs.mesh = Some(named("assetdir", d));
                    dirs.texture = Some(named("assetdir", d));
                }
                if let Some(d) = node.attribute("meshdir") {
                    dirs.mesh = Some(named("meshdir", d));
                }
                if let Some(d) = node.attribute("texturedir") {
                    dirs.texture = Some(named("texturedir", d));
                }
            }
            "include" => {
                if let Some(f) = node.attribute("file") {
                    let element = named("file", f);
                    if Path::new(f).is_absolute() {
                        return Err(element.absolute());
                    }
                    let rel = normalised(Path::new(f)).ok_or_else(|| element.not_a_file())?;
                    let path = root.join(f);
                    if !path.is_file() {
                        return Err(element.missing(path));
                    }
                    collect(&path, root, dirs, includes, assets, depth + 1)?;
                    includes.push((rel, PathBuf::from(f)));
                }
            }
            "mesh" | "hfield" | "skin" | "texture" => {
                let (attrs, under) =
                    if tag == "texture" { (TEXTURE_FILES, Under::Texture) } else { (&["file"][..], Under::Mesh) };
                for attr in attrs {
                    if let Some(f) = node.attribute(*attr) {
                        assets.push((named(attr, f), under));
                    }
                }
            }
            _ => {}
        }
    }
    Ok(())
}

/// `path` (relative) with `.` dropped and each `..` taking back the folder before it, leading `..` kept;
/// `None` if it is empty or names no file (`a/..`).
fn normalised(path: &Path) -> Option<PathBuf> {
    let mut parts: Vec<Component> = Vec::new();
    for c in path.components() {
        match c {
            Component::Normal(_) => parts.push(c),
            Component::CurDir => {}
            Component::ParentDir => match parts.last() {
                Some(Component::Normal(_)) => {
                    parts.pop();
                }
                _ => parts.push(c),
            },
            Component::RootDir | Component::Prefix(_) => return None,
        }
    }
    matches!(parts.last(), Some(Component::Normal(_))).then(|| parts.iter().collect())
}
