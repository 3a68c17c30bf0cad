//! Noise: amplitude 0 changes nothing, factors stay in their documented
//! range with mean near 1, the controls do what they say.

use super::*;
use lightrig_projector::{Noise, NoiseMode};

proptest! {
    #[test]
    fn factors_stay_in_range(f in frame(), p in v3(30.0), seed in any::<u32>(), amplitude in 0.0f32..2.0, octaves in 1u32..8, color in prop::bool::ANY) {
        let mode = if color { NoiseMode::Color } else { NoiseMode::Intensity };
        let noise = Noise::new(mode, seed).with_amplitude(amplitude).unwrap().with_octaves(octaves).unwrap();
        let k = noise.factor(p, &f);
        prop_assert!(k.min_element() >= 0.0 && k.max_element() <= 1.0 + amplitude, "{k}");
        prop_assert!(k.min_element() >= 1.0 - amplitude - 1e-6);
        if !color {
            prop_assert!(k.x == k.y && k.y == k.z);
        }
        let still = Noise::new(mode, seed).with_amplitude(0.0).unwrap();
        prop_assert_eq!(still.factor(p, &f), Vec3::ONE);
    }

    #[test]
    fn offset_and_frequency_move_and_scale_the_pattern(seed in any::<u32>(), st in v2(-2.0, 3.0), offset in v2(-5.0, 5.0)) {
        let plain = Noise::new(NoiseMode::Color, seed);
        let moved = Noise::new(NoiseMode::Color, seed).with_offset(offset).unwrap();
        prop_assert_eq!(moved.value(st), plain.value(st + offset));
        let coarse = Noise::new(NoiseMode::Color, seed).with_frequency(2.0).unwrap();
        prop_assert_eq!(coarse.value(st), plain.value(st * 0.5));
    }
}

fn grid(noise: &Noise) -> Vec<Vec3> {
    (0..100)
        .flat_map(|j| (0..100).map(move |i| Vec2::new(i as f32, j as f32) * 0.0731))
        .map(|st| noise.value(st))
        .collect()
}

#[test]
fn the_mean_factor_is_near_one_and_channels_are_decorrelated() {
    let noise = Noise::new(NoiseMode::Color, 7).with_amplitude(1.0).unwrap();
    let n = grid(&noise);
    let count = n.len() as f32;
    let mean = n.iter().copied().sum::<Vec3>() / count;
    assert!(mean.abs().max_element() < 0.03, "mean n {mean}");
    let var = n.iter().map(|v| (*v - mean) * (*v - mean)).sum::<Vec3>() / count;
    assert!(var.min_element() > 0.01, "the noise is not flat: {var}");
    let cov = |a: usize, b: usize| {
        n.iter()
            .map(|v| (v[a] - mean[a]) * (v[b] - mean[b]))
            .sum::<f32>()
            / count
            / (var[a] * var[b]).sqrt()
    };
    for (a, b) in [(0, 1), (1, 2), (0, 2)] {
        assert!(
            cov(a, b).abs() < 0.15,
            "channels {a}, {b} correlate {}",
            cov(a, b)
        );
    }
    // With amplitude <= 1 the clamp never acts: the mean factor is 1 + mean n.
    let light = wall_frame(Vec2::ONE);
    let mut sum = Vec3::ZERO;
    for j in 0..100 {
        for i in 0..100 {
            let st = Vec2::new(i as f32 + 0.5, j as f32 + 0.5) / 100.0;
            sum += noise.factor(light.unproject(st, 3.0), &light);
        }
    }
    let mean_factor = sum / 10_000.0;
    assert!(
        (mean_factor - Vec3::ONE).abs().max_element() < 0.05,
        "{mean_factor}"
    );
}

#[test]
fn seeds_choose_patterns_and_points_behind_get_one() {
    let a = Noise::new(NoiseMode::Intensity, 1);
    let b = Noise::new(NoiseMode::Intensity, 2);
    let st = Vec2::new(0.37, 0.61);
    assert_eq!(a.value(st), Noise::new(NoiseMode::Intensity, 1).value(st));
    assert_ne!(grid(&a), grid(&b));
    // Seeds at the top of the range are fine.
    let top = Noise::new(NoiseMode::Color, u32::MAX)
        .with_octaves(32)
        .unwrap();
    assert!(top.value(st).abs().max_element() <= 1.0);
    // More octaves add detail: the pattern changes.
    assert_ne!(grid(&a), grid(&a.clone().with_octaves(1).unwrap()));
    let light = wall_frame(Vec2::ONE);
    assert_eq!(a.factor(Vec3::new(0.0, 0.0, 2.0), &light), Vec3::ONE);
    // A frame of its own moves the pattern.
    let own = Frame::look_at(Vec3::new(0.3, 0.0, 0.0), Vec3::new(0.3, 0.0, -1.0), Vec3::Y).unwrap();
    let p = Vec3::new(0.2, 0.1, -2.0);
    let shifted = a.clone().with_frame(own);
    assert_eq!(
        shifted.factor(p, &light),
        a.factor(p - Vec3::new(0.3, 0.0, 0.0), &light)
    );
    assert!(Noise::new(NoiseMode::Intensity, 0).with_octaves(0).is_err());
    assert!(Noise::new(NoiseMode::Intensity, 0)
        .with_octaves(33)
        .is_err());
    assert!(Noise::new(NoiseMode::Intensity, 0)
        .with_frequency(0.0)
        .is_err());
    assert!(Noise::new(NoiseMode::Intensity, 0)
        .with_amplitude(-1.0)
        .is_err());
}
