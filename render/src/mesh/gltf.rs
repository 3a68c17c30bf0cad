//! glTF 2.0 files, `.gltf` (JSON, with external or `data:` buffers) and
//! `.glb` (binary), read with the `gltf` crate.
//!
//! # Geometry
//!
//! [`load`] walks the node trees of the default scene (the first scene when
//! the file names none; every root node when it has no scene at all),
//! composing each node's transform with its parent's
//! (`world_from_node = world_from_parent · parent_from_node`), and turns
//! every mesh primitive of mode `TRIANGLES`, `TRIANGLE_STRIP` or
//! `TRIANGLE_FAN` into one [`MeshPart`], in the file's space:
//!
//! - positions go through `world_from_node`; normals through the inverse
//!   transpose of its upper 3×3, then to unit length (no normals when that
//!   matrix is singular);
//! - when the transform mirrors (negative determinant) the triangles'
//!   winding is reversed, as the glTF spec requires, so front faces stay
//!   counter-clockwise;
//! - without an `indices` accessor the vertices are taken in order;
//! - [`MeshPart::color`] is the material's `baseColorFactor` (RGB, linear);
//!   primitives without a material have no color; textures are ignored;
//! - the part is named after the node, else its mesh, else `node_N`, with
//!   `/P` (the primitive's index in the mesh) appended when the mesh has
//!   more than one triangle primitive. Names are not made unique.
//!
//! Points and lines are skipped; skins and morph targets are ignored (the
//! rest pose is read). Accessors of any component type are accepted (with
//! `normalized` integers as `KHR_mesh_quantization` allows), sparse ones
//! included.
//!
//! # Lights (`KHR_lights_punctual`)
//!
//! Each node that carries a light gives one plain uberlight
//! ([`lightrig::LightDesc`], named after the light, else `gltf_light_N`
//! with N its index in the file's light list). Names become EXR layer
//! names, so `.` becomes `_` (Blender's `Spot.001` is `Spot_001`), a
//! reserved layer name (`R`, `Z`, `beauty`, …) gets `gltf_` in front, and
//! `_2`, `_3`, … are appended when a name comes back within the file (one
//! light used by two nodes).
//!
//! - **Placement**: a [`Placement::Matrix`] built from the node's
//!   `world_from_node`, made rigid (glTF says the node's scale does not
//!   affect a light): the apex at the node's origin; a glTF light looks
//!   down its local −Z with +Y up, ours looks down +Z with +y up and
//!   x = y × z (so +x is to the light's left), hence light space is the
//!   node frame turned 180° about its Y: z = −Z, y = Y, x = −X.
//! - **Spot**: a round superellipse (roundness 1) with
//!   `width = height = tan(innerConeAngle)` and the soft edge zone out to the
//!   outer cone: `width_edge = height_edge = tan(outerConeAngle) −
//!   tan(innerConeAngle)`, smoothstep. The angles are clamped to
//!   [0, [`MAX_CONE_ANGLE_DEGREES`]] (the tangent of 90° is infinite) and
//!   inner to at most outer. `range` becomes a soft cutoff along the axis,
//!   full up to `range / 2` and zero at `range` (glTF's recommended window
//!   also reaches zero at `range`).
//! - **Point**: no shape (`shape: None`), radial rays; `range` is ignored
//!   (our cutoff measures depth along the axis, which has no meaning for a
//!   point light).
//! - **Directional**: no shape, [`Rays::Parallel`] along the light's +Z,
//!   no distance falloff.
//! - **Intensity, plainly: K = glTF intensity / π.** glTF is physically
//!   based: a spot or point light's intensity I is in candela, a directional
//!   light's E in lux, world units are metres, and a surface's base color
//!   is a Lambertian albedo ρ, whose luminance is ρ · I · cos θ / (π d²).
//!   lightrig shades with RenderMan's convention (Kd · K · cos θ for a
//!   light delivering K), so K = I / π, with inverse-square falloff for
//!   spot and point lights (falloff 2, canonical distance L = 1 m:
//!   K · (1/d)² = I / (π d²)), and K = E / π with no falloff for a
//!   directional light. A pixel then holds the luminance in cd/m² that a
//!   physically based glTF viewer computes at exposure 1 (the mapping the
//!   project uses for every physical scene it converts). No
//!   683 lm/W or 4π factor is applied: units stay photometric. The maximum
//!   intensity M keeps its default (2 K, appendix B's clamp near the apex).
//! - `color` is the light's color (linear RGB); everything else keeps the
//!   [`LightParams`] defaults (no beam distribution, no cuton, ambient 0).
//!
//! Lights are in the file's space, like the parts: an object's own
//! transform in the `.rig` scene is applied by whoever places the file.
//!
//! # Errors
//!
//! A file that cannot be read, or an external buffer that cannot, is
//! [`MeshError::Io`] naming that file. A file that is not glTF, fails the
//! `gltf` crate's validation, has an accessor, buffer view or index that
//! points outside its data, a node reached twice (a cycle), or non-finite
//! numbers is [`MeshError::Parse`]; a file whose scene yields no triangle
//! (even if it has lights) is [`MeshError::NoTriangles`]. Every offset, length
//! and index is checked here, so a truncated or hostile file gives one of
//! these errors, never a panic: this module reads accessors and buffers
//! itself instead of through `gltf`'s readers, which trust their input.

