//! Visibility is a fraction; lit in front of every occluder, dark behind a
//! full-map one, lit outside the window; more taps converge.

use crate::support::{overhead, plane_map};
use glam::{Vec2, Vec3};
use projector::{Frame, Projection};
use proptest::prelude::*;
use shadowmap::{DepthMap, ShadowFilter};

fn projection() -> impl Strategy<Value = Projection> {
    prop_oneof![Just(Projection::Perspective), Just(Projection::Parallel)]
}

/// An overhead frame with a random window and shear.
fn frame() -> impl Strategy<Value = Frame> {
    (projection(), 0.1f32..4.0, -0.5f32..0.5, -0.5f32..0.5)
        .prop_map(|(p, half, sx, sy)| overhead(p, half).with_shear(Vec2::new(sx, sy)))
}

/// A small map whose depths lie in `lo..hi`, some pixels (when `holes`)
/// seeing nothing.
fn map(lo: f32, hi: f32, holes: bool) -> impl Strategy<Value = DepthMap> {
    (frame(), 1u32..24, 1u32..24).prop_flat_map(move |(frame, w, h)| {
        let depth = prop_oneof![
            4 => lo..hi,
            (if holes { 1 } else { 0 }) => Just(f32::INFINITY),
        ];
        proptest::collection::vec(depth, (w * h) as usize)
            .prop_map(move |depths| DepthMap::new(frame, w, h, depths).unwrap())
    })
}

/// Any filter, in or out of range (lookups clamp).
fn any_filter() -> impl Strategy<Value = ShadowFilter> {
    let real = prop_oneof![8 => -0.5f32..2.0, 1 => Just(f32::NAN), 1 => Just(f32::INFINITY)];
    (real.clone(), 0u32..300, real.clone(), real).prop_map(|(blur, samples, bias, slope_bias)| {
        ShadowFilter {
            blur,
            samples,
            bias,
            slope_bias,
        }
    })
}

/// A filter within its documented ranges.
fn valid_filter() -> impl Strategy<Value = ShadowFilter> {
    (0.0f32..=1.0, 1u32..=256, 0.0f32..1.0, 0.0f32..3.0).prop_map(
        |(blur, samples, bias, slope_bias)| ShadowFilter {
            blur,
            samples,
            bias,
            slope_bias,
        },
    )
}

