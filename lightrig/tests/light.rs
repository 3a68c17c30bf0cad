//! The light model against worked examples computed by hand from the
//! paper's formulas, and property tests of ranges and limits.

mod common;

use glam::{Mat4, Vec2, Vec3};
use lightrig::{
    BlockerDesc, BlockerParams, BlockerSource, CutParams, Light, LightDesc, LightErrorKind,
    LightParams, Placement, Rays, ShapeParams, SideEdges,
};
use proptest::prelude::*;

/// A light at the origin looking down world +Z with up +Y: light space is
/// world space (x = y × z = +X).
fn desc(params: LightParams) -> LightDesc {
    common::key_light(Vec3::ZERO, Vec3::Z, Vec3::Y, params)
}

fn cone() -> LightParams {
    LightParams {
        shape: Some(ShapeParams {
            width: 0.5,
            height: 0.5,
            edges: SideEdges::symmetric(0.1, 0.1),
            ..ShapeParams::default()
        }),
        ..LightParams::default()
    }
}

fn light(params: LightParams) -> Light {
    Light::compile(&desc(params), &[]).unwrap()
}

fn at(l: &Light, p: Vec3) -> f32 {
    l.illuminate(p).map_or(0.0, |i| i.color.x)
}

fn close(a: f32, b: f32, tol: f32) -> bool {
    (a - b).abs() <= tol
}

#[test]
fn plain_cone_inside_edge_and_outside() {
    let l = light(cone());
    let i = l.illuminate(Vec3::new(0.0, 0.0, 2.0)).unwrap();
    assert_eq!(i.color, Vec3::ONE);
    assert!((i.to_light - Vec3::new(0.0, 0.0, -1.0)).length() < 1e-6);
    assert!(close(i.distance, 2.0, 1e-6));
    // Window (0.55, 0): halfway through the edge zone 0.5..0.6.
    assert!(close(at(&l, Vec3::new(1.1, 0.0, 2.0)), 0.5, 1e-5));
    assert_eq!(at(&l, Vec3::new(1.4, 0.0, 2.0)), 0.0);
    // Nothing behind the apex.
    assert!(l.illuminate(Vec3::new(0.0, 0.0, -1.0)).is_none());
    assert!(l.illuminate(Vec3::ZERO).is_none());
    // Off-axis, round: window (0.3, 0.45), appendix A by hand: 0.63597.
    assert!(close(at(&l, Vec3::new(0.6, 0.9, 2.0)), 0.635_968_8, 1e-4));
}

#[test]
fn the_light_frame_follows_from_to_up() {
    // Light above the floor looking down; +y of light space is world −Z.
    let mut d = desc(cone());
    d.params.placement = Placement::LookAt {
        from: Vec3::new(0.0, 4.0, 0.0),
        to: Vec3::ZERO,
        up: -Vec3::Z,
    };
    let l = Light::compile(&d, &[]).unwrap();
    let p = l.probe(Vec3::new(0.0, 0.0, -1.0)).light_space;
    assert!((p - Vec3::new(0.0, 1.0, 4.0)).length() < 1e-5);
    // Seen from behind the light, +x (left) is world −X here.
    let p = l.probe(Vec3::new(-1.0, 0.0, 0.0)).light_space;
    assert!((p - Vec3::new(1.0, 0.0, 4.0)).length() < 1e-5);
}

#[test]
fn full_transform_with_scale_measures_in_light_space() {
    let mut d = desc(cone());
    d.params.placement = Placement::Matrix(Mat4::from_scale(Vec3::splat(2.0)));
    d.params.cut.cutoff = Some(1.5);
    let l = Light::compile(&d, &[]).unwrap();
    // World z = 2 is light z = 1: inside the cutoff; world z = 4 is not.
    assert_eq!(at(&l, Vec3::new(0.0, 0.0, 2.0)), 1.0);
    assert_eq!(at(&l, Vec3::new(0.0, 0.0, 4.0)), 0.0);
    // A singular matrix is an error, not a panic.
    d.params.placement = Placement::Matrix(Mat4::from_scale(Vec3::new(1.0, 0.0, 1.0)));
    assert!(matches!(
        Light::compile(&d, &[]),
        Err(e) if matches!(e.kind(), LightErrorKind::Placement { .. })
    ));
}