use super::{MeshError, MeshFile, MeshPart};
use glam::{Mat3, Mat4, Quat, Vec3};
use gltf::accessor::{sparse::IndexType, DataType, Dimensions};
use gltf::khr_lights_punctual::Kind;
use gltf::mesh::{Mode, Semantic};
use lightrig::{CutParams, LightDesc, LightParams, Placement, Rays, ShapeParams, SideEdges};
use std::collections::HashSet;
use std::path::{Path, PathBuf};

/// The widest cone half-angle a spot light keeps, in degrees: glTF allows
/// up to 90°, whose tangent (our shape's width at unit distance) is
/// infinite; wider angles are clamped to this (tan ≈ 115).
pub const MAX_CONE_ANGLE_DEGREES: f32 = 89.5;

/// Largest element count of an accessor without a buffer view (zeros plus
/// sparse values), whose size is otherwise bounded by nothing in the file.
const MAX_VIEWLESS_ELEMENTS: usize = 1 << 24;

/// Reads a `.gltf` or `.glb` file (the format is told by its first bytes,
/// not its name) with its external buffers (resolved against the file's
/// folder). Images are not read.
///
/// See the [module documentation](self) for what is read and how lights are
/// converted.
pub fn load(path: &Path) -> Result<MeshFile, MeshError> {
    let bytes = std::fs::read(path).map_err(|source| MeshError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    let parse_error = |message: String| MeshError::Parse {
        path: path.to_path_buf(),
        message,
    };
    let is_glb_name = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("glb"));
    check_glb_header(&bytes, is_glb_name).map_err(parse_error)?;
    let gltf::Gltf { document, blob } = gltf::Gltf::from_slice_without_validation(&bytes)
        .map_err(|e| parse_error(format!("not a glTF file: {e}")))?;
    // The gltf crate's validation indexes accessors unchecked for POSITION:
    // check those indices first, then validate.
    let root = document.into_json();
    check_attribute_indices(&root).map_err(parse_error)?;
    let document = gltf::Document::from_json(root).map_err(|e| parse_error(e.to_string()))?;

    let folder = path.parent().unwrap_or(Path::new(""));
    let buffers = load_buffers(&document, folder, blob, path)?;
    let (parts, lights) = walk_scene(&document, &buffers).map_err(parse_error)?;
    if parts.is_empty() {
        return Err(MeshError::NoTriangles {
            path: path.to_path_buf(),
        });
    }
    Ok(MeshFile { parts, lights })
}

