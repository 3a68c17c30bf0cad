//! The document's own tables beside the lights: `[render]`, `[camera]`,
//! `[[object]]`, `[[material]]` and `[fog]`, and the [`Document`] that holds
//! a whole validated scene. Every field is validated and has its default
//! filled in; units are in each field's doc. Angles are radians here (files
//! say degrees and are converted once, where they are read).

use crate::anim::FrameRange;
use glam::{Mat4, Vec3};
use lightrig::{BlockerDesc, LightDesc, ShadowDesc, TextureDesc};
use std::collections::BTreeMap;
use std::path::PathBuf;

/// Orthographic or perspective camera projection.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum CameraProjection {
    /// Vertical field of view, radians, in (0, pi). Default 40 degrees.
    Perspective {
        /// Vertical field of view in radians.
        fov_y: f32,
    },
    /// Orthographic: the full height of the view in world units (> 0).
    Orthographic {
        /// Height of the view, world units.
        height: f32,
    },
}

/// The `[camera]` table.
#[derive(Clone, Debug, PartialEq)]
pub struct CameraDesc {
    /// Eye position, world space. Default (0, 1.7, 6).
    pub from: Vec3,
    /// Aim point, world space. Default (0, 1, 0).
    pub to: Vec3,
    /// Up reference. Default (0, 1, 0).
    pub up: Vec3,
    /// Projection. Default perspective, 40 degrees vertical.
    pub projection: CameraProjection,
}

impl Default for CameraDesc {
    fn default() -> Self {
        Self {
            from: Vec3::new(0.0, 1.7, 6.0),
            to: Vec3::new(0.0, 1.0, 0.0),
            up: Vec3::Y,
            projection: CameraProjection::Perspective {
                fov_y: 40f32.to_radians(),
            },
        }
    }
}

/// Pixel reconstruction filter.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum PixelFilter {
    /// Box filter over the pixel (the default).
    #[default]
    Box,
    /// Separable triangle (tent) filter of the given radius in pixels.
    Triangle {
        /// Radius in pixels, > 0.
        radius: f32,
    },
    /// Separable Gaussian with the given radius in pixels (alpha = 2).
    Gaussian {
        /// Radius in pixels, > 0.
        radius: f32,
    },
}

/// How a renderer finds the surface each camera sample sees (`[render]
/// visibility`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Visibility {
    /// Project the triangles into each image tile, keep each sample's
    /// nearest one, and confirm it with the exact ray/triangle test (the
    /// default: the same hits as [`Visibility::Trace`] except where two
    /// surfaces meet at the same depth, and several times cheaper).
    #[default]
    Raster,
    /// Trace every camera ray through the BVH (the reference path).
    Trace,
}

/// Where the renderer evaluates the lights (`[render] shading`): at every
/// camera sample, or once per surface per pixel.
///
/// The pixel filter is applied at resolve, to the samples, in both modes;
/// only the points at which the lights and the surface's response are
/// evaluated differ.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Shading {
    /// Every visibility sample is its own shading point (the default: the
    /// images every figure and test was made with).
    #[default]
    Sample,
    /// The samples of a pixel that see one surface (same object and
    /// material, normals within a few degrees, on one tangent plane) merge
    /// into one shading point at their weighted centroid: RenderMan's
    /// shading rate 1. Two of its samples, at opposite corners of the
    /// pixel, are shaded too, and where their light differs from the
    /// merged point's every sample of it is shaded. Anti-aliasing of edges
    /// and silhouettes is kept (each sample still resolves through the
    /// filter).
    Pixel,
}

/// The `[render]` table.
#[derive(Clone, Debug, PartialEq)]
pub struct RenderSettings {
    /// Image width in pixels, 1..=16384. Default 640.
    pub width: u32,
    /// Image height in pixels, 1..=16384. Default 360.
    pub height: u32,
    /// Samples per pixel, 1..=4096. Default 4.
    pub spp: u32,
    /// Pixel filter. Default box.
    pub filter: PixelFilter,
    /// Background color (linear RGB). Default black.
    pub background: Vec3,
    /// How camera samples find their surface. Default raster.
    pub visibility: Visibility,
    /// Where the lights are evaluated. Default sample.
    pub shading: Shading,
    /// The frames of the shot (`frames = "1-48"`): what a renderer renders
    /// when it is not told which frames, and whose first frame the reader
    /// reads by default. Default `None`: the one frame 1.
    pub frames: Option<FrameRange>,
}

impl Default for RenderSettings {
    fn default() -> Self {
        Self {
            width: 640,
            height: 360,
            spp: 4,
            filter: PixelFilter::Box,
            background: Vec3::ZERO,
            visibility: Visibility::Raster,
            shading: Shading::Sample,
            frames: None,
        }
    }
}

