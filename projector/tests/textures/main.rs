//! Integration tests of the light textures, one module per topic.

mod cookies;
mod loading;
mod noise;
mod sampling;
mod slides;

use glam::{Vec2, Vec3};
use lightrig_projector::{Frame, MipImage, Projection, Wrap};
use proptest::prelude::*;
use std::sync::Arc;

/// A one-channel (`Y`) image from a function of (column, row).
pub fn gray(w: usize, h: usize, f: impl Fn(usize, usize) -> f32) -> Arc<MipImage> {
    let data = (0..h)
        .flat_map(|y| (0..w).map(move |x| (x, y)))
        .map(|(x, y)| f(x, y))
        .collect();
    Arc::new(MipImage::from_pixels(w, h, &["Y"], data).unwrap())
}

/// A light at the origin looking down world −Z, +y = world +Y, so world
/// +X is to the right of someone standing behind it; window half-size
/// `half` (perspective).
pub fn wall_frame(half: Vec2) -> Frame {
    Frame::look_at(Vec3::ZERO, -Vec3::Z, Vec3::Y)
        .unwrap()
        .with_window(Projection::Perspective, half)
        .unwrap()
}

pub fn v3(r: f32) -> impl Strategy<Value = Vec3> {
    (-r..r, -r..r, -r..r).prop_map(|(x, y, z)| Vec3::new(x, y, z))
}

pub fn v2(lo: f32, hi: f32) -> impl Strategy<Value = Vec2> {
    (lo..hi, lo..hi).prop_map(|(x, y)| Vec2::new(x, y))
}

pub fn wrap() -> impl Strategy<Value = Wrap> {
    prop_oneof![Just(Wrap::Clamp), Just(Wrap::Repeat), Just(Wrap::Black)]
}

/// Any placeable frame, perspective or parallel, sheared.
pub fn frame() -> impl Strategy<Value = Frame> {
    (
        v3(10.0),
        v3(1.0),
        v3(1.0),
        prop::bool::ANY,
        (0.05f32..3.0, 0.05f32..3.0),
        (-1.0f32..1.0, -1.0f32..1.0),
    )
        .prop_filter_map(
            "degenerate",
            |(from, dir, up, parallel, (w, h), (sx, sy))| {
                let proj = if parallel {
                    Projection::Parallel
                } else {
                    Projection::Perspective
                };
                Frame::look_at(from, from + dir, up)
                    .ok()?
                    .with_window(proj, Vec2::new(w, h))
                    .ok()
                    .map(|f| f.with_shear(Vec2::new(sx, sy)))
            },
        )
}

/// A random image: size, channel count (`R`, `Y A`, `R G B`, `R G B A`)
/// and values.
pub fn image() -> impl Strategy<Value = Arc<MipImage>> {
    (1usize..24, 1usize..24, 1usize..5).prop_flat_map(|(w, h, c)| {
        prop::collection::vec(-3.0f32..3.0, w * h * c).prop_map(move |data| {
            let names: &[&str] = match c {
                1 => &["R"],
                2 => &["Y", "A"],
                3 => &["R", "G", "B"],
                _ => &["R", "G", "B", "A"],
            };
            Arc::new(MipImage::from_pixels(w, h, names, data).unwrap())
        })
    })
}