#[test]
fn cuton_and_cutoff_ramps() {
    let l = light(LightParams {
        cut: CutParams {
            cuton: Some(1.0),
            cuton_edge: 0.5,
            cutoff: Some(4.0),
            cutoff_edge: 1.0,
            ..CutParams::default()
        },
        ..cone()
    });
    assert!(close(at(&l, Vec3::new(0.0, 0.0, 0.75)), 0.5, 1e-6));
    assert_eq!(at(&l, Vec3::new(0.0, 0.0, 0.4)), 0.0);
    assert_eq!(at(&l, Vec3::new(0.0, 0.0, 2.0)), 1.0);
    assert!(close(at(&l, Vec3::new(0.0, 0.0, 4.5)), 0.5, 1e-6));
    assert_eq!(at(&l, Vec3::new(0.0, 0.0, 5.0)), 0.0);
    let f = l.probe(Vec3::new(0.0, 0.0, 4.5)).factors;
    assert_eq!(f.cuton, 1.0);
    assert!(close(f.cutoff, 0.5, 1e-6));
}

#[test]
fn distance_falloff_and_clamp() {
    let l = light(LightParams {
        falloff: 2.0,
        falloff_distance: 1.0,
        max_intensity: Some(4.0),
        shape: None,
        ..LightParams::default()
    });
    assert!(close(at(&l, Vec3::new(0.0, 0.0, 2.0)), 0.25, 1e-6));
    assert!(close(at(&l, Vec3::new(0.0, 0.0, 1.0)), 1.0, 1e-6));
    // Appendix B inside L: M exp(s (d/L)^beta), s = ln(1/4), beta = 2/ln 4.
    assert!(close(at(&l, Vec3::new(0.0, 0.0, 0.5)), 2.402_008, 1e-4));
    // Radial distance, not z: (3, 0, 4) is 5 away.
    assert!(close(at(&l, Vec3::new(3.0, 0.0, 4.0)), 1.0 / 25.0, 1e-6));
}

#[test]
fn beam_distribution_normalized_to_the_edge() {
    let l = light(LightParams {
        beam_distribution: 1.0,
        ..cone()
    });
    // Window (0.3, 0): cos(pi/2 · atan(0.3)/atan(0.6)) = 0.66212.
    let f = l.probe(Vec3::new(0.6, 0.0, 2.0)).factors;
    assert!(close(f.beam, 0.662_117_6, 1e-4), "{}", f.beam);
    assert_eq!(l.probe(Vec3::new(0.0, 0.0, 2.0)).factors.beam, 1.0);
    assert!(l.probe(Vec3::new(1.2, 0.0, 2.0)).factors.beam.abs() < 1e-6);
}

#[test]
fn shear_moves_the_centre_line() {
    let mut p = cone();
    p.shape.as_mut().unwrap().shear = Vec2::new(0.5, 0.0);
    let l = light(p);
    assert_eq!(at(&l, Vec3::new(1.0, 0.0, 2.0)), 1.0);
    assert_eq!(at(&l, Vec3::new(-0.5, 0.0, 2.0)), 0.0);
}

#[test]
fn per_side_edges() {
    let mut p = cone();
    p.shape.as_mut().unwrap().edges = SideEdges {
        left: 0.2,
        right: 0.0,
        top: 0.1,
        bottom: 0.1,
    };
    let l = light(p);
    // +x is the light's left: a 0.2 edge there, window 0.55 → 1 − ss(.25).
    assert!(close(at(&l, Vec3::new(1.1, 0.0, 2.0)), 0.843_75, 1e-5));
    // −x (right) is a hard edge.
    assert_eq!(at(&l, Vec3::new(-1.1, 0.0, 2.0)), 0.0);
    assert_eq!(at(&l, Vec3::new(-0.98, 0.0, 2.0)), 1.0);
}

#[test]
fn parallel_sides_from_a_lamp_face() {
    let l = light(LightParams {
        shape: Some(ShapeParams {
            width: 0.0,
            height: 0.0,
            edges: SideEdges::default(),
            lamp_width: 1.0,
            lamp_height: 1.0,
            lamp_edges: SideEdges::symmetric(0.2, 0.2),
            roundness: 0.0,
            ..ShapeParams::default()
        }),
        ..LightParams::default()
    });
    for z in [0.1f32, 1.0, 10.0, 100.0] {
        assert_eq!(at(&l, Vec3::new(0.9, 0.0, z)), 1.0);
        assert!(close(at(&l, Vec3::new(1.1, 0.0, z)), 0.5, 1e-5));
        assert_eq!(at(&l, Vec3::new(1.3, 0.0, z)), 0.0);
    }
}