/// A built-in primitive, tessellated to triangles by the renderer. All in
/// the object's own space before its transform; Y is up.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Primitive {
    /// A square in the XZ plane centred at the origin, facing +Y, `size` on
    /// a side.
    Plane {
        /// Side length, > 0. Default 1.
        size: f32,
    },
    /// An axis-aligned box centred at the origin with these full extents.
    Box {
        /// Full size along X, Y and Z, each > 0. Default (1, 1, 1).
        size: Vec3,
    },
    /// A sphere at the origin.
    Sphere {
        /// Radius, > 0. Default 0.5.
        radius: f32,
    },
    /// A capped cylinder standing on the origin along +Y.
    Cylinder {
        /// Radius, > 0. Default 0.5.
        radius: f32,
        /// Height, > 0. Default 1.
        height: f32,
    },
    /// A capped cone standing on the origin, apex up along +Y.
    Cone {
        /// Base radius, > 0. Default 0.5.
        radius: f32,
        /// Height, > 0. Default 1.
        height: f32,
    },
    /// A disk in the XZ plane facing +Y.
    Disk {
        /// Radius, > 0. Default 0.5.
        radius: f32,
    },
    /// A torus around the Y axis.
    Torus {
        /// Distance from the centre to the tube's centre, > 0. Default 0.5.
        major_radius: f32,
        /// Radius of the tube, > 0. Default 0.15.
        minor_radius: f32,
    },
}

/// What an object is made of.
#[derive(Clone, Debug, PartialEq)]
pub enum Geometry {
    /// A built-in primitive.
    Primitive(Primitive),
    /// A Wavefront OBJ, glTF or GLB file (absolute, or resolved against the
    /// `.rig` file's folder by the reader).
    Mesh(PathBuf),
}

/// An object's transform: scale, then rotate X, Y, Z (degrees in files,
/// radians here), then translate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ObjectTransform {
    /// Translation, world units. Default 0.
    pub translate: Vec3,
    /// Rotation about X, then Y, then Z, radians. Default 0.
    pub rotate: Vec3,
    /// Scale per axis (non-zero). Default (1, 1, 1).
    pub scale: Vec3,
}

impl Default for ObjectTransform {
    fn default() -> Self {
        Self {
            translate: Vec3::ZERO,
            rotate: Vec3::ZERO,
            scale: Vec3::ONE,
        }
    }
}

impl ObjectTransform {
    /// `world_from_object`: translate · rotZ · rotY · rotX · scale.
    #[must_use]
    pub fn matrix(&self) -> Mat4 {
        Mat4::from_translation(self.translate)
            * Mat4::from_rotation_z(self.rotate.z)
            * Mat4::from_rotation_y(self.rotate.y)
            * Mat4::from_rotation_x(self.rotate.x)
            * Mat4::from_scale(self.scale)
    }
}

/// An `[[object]]` table.
#[derive(Clone, Debug, PartialEq)]
pub struct ObjectDesc {
    /// Unique among objects; what light selection globs match.
    pub name: String,
    /// Its geometry.
    pub geometry: Geometry,
    /// Its transform.
    pub transform: ObjectTransform,
    /// Name of a `[[material]]` table (exists), or `None` for the default
    /// material (or, for meshes, the file's own colors).
    pub material: Option<String>,
    /// Whether it appears in shadows. Default true.
    pub casts_shadows: bool,
    /// Light-name globs this object ignores. Default empty.
    pub ignore_lights: Vec<String>,
}

/// A `[[material]]` table: RenderMan's plastic, plus fluorescence.
#[derive(Clone, Debug, PartialEq)]
pub struct MaterialDesc {
    /// Unique among materials.
    pub name: String,
    /// Surface color (linear RGB, >= 0). Default (0.8, 0.8, 0.8).
    pub color: Vec3,
    /// Ambient coefficient, >= 0. Default 1.
    pub ka: f32,
    /// Diffuse coefficient, >= 0. Default 1.
    pub kd: f32,
    /// Specular coefficient, >= 0. Default 0.
    pub ks: f32,
    /// Specular roughness, in (0, 1]. Default 0.1.
    pub roughness: f32,
    /// Specular color (linear RGB). Default (1, 1, 1).
    pub specular_color: Vec3,
    /// The color emitted per unit of incident ultraviolet (a fluorescent
    /// surface, section 2.7). Default black (not fluorescent).
    pub fluorescence: Vec3,
    /// How the material reacts to lights by their `id` (section 2.7's
    /// "surfaces can react differently to specific lights"). Default: the
    /// same to every light.
    pub light_response: LightResponse,
}

/// A material's reaction to specific lights, by the light's `id`
/// ([`lightrig::LightParams::id`]): the `[[material]]` keys `light_gain`,
/// `light_tint` and `only_light_ids`.
///
/// A light's whole share of the surface's color (ambient, diffuse,
/// specular and fluorescent glow) is multiplied by
/// [`LightResponse::factor`] of its id, so the light's layer of the output
/// is scaled and the layers still sum to the beauty. Fog is not a surface
/// and is not affected. Ids that no light has are allowed (a material
/// library may name lights a shot does not have).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct LightResponse {
    /// Per light id, a gain >= 0 on that light's share. Ids not listed: 1.
    pub gain: BTreeMap<i64, f32>,
    /// Per light id, a tint (linear RGB, each >= 0) on that light's share.
    /// Ids not listed: white.
    pub tint: BTreeMap<i64, Vec3>,
    /// `Some(ids)`: the material responds only to lights whose id is in
    /// the list (the others' shares are zero); `None`: to every light.
    /// No id twice; every id with a gain or tint is in the list.
    pub only: Option<Vec<i64>>,
}

