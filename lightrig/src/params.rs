//! Plain parameter structs for one light and what it references: its
//! placement, shape, cuton/cutoff, rays, blockers, shadows and textures.
//! The contract between a scene reader (the `.rig` document crate, or your
//! own) and the light model ([`crate::light`]). Every field is expected
//! validated and defaulted; units are in each field's doc.
//!
//! Angles are radians here. Distances are world units unless a field says
//! otherwise.

use glam::{Mat4, Vec2, Vec3};
use std::path::PathBuf;

pub use falloff::EdgeCurve;
pub use projector::{Channel, ColorSpace, NoiseMode, Projection, Wrap};

/// Where a light (or a shadow camera, or a texture frame) sits and looks.
#[derive(Clone, Debug, PartialEq)]
pub enum Placement {
    /// Apex at `from`, looking toward `to`; `up` sets the roll (made
    /// orthogonal to the axis, Gram-Schmidt). World units.
    LookAt {
        /// The apex, world space.
        from: Vec3,
        /// The aim point, world space; must differ from `from`.
        to: Vec3,
        /// The roll reference; must not be parallel to `to - from`.
        up: Vec3,
    },
    /// A full affine `world_from_light` transform (column-major glam
    /// matrix, last row 0 0 0 1). Rotation, scale, shear and translation are
    /// allowed; it must be invertible. Light space measures the shape,
    /// cuton/cutoff and falloff, as Fig. 24 does.
    Matrix(Mat4),
}

impl Default for Placement {
    /// At the world origin, looking down −Y (straight down), up = −Z.
    fn default() -> Self {
        Placement::LookAt {
            from: Vec3::new(0.0, 0.0, 0.0),
            to: Vec3::new(0.0, -1.0, 0.0),
            up: Vec3::new(0.0, 0.0, -1.0),
        }
    }
}

/// Widths of the soft edge zone on each side of a superellipse: the
/// `superellipse` crate's [`Edges`](superellipse::Edges), named for the
/// light's sides (`left` is +x, `right` −x, `top` +y, `bottom` −y, from
/// the light's or the card's point of view). Same units as the radii they
/// extend; all >= 0.
pub use superellipse::Edges as SideEdges;

/// The light's cross-section (section 2.2): a superellipse on the plane
/// z = 1 of light space, swept into a pyramid (or a truncated pyramid from a
/// lamp face, down to parallel sides).
///
/// At depth z > 0 the inner curve has half-widths `lamp_width + z * width`
/// and `lamp_height + z * height`; the outer curve adds, per side,
/// `lamp_edge.<side> + z * edges.<side>`. With a zero lamp face this is the
/// plain pyramid tested at (x/z − shear.x, y/z − shear.y); with
/// `width = height = 0` and zero slope edges the sides are parallel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShapeParams {
    /// Inner half-width at unit distance: the tangent of the half-angle.
    /// >= 0. Default 0.5 (about 26.6 degrees).
    pub width: f32,
    /// Inner half-height at unit distance, >= 0. Default 0.5.
    pub height: f32,
    /// Edge zones added to the inner curve at unit distance (slopes), per
    /// side. Default 0.1 on every side.
    pub edges: SideEdges,
    /// Roundness d in [0, 1]: 1 an ellipse, 0 a rectangle. Default 1.
    pub roundness: f32,
    /// The curve of the soft edge. Default smoothstep.
    pub edge_curve: EdgeCurve,
    /// Shear of the centre line on the z = 1 plane (dimensionless offsets;
    /// the centre at depth z is `z * shear`). Default (0, 0).
    pub shear: Vec2,
    /// Half-width of the lamp face at z = 0 (truncation), light-space
    /// units, >= 0. Default 0 (a point apex).
    pub lamp_width: f32,
    /// Half-height of the lamp face at z = 0, >= 0. Default 0.
    pub lamp_height: f32,
    /// Edge zones of the lamp face itself (light-space units, >= 0), per
    /// side; they let a parallel-sided light have soft sides. Default 0.
    pub lamp_edges: SideEdges,
}

impl Default for ShapeParams {
    fn default() -> Self {
        Self {
            width: 0.5,
            height: 0.5,
            edges: SideEdges::symmetric(0.1, 0.1),
            roundness: 1.0,
            edge_curve: EdgeCurve::Smoothstep,
            shear: Vec2::ZERO,
            lamp_width: 0.0,
            lamp_height: 0.0,
            lamp_edges: SideEdges::default(),
        }
    }
}

