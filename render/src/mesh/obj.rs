//! Wavefront OBJ files, read with `tobj`.
//!
//! Faces are triangulated (quads and n-gons as fans), every vertex gets a
//! single index (position and normal together), relative (negative) indices
//! are resolved, points and lines are skipped.
//!
//! # Groups and materials
//!
//! tobj treats `g` and `o` alike and starts a new model at every `usemtl`
//! (under the same name), and again each time a group name comes back later
//! in the file. [`load`] merges models by name to rebuild the file's groups,
//! in order of first appearance. Then:
//!
//! - a group whose faces all use one material (or none) is one
//!   [`MeshPart`] named after the group;
//! - a group whose faces use several materials is split into one part per
//!   material, named `group/material` (`group/default` for its faces that
//!   come before any `usemtl` or name a material the libraries do not
//!   define).
//!
//! Faces before any `g` or `o` belong to tobj's `unnamed_object`.
//!
//! A part's [`MeshPart::color`] is its material's `Kd`. A `Kd` with one
//! number is grey (`Kd r` means `Kd r r r`, as the MTL format says). A
//! missing material library is not an error: the parts simply have no
//! color. A material library that exists but cannot be read or parsed is.
//!
//! # Normals
//!
//! [`MeshPart::normals`] is `Some` only when every vertex of the part has a
//! `vn`; they are scaled to unit length (a zero normal stays zero).
//!
//! # Errors
//!
//! A file that cannot be read is [`MeshError::Io`]; a syntax error, an index
//! that refers to no vertex (0, past the vertices defined so far, or
//! before the first one) or a non-finite position is [`MeshError::Parse`]
//! with the line number; a file without a single triangle is
//! [`MeshError::NoTriangles`]. Garbage input gives one of these, never a
//! panic: indices are checked here before tobj sees them, because tobj's
//! own arithmetic on hostile indices can overflow. Vertex colors
//! (`v x y z r g b`) are ignored.

use super::{MeshError, MeshFile, MeshPart};
use glam::Vec3;
use std::cell::RefCell;
use std::collections::HashMap;
use std::io::{self, BufRead, Read};
use std::path::{Path, PathBuf};

