//! Triangle meshes read from files: Wavefront OBJ (`obj`) and glTF 2.0
//! (`gltf`, `.gltf` or `.glb`). [`load`] picks the reader by extension.

use std::path::Path;

mod file;
pub mod gltf;
pub mod obj;

pub use file::{MeshError, MeshFile, MeshPart};

/// Reads a mesh file, choosing the reader by extension: `.obj` → [`obj::load`],
/// `.gltf` / `.glb` → [`gltf::load`] (case-insensitive). Any other extension
/// is a [`MeshError::Parse`].
pub fn load(path: &Path) -> Result<MeshFile, MeshError> {
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(|e| e.to_ascii_lowercase());
    match ext.as_deref() {
        Some("obj") => obj::load(path),
        Some("gltf") | Some("glb") => gltf::load(path),
        _ => Err(MeshError::Parse {
            path: path.to_path_buf(),
            message: "unknown mesh file extension (expected .obj, .gltf or .glb)".into(),
        }),
    }
}