/// Near and far truncation along the light's axis (section 2.2, Fig. 24):
/// `smoothstep(cuton − cuton_edge, cuton, z) · (1 − smoothstep(cutoff,
/// cutoff + cutoff_edge, z))`, z in light-space units along +Z.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CutParams {
    /// Cuton distance; `None` = no cuton. Default `None`.
    pub cuton: Option<f32>,
    /// Width of the cuton's soft zone (before `cuton`), >= 0. Default 0.
    pub cuton_edge: f32,
    /// Cutoff distance; `None` = no cutoff. Default `None`.
    pub cutoff: Option<f32>,
    /// Width of the cutoff's soft zone (after `cutoff`), >= 0. Default 0.
    pub cutoff_edge: f32,
    /// The curve of both soft zones. Default smoothstep.
    pub edge_curve: EdgeCurve,
}

impl Default for CutParams {
    fn default() -> Self {
        Self {
            cuton: None,
            cuton_edge: 0.0,
            cutoff: None,
            cutoff_edge: 0.0,
            edge_curve: EdgeCurve::Smoothstep,
        }
    }
}

/// The direction of the light's rays (section 2.6).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum Rays {
    /// Rays emanate from the apex. The default.
    #[default]
    Radial,
    /// Rays parallel to the light's centre line (+Z of light space).
    Parallel,
    /// Rays parallel to this world-space direction (the direction the light
    /// travels; need not be unit; non-zero): the paper's imagined cheat.
    ParallelTo(Vec3),
}

/// Everything that defines one light of the model (section 2), without its
/// name and references (see [`LightDesc`]).
#[derive(Clone, Debug, PartialEq)]
pub struct LightParams {
    /// Placement of light space. Default: see [`Placement::default`].
    pub placement: Placement,
    /// The shape; `None` means "no shape": the light fills all of space.
    /// Default `Some(ShapeParams::default())`.
    pub shape: Option<ShapeParams>,
    /// Cuton and cutoff. Default: neither.
    pub cut: CutParams,
    /// Beam distribution exponent n >= 0 (`cos^n` of the normalized angle).
    /// 0 (the default) means no beam dropoff.
    pub beam_distribution: f32,
    /// Distance-falloff exponent alpha >= 0. 0 (the default) means none.
    pub falloff: f32,
    /// Canonical distance L > 0, light-space units. Default 1.
    pub falloff_distance: f32,
    /// Maximum intensity M > 0 (absolute, same units as `intensity`), the
    /// value of the smooth clamp at distance 0 (appendix B). `None` (the
    /// default) means 2 × `intensity`.
    pub max_intensity: Option<f32>,
    /// Nominal intensity K >= 0: the intensity at distance L when there is
    /// falloff, everywhere when there is none. Default 1.
    pub intensity: f32,
    /// When set, the light is scaled so that this world point receives
    /// exactly `intensity` (after shape, cuton/cutoff, beam and falloff).
    pub intensity_at: Option<Vec3>,
    /// Linear RGB color, each channel >= 0. Default (1, 1, 1).
    pub color: Vec3,
    /// The fourth, "ultraviolet" channel (section 2.7), >= 0. Default 0.
    pub ultraviolet: f32,
    /// An integer light id that surfaces may react to. Default 0.
    pub id: i64,
    /// Scale of the ambient effect, >= 0. Default 0.
    pub ambient: f32,
    /// Scale of the diffuse effect, >= 0. Default 1.
    pub diffuse: f32,
    /// Scale of the specular effect, >= 0. Default 1.
    pub specular: f32,
    /// Ray direction. Default radial.
    pub rays: Rays,
}

impl Default for LightParams {
    fn default() -> Self {
        Self {
            placement: Placement::default(),
            shape: Some(ShapeParams::default()),
            cut: CutParams::default(),
            beam_distribution: 0.0,
            falloff: 0.0,
            falloff_distance: 1.0,
            max_intensity: None,
            intensity: 1.0,
            intensity_at: None,
            color: Vec3::ONE,
            ultraviolet: 0.0,
            id: 0,
            ambient: 0.0,
            diffuse: 1.0,
            specular: 1.0,
            rays: Rays::Radial,
        }
    }
}

/// Where a blocker casts its shadow from (section 2.3, "the direction that
/// the blocker casts its shadows can be adjusted").
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum BlockerSource {
    /// From the light: its apex for radial rays, along its rays for
    /// parallel rays. The default.
    #[default]
    Light,
    /// From this world point, whatever the light.
    Point(Vec3),
    /// Along this world direction (the direction light travels; non-zero).
    Direction(Vec3),
}