impl LightResponse {
    /// Whether this is the default response (every light, unscaled): then
    /// [`LightResponse::factor`] is 1 for every id.
    #[must_use]
    pub fn is_identity(&self) -> bool {
        self.gain.is_empty() && self.tint.is_empty() && self.only.is_none()
    }

    /// The factor (linear RGB, each >= 0) on the share of a light with id
    /// `id`: 0 when [`LightResponse::only`] leaves it out, else its gain
    /// times its tint (1 and white when not listed).
    #[must_use]
    pub fn factor(&self, id: i64) -> Vec3 {
        if self.only.as_ref().is_some_and(|ids| !ids.contains(&id)) {
            return Vec3::ZERO;
        }
        let gain = self.gain.get(&id).copied().unwrap_or(1.0);
        let tint = self.tint.get(&id).copied().unwrap_or(Vec3::ONE);
        gain * tint
    }
}

impl Default for MaterialDesc {
    fn default() -> Self {
        Self {
            name: String::new(),
            color: Vec3::splat(0.8),
            ka: 1.0,
            kd: 1.0,
            ks: 0.0,
            roughness: 0.1,
            specular_color: Vec3::ONE,
            fluorescence: Vec3::ZERO,
            light_response: LightResponse::default(),
        }
    }
}

/// Phase function of the fog.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum FogPhase {
    /// Scatters equally in every direction (the default).
    #[default]
    Isotropic,
    /// Henyey-Greenstein with anisotropy g in (−1, 1); g > 0 scatters
    /// forward (brighter looking into the light).
    HenyeyGreenstein {
        /// The anisotropy.
        g: f32,
    },
}

/// The `[fog]` table: single scattering of the lights along view rays.
#[derive(Clone, Debug, PartialEq)]
pub struct FogDesc {
    /// Scattering density, per world unit, >= 0. Default 0.05.
    pub density: f32,
    /// Tint of the scattered light (linear RGB). Default (1, 1, 1).
    pub color: Vec3,
    /// Phase function. Default isotropic.
    pub phase: FogPhase,
    /// March step, world units, > 0. Default 0.1.
    pub step_length: f32,
    /// Whether the fog also dims what lies behind it. Default false.
    pub extinction: bool,
    /// Exponential height falloff `(base height, rate per world unit)`;
    /// `None` = uniform fog. Default none.
    pub height_falloff: Option<(f32, f32)>,
}

impl Default for FogDesc {
    fn default() -> Self {
        Self {
            density: 0.05,
            color: Vec3::ONE,
            phase: FogPhase::Isotropic,
            step_length: 0.1,
            extinction: false,
            height_falloff: None,
        }
    }
}

/// A whole validated `.rig` document (after includes are merged).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Document {
    /// The file it was read from (`None` for a string).
    pub path: Option<PathBuf>,
    /// `[render]`.
    pub render: RenderSettings,
    /// `[camera]`.
    pub camera: CameraDesc,
    /// `[[light]]` tables, in file order.
    pub lights: Vec<LightDesc>,
    /// `[[blocker]]` tables.
    pub blockers: Vec<BlockerDesc>,
    /// `[[object]]` tables.
    pub objects: Vec<ObjectDesc>,
    /// `[[material]]` tables.
    pub materials: Vec<MaterialDesc>,
    /// `[[shadow]]` tables.
    pub shadows: Vec<ShadowDesc>,
    /// `[[texture]]` tables.
    pub textures: Vec<TextureDesc>,
    /// `[fog]`, when the scene has fog.
    pub fog: Option<FogDesc>,
}

impl Document {
    /// What the document's lights may reference (its blockers, textures and
    /// shadows), with these depth maps (by index into [`Document::shadows`])
    /// and this image cache: the argument of [`lightrig::Light::compile_with`].
    ///
    /// No shadow origins are given ([`lightrig::Resources::shadow_origins`]
    /// is empty), so a ray-traced shadow without a camera of its own is
    /// traced toward each light's own apex. A renderer that shares such a
    /// shadow among lights as one volume of darkness fills in the origin of
    /// each shadow's owner, as `lightrig-render`'s scene does.
    #[must_use]
    pub fn resources<'a>(
        &'a self,
        images: &'a lightrig::ImageCache,
        maps: &'a [Option<std::sync::Arc<shadowmap::DepthMap>>],
    ) -> lightrig::Resources<'a> {
        lightrig::Resources {
            blockers: &self.blockers,
            textures: &self.textures,
            shadows: &self.shadows,
            maps,
            images: Some(images),
            shadow_origins: &[],
        }
    }
}