/// Checks a GLB header (when the bytes start with the `glTF` magic) before
/// the gltf crate does arithmetic on its length. A file named `.glb`
/// without the magic is an error too (it would otherwise be reported as
/// bad JSON).
fn check_glb_header(bytes: &[u8], is_glb_name: bool) -> Result<(), String> {
    if !bytes.starts_with(b"glTF") {
        if is_glb_name
            && !bytes
                .first()
                .is_some_and(|&b| b == b'{' || b.is_ascii_whitespace())
        {
            return Err("not a GLB file (it does not start with the glTF magic)".into());
        }
        return Ok(());
    }
    let word = |at: usize| {
        bytes
            .get(at..at + 4)
            .map(|b| u32::from_le_bytes([b[0], b[1], b[2], b[3]]))
    };
    let (Some(version), Some(length)) = (word(4), word(8)) else {
        return Err(format!(
            "truncated GLB header ({} bytes, 12 needed)",
            bytes.len()
        ));
    };
    if version != 2 {
        return Err(format!("GLB version {version} (only 2 is supported)"));
    }
    // Header (12) plus one chunk header (8).
    if length < 20 {
        return Err(format!(
            "GLB header gives a length of {length} bytes, too short"
        ));
    }
    if length as usize > bytes.len() {
        return Err(format!(
            "GLB header gives a length of {length} bytes but the file has {} (truncated?)",
            bytes.len()
        ));
    }
    Ok(())
}

/// Every primitive attribute must name an existing accessor.
fn check_attribute_indices(root: &gltf::json::Root) -> Result<(), String> {
    for (m, mesh) in root.meshes.iter().enumerate() {
        for (p, primitive) in mesh.primitives.iter().enumerate() {
            for index in primitive.attributes.values() {
                if index.value() >= root.accessors.len() {
                    return Err(format!(
                        "meshes[{m}].primitives[{p}]: attribute accessor {} does not exist \
                         ({} accessors)",
                        index.value(),
                        root.accessors.len()
                    ));
                }
            }
        }
    }
    Ok(())
}

/// Reads every buffer: the GLB binary chunk, a `data:` URI, or a file.
fn load_buffers(
    document: &gltf::Document,
    folder: &Path,
    mut blob: Option<Vec<u8>>,
    path: &Path,
) -> Result<Vec<Vec<u8>>, MeshError> {
    let parse_error = |message: String| MeshError::Parse {
        path: path.to_path_buf(),
        message,
    };
    let mut buffers = Vec::new();
    for buffer in document.buffers() {
        let i = buffer.index();
        let data = match buffer.source() {
            gltf::buffer::Source::Bin => blob.take().ok_or_else(|| {
                parse_error(format!(
                    "buffer {i} is the GLB binary chunk, which the file does not have"
                ))
            })?,
            gltf::buffer::Source::Uri(uri) => match resolve_uri(uri, folder) {
                Ok(Resource::Data(data)) => data,
                Ok(Resource::File(file)) => {
                    std::fs::read(&file).map_err(|source| MeshError::Io { path: file, source })?
                }
                Err(message) => return Err(parse_error(format!("buffer {i}: {message}"))),
            },
        };
        if data.len() < buffer.length() {
            return Err(parse_error(format!(
                "buffer {i}: byteLength is {} but only {} bytes are there",
                buffer.length(),
                data.len()
            )));
        }
        buffers.push(data);
    }
    Ok(buffers)
}

/// Where a URI's bytes are.
enum Resource {
    /// Decoded from a `data:` URI.
    Data(Vec<u8>),
    /// A file to read.
    File(PathBuf),
}

/// Resolves a buffer URI: `data:…;base64,…`, `file:` or a relative
/// (percent-encoded) path against `folder`.
fn resolve_uri(uri: &str, folder: &Path) -> Result<Resource, String> {
    if let Some(rest) = uri.strip_prefix("data:") {
        let Some((_, payload)) = rest.split_once(";base64,") else {
            return Err("only base64 data: URIs are supported".into());
        };
        return decode_base64(payload).map(Resource::Data);
    }
    if let Some(rest) = uri
        .strip_prefix("file://")
        .or_else(|| uri.strip_prefix("file:"))
    {
        return Ok(Resource::File(PathBuf::from(percent_decode(rest)?)));
    }
    if uri.contains(':') {
        return Err(format!("unsupported URI scheme in {uri:?}"));
    }
    Ok(Resource::File(folder.join(percent_decode(uri)?)))
}

