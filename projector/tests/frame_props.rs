//! Property tests for `Frame`: projection and its inverse agree.

use glam::{Vec2, Vec3};
use lightrig_projector::{Frame, Projection};
use proptest::prelude::*;

fn v3(r: f32) -> impl Strategy<Value = Vec3> {
    (-r..r, -r..r, -r..r).prop_map(|(x, y, z)| Vec3::new(x, y, z))
}

fn frame() -> impl Strategy<Value = Frame> {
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

proptest! {
    #[test]
    fn unproject_inverts_project(f in frame(), s in -0.5f32..1.5, t in -0.5f32..1.5, depth in 0.1f32..20.0) {
        let p = f.unproject(Vec2::new(s, t), depth);
        let q = f.project(p).expect("a point in front of the frame projects");
        prop_assert!((q.st - Vec2::new(s, t)).length() < 2e-3, "{:?} vs {s},{t}", q.st);
        prop_assert!((q.depth - depth).abs() < 1e-3 * depth.max(1.0));
    }

    #[test]
    fn project_inverts_unproject(f in frame(), p in v3(20.0)) {
        if let Some(q) = f.project(p) {
            prop_assume!(q.depth.abs() > 0.05);
            let back = f.unproject(q.st, q.depth);
            prop_assert!((back - p).length() < 1e-3 * (1.0 + p.length()) * (1.0 + q.st.abs().max_element()));
        }
    }

    #[test]
    fn local_and_world_are_inverse(f in frame(), p in v3(50.0)) {
        let back = f.to_world(f.to_local(p));
        prop_assert!((back - p).length() < 1e-4 * (1.0 + p.length()));
    }
}
