//! `[[object]]`: a primitive or a mesh file, its transform, material and
//! shadow and light-selection flags.

use super::super::error::{Error, ErrorKind};
use super::super::node::Node;
use super::super::reader::{closest, Arity, TableReader, TableSpec, Val};
use crate::document::{Geometry, MaterialDesc, ObjectDesc, ObjectTransform, Primitive};
use crate::keys::default::{boolean, names, vec3};
use crate::keys::Group::{Other, Placement};
use crate::keys::KeyKind::{Bool, Globs, Names, Path, Vec3, Word};
use crate::keys::{key, name_key, words, KeyInfo, POSITIVE};

/// The size keys of the primitives.
const PRIMITIVE_KEYS: [&str; 5] = ["size", "radius", "height", "major_radius", "minor_radius"];

const KEYS: &[KeyInfo] = &[
    name_key("unique among objects in a file; what light-selection globs match"),
    key("primitive", Other, Word(&words(&KINDS)), None, "",
        "a built-in shape; an object has a `primitive` or a `mesh`"),
    key("mesh", Other, Path, None, "", "a .obj, .gltf or .glb file, relative to this file"),
    key("size", Other, POSITIVE, None, "world units",
        "a plane's side (default 1), or a box's extents, a number or [x, y, z] (default [1, 1, 1]); > 0"),
    key("radius", Other, POSITIVE, None, "world units",
        "of a sphere, cylinder, cone or disk, > 0; default 0.5"),
    key("height", Other, POSITIVE, None, "world units", "of a cylinder or cone, > 0; default 1"),
    key("major_radius", Other, POSITIVE, None, "world units", "of a torus, > 0; default 0.5"),
    key("minor_radius", Other, POSITIVE, None, "world units", "of a torus, > 0; default 0.15"),
    key("translate", Placement, Vec3, vec3([0.0, 0.0, 0.0]), "world units", "the object's position"),
    key("rotate", Placement, Vec3, vec3([0.0, 0.0, 0.0]), "degrees", "about X, then Y, then Z"),
    key("scale", Placement, Vec3, vec3([1.0, 1.0, 1.0]), "",
        "a number or [x, y, z], non-zero on every axis (negative mirrors)"),
    key("material", Other, Names { table: "material" }, None, "",
        "name of a `[[material]]`; default the default material (or a mesh's own)"),
    key("casts_shadows", Other, Bool, boolean(true), "", "whether it appears in shadows"),
    key("ignore_lights", Other, Globs, names(&[]), "", "light names this object ignores"),
];

pub(crate) const SPEC: TableSpec = TableSpec {
    name: "object",
    arity: Arity::Named,
    keys: KEYS,
    supersedes,
};

/// A later `primitive` or `mesh` replaces the earlier geometry whole.
fn supersedes(key: &str, _value: &Node) -> &'static [&'static str] {
    match key {
        "primitive" | "mesh" => &[
            "primitive",
            "mesh",
            "size",
            "radius",
            "height",
            "major_radius",
            "minor_radius",
        ],
        _ => &[],
    }
}

#[derive(Clone, Copy, PartialEq, Eq)]
enum Kind {
    Plane,
    Box,
    Sphere,
    Cylinder,
    Cone,
    Disk,
    Torus,
}

const KINDS: [(&str, Kind); 7] = [
    ("plane", Kind::Plane),
    ("box", Kind::Box),
    ("sphere", Kind::Sphere),
    ("cylinder", Kind::Cylinder),
    ("cone", Kind::Cone),
    ("disk", Kind::Disk),
    ("torus", Kind::Torus),
];

impl Kind {
    fn name(self) -> &'static str {
        KINDS
            .iter()
            .find(|(_, k)| *k == self)
            .map_or("", |(n, _)| n)
    }

    /// The size keys this primitive takes.
    fn keys(self) -> &'static [&'static str] {
        match self {
            Kind::Plane | Kind::Box => &["size"],
            Kind::Sphere | Kind::Disk => &["radius"],
            Kind::Cylinder | Kind::Cone => &["radius", "height"],
            Kind::Torus => &["major_radius", "minor_radius"],
        }
    }
}

/// Mesh file kinds the renderer loads, by extension (any case).
const MESH_EXTENSIONS: [&str; 3] = ["obj", "gltf", "glb"];

pub(crate) fn read(
    mut r: TableReader<'_>,
    materials: &[MaterialDesc],
) -> Result<ObjectDesc, Error> {
    let geometry = read_geometry(&mut r)?;
    let translate = r.vec3("translate")?;
    let deg = r.vec3("rotate")?;
    let rotate = glam::Vec3::new(deg.x.to_radians(), deg.y.to_radians(), deg.z.to_radians());
    let scale = match r.take("scale") {
        None => r.default_vec3("scale")?,
        Some(v) => {
            let s = v.scalar_or_vec3(super::super::reader::Bounds::ANY)?;
            if s.x == 0.0 || s.y == 0.0 || s.z == 0.0 {
                return Err(v.error(
                    ErrorKind::OutOfRange,
                    format!("the scale must be non-zero on every axis, got {s}"),
                ));
            }
            s
        }
    };
    let material = match r.take("material") {
        None => None,
        Some(v) => Some(material_ref(&v, materials)?),
    };
    let casts_shadows = r.boolean("casts_shadows")?;
    let ignore_lights = r.globs("ignore_lights")?;
    let object = ObjectDesc {
        name: r.name().to_owned(),
        geometry,
        transform: ObjectTransform {
            translate,
            rotate,
            scale,
        },
        material,
        casts_shadows,
        ignore_lights,
    };
    r.finish()?;
    Ok(object)
}