/// Decodes `%XX` escapes; the result must be UTF-8.
fn percent_decode(text: &str) -> Result<String, String> {
    let bytes = text.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' {
            let hex = bytes
                .get(i + 1..i + 3)
                .and_then(|h| std::str::from_utf8(h).ok())
                .and_then(|h| u8::from_str_radix(h, 16).ok())
                .ok_or_else(|| format!("bad percent escape in URI {text:?}"))?;
            out.push(hex);
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    String::from_utf8(out).map_err(|_| format!("URI {text:?} does not decode to UTF-8"))
}

/// Decodes standard or URL-safe base64, ignoring whitespace; `=` may only
/// end the text.
fn decode_base64(text: &str) -> Result<Vec<u8>, String> {
    let mut out = Vec::with_capacity(text.len() / 4 * 3 + 3);
    let mut accumulator: u32 = 0;
    let mut bits = 0;
    let mut padded = false;
    for c in text.bytes() {
        let value = match c {
            b'A'..=b'Z' => c - b'A',
            b'a'..=b'z' => c - b'a' + 26,
            b'0'..=b'9' => c - b'0' + 52,
            b'+' | b'-' => 62,
            b'/' | b'_' => 63,
            b'=' => {
                padded = true;
                continue;
            }
            b' ' | b'\t' | b'\r' | b'\n' => continue,
            _ => return Err(format!("invalid base64 character {:?}", c as char)),
        };
        if padded {
            return Err("base64 data continues after '=' padding".into());
        }
        accumulator = (accumulator << 6) | u32::from(value);
        bits += 6;
        if bits >= 8 {
            bits -= 8;
            out.push((accumulator >> bits) as u8);
            accumulator &= (1 << bits) - 1;
        }
    }
    Ok(out)
}

/// Walks the scene's node trees; returns the parts and lights.
fn walk_scene(
    document: &gltf::Document,
    buffers: &[Vec<u8>],
) -> Result<(Vec<MeshPart>, Vec<LightDesc>), String> {
    let node_count = document.nodes().len();
    let roots: Vec<gltf::Node> = match document
        .default_scene()
        .or_else(|| document.scenes().next())
    {
        Some(scene) => scene.nodes().collect(),
        None => {
            let mut is_child = vec![false; node_count];
            for node in document.nodes() {
                for child in node.children() {
                    is_child[child.index()] = true;
                }
            }
            document.nodes().filter(|n| !is_child[n.index()]).collect()
        }
    };

    let mut parts = Vec::new();
    let mut lights = Vec::new();
    let mut light_names = HashSet::new();
    let mut visited = vec![false; node_count];
    // Depth first, children in file order; an explicit stack so a deep
    // hierarchy cannot overflow the call stack.
    let mut stack: Vec<(gltf::Node, Mat4)> = roots
        .into_iter()
        .rev()
        .map(|n| (n, Mat4::IDENTITY))
        .collect();
    while let Some((node, world_from_parent)) = stack.pop() {
        let n = node.index();
        if std::mem::replace(&mut visited[n], true) {
            return Err(format!(
                "node {n} is reached twice (glTF nodes must form trees)"
            ));
        }
        let world_from_node = world_from_parent * parent_from_node(&node)?;
        if !world_from_node.is_finite() {
            return Err(format!("node {n}: its world transform is not finite"));
        }
        if let Some(mesh) = node.mesh() {
            add_mesh(&node, &mesh, world_from_node, buffers, &mut parts)?;
        }
        if let Some(light) = node.light() {
            let base = light_name(light.name(), light.index());
            let mut name = base.clone();
            let mut k = 2;
            while !light_names.insert(name.clone()) {
                name = format!("{base}_{k}");
                k += 1;
            }
            let params = light_params(&light, world_from_node)
                .map_err(|m| format!("node {n}: light {}: {m}", light.index()))?;
            lights.push(LightDesc {
                name,
                params,
                // Enabled, lights every object, no blockers, shadows or
                // textures.
                ..LightDesc::default()
            });
        }
        let children: Vec<gltf::Node> = node.children().collect();
        for child in children.into_iter().rev() {
            stack.push((child, world_from_node));
        }
    }
    Ok((parts, lights))
}