/// A blocker: a soft 2D superellipse card placed anywhere in space
/// (section 2.3, "fake shadows"). A point is blocked when the segment from
/// it to the blocker's source crosses the card's plane inside the card.
#[derive(Clone, Debug, PartialEq)]
pub struct BlockerParams {
    /// The card's centre, world space.
    pub center: Vec3,
    /// The card's normal (non-zero; its sign does not matter).
    pub normal: Vec3,
    /// Roll reference for the card's +y (must not be parallel to the
    /// normal). Default (0, 1, 0).
    pub up: Vec3,
    /// Inner (fully opaque) half-width along the card's x, world units, >= 0.
    pub width: f32,
    /// Inner half-height along the card's y, world units, >= 0.
    pub height: f32,
    /// Soft edges outside the inner curve, world units, per side (left = +x
    /// of the card frame, x = y × normal). Default 0.
    pub edges: SideEdges,
    /// Roundness d in [0, 1]. Default 0 (a rectangle, like a card).
    pub roundness: f32,
    /// Curve of the soft edge. Default smoothstep.
    pub edge_curve: EdgeCurve,
    /// How much light the card stops, in [0, 1]: 1 opaque, below 1
    /// translucent. Default 1.
    pub density: f32,
    /// The color the blocked region goes to (linear RGB, >= 0); black by
    /// default. The factor is `1 − density · clip · (1 − color)`.
    pub color: Vec3,
    /// Where the shadow is cast from. Default: the light.
    pub source: BlockerSource,
}

impl Default for BlockerParams {
    fn default() -> Self {
        Self {
            center: Vec3::ZERO,
            normal: Vec3::Y,
            up: Vec3::Z,
            width: 1.0,
            height: 1.0,
            edges: SideEdges::default(),
            roundness: 0.0,
            edge_curve: EdgeCurve::Smoothstep,
            density: 1.0,
            color: Vec3::ZERO,
            source: BlockerSource::Light,
        }
    }
}

/// A named `[[blocker]]` table.
#[derive(Clone, Debug, PartialEq)]
pub struct BlockerDesc {
    /// Unique among blockers.
    pub name: String,
    /// Its parameters.
    pub params: BlockerParams,
}

/// A named `[[light]]` table: parameters plus references and selection.
#[derive(Clone, Debug, PartialEq)]
pub struct LightDesc {
    /// Unique among lights; not a reserved EXR layer name.
    pub name: String,
    /// `enabled = false` mutes the light. Default true.
    pub enabled: bool,
    /// The light itself.
    pub params: LightParams,
    /// Names of `[[blocker]]` tables, in order. All exist.
    pub blockers: Vec<String>,
    /// Object-name globs the light lights. Default `["*"]`.
    pub include: Vec<String>,
    /// Object-name globs the light does not light. Default empty.
    pub exclude: Vec<String>,
    /// Names of `[[shadow]]` tables whose volumes of darkness inhibit this
    /// light, in order (a light casts no shadow unless it references one;
    /// several lights may share one). All exist. Default empty.
    pub shadows: Vec<String>,
    /// Names of `[[texture]]` tables (cookies, slides, noise) projected
    /// through this light, in order. All exist. Default empty.
    pub textures: Vec<String>,
    /// Whether the light scatters in the scene's `[fog]`. Default true.
    pub fog: bool,
    /// Scale of the light's fog contribution, >= 0. Default 1.
    pub fog_scale: f32,
    /// Whether the light illuminates surfaces at all; `false` makes a
    /// fog-only light (Plate 4's flashlight beam). Default true.
    pub surfaces: bool,
}

impl Default for LightDesc {
    /// An enabled default light named `light` that lights every object,
    /// with no blockers, shadows or textures, that scatters in fog.
    fn default() -> Self {
        Self {
            name: "light".into(),
            enabled: true,
            params: LightParams::default(),
            blockers: Vec::new(),
            include: vec!["*".into()],
            exclude: Vec::new(),
            shadows: Vec::new(),
            textures: Vec::new(),
            fog: true,
            fog_scale: 1.0,
            surfaces: true,
        }
    }
}

/// A projection frame placed in the scene for a shadow camera or a
/// texture: the "cheated" origin and direction of section 2.3 and 2.4.
#[derive(Clone, Debug, PartialEq)]
pub struct FrameDesc {
    /// Where it sits and looks (light-space conventions: looks down +Z).
    pub placement: Placement,
    /// Perspective (rays from the origin) or parallel (rays along +Z).
    pub projection: Projection,
    /// Window half-size: tangents of the half-angles for perspective,
    /// world units for parallel; `None` = fit the light's outer shape (the
    /// light's window), or 1 × 1 for a shapeless light.
    pub half_size: Option<Vec2>,
    /// Shear of the centre line (dimensionless). Default (0, 0).
    pub shear: Vec2,
}