#[test]
fn shapeless_light_fills_all_of_space() {
    let l = light(LightParams {
        shape: None,
        ..LightParams::default()
    });
    for p in [Vec3::Z, -Vec3::Z * 3.0, Vec3::new(5.0, -2.0, 0.0)] {
        assert_eq!(at(&l, p), 1.0);
    }
}

#[test]
fn parallel_and_cheated_rays() {
    let l = light(LightParams {
        rays: Rays::Parallel,
        falloff: 1.0,
        max_intensity: Some(1.5),
        ..cone()
    });
    let i = l.illuminate(Vec3::new(0.4, 0.0, 2.0)).unwrap();
    assert!((i.to_light + Vec3::Z).length() < 1e-6);
    assert_eq!(i.distance, f32::INFINITY);
    // Parallel rays measure the falloff along z: (0.4, 0, 2) is at 2.
    assert!(close(i.color.x, 0.5, 1e-6));
    let dir = Vec3::new(1.0, -1.0, 0.0);
    let l = light(LightParams {
        rays: Rays::ParallelTo(dir),
        ..cone()
    });
    let i = l.illuminate(Vec3::new(0.0, 0.0, 2.0)).unwrap();
    assert!((i.to_light + dir.normalize()).length() < 1e-6);
}

fn card(params: BlockerParams) -> Vec<BlockerDesc> {
    vec![BlockerDesc {
        name: "card".into(),
        params,
    }]
}

fn card_at_z1() -> BlockerParams {
    BlockerParams {
        center: Vec3::Z,
        normal: Vec3::Z,
        up: Vec3::Y,
        width: 0.2,
        height: 0.2,
        ..BlockerParams::default()
    }
}

fn blocked(params: BlockerParams, light_params: LightParams) -> Light {
    let mut d = desc(light_params);
    d.blockers = vec!["card".into()];
    Light::compile(&d, &card(params)).unwrap()
}

#[test]
fn blockers_cast_shadows_from_the_apex() {
    let l = blocked(card_at_z1(), cone());
    assert!(l.illuminate(Vec3::new(0.0, 0.0, 2.0)).is_none());
    assert_eq!(
        at(&l, Vec3::new(0.0, 0.0, 0.5)),
        1.0,
        "between apex and card"
    );
    assert_eq!(
        at(&l, Vec3::new(0.8, 0.0, 2.0)),
        1.0,
        "crosses outside the card"
    );
    // The shadow grows with distance: (0.3, 0, 2) crosses at (0.15, 0, 1).
    assert!(l.illuminate(Vec3::new(0.3, 0.0, 2.0)).is_none());
}

#[test]
fn translucent_colored_blocker() {
    let l = blocked(
        BlockerParams {
            density: 0.5,
            color: Vec3::new(1.0, 0.0, 0.0),
            ..card_at_z1()
        },
        cone(),
    );
    let i = l.illuminate(Vec3::new(0.0, 0.0, 2.0)).unwrap();
    assert!((i.color - Vec3::new(1.0, 0.5, 0.5)).length() < 1e-6);
    let f = l.probe(Vec3::new(0.0, 0.0, 2.0)).factors;
    assert!((f.blockers - Vec3::new(1.0, 0.5, 0.5)).length() < 1e-6);
}

#[test]
fn cheated_blocker_direction_and_origin() {
    // Cast along +Z instead of from the apex: (0.3, 0, 2) now crosses the
    // card plane at (0.3, 0): outside the card.
    let l = blocked(
        BlockerParams {
            source: BlockerSource::Direction(Vec3::Z),
            ..card_at_z1()
        },
        cone(),
    );
    assert_eq!(at(&l, Vec3::new(0.3, 0.0, 2.0)), 1.0);
    assert!(l.illuminate(Vec3::new(0.1, 0.0, 2.0)).is_none());
    // Cast from a point off to the side: the shadow moves.
    let l = blocked(
        BlockerParams {
            source: BlockerSource::Point(Vec3::new(-1.0, 0.0, 0.0)),
            ..card_at_z1()
        },
        cone(),
    );
    // From (-1,0,0) through the card centre (0,0,1) to z = 2: x = 1.
    assert!(l.illuminate(Vec3::new(1.0, 0.0, 2.0)).is_none());
    assert_eq!(at(&l, Vec3::new(0.0, 0.0, 2.0)), 1.0);
}