/// A light's name as an EXR layer can carry it: the file's name with `.`
/// replaced by `_` (Blender writes `Spot.001`), `gltf_` put before a
/// reserved layer name, `gltf_light_N` when the light has no name.
fn light_name(name: Option<&str>, index: usize) -> String {
    match name {
        Some(name) if !name.is_empty() => {
            let name = name.replace('.', "_");
            if rig::RESERVED_NAMES.contains(&name.as_str()) {
                format!("gltf_{name}")
            } else {
                name
            }
        }
        _ => format!("gltf_light_{index}"),
    }
}

/// A node's local transform (its matrix, or translation · rotation · scale
/// with the quaternion normalized).
fn parent_from_node(node: &gltf::Node) -> Result<Mat4, String> {
    match node.transform() {
        gltf::scene::Transform::Matrix { matrix } => Ok(Mat4::from_cols_array_2d(&matrix)),
        gltf::scene::Transform::Decomposed {
            translation,
            rotation,
            scale,
        } => {
            let q = Quat::from_array(rotation);
            let length = q.length();
            if !(length.is_finite() && length > 1e-6) {
                return Err(format!(
                    "node {}: rotation {rotation:?} is not a usable quaternion",
                    node.index()
                ));
            }
            Ok(Mat4::from_scale_rotation_translation(
                Vec3::from_array(scale),
                q / length,
                Vec3::from_array(translation),
            ))
        }
    }
}

/// Appends one part per triangle primitive of `mesh`, placed by
/// `world_from_node`.
fn add_mesh(
    node: &gltf::Node,
    mesh: &gltf::Mesh,
    world_from_node: Mat4,
    buffers: &[Vec<u8>],
    parts: &mut Vec<MeshPart>,
) -> Result<(), String> {
    let base = [node.name(), mesh.name()]
        .into_iter()
        .flatten()
        .find(|s| !s.is_empty())
        .map(str::to_string)
        .unwrap_or_else(|| format!("node_{}", node.index()));
    let primitives: Vec<gltf::Primitive> = mesh
        .primitives()
        .filter(|p| {
            matches!(
                p.mode(),
                Mode::Triangles | Mode::TriangleStrip | Mode::TriangleFan
            ) && p.get(&Semantic::Positions).is_some()
        })
        .collect();

    let linear = Mat3::from_mat4(world_from_node);
    let determinant = linear.determinant();
    let normal_matrix =
        Some(linear.inverse().transpose()).filter(|m| determinant != 0.0 && m.is_finite());
    let mirrored = determinant < 0.0;

    for primitive in &primitives {
        let context = |message: String| {
            format!(
                "mesh {} ({}) primitive {}: {message}",
                mesh.index(),
                mesh.name().unwrap_or("unnamed"),
                primitive.index()
            )
        };
        let Some(position_accessor) = primitive.get(&Semantic::Positions) else {
            continue;
        };
        let positions = read_vec3(&position_accessor, buffers, "POSITION").map_err(context)?;
        let vertex_count = positions.len();
        let normals = match primitive.get(&Semantic::Normals) {
            Some(accessor) => {
                let normals = read_vec3(&accessor, buffers, "NORMAL").map_err(context)?;
                if normals.len() != vertex_count {
                    return Err(context(format!(
                        "NORMAL has {} items but POSITION has {vertex_count}",
                        normals.len()
                    )));
                }
                Some(normals)
            }
            None => None,
        };
        let indices = match primitive.indices() {
            Some(accessor) => read_indices(&accessor, buffers, vertex_count).map_err(context)?,
            None => {
                let count = u32::try_from(vertex_count)
                    .map_err(|_| context(format!("{vertex_count} vertices is too many")))?;
                (0..count).collect()
            }
        };
        let mut triangles = assemble(primitive.mode(), &indices).map_err(context)?;
        if triangles.is_empty() {
            continue;
        }
        if mirrored {
            for t in &mut triangles {
                t.swap(1, 2);
            }
        }

        let positions: Vec<Vec3> = positions
            .into_iter()
            .map(|p| world_from_node.transform_point3(p))
            .collect();
        if let Some(p) = positions.iter().find(|p| !p.is_finite()) {
            return Err(context(format!("position {p} is not finite")));
        }
        let normals = match (normals, normal_matrix) {
            (Some(normals), Some(m)) => Some(
                normals
                    .into_iter()
                    .map(|n| (m * n).normalize_or_zero())
                    .collect(),
            ),
            _ => None,
        };
        let color = match primitive.material().index() {
            Some(_) => {
                let [r, g, b, _] = primitive
                    .material()
                    .pbr_metallic_roughness()
                    .base_color_factor();
                let color = Vec3::new(r, g, b);
                if !color.is_finite() {
                    return Err(context("baseColorFactor is not finite".into()));
                }
                Some(color)
            }
            None => None,
        };
        let name = if primitives.len() == 1 {
            base.clone()
        } else {
            format!("{base}/{}", primitive.index())
        };
        parts.push(MeshPart {
            name,
            positions,
            normals,
            triangles,
            color,
        });
    }
    Ok(())
}