fn point() -> impl Strategy<Value = Vec3> {
    prop_oneof![
        8 => (-30.0f32..30.0, -30.0f32..30.0, -30.0f32..30.0).prop_map(|(x, y, z)| Vec3::new(x, y, z)),
        1 => Just(Vec3::new(0.0, 10.0, 0.0)), // the apex
        1 => Just(Vec3::splat(f32::NAN)),
        1 => Just(Vec3::new(1e30, -1e30, 3.0)),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    #[test]
    fn visibility_is_in_the_unit_interval(map in map(-5.0, 30.0, true), p in point(), filter in any_filter()) {
        let v = map.visibility(p, &filter);
        prop_assert!((0.0..=1.0).contains(&v), "{v}");
    }

    /// Nothing between the point and the frame: exactly 1, whatever the
    /// filter (biases only ever move the point toward the frame).
    #[test]
    fn a_point_in_front_of_every_occluder_is_lit(
        map in map(2.0, 10.0, true),
        st in (-0.2f32..1.2, -0.2f32..1.2),
        depth in 0.01f32..1.99,
        filter in valid_filter(),
    ) {
        let p = map.frame().unproject(Vec2::new(st.0, st.1), depth);
        prop_assert_eq!(map.visibility(p, &filter), 1.0);
    }

    /// Behind an occluder covering the whole map (a flat one, so the slope
    /// bias is 0), with the footprint and its bilinear reach inside the
    /// map: exactly 0.
    #[test]
    fn a_point_behind_a_full_map_occluder_is_dark(
        projection in projection(),
        size in 8u32..64,
        blur in 0.0f32..0.2,
        samples in 1u32..=256,
        bias in 0.0f32..0.5,
        st in (0.0f32..1.0, 0.0f32..1.0),
        behind in 0.51f32..20.0,
    ) {
        let frame = overhead(projection, 1.0);
        let map = DepthMap::from_fn(frame, size, size, |_, _| 6.0).unwrap();
        let filter = ShadowFilter { blur, samples, bias, ..ShadowFilter::default() };
        // Keep the taps' texels inside: half the footprint plus one texel.
        let margin = (0.5 * blur * size as f32 + 1.0) / size as f32;
        prop_assume!(margin < 0.5);
        let inside = |s: f32| margin + s * (1.0 - 2.0 * margin);
        let p = frame.unproject(Vec2::new(inside(st.0), inside(st.1)), 6.0 + behind);
        prop_assert_eq!(map.visibility(p, &filter), 0.0);
    }
}

#[test]
fn outside_the_window_and_behind_the_apex_is_lit() {
    let frame = overhead(Projection::Perspective, 0.5);
    let map = DepthMap::from_fn(frame, 32, 32, |_, _| 1.0).unwrap();
    let filter = ShadowFilter {
        blur: 0.1,
        ..ShadowFilter::default()
    };
    assert_eq!(map.visibility(Vec3::new(0.0, 0.0, 0.0), &filter), 0.0);
    assert_eq!(map.visibility(Vec3::new(8.0, 0.0, 0.0), &filter), 1.0); // outside
    assert_eq!(map.visibility(Vec3::new(0.0, 11.0, 0.0), &filter), 1.0); // behind the apex
    assert_eq!(map.visibility(Vec3::new(0.0, 10.0, 0.0), &filter), 1.0); // at the apex
                                                                         // Just inside the edge of the window, the texels beyond it count as
                                                                         // lit: half dark with a single tap on the edge texel's outer boundary.
    let edge = frame.unproject(Vec2::new(0.5, 1.0), 5.0);
    let sharp = ShadowFilter::default();
    assert!((map.visibility(edge, &sharp) - 0.5).abs() < 1e-3);
}

#[test]
fn penumbra_is_as_wide_as_the_blur() {
    // A parallel map, 4 world units wide, of a half-plane card at depth 5
    // covering s < 0.5; receivers at depth 9 across the edge.
    let frame = overhead(Projection::Parallel, 2.0);
    let size = 200;
    let map = DepthMap::from_fn(frame, size, size, |x, _| {
        if x < size / 2 {
            5.0
        } else {
            f32::INFINITY
        }
    })
    .unwrap();
    let filter = ShadowFilter {
        blur: 0.1,
        samples: 256,
        ..ShadowFilter::default()
    };
    let at = |s: f32| map.visibility(frame.unproject(Vec2::new(s, 0.5), 9.0), &filter);
    // Full shadow and full light beyond half the footprint plus a texel.
    assert_eq!(at(0.5 - 0.06), 0.0);
    assert_eq!(at(0.5 + 0.06), 1.0);
    assert!((at(0.5) - 0.5).abs() < 0.02, "{}", at(0.5));
    // Monotone across the penumbra.
    let mut last = 0.0;
    for i in 0..=60 {
        let v = at(0.44 + 0.002 * i as f32);
        assert!(v >= last - 1e-6, "{i}: {v} < {last}");
        last = v;
    }
}

#[test]
fn more_samples_converge() {
    // A perspective map of a sphere's silhouette, blurred over 8% of the
    // map; lookups on a grid over the whole penumbra.
    let frame = overhead(Projection::Perspective, 0.5);
    let size = 256;
    let (centre, radius) = (Vec3::new(0.3, 5.0, -0.2), 1.5);
    let map = DepthMap::from_fn(frame, size, size, |x, y| {
        let (o, d) = DepthMap::pixel_ray(&frame, size, size, x, y);
        // Ray-sphere: |o + t d - c|^2 = r^2.
        let oc = o - centre;
        let (a, b, c) = (d.dot(d), oc.dot(d), oc.dot(oc) - radius * radius);
        let disc = b * b - a * c;
        if disc < 0.0 {
            f32::INFINITY
        } else {
            (-b - disc.sqrt()) / a
        }
    })
    .unwrap();
    let filter = |samples| ShadowFilter {
        blur: 0.08,
        samples,
        ..ShadowFilter::default()
    };
    let (f16, f64, f256) = (filter(16), filter(64), filter(256));
    let (mut worst64, mut worst16, mut penumbra) = (0.0f32, 0.0f32, 0);
    let (mut mean64, mut mean16) = (0.0f32, 0.0f32);
    for i in 0..64 {
        for j in 0..64 {
            let st = Vec2::new(i as f32 + 0.37, j as f32 + 0.61) / 64.0;
            let p = frame.unproject(st, 9.5);
            let exact = map.visibility(p, &f256);
            if exact > 0.0 && exact < 1.0 {
                penumbra += 1;
            }
            let (e64, e16) = (
                (map.visibility(p, &f64) - exact).abs(),
                (map.visibility(p, &f16) - exact).abs(),
            );
            worst64 = worst64.max(e64);
            worst16 = worst16.max(e16);
            mean64 += e64;
            mean16 += e16;
        }
    }
    assert!(
        penumbra > 200,
        "the grid must cross the penumbra: {penumbra}"
    );
    let (mean64, mean16) = (mean64 / penumbra as f32, mean16 / penumbra as f32);
    // Measured: worst 0.029 and 0.096, mean 0.007 and 0.026.
    assert!(worst64 < 0.04, "64 vs 256 taps, worst: {worst64}");
    assert!(mean64 < 0.01, "64 vs 256 taps, mean: {mean64}");
    assert!(
        worst16 < 0.12 && mean16 < 0.035,
        "16 vs 256 taps: {worst16} {mean16}"
    );
    assert!(mean64 < 0.5 * mean16, "{mean64} {mean16}");
}

#[test]
fn a_plane_shadows_what_is_behind_it_and_not_what_is_in_front() {
    // Sanity of the whole chain with a tilted plane and pixel rays.
    let frame = overhead(Projection::Perspective, 0.5);
    let plane = (
        Vec3::new(0.0, 3.0, 0.0),
        Vec3::new(0.0, 1.0, 0.3).normalize(),
    );
    let map = plane_map(frame, 64, 0.0, plane);
    let filter = ShadowFilter {
        bias: 1e-3,
        ..ShadowFilter::default()
    };
    for (x, z) in [(0.0, 0.0), (1.0, -1.5), (-2.0, 2.0)] {
        let on_plane_y = 3.0 - 0.3 * z; // n·(p − p0) = 0
        let above = Vec3::new(x, on_plane_y + 1.0, z);
        let below = Vec3::new(x, on_plane_y - 1.0, z);
        assert_eq!(map.visibility(above, &filter), 1.0, "{above}");
        assert_eq!(map.visibility(below, &filter), 0.0, "{below}");
    }
}
