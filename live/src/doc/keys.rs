//! TEMPORARY: the table of keys of `[[light]]`, `[[blocker]]`,
//! `[[shadow]]` and `[[texture]]`, written from `docs/rig-format.md`
//! until `rig::keys` (the document crate's own table) lands; then this
//! file is deleted and [`crate::doc`] re-exports `rig::keys`. The names
//! and types are those of `rig::keys`.

use serde::Serialize;

/// The paper's groups of controls (section 2), which the page's panels
/// follow.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum Group {
    /// The table's name and switches.
    Identity,
    /// Light selection (section 2.1): which objects a light lights.
    Selection,
    /// Where the light (or frame, or card) sits.
    Placement,
    /// The superellipse shape (section 2.2, appendix A).
    Shape,
    /// Cuton and cutoff (section 2.2).
    Cut,
    /// Beam distribution and distance falloff (section 2.5).
    Dropoff,
    /// Radial or parallel rays (section 2.6).
    Direction,
    /// Intensity, color and the effect scales (section 2.7).
    Properties,
    /// Shadows (section 2.3).
    Shadows,
    /// Cookies, slides and noise (section 2.4).
    Textures,
    /// Blockers (section 2.3).
    Blockers,
    /// The light in fog (footnote 2).
    Fog,
    /// Anything else.
    Other,
}

/// What values a key takes.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub enum KeyKind {
    /// A number, within the bounds that are set.
    Number {
        /// Lower bound.
        min: Option<f64>,
        /// Whether `min` itself is allowed.
        min_inclusive: bool,
        /// Upper bound.
        max: Option<f64>,
        /// Whether `max` itself is allowed.
        max_inclusive: bool,
    },
    /// A whole number, within the bounds that are set.
    Integer {
        /// Lower bound (inclusive).
        min: Option<i64>,
        /// Upper bound (inclusive).
        max: Option<i64>,
    },
    /// `true` or `false`.
    Bool,
    /// Linear RGB `[r, g, b]`, each >= 0.
    Color,
    /// `[x, y]`.
    Vec2,
    /// `[x, y, z]`.
    Vec3,
    /// One of these words.
    Word(&'static [&'static str]),
    /// Names of tables of this kind.
    Names {
        /// The table kind (`"blocker"`, `"shadow"`, `"texture"`).
        table: &'static str,
    },
    /// Glob patterns of names.
    Globs,
    /// A string.
    Text,
    /// A 4×4 row-major matrix.
    Transform,
    /// A file path, relative to the file that names it.
    Path,
}

/// A key's default, when it has a fixed one.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub enum DefaultValue {
    /// A number.
    Number(f64),
    /// A whole number.
    Integer(i64),
    /// A boolean.
    Bool(bool),
    /// A vector or color.
    Vector(&'static [f64]),
    /// A word or string.
    Word(&'static str),
    /// A list of names or globs.
    Names(&'static [&'static str]),
    /// A default that depends on other keys, said in words.
    Derived(&'static str),
}

/// One key of a table.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct KeyInfo {
    /// The key as written in the file.
    pub name: &'static str,
    /// Its group of controls.
    pub group: Group,
    /// What values it takes.
    pub kind: KeyKind,
    /// Its default, if it has one.
    pub default: Option<DefaultValue>,
    /// Its unit, in words (empty when it has none).
    pub unit: &'static str,
    /// One line on what it does.
    pub doc: &'static str,
}

use DefaultValue as D;
use Group as G;

const fn key(
    name: &'static str,
    group: Group,
    kind: KeyKind,
    default: Option<DefaultValue>,
    unit: &'static str,
    doc: &'static str,
) -> KeyInfo {
    KeyInfo {
        name,
        group,
        kind,
        default,
        unit,
        doc,
    }
}

/// A number >= 0.
const NONNEG: KeyKind = KeyKind::Number {
    min: Some(0.0),
    min_inclusive: true,
    max: None,
    max_inclusive: false,
};
/// A number > 0.
const POS: KeyKind = KeyKind::Number {
    min: Some(0.0),
    min_inclusive: false,
    max: None,
    max_inclusive: false,
};
/// A number in [0, 1].
const UNIT: KeyKind = KeyKind::Number {
    min: Some(0.0),
    min_inclusive: true,
    max: Some(1.0),
    max_inclusive: true,
};
/// A half-angle in (0, 90) degrees.
const HALF_ANGLE: KeyKind = KeyKind::Number {
    min: Some(0.0),
    min_inclusive: false,
    max: Some(90.0),
    max_inclusive: false,
};
const EDGE_CURVES: KeyKind = KeyKind::Word(&["smoothstep", "linear", "smootherstep"]);
const WHITE: Option<DefaultValue> = Some(D::Vector(&[1.0, 1.0, 1.0]));
const BLACK: Option<DefaultValue> = Some(D::Vector(&[0.0, 0.0, 0.0]));