/// Triangles from an index list of the given mode (glTF spec, 3.7.2.1).
fn assemble(mode: Mode, indices: &[u32]) -> Result<Vec<[u32; 3]>, String> {
    let n = indices.len();
    Ok(match mode {
        Mode::Triangles => {
            if !n.is_multiple_of(3) {
                return Err(format!("{n} indices for TRIANGLES is not a multiple of 3"));
            }
            indices
                .chunks_exact(3)
                .map(|t| [t[0], t[1], t[2]])
                .collect()
        }
        Mode::TriangleStrip => (0..n.saturating_sub(2))
            .map(|i| {
                let odd = i % 2;
                [indices[i], indices[i + 1 + odd], indices[i + 2 - odd]]
            })
            .collect(),
        Mode::TriangleFan => (0..n.saturating_sub(2))
            .map(|i| [indices[i + 1], indices[i + 2], indices[0]])
            .collect(),
        _ => Vec::new(),
    })
}

/// Reads a VEC3 accessor as floats.
fn read_vec3(
    accessor: &gltf::Accessor,
    buffers: &[Vec<u8>],
    what: &str,
) -> Result<Vec<Vec3>, String> {
    let values = read_accessor(accessor, buffers, Dimensions::Vec3, what)?;
    Ok(values
        .chunks_exact(3)
        .map(|c| Vec3::new(c[0] as f32, c[1] as f32, c[2] as f32))
        .collect())
}

/// Reads an index accessor (unsigned integers); every index must be below
/// `vertex_count`.
fn read_indices(
    accessor: &gltf::Accessor,
    buffers: &[Vec<u8>],
    vertex_count: usize,
) -> Result<Vec<u32>, String> {
    if !matches!(
        accessor.data_type(),
        DataType::U8 | DataType::U16 | DataType::U32
    ) || accessor.normalized()
    {
        return Err(format!(
            "indices accessor {} must hold unsigned integers, not {:?}{}",
            accessor.index(),
            accessor.data_type(),
            if accessor.normalized() {
                " (normalized)"
            } else {
                ""
            }
        ));
    }
    let values = read_accessor(accessor, buffers, Dimensions::Scalar, "indices")?;
    values
        .into_iter()
        .map(|v| {
            // Exact: the values are u8, u16 or u32.
            let index = v as u32;
            if (index as usize) < vertex_count {
                Ok(index)
            } else {
                Err(format!(
                    "index {index} is out of range ({vertex_count} vertices)"
                ))
            }
        })
        .collect()
}

/// The bytes of a buffer view, checked against its buffer.
fn view_bytes<'b>(view: &gltf::buffer::View, buffers: &'b [Vec<u8>]) -> Result<&'b [u8], String> {
    let buffer = buffers.get(view.buffer().index()).ok_or_else(|| {
        format!(
            "buffer view {}: no buffer {}",
            view.index(),
            view.buffer().index()
        )
    })?;
    let start = view.offset();
    view.offset()
        .checked_add(view.length())
        .and_then(|end| buffer.get(start..end))
        .ok_or_else(|| {
            format!(
                "buffer view {} (bytes {start}, length {}) lies outside buffer {} ({} bytes)",
                view.index(),
                view.length(),
                view.buffer().index(),
                buffer.len()
            )
        })
}

