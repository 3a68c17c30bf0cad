//! The bias rule removes self-shadowing on a flat plane seen at 0 to 85
//! degrees from its normal, by parallel and perspective maps, sharp or
//! blurred, for `slope_bias` 1 (the rule's bound) and the default 1.5;
//! below 1, or without the slope term, it does not; and it does not hide
//! what is really behind the plane.

use crate::support::{overhead, plane_map};
use glam::{Vec2, Vec3};
use projector::{Frame, Projection};
use shadowmap::{depth_from_hit, DepthMap, ShadowFilter};

/// The largest angle between the ray and the plane's normal at which the
/// documented rule is tested to leave a plane fully lit.
const MAX_ANGLE_DEG: f32 = 85.0;
/// The map's side, pixels.
const SIZE: u32 = 256;
/// The constant bias: 1e-4 of the depths (about 10) of these scenes.
const BIAS: f32 = 1e-3;

/// Fixed-seed points in [0, 1)², the same every run.
fn st_points(n: usize) -> Vec<Vec2> {
    let mut state = 0x2545_f491u32;
    let mut next = move || {
        state ^= state << 13;
        state ^= state >> 17;
        state ^= state << 5;
        (state >> 8) as f32 / (1u32 << 24) as f32
    };
    (0..n).map(|_| Vec2::new(next(), next())).collect()
}

/// The ray through texture coordinates `st` (any, not only pixel centres).
fn ray(frame: &Frame, st: Vec2) -> (Vec3, Vec3) {
    match frame.projection() {
        Projection::Perspective => (frame.origin(), frame.unproject(st, 1.0) - frame.origin()),
        Projection::Parallel => (frame.unproject(st, -50.0), frame.axis()),
    }
}

struct Case {
    frame: Frame,
    normal: Vec3,
    map: DepthMap,
}

/// A map of the plane through the origin tilted `deg` degrees about world
/// X, seen from overhead.
fn case(projection: Projection, deg: f32) -> Case {
    let (half, near) = match projection {
        Projection::Perspective => (0.4, 0.0),
        Projection::Parallel => (3.0, -50.0),
    };
    let frame = overhead(projection, half);
    let t = deg.to_radians();
    let normal = Vec3::new(0.0, t.cos(), t.sin());
    let map = plane_map(frame, SIZE, near, (Vec3::ZERO, normal));
    Case { frame, normal, map }
}

/// The points on the plane seen through `st`, with the angle (degrees)
/// between their ray and the normal, and the ray's unit direction.
fn on_plane(c: &Case, st: Vec2) -> Option<(Vec3, f32, Vec3)> {
    let (o, d) = ray(&c.frame, st);
    let t = -o.dot(c.normal) / d.dot(c.normal);
    if !(t.is_finite() && t > 0.0) {
        return None;
    }
    let unit = d.normalize();
    let angle = unit.dot(c.normal).abs().acos().to_degrees();
    Some((o + d * t, angle, unit))
}

fn filters(slope_bias: f32) -> [ShadowFilter; 2] {
    [0.0, 0.03].map(|blur| ShadowFilter {
        blur,
        samples: 16,
        bias: BIAS,
        slope_bias,
    })
}

#[test]
fn bias_removes_self_shadowing_up_to_the_stated_angle() {
    let points = st_points(400);
    for projection in [Projection::Parallel, Projection::Perspective] {
        for deg in (0..=85).step_by(5) {
            let c = case(projection, deg as f32);
            let mut checked = 0;
            for &st in &points {
                let Some((p, angle, _)) = on_plane(&c, st) else {
                    continue;
                };
                if angle > MAX_ANGLE_DEG {
                    continue;
                }
                checked += 1;
                for slope_bias in [1.0, ShadowFilter::default().slope_bias] {
                    for filter in filters(slope_bias) {
                        let v = c.map.visibility(p, &filter);
                        assert_eq!(
                            v, 1.0,
                            "{projection:?} plane at {deg} deg, ray at {angle:.1} deg, st {st}, \
                             blur {}, slope_bias {slope_bias}",
                            filter.blur
                        );
                    }
                }
            }
            assert!(checked > 50, "{projection:?} {deg}: only {checked} points");
        }
    }
}

#[test]
fn below_the_bound_grazing_planes_shadow_themselves() {
    // The negative control: the constant bias alone, or a slope term below
    // the rule's bound of 1, leaves acne at 60 degrees, so the test above
    // tests the slope term and its bound.
    let points = st_points(400);
    for projection in [Projection::Parallel, Projection::Perspective] {
        let c = case(projection, 60.0);
        for filter in filters(0.0).into_iter().chain(filters(0.75)) {
            let dark = points
                .iter()
                .filter_map(|&st| on_plane(&c, st))
                .filter(|&(p, _, _)| c.map.visibility(p, &filter) < 1.0)
                .count();
            assert!(
                dark > 20,
                "{projection:?} blur {} slope_bias {}: {dark}",
                filter.blur,
                filter.slope_bias
            );
        }
    }
}

#[test]
fn the_bias_does_not_hide_what_is_behind_the_plane() {
    // Beyond the plane along the ray by 15% of its depth, up to 45
    // degrees, with the footprint inside the map: fully dark. (The slope
    // term grows with the depth slope, which a perspective map sees grow
    // with the square of the depth.)
    let points = st_points(400);
    for projection in [Projection::Parallel, Projection::Perspective] {
        for deg in [0.0, 20.0, 45.0] {
            let c = case(projection, deg);
            for filter in filters(ShadowFilter::default().slope_bias) {
                let margin = (0.5 * filter.blur * SIZE as f32 + 1.0) / SIZE as f32;
                for &st in &points {
                    if st.min_element() < margin || st.max_element() > 1.0 - margin {
                        continue;
                    }
                    let Some((p, _, d)) = on_plane(&c, st) else {
                        continue;
                    };
                    let behind = p + d * (0.15 * depth_from_hit(&c.frame, p));
                    assert_eq!(
                        c.map.visibility(behind, &filter),
                        0.0,
                        "{projection:?} {deg} deg, st {st}, blur {}",
                        filter.blur
                    );
                }
            }
        }
    }
}