static LIGHT: &[KeyInfo] = &[
    key(
        "name",
        G::Identity,
        KeyKind::Text,
        None,
        "",
        "the light's name (its EXR layer); required, unique",
    ),
    key(
        "enabled",
        G::Identity,
        KeyKind::Bool,
        Some(D::Bool(true)),
        "",
        "false mutes the light",
    ),
    key(
        "include",
        G::Selection,
        KeyKind::Globs,
        Some(D::Names(&["*"])),
        "",
        "object names the light lights",
    ),
    key(
        "exclude",
        G::Selection,
        KeyKind::Globs,
        Some(D::Names(&[])),
        "",
        "object names it does not light",
    ),
    key(
        "from",
        G::Placement,
        KeyKind::Vec3,
        Some(D::Vector(&[0.0, 0.0, 0.0])),
        "world",
        "the apex",
    ),
    key(
        "to",
        G::Placement,
        KeyKind::Vec3,
        Some(D::Derived("from + [0, -1, 0]")),
        "world",
        "the aim point; != from",
    ),
    key(
        "up",
        G::Placement,
        KeyKind::Vec3,
        Some(D::Vector(&[0.0, 1.0, 0.0])),
        "",
        "roll reference; not parallel to the axis",
    ),
    key(
        "transform",
        G::Placement,
        KeyKind::Transform,
        None,
        "",
        "world_from_light, row-major; not with from/to/up",
    ),
    key(
        "shape",
        G::Shape,
        KeyKind::Word(&["superellipse", "none"]),
        Some(D::Word("superellipse")),
        "",
        "\"none\" fills all of space",
    ),
    key(
        "width",
        G::Shape,
        NONNEG,
        Some(D::Number(0.5)),
        "tan of the half-angle (z = 1)",
        "inner half-width",
    ),
    key(
        "height",
        G::Shape,
        NONNEG,
        Some(D::Number(0.5)),
        "tan of the half-angle (z = 1)",
        "inner half-height",
    ),
    key(
        "angle",
        G::Shape,
        HALF_ANGLE,
        None,
        "degrees",
        "half-angle: width = height = tan(angle)",
    ),
    key(
        "width_edge",
        G::Shape,
        NONNEG,
        Some(D::Number(0.1)),
        "z = 1 units",
        "soft zone on the left and right",
    ),
    key(
        "height_edge",
        G::Shape,
        NONNEG,
        Some(D::Number(0.1)),
        "z = 1 units",
        "soft zone on the top and bottom",
    ),
    key(
        "left_edge",
        G::Shape,
        NONNEG,
        Some(D::Derived("width_edge")),
        "z = 1 units",
        "soft zone on the left (+x)",
    ),
    key(
        "right_edge",
        G::Shape,
        NONNEG,
        Some(D::Derived("width_edge")),
        "z = 1 units",
        "soft zone on the right (-x)",
    ),
    key(
        "top_edge",
        G::Shape,
        NONNEG,
        Some(D::Derived("height_edge")),
        "z = 1 units",
        "soft zone on the top",
    ),
    key(
        "bottom_edge",
        G::Shape,
        NONNEG,
        Some(D::Derived("height_edge")),
        "z = 1 units",
        "soft zone on the bottom",
    ),
    key(
        "roundness",
        G::Shape,
        UNIT,
        Some(D::Number(1.0)),
        "",
        "d: 1 an ellipse, 0 a rectangle",
    ),
    key(
        "edge_curve",
        G::Shape,
        EDGE_CURVES,
        Some(D::Word("smoothstep")),
        "",
        "curve of the soft edges and cut zones",
    ),
    key(
        "shear",
        G::Shape,
        KeyKind::Vec2,
        Some(D::Vector(&[0.0, 0.0])),
        "z = 1 units",
        "centre offset (windows, doorways)",
    ),
    key(
        "lamp_width",
        G::Shape,
        NONNEG,
        Some(D::Number(0.0)),
        "light-space units at z = 0",
        "half-width of the lamp face",
    ),
    key(
        "lamp_height",
        G::Shape,
        NONNEG,
        Some(D::Number(0.0)),
        "light-space units at z = 0",
        "half-height of the lamp face",
    ),
    key(
        "lamp_width_edge",
        G::Shape,
        NONNEG,
        Some(D::Number(0.0)),
        "light-space units at z = 0",
        "soft zone of the lamp face, left/right",
    ),
    key(
        "lamp_height_edge",
        G::Shape,
        NONNEG,
        Some(D::Number(0.0)),
        "light-space units at z = 0",
        "soft zone of the lamp face, top/bottom",
    ),
    key(
        "lamp_left_edge",
        G::Shape,
        NONNEG,
        Some(D::Derived("lamp_width_edge")),
        "light-space units at z = 0",
        "lamp face's left soft zone",
    ),
    key(
        "lamp_right_edge",
        G::Shape,
        NONNEG,
        Some(D::Derived("lamp_width_edge")),
        "light-space units at z = 0",
        "lamp face's right soft zone",
    ),
    key(
        "lamp_top_edge",
        G::Shape,
        NONNEG,
        Some(D::Derived("lamp_height_edge")),
        "light-space units at z = 0",
        "lamp face's top soft zone",
    ),
    key(
        "lamp_bottom_edge",
        G::Shape,
        NONNEG,
        Some(D::Derived("lamp_height_edge")),
        "light-space units at z = 0",
        "lamp face's bottom soft zone",
    ),
    key(
        "cuton",
        G::Cut,
        NONNEG,
        None,
        "light-space distance",
        "near truncation along the axis",
    ),
    key(
        "cuton_edge",
        G::Cut,
        NONNEG,
        Some(D::Number(0.0)),
        "light-space distance",
        "soft zone before cuton",
    ),
    key(
        "cutoff",
        G::Cut,
        POS,
        None,
        "light-space distance",
        "far truncation; beyond cuton",
    ),
    key(
        "cutoff_edge",
        G::Cut,
        NONNEG,
        Some(D::Number(0.0)),
        "light-space distance",
        "soft zone after cutoff",
    ),
    key(
        "beam_distribution",
        G::Dropoff,
        NONNEG,
        Some(D::Number(0.0)),
        "exponent",
        "n of the normalized cosine; 0 = none",
    ),
    key(
        "falloff",
        G::Dropoff,
        NONNEG,
        Some(D::Number(0.0)),
        "exponent",
        "alpha of the distance falloff; 0 = none",
    ),
    key(
        "falloff_distance",
        G::Dropoff,
        POS,
        Some(D::Number(1.0)),
        "light-space units",
        "canonical distance L",
    ),
    key(
        "max_intensity",
        G::Dropoff,
        POS,
        Some(D::Derived("2 × intensity")),
        "as intensity",
        "M, the smooth clamp at distance 0",
    ),
    key(
        "rays",
        G::Direction,
        KeyKind::Word(&["radial", "parallel"]),
        Some(D::Word("radial")),
        "",
        "from the apex, or parallel to the axis",
    ),
    key(
        "ray_direction",
        G::Direction,
        KeyKind::Vec3,
        None,
        "world",
        "the direction light travels (cheated); not with radial",
    ),
    key(
        "intensity",
        G::Properties,
        NONNEG,
        Some(D::Number(1.0)),
        "",
        "K: at distance L with falloff, everywhere without",
    ),
    key(
        "intensity_at",
        G::Properties,
        KeyKind::Vec3,
        None,
        "world",
        "a point that receives exactly intensity",
    ),
    key(
        "color",
        G::Properties,
        KeyKind::Color,
        WHITE,
        "linear RGB",
        "the light's color",
    ),
    key(
        "ultraviolet",
        G::Properties,
        NONNEG,
        Some(D::Number(0.0)),
        "",
        "the extra ultraviolet channel",
    ),
    key(
        "id",
        G::Properties,
        KeyKind::Integer {
            min: None,
            max: None,
        },
        Some(D::Integer(0)),
        "",
        "light id materials react to",
    ),
    key(
        "ambient",
        G::Properties,
        NONNEG,
        Some(D::Number(0.0)),
        "",
        "scale of the ambient effect",
    ),
    key(
        "diffuse",
        G::Properties,
        NONNEG,
        Some(D::Number(1.0)),
        "",
        "scale of the diffuse effect",
    ),
    key(
        "specular",
        G::Properties,
        NONNEG,
        Some(D::Number(1.0)),
        "",
        "scale of the specular effect",
    ),
    key(
        "surfaces",
        G::Properties,
        KeyKind::Bool,
        Some(D::Bool(true)),
        "",
        "false makes a fog-only light",
    ),
    key(
        "shadows",
        G::Shadows,
        KeyKind::Names { table: "shadow" },
        Some(D::Names(&[])),
        "",
        "[[shadow]] tables that inhibit this light",
    ),
    key(
        "textures",
        G::Textures,
        KeyKind::Names { table: "texture" },
        Some(D::Names(&[])),
        "",
        "[[texture]] tables projected through it",
    ),
    key(
        "blockers",
        G::Blockers,
        KeyKind::Names { table: "blocker" },
        Some(D::Names(&[])),
        "",
        "[[blocker]] cards, in order",
    ),
    key(
        "fog",
        G::Fog,
        KeyKind::Bool,
        Some(D::Bool(true)),
        "",
        "whether the light scatters in [fog]",
    ),
    key(
        "fog_scale",
        G::Fog,
        NONNEG,
        Some(D::Number(1.0)),
        "",
        "scale of its fog contribution",
    ),
];