/// Reads a Wavefront OBJ file and the material libraries it names (`mtllib`,
/// resolved against the OBJ file's folder).
///
/// See the [module documentation](self) for how groups, materials, normals
/// and errors are handled.
pub fn load(path: &Path) -> Result<MeshFile, MeshError> {
    let bytes = std::fs::read(path).map_err(|source| MeshError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    let text = String::from_utf8_lossy(&bytes);
    let parse_error = |message: String| MeshError::Parse {
        path: path.to_path_buf(),
        message,
    };
    let text = prepare(&text).map_err(parse_error)?;

    let folder = path.parent().unwrap_or(Path::new("")).to_path_buf();
    let library_error: RefCell<Option<LibraryError>> = RefCell::new(None);
    // tobj's optional features add fields to LoadOptions.
    #[allow(clippy::needless_update)]
    let options = tobj::LoadOptions {
        single_index: true,
        triangulate: true,
        ignore_points: true,
        ignore_lines: true,
        ..Default::default()
    };
    let mut reader = LineCounter::new(text.as_bytes());
    let loaded = tobj::load_obj_buf(&mut reader, &options, |name| {
        match load_library(&folder, name) {
            Ok(materials) => {
                // Later definitions of a name win, as in tobj.
                let names = materials
                    .iter()
                    .enumerate()
                    .map(|(i, m)| (m.name.clone(), i))
                    .collect();
                Ok((materials, names))
            }
            Err(error) => {
                if let Some(error) = error {
                    library_error.borrow_mut().get_or_insert(error);
                }
                Err(tobj::LoadError::OpenFileFailed)
            }
        }
    });
    let (models, materials) = match loaded {
        Ok(loaded) => loaded,
        Err(error) => {
            return Err(parse_error(format!("line {}: {error}", reader.line())));
        }
    };
    if let Some(error) = library_error.into_inner() {
        return Err(error.into_mesh_error(path));
    }
    // A failed library load was either a missing file (silently no colors)
    // or an error returned above.
    let materials = materials.unwrap_or_default();

    let parts = build_parts(models, &materials).map_err(parse_error)?;
    if parts.is_empty() {
        return Err(MeshError::NoTriangles {
            path: path.to_path_buf(),
        });
    }
    Ok(MeshFile {
        parts,
        lights: Vec::new(),
    })
}

/// Merges tobj's models into parts: by name first (rebuilding groups), then
/// split by material when a group has several.
fn build_parts(
    models: Vec<tobj::Model>,
    materials: &[tobj::Material],
) -> Result<Vec<MeshPart>, String> {
    // Groups in first-seen order, each with its parts by material id.
    let mut groups: Vec<Group> = Vec::new();
    let mut group_index: HashMap<String, usize> = HashMap::new();
    for model in models {
        let mesh = model.mesh;
        if mesh.indices.len() < 3 {
            continue;
        }
        // An unknown material id (cannot happen with tobj, but cheap to
        // guard) counts as no material.
        let material = mesh.material_id.filter(|&id| id < materials.len());
        let i = *group_index.entry(model.name.clone()).or_insert_with(|| {
            groups.push(Group {
                name: model.name,
                by_material: Vec::new(),
            });
            groups.len() - 1
        });
        let group = &mut groups[i].by_material;
        let part = match group.iter_mut().position(|(m, _)| *m == material) {
            Some(i) => &mut group[i].1,
            None => {
                group.push((material, Accumulated::default()));
                &mut group.last_mut().expect("just pushed").1
            }
        };
        part.append(&mesh);
    }

    let mut parts = Vec::new();
    for Group {
        name: group_name,
        by_material,
    } in groups
    {
        let split = by_material.len() > 1;
        for (material, acc) in by_material {
            let material = material.map(|id| &materials[id]);
            let name = match (split, material) {
                (false, _) => group_name.clone(),
                (true, Some(m)) => format!("{group_name}/{}", m.name),
                (true, None) => format!("{group_name}/default"),
            };
            let color = match material.and_then(|m| m.diffuse) {
                Some(kd) => {
                    let kd = Vec3::from_array(kd);
                    if !kd.is_finite() || kd.min_element() < 0.0 {
                        return Err(format!(
                            "material {:?}: Kd must be finite and >= 0, got {kd}",
                            material.map_or("", |m| m.name.as_str())
                        ));
                    }
                    Some(kd)
                }
                None => None,
            };
            if let Some(p) = acc.positions.iter().find(|p| !p.is_finite()) {
                return Err(format!(
                    "group {group_name:?}: vertex position {p} is not finite"
                ));
            }
            parts.push(MeshPart {
                name,
                positions: acc.positions,
                normals: acc.normals,
                triangles: acc.triangles,
                color,
            });
        }
    }
    Ok(parts)
}

/// A group of the file: its name and its parts, by material id.
struct Group {
    name: String,
    by_material: Vec<(Option<usize>, Accumulated)>,
}

/// One part being assembled from several tobj models.
struct Accumulated {
    positions: Vec<Vec3>,
    /// `None` as soon as one appended model lacks normals.
    normals: Option<Vec<Vec3>>,
    triangles: Vec<[u32; 3]>,
}

impl Default for Accumulated {
    fn default() -> Self {
        Self {
            positions: Vec::new(),
            normals: Some(Vec::new()),
            triangles: Vec::new(),
        }
    }
}

impl Accumulated {
    /// Appends a triangulated, single-index tobj mesh.
    fn append(&mut self, mesh: &tobj::Mesh) {
        let base = self.positions.len() as u32;
        let vertex_count = mesh.positions.len() / 3;
        self.positions.extend(
            mesh.positions
                .chunks_exact(3)
                .map(|p| Vec3::new(p[0], p[1], p[2])),
        );
        // tobj stores a normal only for the vertices whose face corner has
        // one: anything but one normal per vertex cannot be lined up.
        if mesh.normals.len() == vertex_count * 3 {
            if let Some(normals) = &mut self.normals {
                normals.extend(
                    mesh.normals
                        .chunks_exact(3)
                        .map(|n| Vec3::new(n[0], n[1], n[2]).normalize_or_zero()),
                );
            }
        } else {
            self.normals = None;
        }
        self.triangles.extend(
            mesh.indices
                .chunks_exact(3)
                .map(|t| [base + t[0], base + t[1], base + t[2]]),
        );
    }
}

/// Checks the file line by line before tobj reads it, and returns the text
/// tobj gets (same lines, so line numbers hold):
///
/// - every face and line index must not be 0 and must name an element
///   (`v`, `vt` or `vn`) already defined, counting back from the last one
///   for negative indices (tobj's own arithmetic on others can overflow,
///   and it reports some of them only at the end of the group);
/// - a face needs at least one vertex (tobj reports an empty one late);
/// - positions must be finite;
/// - vertex colors (`v x y z r g b`) are dropped: they are not used, and
///   tobj mislays them when only some vertices have one.
///
/// Errors carry the 1-based line number.
fn prepare(text: &str) -> Result<String, String> {
    let mut out = String::with_capacity(text.len() + 1);
    // Elements defined so far: positions, texture coordinates, normals.
    let mut counts = [0usize; 3];
    for (number, line) in text.lines().enumerate() {
        let line_no = number + 1;
        let mut words = line.split_whitespace();
        match words.next() {
            Some("v") => {
                counts[0] += 1;
                let values: Vec<&str> = words.collect();
                let xyz: Vec<f32> = values
                    .iter()
                    .take(3)
                    .filter_map(|w| w.parse().ok())
                    .collect();
                if xyz.iter().any(|c| !c.is_finite()) {
                    return Err(format!("line {line_no}: vertex position is not finite"));
                }
                if values.len() == 6 {
                    out.push_str("v ");
                    out.push_str(&values[..3].join(" "));
                    out.push('\n');
                    continue;
                }
            }
            Some("vt") => counts[1] += 1,
            Some("vn") => counts[2] += 1,
            Some(keyword @ ("f" | "l")) => {
                let mut corners = 0;
                for corner in words {
                    corners += 1;
                    for (kind, field) in corner.split('/').take(3).enumerate() {
                        if field.is_empty() {
                            continue;
                        }
                        // Anything that is not an integer is tobj's to report.
                        let Ok(index) = field.parse::<i64>() else {
                            continue;
                        };
                        let defined = counts[kind];
                        let what = ["vertex", "texture coordinate", "normal"][kind];
                        if index == 0 || index.unsigned_abs() > defined as u64 {
                            return Err(format!(
                                "line {line_no}: {what} index {index} refers to no {what} \
                                 ({defined} defined so far; indices start at 1, negative ones \
                                 count back from the last)"
                            ));
                        }
                    }
                }
                if corners == 0 {
                    let what = if keyword == "f" { "face" } else { "line" };
                    return Err(format!("line {line_no}: {what} without vertices"));
                }
            }
            _ => {}
        }
        out.push_str(line);
        out.push('\n');
    }
    Ok(out)
}

/// Why a material library could not be used (`Err(None)` from
/// [`load_library`] means "missing", which is not an error).
enum LibraryError {
    Io { path: PathBuf, source: io::Error },
    Parse { path: PathBuf, message: String },
}

impl LibraryError {
    /// The error of the OBJ file at `obj` that names this library. An
    /// unreadable library is an I/O error on the library's own path.
    fn into_mesh_error(self, obj: &Path) -> MeshError {
        match self {
            LibraryError::Io { path, source } => MeshError::Io { path, source },
            LibraryError::Parse { path, message } => MeshError::Parse {
                path: obj.to_path_buf(),
                message: format!("material library {}: {message}", path.display()),
            },
        }
    }
}

/// Loads the material library `name` (the rest of an `mtllib` line),
/// relative to `folder`. When no file has that whole name and it contains
/// spaces, each word is tried as a file of its own (the MTL format allows
/// several libraries on one line) and the materials are concatenated.
/// `Err(None)`: no such file.
fn load_library(folder: &Path, name: &Path) -> Result<Vec<tobj::Material>, Option<LibraryError>> {
    if name.as_os_str().is_empty() {
        return Err(None);
    }
    let whole = folder.join(name);
    match load_one_library(&whole) {
        Err(None) => {}
        other => return other,
    }
    let words: Vec<&str> = name
        .to_str()
        .map(|s| s.split_whitespace().collect())
        .unwrap_or_default();
    if words.len() < 2 {
        return Err(None);
    }
    let mut materials = Vec::new();
    let mut found = false;
    for word in words {
        match load_one_library(&folder.join(word)) {
            Ok(more) => {
                found = true;
                materials.extend(more);
            }
            Err(None) => {}
            Err(error) => return Err(error),
        }
    }
    if found {
        Ok(materials)
    } else {
        Err(None)
    }
}

/// Reads and parses one MTL file; `Err(None)` when it does not exist.
fn load_one_library(path: &Path) -> Result<Vec<tobj::Material>, Option<LibraryError>> {
    let bytes = match std::fs::read(path) {
        Ok(bytes) => bytes,
        Err(e) if e.kind() == io::ErrorKind::NotFound => return Err(None),
        Err(source) => {
            return Err(Some(LibraryError::Io {
                path: path.to_path_buf(),
                source,
            }))
        }
    };
    let parse_error = |message: String| {
        Some(LibraryError::Parse {
            path: path.to_path_buf(),
            message,
        })
    };
    let text = normalize_library(&String::from_utf8_lossy(&bytes)).map_err(parse_error)?;
    let mut reader = LineCounter::new(text.as_bytes());
    match tobj::load_mtl_buf(&mut reader) {
        Ok((materials, _)) => Ok(materials),
        Err(error) => Err(parse_error(format!("line {}: {error}", reader.line()))),
    }
}

/// Rewrites a library so tobj can read it safely: `Ka`/`Kd`/`Ks`/`Ke`
/// with one number becomes three equal numbers (the MTL rule); with two
/// numbers, or none, it is an error (tobj would panic on it). Line numbers
/// are kept.
fn normalize_library(text: &str) -> Result<String, String> {
    let mut out = String::with_capacity(text.len() + 16);
    for (number, line) in text.lines().enumerate() {
        let mut words = line.split_whitespace();
        let key = words.next();
        if let Some(key @ ("Ka" | "Kd" | "Ks" | "Ke")) = key {
            let values: Vec<&str> = words.collect();
            match values.len() {
                1 if values[0].parse::<f32>().is_ok() => {
                    let v = values[0];
                    out.push_str(&format!("{key} {v} {v} {v}\n"));
                    continue;
                }
                0..=2 => {
                    return Err(format!(
                        "line {}: {key} needs one or three numbers",
                        number + 1
                    ));
                }
                _ => {}
            }
        }
        out.push_str(line);
        out.push('\n');
    }
    Ok(out)
}

/// A `BufRead` that counts the lines handed out, so that tobj's errors
/// (which carry no position) can name the line they stopped at.
struct LineCounter<'a> {
    data: &'a [u8],
    /// Newlines consumed so far.
    newlines: usize,
    /// Whether the last consumed byte was a newline (or nothing was read).
    at_line_start: bool,
}

impl<'a> LineCounter<'a> {
    fn new(data: &'a [u8]) -> Self {
        Self {
            data,
            newlines: 0,
            at_line_start: true,
        }
    }

    /// The 1-based number of the line read last.
    fn line(&self) -> usize {
        if self.at_line_start {
            self.newlines.max(1)
        } else {
            self.newlines + 1
        }
    }
}

impl Read for LineCounter<'_> {
    fn read(&mut self, buf: &mut [u8]) -> io::Result<usize> {
        let n = buf.len().min(self.data.len());
        buf[..n].copy_from_slice(&self.data[..n]);
        self.consume(n);
        Ok(n)
    }
}

impl BufRead for LineCounter<'_> {
    fn fill_buf(&mut self) -> io::Result<&[u8]> {
        Ok(self.data)
    }

    fn consume(&mut self, amount: usize) {
        let (taken, rest) = self.data.split_at(amount.min(self.data.len()));
        if let Some(&last) = taken.last() {
            self.newlines += taken.iter().filter(|&&b| b == b'\n').count();
            self.at_line_start = last == b'\n';
        }
        self.data = rest;
    }
}
