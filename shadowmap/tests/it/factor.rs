//! Translucent and colored shadows.

use glam::Vec3;
use proptest::prelude::*;
use shadowmap::shadow_factor;

fn unit_color() -> impl Strategy<Value = Vec3> {
    (0.0f32..=1.0, 0.0f32..=1.0, 0.0f32..=1.0).prop_map(|(r, g, b)| Vec3::new(r, g, b))
}

proptest! {
    #[test]
    fn density_zero_leaves_light_alone(v in 0.0f32..=1.0, color in unit_color()) {
        prop_assert_eq!(shadow_factor(v, 0.0, color), Vec3::ONE);
    }

    #[test]
    fn lit_points_are_untouched(density in 0.0f32..=1.0, color in unit_color()) {
        prop_assert_eq!(shadow_factor(1.0, density, color), Vec3::ONE);
    }

    #[test]
    fn a_dense_black_shadow_is_the_visibility(v in 0.0f32..=1.0) {
        let f = shadow_factor(v, 1.0, Vec3::ZERO);
        prop_assert!((f - Vec3::splat(v)).abs().max_element() <= 1e-6, "{f}");
    }

    /// Between the color and 1, and monotone: more visibility or less
    /// density, more light.
    #[test]
    fn the_factor_lies_between_the_color_and_one(
        v in 0.0f32..=1.0, dv in 0.0f32..=1.0, density in 0.0f32..=1.0, color in unit_color(),
    ) {
        let f = shadow_factor(v, density, color);
        prop_assert!(f.cmpge(color - 1e-6).all() && f.cmple(Vec3::splat(1.0 + 1e-6)).all(), "{f}");
        let brighter = shadow_factor((v + dv).min(1.0), density, color);
        prop_assert!(brighter.cmpge(f - 1e-6).all());
        let thinner = shadow_factor(v, density * 0.5, color);
        prop_assert!(thinner.cmpge(f - 1e-6).all());
    }
}

#[test]
fn colored_and_translucent_shadows() {
    let blue = Vec3::new(0.1, 0.2, 0.9);
    // Full shadow, full density: the shadow's color.
    assert!((shadow_factor(0.0, 1.0, blue) - blue).length() < 1e-6);
    // Half density: halfway between white and the color.
    let half = shadow_factor(0.0, 0.5, blue);
    assert!((half - (Vec3::ONE + blue) * 0.5).length() < 1e-6, "{half}");
    // A quarter into the penumbra of a dense black shadow.
    assert!((shadow_factor(0.25, 1.0, Vec3::ZERO) - Vec3::splat(0.25)).length() < 1e-6);
    // Out-of-range inputs are clamped; NaN visibility is lit.
    assert_eq!(shadow_factor(f32::NAN, 1.0, Vec3::ZERO), Vec3::ONE);
    assert_eq!(shadow_factor(-1.0, 2.0, Vec3::ZERO), Vec3::ZERO);
    assert_eq!(shadow_factor(0.0, f32::NAN, Vec3::ZERO), Vec3::ONE);
}
