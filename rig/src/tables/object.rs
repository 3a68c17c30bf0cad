//! `[[object]]`: a primitive or a mesh file, its transform, material and
//! shadow and light-selection flags.

use super::super::error::{Error, ErrorKind};
use super::super::node::Node;
use super::super::reader::{closest, Arity, Bounds, TableReader, TableSpec, Val};
use crate::document::{Geometry, MaterialDesc, ObjectDesc, ObjectTransform, Primitive};
use glam::Vec3;

/// The size keys of the primitives.
const PRIMITIVE_KEYS: [&str; 5] = ["size", "radius", "height", "major_radius", "minor_radius"];

pub(crate) const SPEC: TableSpec = TableSpec {
    name: "object",
    arity: Arity::Named,
    keys: &[
        "name",
        "primitive",
        "mesh",
        "size",
        "radius",
        "height",
        "major_radius",
        "minor_radius",
        "translate",
        "rotate",
        "scale",
        "material",
        "casts_shadows",
        "ignore_lights",
    ],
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
    let translate = r.vec3("translate", Bounds::ANY)?.unwrap_or(Vec3::ZERO);
    let rotate = r.vec3("rotate", Bounds::ANY)?.map_or(Vec3::ZERO, |deg| {
        Vec3::new(deg.x.to_radians(), deg.y.to_radians(), deg.z.to_radians())
    });
    let scale = match r.take("scale") {
        None => Vec3::ONE,
        Some(v) => {
            let s = v.scalar_or_vec3(Bounds::ANY)?;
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
    let casts_shadows = r.bool_or("casts_shadows", true)?;
    let ignore_lights = r.globs_or("ignore_lights", &[])?;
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
    let p = Bounds::POSITIVE;
    let primitive = match kind {
        Kind::Plane => Primitive::Plane {
            size: r.f32_or("size", p, 1.0)?,
        },
        Kind::Box => Primitive::Box {
            size: r
                .take("size")
                .map(|v| v.scalar_or_vec3(p))
                .transpose()?
                .unwrap_or(Vec3::ONE),
        },
        Kind::Sphere => Primitive::Sphere {
            radius: r.f32_or("radius", p, 0.5)?,
        },
        Kind::Cylinder => Primitive::Cylinder {
            radius: r.f32_or("radius", p, 0.5)?,
            height: r.f32_or("height", p, 1.0)?,
        },
        Kind::Cone => Primitive::Cone {
            radius: r.f32_or("radius", p, 0.5)?,
            height: r.f32_or("height", p, 1.0)?,
        },
        Kind::Disk => Primitive::Disk {
            radius: r.f32_or("radius", p, 0.5)?,
        },
        Kind::Torus => Primitive::Torus {
            major_radius: r.f32_or("major_radius", p, 0.5)?,
            minor_radius: r.f32_or("minor_radius", p, 0.15)?,
        },
    };
    Ok(Geometry::Primitive(primitive))
}