static BLOCKER: &[KeyInfo] = &[
    key(
        "name",
        G::Identity,
        KeyKind::Text,
        None,
        "",
        "the blocker's name; required, unique",
    ),
    key(
        "center",
        G::Placement,
        KeyKind::Vec3,
        None,
        "world",
        "the card's centre; required",
    ),
    key(
        "normal",
        G::Placement,
        KeyKind::Vec3,
        None,
        "",
        "the card's normal; required, non-zero",
    ),
    key(
        "up",
        G::Placement,
        KeyKind::Vec3,
        Some(D::Vector(&[0.0, 1.0, 0.0])),
        "",
        "roll reference; not parallel to normal",
    ),
    key(
        "origin",
        G::Placement,
        KeyKind::Vec3,
        Some(D::Derived("the light")),
        "world",
        "cast from this point instead of the light",
    ),
    key(
        "direction",
        G::Placement,
        KeyKind::Vec3,
        Some(D::Derived("the light")),
        "world",
        "cast along this direction; not with origin",
    ),
    key(
        "width",
        G::Shape,
        NONNEG,
        None,
        "world units",
        "inner (opaque) half-width; required",
    ),
    key(
        "height",
        G::Shape,
        NONNEG,
        None,
        "world units",
        "inner half-height; required",
    ),
    key(
        "width_edge",
        G::Shape,
        NONNEG,
        Some(D::Number(0.0)),
        "world units",
        "soft zone, left and right",
    ),
    key(
        "height_edge",
        G::Shape,
        NONNEG,
        Some(D::Number(0.0)),
        "world units",
        "soft zone, top and bottom",
    ),
    key(
        "left_edge",
        G::Shape,
        NONNEG,
        Some(D::Derived("width_edge")),
        "world units",
        "left soft zone",
    ),
    key(
        "right_edge",
        G::Shape,
        NONNEG,
        Some(D::Derived("width_edge")),
        "world units",
        "right soft zone",
    ),
    key(
        "top_edge",
        G::Shape,
        NONNEG,
        Some(D::Derived("height_edge")),
        "world units",
        "top soft zone",
    ),
    key(
        "bottom_edge",
        G::Shape,
        NONNEG,
        Some(D::Derived("height_edge")),
        "world units",
        "bottom soft zone",
    ),
    key(
        "roundness",
        G::Shape,
        UNIT,
        Some(D::Number(0.0)),
        "",
        "d: 0 a rectangle, 1 an ellipse",
    ),
    key(
        "edge_curve",
        G::Shape,
        EDGE_CURVES,
        Some(D::Word("smoothstep")),
        "",
        "curve of the soft zone",
    ),
    key(
        "density",
        G::Properties,
        UNIT,
        Some(D::Number(1.0)),
        "",
        "1 opaque, less is translucent",
    ),
    key(
        "color",
        G::Properties,
        KeyKind::Color,
        BLACK,
        "linear RGB",
        "what blocked light turns into",
    ),
];

