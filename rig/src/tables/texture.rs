//! `[[texture]]`: a cookie, slide or noise projected through the lights
//! that reference it (section 2.4), with its own frame when cheated.

use super::super::error::{Error, ErrorKind};
use super::super::node::{Node, NodeKind};
use super::super::reader::{Arity, Bounds, TableReader, TableSpec, Val};
use super::frame::{frame_supersedes, read_frame, FRAME};
use super::read_path;
use crate::keys::default::{boolean, integer, number, text, vec2, word};
use crate::keys::Group::Other;
use crate::keys::KeyKind::{Bool, Path, Text, Vec2, Word};
use crate::keys::{int, join, key, name_key, required, words, KeyInfo, NON_NEG, POSITIVE, UNIT};
use lightrig::{Channel, ColorSpace, NoiseMode, TextureDesc, TextureKind, Wrap};

/// The keys that belong to some kinds only (every other key is common).
const KIND_KEYS: [&str; 9] = [
    "file",
    "channel",
    "invert",
    "color_space",
    "amplitude",
    "frequency",
    "octaves",
    "seed",
    "mode",
];

/// The most octaves of a noise texture.
const MAX_OCTAVES: i64 = 8;

#[derive(Clone, Copy, PartialEq, Eq)]
enum Kind {
    Cookie,
    Slide,
    Noise,
}

const KINDS: [(&str, Kind); 3] = [
    ("cookie", Kind::Cookie),
    ("slide", Kind::Slide),
    ("noise", Kind::Noise),
];

const COLOR_SPACES: [(&str, ColorSpace); 3] = [
    ("auto", ColorSpace::Auto),
    ("linear", ColorSpace::Linear),
    ("srgb", ColorSpace::Srgb),
];

const MODES: [(&str, NoiseMode); 2] = [
    ("intensity", NoiseMode::Intensity),
    ("color", NoiseMode::Color),
];

const WRAPS: [(&str, Wrap); 3] = [
    ("clamp", Wrap::Clamp),
    ("repeat", Wrap::Repeat),
    ("black", Wrap::Black),
];

const HEAD: &[KeyInfo] = &[
    name_key("unique among textures in a file"),
    required("kind", Other, Word(&words(&KINDS)), "",
        "a matte (cookie), a color image (slide) or 2D noise"),
    key("file", Other, Path, None, "",
        "a PNG, JPEG or EXR image, relative to this file; required for cookies and slides"),
    key("channel", Other, Text, text("luminance"), "",
        "the matte of a cookie: \"r\", \"g\", \"b\", \"a\", \"luminance\" or a channel name of the file"),
    key("invert", Other, Bool, boolean(false), "", "a cookie's 1 − value"),
    key("color_space", Other, Word(&words(&COLOR_SPACES)), word("auto"), "",
        "how a cookie's or slide's stored values decode"),
    key("amplitude", Other, UNIT, number(0.5), "", "noise: in [0, 1], the factor is max(0, 1 + amplitude · n)"),
    key("frequency", Other, POSITIVE, number(4.0), "", "noise cells per (s, t) unit, > 0"),
    key("octaves", Other, int(1, MAX_OCTAVES), integer(3), "", "octaves of fractal noise"),
    key("seed", Other, int(0, u32::MAX as i64), integer(0), "", "the noise's seed"),
    key("mode", Other, Word(&words(&MODES)), word("intensity"), "",
        "one noise for R, G and B, or three"),
    key("intensity", Other, UNIT, number(1.0), "", "in [0, 1]: how strongly it applies"),
    key("wrap", Other, Word(&words(&WRAPS)), None, "",
        "outside [0, 1]²; default \"black\" for cookies and slides, \"repeat\" for noise"),
    key("scale", Other, Vec2, vec2([1.0, 1.0]), "",
        "texture-space scale, a number or [s, t], non-zero (negative flips)"),
    key("offset", Other, Vec2, vec2([0.0, 0.0]), "",
        "texture-space offset; for noise, the noise's own offset"),
    key("near_blur", Other, NON_NEG, number(0.0), "", "filter width at `near_depth`, (s, t) units, >= 0"),
    key("far_blur", Other, NON_NEG, None, "",
        "filter width at `far_depth`, >= 0; default `near_blur`"),
    key("near_depth", Other, NON_NEG, number(0.0), "", "depth of `near_blur` along the axis, >= 0"),
    key("far_depth", Other, NON_NEG, number(10.0), "", "depth of `far_blur`, beyond `near_depth`"),
];

const KEYS: [KeyInfo; 28] = join(&[HEAD, &FRAME]);

pub(crate) const SPEC: TableSpec = TableSpec {
    name: "texture",
    arity: Arity::Named,
    keys: &KEYS,
    supersedes,
};

impl Kind {
    fn name(self) -> &'static str {
        KINDS
            .iter()
            .find(|(_, k)| *k == self)
            .map_or("", |(n, _)| n)
    }

    /// The kind keys ([`KIND_KEYS`]) this kind takes.
    fn keys(self) -> &'static [&'static str] {
        match self {
            Kind::Cookie => &["file", "channel", "invert", "color_space"],
            Kind::Slide => &["file", "color_space"],
            Kind::Noise => &["amplitude", "frequency", "octaves", "seed", "mode"],
        }
    }
}

/// A later `kind` drops the earlier keys the new kind does not take; the
/// frame keys supersede as a light's do.
fn supersedes(key: &str, value: &Node) -> &'static [&'static str] {
    match (key, &value.kind) {
        ("kind", NodeKind::Str(s)) if s == "cookie" => {
            &["amplitude", "frequency", "octaves", "seed", "mode"]
        }
        ("kind", NodeKind::Str(s)) if s == "slide" => &[
            "channel",
            "invert",
            "amplitude",
            "frequency",
            "octaves",
            "seed",
            "mode",
        ],
        ("kind", NodeKind::Str(s)) if s == "noise" => &["file", "channel", "invert", "color_space"],
        _ => frame_supersedes(key, value),
    }
}