#[test]
fn blocker_follows_parallel_rays() {
    let l = blocked(
        card_at_z1(),
        LightParams {
            rays: Rays::Parallel,
            ..cone()
        },
    );
    // Parallel rays: the shadow is the card's own size at any depth.
    assert!(l.illuminate(Vec3::new(0.15, 0.0, 3.0)).is_none());
    assert_eq!(at(&l, Vec3::new(0.3, 0.0, 3.0)), 1.0);
}

#[test]
fn unknown_blocker_is_an_error() {
    let mut d = desc(cone());
    d.blockers = vec!["nope".into()];
    assert!(matches!(
        Light::compile(&d, &[]),
        Err(e) if matches!(e.kind(), LightErrorKind::UnknownBlocker { .. })
    ));
}

#[test]
fn intensity_at_a_target_is_exact() {
    let target = Vec3::new(0.5, 0.2, 3.0);
    let l = light(LightParams {
        intensity: 2.0,
        falloff: 2.0,
        beam_distribution: 3.0,
        intensity_at: Some(target),
        ..cone()
    });
    let i = l.illuminate(target).unwrap();
    assert!(close(i.color.x, 2.0, 1e-5), "{}", i.color.x);
    // Outside the shape there is nothing to scale from: an error.
    let d = desc(LightParams {
        intensity_at: Some(Vec3::new(0.0, 0.0, -3.0)),
        ..cone()
    });
    assert!(Light::compile(&d, &[]).is_err());
}

#[test]
fn extra_channels_and_effects() {
    let l = light(LightParams {
        ultraviolet: 0.5,
        intensity: 2.0,
        color: Vec3::new(1.0, 0.5, 0.25),
        id: 7,
        ambient: 0.1,
        diffuse: 0.8,
        specular: 0.0,
        ..cone()
    });
    let i = l.illuminate(Vec3::new(0.0, 0.0, 2.0)).unwrap();
    assert_eq!(i.color, Vec3::new(2.0, 1.0, 0.5));
    assert_eq!(i.ultraviolet, 1.0);
    assert_eq!((l.id, l.ambient, l.diffuse, l.specular), (7, 0.1, 0.8, 0.0));
}

#[test]
fn disabled_lights_and_unused_features_compile_away() {
    let mut d = desc(cone());
    d.enabled = false;
    assert!(Light::compile(&d, &[])
        .unwrap()
        .illuminate(Vec3::Z)
        .is_none());
    assert_eq!(light(cone()).stage_count(), 1);
    let none = light(LightParams {
        shape: None,
        ..LightParams::default()
    });
    assert_eq!(none.stage_count(), 0);
}

fn any_params() -> impl Strategy<Value = LightParams> {
    (
        (
            0.05f32..1.5,
            0.05f32..1.5,
            0.0f32..0.5,
            0.0f32..0.5,
            0.0f32..=1.0,
        ),
        (-0.5f32..0.5, -0.5f32..0.5),
        (0.0f32..2.0, 0.0f32..3.0, 0.0f32..4.0),
        (prop::bool::ANY, prop::bool::ANY, 0.0f32..1.0),
    )
        .prop_map(
            |((w, h, we, he, d), (sx, sy), (lamp, alpha, beam), (parallel, cut, cut_edge))| {
                LightParams {
                    shape: Some(ShapeParams {
                        width: w,
                        height: h,
                        edges: SideEdges::symmetric(we, he),
                        roundness: d,
                        shear: Vec2::new(sx, sy),
                        lamp_width: lamp,
                        lamp_height: lamp * 0.5,
                        ..ShapeParams::default()
                    }),
                    cut: CutParams {
                        cutoff: cut.then_some(3.0),
                        cutoff_edge: cut_edge,
                        ..CutParams::default()
                    },
                    ..common::dropoff(alpha, beam, parallel)
                }
            },
        )
}

fn any_light() -> impl Strategy<Value = Light> {
    any_params().prop_map(light)
}

fn point() -> impl Strategy<Value = Vec3> {
    (-5.0f32..5.0, -5.0f32..5.0, -1.0f32..8.0).prop_map(|(x, y, z)| Vec3::new(x, y, z))
}