/// How a `[[shadow]]` computes its volume of darkness.
#[derive(Clone, Debug, PartialEq)]
pub enum ShadowMethod {
    /// A depth map rendered from the shadow camera (Williams 1978) with
    /// percentage-closer filtering (Reeves, Salesin and Cook 1987).
    Map {
        /// Map size in texels per side, 1..=16384. Default 1024.
        resolution: u32,
        /// PCF filter width as a fraction of the map's width, >= 0 (0 =
        /// one tap). Default 0.002.
        blur: f32,
        /// PCF taps, 1..=256. Default 16.
        samples: u32,
        /// Constant depth bias, world units along the camera axis, >= 0.
        /// Default 0.02.
        bias: f32,
        /// Slope-scaled bias (see the shadowmap crate), >= 0. Default 1.
        slope_bias: f32,
        /// Read the map from this EXR instead of rendering it (made once,
        /// reused across frames and lights). Default none.
        file: Option<PathBuf>,
        /// Also write the rendered map to this EXR. Default none.
        save: Option<PathBuf>,
    },
    /// Occlusion rays through the BVH toward the shadow camera's origin (or
    /// against its axis for a parallel camera).
    Raytraced {
        /// Radius of the disk around the origin that rays sample, world
        /// units, >= 0 (0 = hard shadows). Default 0.
        soft_radius: f32,
        /// Rays per lookup when `soft_radius > 0`, 1..=256. Default 16.
        samples: u32,
        /// Offset of the ray start along the surface normal, world units,
        /// >= 0. Default 1e-3.
        bias: f32,
    },
}

/// A named `[[shadow]]` table: one volume of darkness (section 2.3).
#[derive(Clone, Debug, PartialEq)]
pub struct ShadowDesc {
    /// Unique among shadows.
    pub name: String,
    /// Map or ray traced.
    pub method: ShadowMethod,
    /// The shadow camera; `None` = the frame of the first light with a shape that
    /// references the shadow (moving it is how shadows are cheated).
    pub camera: Option<FrameDesc>,
    /// How much light the shadow stops, in [0, 1]. Default 1.
    pub density: f32,
    /// The color shadowed regions go to (linear RGB). Default black.
    pub color: Vec3,
    /// Object-name globs that cast into this shadow. Default `["*"]`;
    /// objects with `casts_shadows = false` never do.
    pub include: Vec<String>,
    /// Object-name globs left out of this shadow. Default empty.
    pub exclude: Vec<String>,
}

/// What a `[[texture]]` is.
#[derive(Clone, Debug, PartialEq)]
pub enum TextureKind {
    /// A single-channel matte that multiplies the attenuation (Figs. 17–18).
    Cookie {
        /// Image file (PNG, JPEG or EXR), resolved against the `.rig` file.
        file: PathBuf,
        /// Which channel is the matte. Default luminance.
        channel: Channel,
        /// Use 1 − value. Default false.
        invert: bool,
    },
    /// A full-color image that filters the light's color (Fig. 20).
    Slide {
        /// Image file (PNG, JPEG or EXR), resolved against the `.rig` file.
        file: PathBuf,
    },
    /// 2D noise projected like a texture ("dirty" lights).
    Noise {
        /// Strength in [0, 1]. Default 0.5.
        amplitude: f32,
        /// Cycles per unit of texture space, > 0. Default 4.
        frequency: f32,
        /// Offset in texture space (animate it to make the noise move).
        offset: Vec2,
        /// Octaves of fractal noise, 1..=8. Default 3.
        octaves: u32,
        /// Seed. Default 0.
        seed: u32,
        /// Modifies intensity (gray) or color. Default intensity.
        mode: NoiseMode,
    },
}

/// A named `[[texture]]` table: a cookie, slide or noise projected through
/// the lights that reference it (section 2.4).
#[derive(Clone, Debug, PartialEq)]
pub struct TextureDesc {
    /// Unique among textures.
    pub name: String,
    /// Cookie, slide or noise.
    pub kind: TextureKind,
    /// Its own projection frame (a cheated origin and direction); `None` =
    /// the light's own frame and window.
    pub frame: Option<FrameDesc>,
    /// How strongly it applies, in [0, 1]. Default 1.
    pub intensity: f32,
    /// Outside [0, 1]²: clamp, repeat or black. Default black for cookies
    /// and slides, repeat for noise.
    pub wrap: Wrap,
    /// Texture-space scale, applied as `st · scale + offset`. Default (1, 1).
    pub scale: Vec2,
    /// Texture-space offset. Default (0, 0). Always (0, 0) for noise: a
    /// noise's `offset` key sets [`TextureKind::Noise`]'s own offset.
    pub offset: Vec2,
    /// Filter width (texture units) at `near_depth`. Default 0.
    pub near_blur: f32,
    /// Filter width at `far_depth`. Default = `near_blur`.
    pub far_blur: f32,
    /// Depth (light-space units along the projection axis) of `near_blur`.
    /// Default 0.
    pub near_depth: f32,
    /// Depth of `far_blur`. Default 10.
    pub far_depth: f32,
    /// How the file's values are decoded. Default: follow the file.
    pub color_space: ColorSpace,
}