fn material_ref(v: &Val<'_>, materials: &[MaterialDesc]) -> Result<String, Error> {
    let name = v.str()?;
    if materials.iter().any(|m| m.name == name) {
        return Ok(name.to_owned());
    }
    let help = match closest(name, materials.iter().map(|m| m.name.as_str())) {
        Some(best) => format!("did you mean {best:?}?"),
        None if materials.is_empty() => "define it in a [[material]] table".to_owned(),
        None => {
            let names: Vec<String> = materials.iter().map(|m| format!("{:?}", m.name)).collect();
            format!("the materials are {}", names.join(", "))
        }
    };
    Err(v
        .error(
            ErrorKind::UnknownReference,
            format!("no [[material]] named {name:?}"),
        )
        .with_help(help))
}

fn read_geometry(r: &mut TableReader<'_>) -> Result<Geometry, Error> {
    let primitive = r.take("primitive");
    let mesh = r.take("mesh");
    match (primitive, mesh) {
        (Some(_), Some(_)) => Err(r.conflict(
            "mesh",
            "primitive",
            "an object is either a built-in primitive or a mesh file",
        )),
        (None, None) => Err(r
            .header_error(
                ErrorKind::MissingKey,
                "an object needs `primitive` or `mesh`",
            )
            .with_help(
                "add `primitive = \"box\"` (plane, box, sphere, cylinder, cone, disk, torus) \
                 or `mesh = \"file.obj\"`",
            )),
        (Some(p), None) => read_primitive(r, p.word(&KINDS)?),
        (None, Some(m)) => {
            if let Some(k) = PRIMITIVE_KEYS.iter().find(|k| r.has(k)) {
                return Err(r
                    .conflict(k, "mesh", "a mesh has no primitive size")
                    .with_help("use `scale` to size a mesh"));
            }
            let file = m.str()?;
            if file.is_empty() {
                return Err(m.error(ErrorKind::InvalidValue, "the file name is empty"));
            }
            let path = std::path::Path::new(file);
            let known = path
                .extension()
                .and_then(|e| e.to_str())
                .is_some_and(|e| MESH_EXTENSIONS.iter().any(|k| k.eq_ignore_ascii_case(e)));
            if !known {
                return Err(m.error(
                    ErrorKind::InvalidValue,
                    format!("expected a .obj, .gltf or .glb file, got {file:?}"),
                ));
            }
            Ok(Geometry::Mesh(r.folder_of(&m).join(path)))
        }
    }
}

fn read_primitive(r: &mut TableReader<'_>, kind: Kind) -> Result<Geometry, Error> {
    if let Some(k) = PRIMITIVE_KEYS
        .iter()
        .find(|k| r.has(k) && !kind.keys().contains(k))
    {
        let takes: Vec<String> = kind.keys().iter().map(|k| format!("`{k}`")).collect();
        return Err(r
            .conflict(
                k,
                &format!("primitive = {:?}", kind.name()),
                "it is not a size of this primitive",
            )
            .with_help(format!("a {} takes {}", kind.name(), takes.join(" and "))));
    }
    // The sizes' defaults depend on the primitive (their rows have none).
    let mut size = |key: &str, default: f32| Ok::<_, Error>(r.number_opt(key)?.unwrap_or(default));
    let primitive = match kind {
        Kind::Plane => Primitive::Plane {
            size: size("size", 1.0)?,
        },
        Kind::Sphere => Primitive::Sphere {
            radius: size("radius", 0.5)?,
        },
        Kind::Cylinder => Primitive::Cylinder {
            radius: size("radius", 0.5)?,
            height: size("height", 1.0)?,
        },
        Kind::Cone => Primitive::Cone {
            radius: size("radius", 0.5)?,
            height: size("height", 1.0)?,
        },
        Kind::Disk => Primitive::Disk {
            radius: size("radius", 0.5)?,
        },
        Kind::Torus => Primitive::Torus {
            major_radius: size("major_radius", 0.5)?,
            minor_radius: size("minor_radius", 0.15)?,
        },
        Kind::Box => {
            let bounds = r.bounds("size")?;
            Primitive::Box {
                size: r
                    .take("size")
                    .map(|v| v.scalar_or_vec3(bounds))
                    .transpose()?
                    .unwrap_or(glam::Vec3::ONE),
            }
        }
    };
    Ok(Geometry::Primitive(primitive))
}
