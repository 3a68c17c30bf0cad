//! What a mesh file gives ([`MeshFile`]: its triangle meshes and lights)
//! and why one could not be read ([`MeshError`]): the types every reader
//! returns, below the readers and the dispatch in [`crate::mesh`].

use std::path::PathBuf;

/// One triangle mesh read from a file, in the file's own space (transform of the file's node hierarchy already applied).
pub struct MeshPart {
    /// The part's name (OBJ group/object name, glTF node or mesh name).
    pub name: String,
    /// Vertex positions, in the file's space.
    pub positions: Vec<glam::Vec3>,
    /// Per-vertex normals (same length as `positions`) when the file has them.
    pub normals: Option<Vec<glam::Vec3>>,
    /// Triangles as indices into `positions`.
    pub triangles: Vec<[u32; 3]>,
    /// The part's base color from the file's material, when it has one.
    pub color: Option<glam::Vec3>,
}

/// Everything a mesh file gives.
pub struct MeshFile {
    /// The triangle meshes.
    pub parts: Vec<MeshPart>,
    /// Lights the file defines (glTF `KHR_lights_punctual`).
    pub lights: Vec<lightrig::LightDesc>,
}

/// Why a mesh file could not be read.
#[derive(Debug, thiserror::Error)]
pub enum MeshError {
    /// The file could not be opened or read.
    #[error("cannot read mesh file {}: {source}", path.display())]
    Io {
        /// The mesh file.
        path: PathBuf,
        /// The underlying I/O error.
        #[source]
        source: std::io::Error,
    },
    /// The file was read but its contents are not a valid mesh.
    #[error("cannot parse mesh file {}: {message}", path.display())]
    Parse {
        /// The mesh file.
        path: PathBuf,
        /// What was wrong.
        message: String,
    },
    /// The file holds no triangles.
    #[error("mesh file {} contains no triangles", path.display())]
    NoTriangles {
        /// The mesh file.
        path: PathBuf,
    },
}
