//! The paper's Fig. 2 scene (floor, back wall, cylinder and cube on the
//! floor, torus in midair; two diffuse-only fills and a conical key light with
//! soft edges), built in code with the geometry, camera and lights of
//! `../shared/peers/scene.json`, converted to RenderMan radiometry as that
//! folder's README says (K = I / pi, falloff exponent 2 at distance 1).
//! `examples/fig02.rig` is the same scene as a file.

#![allow(dead_code)]

use glam::Vec3;
use lightrig::*;
use rig::*;
use std::f32::consts::PI;

pub fn light(name: &str, from: Vec3, to: Vec3, intensity: f32, color: Vec3) -> LightDesc {
    LightDesc {
        name: name.into(),
        enabled: true,
        params: LightParams {
            placement: Placement::LookAt {
                from,
                to,
                up: Vec3::Y,
            },
            shape: None,
            falloff: 2.0,
            falloff_distance: 1.0,
            intensity,
            color,
            specular: 0.0,
            ..LightParams::default()
        },
        blockers: vec![],
        include: vec!["*".into()],
        exclude: vec![],
        ..LightDesc::default()
    }
}

pub fn key() -> LightDesc {
    let (inner, outer) = (18f32.to_radians().tan(), 25f32.to_radians().tan());
    let mut key = light(
        "key",
        Vec3::new(2.8, 5.0, 3.2),
        Vec3::new(0.0, 0.6, -0.4),
        38.0 / PI,
        Vec3::ONE,
    );
    key.params.specular = 1.0;
    key.params.shape = Some(ShapeParams {
        width: inner,
        height: inner,
        edges: SideEdges::symmetric(outer - inner, outer - inner),
        roundness: 1.0,
        ..ShapeParams::default()
    });
    key
}

pub fn fills() -> Vec<LightDesc> {
    vec![
        light(
            "fill1",
            Vec3::new(-4.5, 3.0, 4.0),
            Vec3::ZERO,
            5.0 / PI,
            Vec3::new(1.0, 1.0, 1.1),
        ),
        light(
            "fill2",
            Vec3::new(1.5, 1.2, 6.5),
            Vec3::ZERO,
            2.5 / PI,
            Vec3::ONE,
        ),
    ]
}

pub fn material(name: &str, color: Vec3) -> MaterialDesc {
    MaterialDesc {
        name: name.into(),
        color,
        ka: 0.0,
        kd: 1.0,
        ks: 0.0,
        ..MaterialDesc::default()
    }
}

pub fn object(
    name: &str,
    primitive: Primitive,
    translate: Vec3,
    rotate_deg: Vec3,
    scale: Vec3,
) -> ObjectDesc {
    ObjectDesc {
        name: name.into(),
        geometry: Geometry::Primitive(primitive),
        transform: ObjectTransform {
            translate,
            rotate: rotate_deg * (PI / 180.0),
            scale,
        },
        material: Some(name.into()),
        casts_shadows: true,
        ignore_lights: vec![],
    }
}

/// The Fig. 2 document at `width` x `height`, `spp` samples.
pub fn fig02(width: u32, height: u32, spp: u32) -> Document {
    let mut lights = fills();
    lights.push(key());
    Document {
        render: RenderSettings {
            width,
            height,
            spp,
            ..RenderSettings::default()
        },
        camera: CameraDesc {
            from: Vec3::new(0.0, 1.7, 6.0),
            to: Vec3::new(0.0, 1.0, -0.3),
            up: Vec3::Y,
            projection: CameraProjection::Perspective {
                fov_y: 40f32.to_radians(),
            },
        },
        lights,
        objects: vec![
            object(
                "floor",
                Primitive::Plane { size: 1.0 },
                Vec3::new(0.0, 0.0, 1.0),
                Vec3::ZERO,
                Vec3::new(12.0, 1.0, 6.0),
            ),
            object(
                "wall",
                Primitive::Plane { size: 1.0 },
                Vec3::new(0.0, 2.5, -2.0),
                Vec3::new(90.0, 0.0, 0.0),
                Vec3::new(12.0, 1.0, 5.0),
            ),
            object(
                "cylinder",
                Primitive::Cylinder {
                    radius: 0.5,
                    height: 1.5,
                },
                Vec3::new(-1.3, 0.0, -0.5),
                Vec3::ZERO,
                Vec3::ONE,
            ),
            object(
                "cube",
                Primitive::Box {
                    size: Vec3::splat(0.9),
                },
                Vec3::new(1.1, 0.45, 0.1),
                Vec3::new(0.0, 30.0, 0.0),
                Vec3::ONE,
            ),
            object(
                "torus",
                Primitive::Torus {
                    major_radius: 0.6,
                    minor_radius: 0.18,
                },
                Vec3::new(0.0, 2.1, -0.4),
                Vec3::new(70.0, 0.0, -20.0),
                Vec3::ONE,
            ),
        ],
        materials: vec![
            material("floor", Vec3::splat(0.7)),
            material("wall", Vec3::splat(0.6)),
            material("cylinder", Vec3::new(0.7, 0.15, 0.15)),
            material("cube", Vec3::new(0.15, 0.3, 0.7)),
            material("torus", Vec3::new(0.75, 0.6, 0.15)),
        ],
        ..Document::default()
    }
}