const SHADOW_FRAME: [KeyInfo; 9] = [
    key(
        "from",
        G::Placement,
        KeyKind::Vec3,
        None,
        "world",
        "the shadow camera's origin",
    ),
    key(
        "to",
        G::Placement,
        KeyKind::Vec3,
        Some(D::Derived("from + [0, -1, 0]")),
        "world",
        "its aim point",
    ),
    key(
        "up",
        G::Placement,
        KeyKind::Vec3,
        Some(D::Vector(&[0.0, 1.0, 0.0])),
        "",
        "roll reference",
    ),
    key(
        "transform",
        G::Placement,
        KeyKind::Transform,
        None,
        "",
        "world_from_frame, row-major; not with from/to/up",
    ),
    key(
        "projection",
        G::Placement,
        KeyKind::Word(&["perspective", "parallel"]),
        Some(D::Word("perspective")),
        "",
        "rays from the origin or parallel",
    ),
    key(
        "width",
        G::Placement,
        POS,
        Some(D::Derived("the light's window")),
        "tan (perspective) or world units (parallel)",
        "window half-width",
    ),
    key(
        "height",
        G::Placement,
        POS,
        Some(D::Derived("the light's window")),
        "tan (perspective) or world units (parallel)",
        "window half-height",
    ),
    key(
        "angle",
        G::Placement,
        HALF_ANGLE,
        None,
        "degrees",
        "half-angle of the window; perspective only",
    ),
    key(
        "shear",
        G::Placement,
        KeyKind::Vec2,
        Some(D::Vector(&[0.0, 0.0])),
        "",
        "shear of the centre line",
    ),
];

