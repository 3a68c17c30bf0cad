//! `[render]`: image size, sampling and the pixel filter.

use super::super::error::Error;
use super::super::node::Node;
use super::super::reader::{Arity, Bounds, TableReader, TableSpec};
use crate::params::{PixelFilter, RenderSettings};

pub(crate) const SPEC: TableSpec = TableSpec {
    name: "render",
    arity: Arity::Single,
    keys: &[
        "width",
        "height",
        "spp",
        "filter",
        "filter_radius",
        "background",
    ],
    supersedes,
};

/// A later `filter` drops an earlier `filter_radius` (the default radius
/// differs per filter).
fn supersedes(key: &str, _value: &Node) -> &'static [&'static str] {
    match key {
        "filter" => &["filter_radius"],
        _ => &[],
    }
}

#[derive(Clone, Copy)]
enum Filter {
    Box,
    Triangle,
    Gaussian,
}

/// Largest image side, pixels.
const MAX_SIDE: i64 = 16384;
/// Most samples per pixel.
const MAX_SPP: i64 = 4096;

pub(crate) fn read(mut r: TableReader<'_>) -> Result<RenderSettings, Error> {
    let d = RenderSettings::default();
    let side = |r: &mut TableReader<'_>, key: &str, max: i64, default: u32| {
        // The bound keeps the value in u32.
        r.take(key)
            .map(|v| v.int(1, max).map(|i| i as u32))
            .transpose()
            .map(|x| x.unwrap_or(default))
    };
    let width = side(&mut r, "width", MAX_SIDE, d.width)?;
    let height = side(&mut r, "height", MAX_SIDE, d.height)?;
    let spp = side(&mut r, "spp", MAX_SPP, d.spp)?;
    let kind = r.word(
        "filter",
        &[
            ("box", Filter::Box),
            ("triangle", Filter::Triangle),
            ("gaussian", Filter::Gaussian),
        ],
    )?;
    let radius = r.f32("filter_radius", Bounds::POSITIVE)?;
    let filter = match kind.unwrap_or(Filter::Box) {
        Filter::Box => {
            if radius.is_some() {
                return Err(r.conflict(
                    "filter_radius",
                    "filter = \"box\"",
                    "the box filter covers exactly its pixel; use \"triangle\" or \"gaussian\"",
                ));
            }
            PixelFilter::Box
        }
        Filter::Triangle => PixelFilter::Triangle {
            radius: radius.unwrap_or(1.0),
        },
        Filter::Gaussian => PixelFilter::Gaussian {
            radius: radius.unwrap_or(1.5),
        },
    };
    let background = r.color_or("background", d.background)?;
    r.finish()?;
    Ok(RenderSettings {
        width,
        height,
        spp,
        filter,
        background,
    })
}