/// One component of an accessor element, as a number (normalized integers
/// mapped to [0, 1] or [−1, 1] as the glTF spec says). `bytes` holds
/// exactly one component.
fn component(data_type: DataType, normalized: bool, bytes: &[u8]) -> f64 {
    let word = |n: usize| {
        let mut b = [0u8; 4];
        b[..n].copy_from_slice(&bytes[..n]);
        b
    };
    match data_type {
        DataType::I8 => {
            let v = f64::from(bytes[0] as i8);
            if normalized {
                (v / 127.0).max(-1.0)
            } else {
                v
            }
        }
        DataType::U8 => {
            let v = f64::from(bytes[0]);
            if normalized {
                v / 255.0
            } else {
                v
            }
        }
        DataType::I16 => {
            let b = word(2);
            let v = f64::from(i16::from_le_bytes([b[0], b[1]]));
            if normalized {
                (v / 32767.0).max(-1.0)
            } else {
                v
            }
        }
        DataType::U16 => {
            let b = word(2);
            let v = f64::from(u16::from_le_bytes([b[0], b[1]]));
            if normalized {
                v / 65535.0
            } else {
                v
            }
        }
        DataType::U32 => {
            let v = f64::from(u32::from_le_bytes(word(4)));
            if normalized {
                v / f64::from(u32::MAX)
            } else {
                v
            }
        }
        DataType::F32 => f64::from(f32::from_le_bytes(word(4))),
    }
}

/// Reads a whole accessor of the expected type as numbers, `count ×
/// components` long, with every offset and length checked (sparse
/// substitution included).
fn read_accessor(
    accessor: &gltf::Accessor,
    buffers: &[Vec<u8>],
    dimensions: Dimensions,
    what: &str,
) -> Result<Vec<f64>, String> {
    let a = accessor.index();
    if accessor.dimensions() != dimensions {
        return Err(format!(
            "{what}: accessor {a} is {:?}, expected {dimensions:?}",
            accessor.dimensions()
        ));
    }
    let components = dimensions.multiplicity();
    let data_type = accessor.data_type();
    let normalized = accessor.normalized();
    let component_size = data_type.size();
    let element_size = components * component_size;
    let count = accessor.count();
    let too_big = || format!("{what}: accessor {a} has an absurd count {count}");

    let mut values;
    if let Some(view) = accessor.view() {
        let bytes = view_bytes(&view, buffers)?;
        let stride = view.stride().unwrap_or(element_size);
        if stride < element_size {
            return Err(format!(
                "{what}: buffer view {} has stride {stride}, less than the {element_size}-byte \
                 elements of accessor {a}",
                view.index()
            ));
        }
        let offset = accessor.offset();
        if count > 0 {
            let needed = (count - 1)
                .checked_mul(stride)
                .and_then(|n| n.checked_add(offset))
                .and_then(|n| n.checked_add(element_size))
                .ok_or_else(too_big)?;
            if needed > bytes.len() {
                return Err(format!(
                    "{what}: accessor {a} needs {needed} bytes of buffer view {}, which has {}",
                    view.index(),
                    bytes.len()
                ));
            }
        }
        values = Vec::with_capacity(count * components);
        for i in 0..count {
            let start = offset + i * stride;
            let element = &bytes[start..start + element_size];
            values.extend(
                element
                    .chunks_exact(component_size)
                    .map(|c| component(data_type, normalized, c)),
            );
        }
    } else {
        if count > MAX_VIEWLESS_ELEMENTS {
            return Err(too_big());
        }
        values = vec![0.0; count * components];
    }

    if let Some(sparse) = accessor.sparse() {
        let k = sparse.count();
        let index_size = match sparse.indices().index_type() {
            IndexType::U8 => 1,
            IndexType::U16 => 2,
            IndexType::U32 => 4,
        };
        let slice =
            |view: gltf::buffer::View, offset: usize, size: usize| -> Result<&[u8], String> {
                let bytes = view_bytes(&view, buffers)?;
                k.checked_mul(size)
                    .and_then(|n| n.checked_add(offset))
                    .and_then(|end| bytes.get(offset..end))
                    .ok_or_else(|| {
                        format!(
                            "{what}: sparse accessor {a}: {k} items of {size} bytes from offset \
                         {offset} do not fit in buffer view {} ({} bytes)",
                            view.index(),
                            bytes.len()
                        )
                    })
            };
        let index_bytes = slice(
            sparse.indices().view(),
            sparse.indices().offset(),
            index_size,
        )?;
        let value_bytes = slice(
            sparse.values().view(),
            sparse.values().offset(),
            element_size,
        )?;
        for (index, value) in index_bytes
            .chunks_exact(index_size)
            .zip(value_bytes.chunks_exact(element_size))
        {
            let index = component(
                match index_size {
                    1 => DataType::U8,
                    2 => DataType::U16,
                    _ => DataType::U32,
                },
                false,
                index,
            ) as usize;
            if index >= count {
                return Err(format!(
                    "{what}: sparse accessor {a}: index {index} is out of range ({count} elements)"
                ));
            }
            for (c, bytes) in value.chunks_exact(component_size).enumerate() {
                values[index * components + c] = component(data_type, normalized, bytes);
            }
        }
    }
    Ok(values)
}

