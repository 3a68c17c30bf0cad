//! Filtering is continuous across the map: for a point at a fixed depth,
//! visibility changes by at most 1 per texel moved along each map axis,
//! across texel boundaries and the window's edges.

use crate::support::overhead;
use glam::Vec2;
use projector::Projection;
use proptest::prelude::*;
use shadowmap::{DepthMap, ShadowFilter};

/// A map of random occluders (depths in 2..6, or nothing) of random size.
fn random_map(projection: Projection) -> impl Strategy<Value = DepthMap> {
    (4u32..48, 4u32..48).prop_flat_map(move |(w, h)| {
        let depth = prop_oneof![2.0f32..6.0, Just(f32::INFINITY)];
        proptest::collection::vec(depth, (w * h) as usize)
            .prop_map(move |depths| DepthMap::new(overhead(projection, 1.0), w, h, depths).unwrap())
    })
}

fn projection() -> impl Strategy<Value = Projection> {
    prop_oneof![Just(Projection::Perspective), Just(Projection::Parallel)]
}

/// Checks `|Δv| <= |Δu| + |Δv_texels|` between `st` and `st + step`.
fn check(
    map: &DepthMap,
    filter: &ShadowFilter,
    st: Vec2,
    step: Vec2,
    depth: f32,
) -> Result<(), TestCaseError> {
    let frame = map.frame();
    let a = map.visibility(frame.unproject(st, depth), filter);
    let b = map.visibility(frame.unproject(st + step, depth), filter);
    let texels = (step * Vec2::new(map.width() as f32, map.height() as f32)).abs();
    let bound = texels.x + texels.y + 1e-3;
    prop_assert!((a - b).abs() <= bound, "{a} -> {b}: moved {texels} texels");
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    /// Random occluders, receivers behind all of them, no slope bias (so
    /// the comparisons cannot change): the bound holds for moves of up to
    /// two texels, sharp or blurred.
    #[test]
    fn visibility_is_lipschitz_in_position(
        map in projection().prop_flat_map(random_map),
        st in (-0.1f32..1.1, -0.1f32..1.1),
        step in (-2.0f32..2.0, -2.0f32..2.0),
        blur in prop_oneof![Just(0.0f32), 0.0f32..0.3],
        samples in 1u32..=64,
        depth in 7.0f32..9.0,
    ) {
        let filter = ShadowFilter { blur, samples, bias: 1e-3, slope_bias: 0.0 };
        let step = Vec2::new(step.0 / map.width() as f32, step.1 / map.height() as f32);
        check(&map, &filter, Vec2::new(st.0, st.1), step, depth)?;
    }

    /// Tiny moves change visibility by tiny amounts, with the default slope
    /// bias, on a smooth occluder well in front of the receiver.
    #[test]
    fn tiny_moves_make_tiny_changes(
        projection in projection(),
        st in (-0.1f32..1.1, -0.1f32..1.1),
        step in (-1e-3f32..1e-3, -1e-3f32..1e-3),
        blur in 0.0f32..0.1,
        samples in 1u32..=64,
    ) {
        let frame = overhead(projection, 1.0);
        let map = DepthMap::from_fn(frame, 64, 64, |x, y| {
            let r = Vec2::new(x as f32 - 30.0, y as f32 - 34.0).length();
            if r < 20.0 { 4.0 + 0.02 * r } else { f32::INFINITY }
        }).unwrap();
        let filter = ShadowFilter { blur, samples, ..ShadowFilter::default() };
        check(&map, &filter, Vec2::new(st.0, st.1), Vec2::new(step.0, step.1), 8.0)?;
    }
}

#[test]
fn sweeping_across_texel_boundaries_never_jumps() {
    // A checkerboard of occluders, the worst case for a single tap: a
    // sweep in steps of 1/50 texel changes visibility by at most 1/50 (plus
    // rounding) per step, and blurring makes it smoother still.
    let frame = overhead(Projection::Parallel, 1.0);
    let map = DepthMap::from_fn(frame, 16, 16, |x, y| {
        if (x + y) % 2 == 0 {
            3.0
        } else {
            f32::INFINITY
        }
    })
    .unwrap();
    for (blur, samples) in [(0.0, 1), (0.1, 64)] {
        let filter = ShadowFilter {
            blur,
            samples,
            ..ShadowFilter::default()
        };
        let mut last: Option<f32> = None;
        let mut largest = 0.0f32;
        for i in 0..=50 * 20 {
            let s = 0.2 + i as f32 / (50.0 * 16.0);
            let v = map.visibility(frame.unproject(Vec2::new(s, 0.53), 6.0), &filter);
            if let Some(last) = last {
                largest = largest.max((v - last).abs());
            }
            last = Some(v);
        }
        assert!(largest <= 1.0 / 50.0 + 1e-4, "blur {blur}: {largest}");
        assert!(largest > 0.0);
    }
}