static SHADOW: &[KeyInfo] = &[
    key(
        "name",
        G::Identity,
        KeyKind::Text,
        None,
        "",
        "the shadow's name; required, unique",
    ),
    key(
        "method",
        G::Shadows,
        KeyKind::Word(&["map", "raytraced"]),
        Some(D::Word("map")),
        "",
        "depth map or occlusion rays",
    ),
    key(
        "density",
        G::Shadows,
        UNIT,
        Some(D::Number(1.0)),
        "",
        "how much light the shadow stops",
    ),
    key(
        "color",
        G::Shadows,
        KeyKind::Color,
        BLACK,
        "linear RGB",
        "what shadowed light turns into",
    ),
    key(
        "resolution",
        G::Shadows,
        KeyKind::Integer {
            min: Some(1),
            max: Some(16384),
        },
        Some(D::Integer(1024)),
        "texels per side",
        "map size (map)",
    ),
    key(
        "blur",
        G::Shadows,
        NONNEG,
        Some(D::Number(0.002)),
        "fraction of the map's width",
        "PCF filter width (map)",
    ),
    key(
        "samples",
        G::Shadows,
        KeyKind::Integer {
            min: Some(1),
            max: Some(256),
        },
        Some(D::Integer(16)),
        "",
        "PCF taps or rays per lookup",
    ),
    key(
        "bias",
        G::Shadows,
        NONNEG,
        Some(D::Derived("0.02 (map), 0.001 (raytraced)")),
        "world units",
        "depth bias / ray offset",
    ),
    key(
        "slope_bias",
        G::Shadows,
        NONNEG,
        Some(D::Number(1.0)),
        "",
        "slope-scaled depth bias (map)",
    ),
    key(
        "file",
        G::Shadows,
        KeyKind::Path,
        None,
        "",
        "a depth-map EXR to read instead (map)",
    ),
    key(
        "save",
        G::Shadows,
        KeyKind::Path,
        None,
        "",
        "write the rendered map here (map)",
    ),
    key(
        "soft_radius",
        G::Shadows,
        NONNEG,
        Some(D::Number(0.0)),
        "world units",
        "disk the rays sample (raytraced)",
    ),
    key(
        "include",
        G::Selection,
        KeyKind::Globs,
        Some(D::Names(&["*"])),
        "",
        "objects that cast into this shadow",
    ),
    key(
        "exclude",
        G::Selection,
        KeyKind::Globs,
        Some(D::Names(&[])),
        "",
        "objects left out of it",
    ),
    SHADOW_FRAME[0],
    SHADOW_FRAME[1],
    SHADOW_FRAME[2],
    SHADOW_FRAME[3],
    SHADOW_FRAME[4],
    SHADOW_FRAME[5],
    SHADOW_FRAME[6],
    SHADOW_FRAME[7],
    SHADOW_FRAME[8],
];