proptest! {
    #[test]
    fn probe_agrees_with_illuminate_and_factors_stay_in_range(l in any_light(), p in point()) {
        let probe = l.probe(p);
        let color = l.illuminate(p).map_or(Vec3::ZERO, |i| i.color);
        prop_assert!((probe.color - color).abs().max_element() <= 1e-5 * (1.0 + color.max_element()));
        let f = probe.factors;
        for v in [f.cuton, f.cutoff, f.shape, f.beam] {
            prop_assert!((0.0..=1.0).contains(&v), "{f:?}");
        }
        prop_assert!((0.0..=3.0 + 1e-4).contains(&f.falloff));
        prop_assert!(color.is_finite() && color.min_element() >= 0.0 && color.max_element() <= 3.0 + 1e-4);
    }

    #[test]
    fn shape_and_beam_are_non_increasing_away_from_the_centre_line(
        params in any_params(),
        dir in 0.0f32..std::f32::consts::TAU,
        z in 0.1f32..6.0,
    ) {
        let shear = params.shape.unwrap().shear;
        let l = light(params);
        let (mut last_shape, mut last_beam) = (1.0f32, 1.0f32);
        for k in 0..80 {
            let r = k as f32 * 0.05 * (1.0 + z);
            let local = Vec3::new(z * shear.x + r * dir.cos(), z * shear.y + r * dir.sin(), z);
            let f = l.probe(l.frame().to_world(local)).factors;
            prop_assert!(f.shape <= last_shape + 1e-5, "shape at step {k}: {} after {last_shape}", f.shape);
            prop_assert!(f.beam <= last_beam + 1e-5, "beam at step {k}: {} after {last_beam}", f.beam);
            last_shape = f.shape;
            last_beam = f.beam;
        }
    }

    #[test]
    fn zero_lamp_face_is_the_plain_pyramid(w in 0.05f32..1.5, e in 0.01f32..0.5, d in 0.0f32..=1.0, p in point()) {
        let shape = ShapeParams {
            width: w,
            height: w * 0.7,
            edges: SideEdges::symmetric(e, e),
            roundness: d,
            ..ShapeParams::default()
        };
        let plain = light(LightParams { shape: Some(shape), ..LightParams::default() });
        let tiny = light(LightParams {
            shape: Some(ShapeParams { lamp_width: 1e-7, lamp_height: 1e-7, ..shape }),
            ..LightParams::default()
        });
        let (a, b) = (plain.probe(p).factors.shape, tiny.probe(p).factors.shape);
        prop_assert!((a - b).abs() < 1e-3, "{a} vs {b}");
    }
}

proptest! {
    #[test]
    fn ray_span_bounds_every_lit_point(
        params in any_params(),
        o in (-6.0f32..6.0, -6.0f32..6.0, -3.0f32..8.0),
        d in (-1.0f32..1.0, -1.0f32..1.0, -1.0f32..1.0),
    ) {
        let l = light(params);
        let origin = Vec3::new(o.0, o.1, o.2);
        let dir = Vec3::new(d.0, d.1, d.2);
        prop_assume!(dir.length() > 0.1);
        let t_max = 20.0;
        let span = l.ray_span(origin, dir, t_max);
        for k in 0..400 {
            let t = t_max * (k as f32 + 0.5) / 400.0;
            let lit = l.illuminate(origin + t * dir).is_some();
            let inside = span.is_some_and(|(a, b)| t >= a - 1e-3 && t <= b + 1e-3);
            prop_assert!(!lit || inside, "t = {t} lit outside the span {span:?}");
        }
    }
}

#[test]
fn ray_span_of_a_cone_with_cutoff() {
    let l = light(LightParams {
        cut: CutParams {
            cutoff: Some(4.0),
            cutoff_edge: 1.0,
            ..CutParams::default()
        },
        ..cone()
    });
    // Straight down the axis from behind the apex: lit from z = 0 to 5.
    let (a, b) = l
        .ray_span(Vec3::new(0.0, 0.0, -2.0), Vec3::Z, 100.0)
        .unwrap();
    assert!((a - 2.0).abs() < 1e-5 && (b - 7.0).abs() < 1e-5, "{a} {b}");
    // A ray beside the cone misses it.
    assert!(l
        .ray_span(Vec3::new(10.0, 0.0, 1.0), Vec3::Y, 100.0)
        .is_none());
    // Across the cone at z = 2: outer half-width 1.2 on both sides.
    let (a, b) = l
        .ray_span(Vec3::new(-5.0, 0.0, 2.0), Vec3::X, 100.0)
        .unwrap();
    assert!((a - 3.8).abs() < 1e-4 && (b - 6.2).abs() < 1e-4, "{a} {b}");
}