/// The uberlight for a `KHR_lights_punctual` light at a node (see the
/// module documentation for the conversion).
fn light_params(
    light: &gltf::khr_lights_punctual::Light,
    world_from_node: Mat4,
) -> Result<LightParams, String> {
    let intensity = light.intensity();
    if !(intensity.is_finite() && intensity >= 0.0) {
        return Err(format!("intensity {intensity} must be finite and >= 0"));
    }
    let color = Vec3::from_array(light.color());
    if !(color.is_finite() && color.min_element() >= 0.0) {
        return Err(format!("color {color} must be finite and >= 0"));
    }

    // Light space: apex at the node's origin, z = the node's −Z, y = its Y
    // made orthogonal to z, x = y × z; the node's scale is dropped.
    let apex = world_from_node.w_axis.truncate();
    let z = (-world_from_node.z_axis.truncate()).normalize_or_zero();
    let up = world_from_node.y_axis.truncate();
    let y = (up - up.dot(z) * z).normalize_or_zero();
    if z == Vec3::ZERO || y == Vec3::ZERO {
        return Err("the node's transform is singular: the light has no direction".into());
    }
    let x = y.cross(z);
    let world_from_light = Mat4::from_cols(
        x.extend(0.0),
        y.extend(0.0),
        z.extend(0.0),
        apex.extend(1.0),
    );

    let mut params = LightParams {
        placement: Placement::Matrix(world_from_light),
        // Candela (or lux) to RenderMan's convention: see the module docs.
        intensity: intensity / std::f32::consts::PI,
        color,
        ..LightParams::default()
    };
    match light.kind() {
        Kind::Spot {
            inner_cone_angle,
            outer_cone_angle,
        } => {
            if !(inner_cone_angle.is_finite() && outer_cone_angle.is_finite()) {
                return Err("cone angles must be finite".into());
            }
            let max = MAX_CONE_ANGLE_DEGREES.to_radians();
            let outer = outer_cone_angle.clamp(0.0, max);
            let inner = inner_cone_angle.clamp(0.0, outer);
            let (inner_tan, outer_tan) = (inner.tan(), outer.tan());
            let edge = (outer_tan - inner_tan).max(0.0);
            params.shape = Some(ShapeParams {
                width: inner_tan,
                height: inner_tan,
                edges: SideEdges::symmetric(edge, edge),
                roundness: 1.0,
                ..ShapeParams::default()
            });
            params.falloff = 2.0;
            params.falloff_distance = 1.0;
            if let Some(range) = light.range() {
                if !(range.is_finite() && range > 0.0) {
                    return Err(format!("range {range} must be finite and > 0"));
                }
                params.cut = CutParams {
                    cutoff: Some(range / 2.0),
                    cutoff_edge: range / 2.0,
                    ..CutParams::default()
                };
            }
        }
        Kind::Point => {
            params.shape = None;
            params.falloff = 2.0;
            params.falloff_distance = 1.0;
        }
        Kind::Directional => {
            params.shape = None;
            params.rays = Rays::Parallel;
            params.falloff = 0.0;
        }
    }
    Ok(params)
}