pub(crate) fn read(mut r: TableReader<'_>) -> Result<TextureDesc, Error> {
    let kind = match r.take("kind") {
        Some(v) => v.word(&KINDS)?,
        None => {
            return Err(r
                .header_error(
                    ErrorKind::MissingKey,
                    "missing `kind` (what the texture is)",
                )
                .with_help(
                    "add `kind = \"cookie\"` (a matte), `kind = \"slide\"` (a color image) \
                     or `kind = \"noise\"`",
                ))
        }
    };
    if let Some(k) = KIND_KEYS
        .iter()
        .find(|k| r.has(k) && !kind.keys().contains(k))
    {
        let takes: Vec<String> = kind.keys().iter().map(|k| format!("`{k}`")).collect();
        return Err(r
            .conflict(
                k,
                &format!("kind = {:?}", kind.name()),
                "it is not a key of this kind of texture",
            )
            .with_help(format!("a {} takes {}", kind.name(), takes.join(", "))));
    }
    let mut noise_offset = None;
    let texture_kind = match kind {
        Kind::Cookie => TextureKind::Cookie {
            file: required_file(&mut r)?,
            channel: match r.take("channel") {
                Some(v) => read_channel(&v)?,
                None => Channel::Luminance,
            },
            invert: r.boolean("invert")?,
        },
        Kind::Slide => TextureKind::Slide {
            file: required_file(&mut r)?,
        },
        Kind::Noise => {
            // A noise's `offset` is its own (TextureKind::Noise::offset,
            // in (s, t) units, before the frequency); the texture's stays 0.
            let offset = r.vec2("offset")?;
            noise_offset = Some(offset);
            TextureKind::Noise {
                amplitude: r.number("amplitude")?,
                frequency: r.number("frequency")?,
                offset,
                octaves: r.count("octaves")?,
                seed: r.count("seed")?,
                mode: r.word_or_default("mode", &MODES)?,
            }
        }
    };
    let color_space = r.word_or_default("color_space", &COLOR_SPACES)?;
    let frame = read_frame(&mut r, "a texture frame")?;
    let intensity = r.number("intensity")?;
    let default_wrap = if kind == Kind::Noise {
        Wrap::Repeat
    } else {
        Wrap::Black
    };
    let wrap = r.word("wrap", &WRAPS)?.unwrap_or(default_wrap);
    let scale = match r.take("scale") {
        None => r.default_vec2("scale")?,
        Some(v) => {
            let s = v.scalar_or_vec2(Bounds::ANY)?;
            if s.x == 0.0 || s.y == 0.0 {
                return Err(v.error(
                    ErrorKind::OutOfRange,
                    format!("the scale must be non-zero in s and t, got {s}"),
                ));
            }
            s
        }
    };
    let offset = match noise_offset {
        Some(_) => glam::Vec2::ZERO,
        None => r.vec2("offset")?,
    };
    let near_blur = r.number("near_blur")?;
    let far_blur = r.number_opt("far_blur")?.unwrap_or(near_blur);
    let near_depth = r.number("near_depth")?;
    let far_given = r.has("far_depth");
    let far_depth = r.number("far_depth")?;
    if far_depth <= near_depth {
        let message = if far_given {
            format!("`far_depth` ({far_depth}) must be greater than `near_depth` ({near_depth})")
        } else {
            format!(
                "`near_depth` ({near_depth}) must be less than `far_depth` ({far_depth}, the \
                 default)"
            )
        };
        let e = super::error_at_first(
            &r,
            &["far_depth", "near_depth"],
            ErrorKind::OutOfRange,
            message,
        );
        return Err(if far_given {
            e
        } else {
            e.with_help("set `far_depth` beyond it")
        });
    }
    let texture = TextureDesc {
        name: r.name().to_owned(),
        kind: texture_kind,
        frame,
        intensity,
        wrap,
        scale,
        offset,
        near_blur,
        far_blur,
        near_depth,
        far_depth,
        color_space,
    };
    r.finish()?;
    Ok(texture)
}

/// The `file` of a cookie or slide: required.
fn required_file(r: &mut TableReader<'_>) -> Result<std::path::PathBuf, Error> {
    read_path(r, "file")?.ok_or_else(|| {
        r.missing(
            "file",
            "the image, PNG, JPEG or EXR, relative to this .rig file",
        )
    })
}

/// `r`, `g`, `b`, `a` (either case) or `luminance`; any other non-empty
/// string names a channel of the file exactly (an EXR's `leaf.mask`),
/// except one within two edits of `luminance` (`Luminance`, `luminence`),
/// which is taken for a typo.
fn read_channel(v: &Val<'_>) -> Result<Channel, Error> {
    let s = v.str()?;
    if s.is_empty() {
        return Err(v.error(ErrorKind::InvalidValue, "the channel name is empty"));
    }
    let builtin = ["r", "g", "b", "a", "R", "G", "B", "A", "luminance"];
    if !builtin.contains(&s) && strsim::damerau_levenshtein(s, "luminance") <= 2 {
        return Err(v
            .error(
                ErrorKind::InvalidValue,
                format!("expected \"r\", \"g\", \"b\", \"a\", \"luminance\" or a channel name of the file, got {s:?}"),
            )
            .with_help("did you mean \"luminance\"?"));
    }
    // `Channel`'s parse accepts every string.
    Ok(s.parse().unwrap_or(Channel::Luminance))
}