static TEXTURE: &[KeyInfo] = &[
    key(
        "name",
        G::Identity,
        KeyKind::Text,
        None,
        "",
        "the texture's name; required, unique",
    ),
    key(
        "kind",
        G::Textures,
        KeyKind::Word(&["cookie", "slide", "noise"]),
        None,
        "",
        "matte, color filter, or noise; required",
    ),
    key(
        "intensity",
        G::Textures,
        UNIT,
        Some(D::Number(1.0)),
        "",
        "how strongly it applies",
    ),
    key(
        "file",
        G::Textures,
        KeyKind::Path,
        None,
        "",
        "PNG, JPEG or EXR image (cookie, slide)",
    ),
    key(
        "color_space",
        G::Textures,
        KeyKind::Word(&["auto", "linear", "srgb"]),
        Some(D::Word("auto")),
        "",
        "how stored values decode (cookie, slide)",
    ),
    key(
        "channel",
        G::Textures,
        KeyKind::Text,
        Some(D::Word("luminance")),
        "",
        "the matte's channel (cookie)",
    ),
    key(
        "invert",
        G::Textures,
        KeyKind::Bool,
        Some(D::Bool(false)),
        "",
        "use 1 - value (cookie)",
    ),
    key(
        "amplitude",
        G::Textures,
        UNIT,
        Some(D::Number(0.5)),
        "",
        "noise strength (noise)",
    ),
    key(
        "frequency",
        G::Textures,
        POS,
        Some(D::Number(4.0)),
        "cells per (s, t) unit",
        "noise frequency (noise)",
    ),
    key(
        "octaves",
        G::Textures,
        KeyKind::Integer {
            min: Some(1),
            max: Some(8),
        },
        Some(D::Integer(3)),
        "",
        "octaves of fractal noise (noise)",
    ),
    key(
        "seed",
        G::Textures,
        KeyKind::Integer {
            min: Some(0),
            max: Some(4_294_967_295),
        },
        Some(D::Integer(0)),
        "",
        "noise seed (noise)",
    ),
    key(
        "mode",
        G::Textures,
        KeyKind::Word(&["intensity", "color"]),
        Some(D::Word("intensity")),
        "",
        "one noise or three (noise)",
    ),
    key(
        "wrap",
        G::Textures,
        KeyKind::Word(&["clamp", "repeat", "black"]),
        Some(D::Derived("black; repeat for noise")),
        "",
        "outside [0, 1]²",
    ),
    key(
        "scale",
        G::Textures,
        KeyKind::Vec2,
        Some(D::Vector(&[1.0, 1.0])),
        "",
        "texture-space scale; non-zero",
    ),
    key(
        "offset",
        G::Textures,
        KeyKind::Vec2,
        Some(D::Vector(&[0.0, 0.0])),
        "(s, t) units",
        "texture-space offset",
    ),
    key(
        "near_blur",
        G::Textures,
        NONNEG,
        Some(D::Number(0.0)),
        "(s, t) units",
        "filter width at near_depth",
    ),
    key(
        "far_blur",
        G::Textures,
        NONNEG,
        Some(D::Derived("near_blur")),
        "(s, t) units",
        "filter width at far_depth",
    ),
    key(
        "near_depth",
        G::Textures,
        NONNEG,
        Some(D::Number(0.0)),
        "frame units",
        "depth of near_blur",
    ),
    key(
        "far_depth",
        G::Textures,
        NONNEG,
        Some(D::Number(10.0)),
        "frame units",
        "depth of far_blur; beyond near_depth",
    ),
    SHADOW_FRAME[0],
    SHADOW_FRAME[1],
    SHADOW_FRAME[2],
    SHADOW_FRAME[3],
    SHADOW_FRAME[4],
    SHADOW_FRAME[5],
    SHADOW_FRAME[6],
    SHADOW_FRAME[7],
    SHADOW_FRAME[8],
];

/// The keys of a table kind (`"light"`, `"blocker"`, `"shadow"`,
/// `"texture"`), in the order of `docs/rig-format.md`; `None` for a kind
/// this table does not cover.
#[must_use]
pub fn table_keys(table: &str) -> Option<&'static [KeyInfo]> {
    match table {
        "light" => Some(LIGHT),
        "blocker" => Some(BLOCKER),
        "shadow" => Some(SHADOW),
        "texture" => Some(TEXTURE),
        _ => None,
    }
}
