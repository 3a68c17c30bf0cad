//! Curves (property tests of each interpolation), frame ranges and
//! frame-numbered file names.

// Components are compared across several arrays by index.
#![allow(clippy::needless_range_loop)]

use lightrig_rig::anim::{
    frame_path, has_frame_pattern, Curve, CurveError, FrameRange, Interpolation, Key, MAX_FRAME,
};
use proptest::prelude::*;
use std::path::Path;

const ALL: [Interpolation; 4] = [
    Interpolation::Step,
    Interpolation::Linear,
    Interpolation::Smooth,
    Interpolation::CatmullRom,
];

/// 1 to 8 keys: frames strictly increasing (gaps 0.5 to 20), values in
/// [-100, 100].
fn keys<const N: usize>() -> impl Strategy<Value = Vec<Key<N>>> {
    (
        -100.0f32..100.0,
        prop::collection::vec((0.5f32..20.0, prop::array::uniform(-100.0f32..100.0)), 1..8),
    )
        .prop_map(|(start, steps)| {
            let mut frame = start;
            steps
                .into_iter()
                .map(|(gap, value)| {
                    let k = Key::new(frame, value);
                    frame += gap;
                    k
                })
                .collect()
        })
}

/// Monotone keys of one component: increasing (or, with `down`,
/// decreasing) values, some steps flat.
fn monotone_keys() -> impl Strategy<Value = Vec<Key<1>>> {
    (
        -50.0f32..50.0,
        -50.0f32..50.0,
        prop::collection::vec(
            (0.5f32..20.0, prop_oneof![Just(0.0f32), 0.0f32..30.0]),
            2..9,
        ),
        any::<bool>(),
    )
        .prop_map(|(frame0, value0, steps, down)| {
            let (mut frame, mut value) = (frame0, value0);
            let sign = if down { -1.0 } else { 1.0 };
            steps
                .into_iter()
                .map(|(gap, rise)| {
                    let k = Key::new(frame, [value]);
                    frame += gap;
                    value += sign * rise;
                    k
                })
                .collect()
        })
}

/// A frame `u` of the way from key `i` to key `i + 1` (strictly inside,
/// unless rounding lands on a key).
fn between<const N: usize>(keys: &[Key<N>], i: usize, u: f32) -> f32 {
    let (a, b) = (keys[i].frame, keys[i + 1].frame);
    a + u * (b - a)
}

/// The largest slope between consecutive keys, over every component.
fn max_slope<const N: usize>(keys: &[Key<N>]) -> f64 {
    keys.windows(2)
        .flat_map(|w| {
            let h = f64::from(w[1].frame - w[0].frame);
            (0..N).map(move |c| (f64::from(w[1].value[c]) - f64::from(w[0].value[c])).abs() / h)
        })
        .fold(0.0, f64::max)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn every_interpolation_passes_through_its_keys(keys in keys::<3>(), which in 0usize..4) {
        let curve = Curve::new(keys.clone(), ALL[which]).unwrap();
        for k in &keys {
            prop_assert_eq!(curve.eval(k.frame), k.value);
        }
    }

    #[test]
    fn the_ends_hold(keys in keys::<2>(), which in 0usize..4, before in 0.0f32..1e4, after in 0.0f32..1e4) {
        let curve = Curve::new(keys.clone(), ALL[which]).unwrap();
        let (first, last) = (keys[0], keys[keys.len() - 1]);
        prop_assert_eq!(curve.eval(first.frame - before), first.value);
        prop_assert_eq!(curve.eval(last.frame + after), last.value);
    }

    #[test]
    fn step_holds_the_previous_key(keys in keys::<3>(), u in 0.0f32..1.0) {
        let curve = Curve::new(keys.clone(), Interpolation::Step).unwrap();
        for i in 0..keys.len().saturating_sub(1) {
            let f = between(&keys, i, u);
            if f < keys[i + 1].frame {
                prop_assert_eq!(curve.eval(f), keys[i].value, "frame {}", f);
            }
        }
    }

    #[test]
    fn linear_is_linear_between_keys(keys in keys::<3>(), u in 0.0f32..1.0) {
        let curve = Curve::new(keys.clone(), Interpolation::Linear).unwrap();
        for i in 0..keys.len().saturating_sub(1) {
            let (a, b) = (keys[i], keys[i + 1]);
            let f = between(&keys, i, u);
            let t = (f64::from(f) - f64::from(a.frame)) / (f64::from(b.frame) - f64::from(a.frame));
            let got = curve.eval(f);
            for c in 0..3 {
                let want = f64::from(a.value[c]) + t * (f64::from(b.value[c]) - f64::from(a.value[c]));
                prop_assert!((f64::from(got[c]) - want).abs() <= 1e-4, "frame {f}: {} vs {want}", got[c]);
            }
        }
    }

    #[test]
    fn smooth_on_monotone_keys_is_monotone_and_never_overshoots(keys in monotone_keys()) {
        let curve = Curve::new(keys.clone(), Interpolation::Smooth).unwrap();
        let (first, last) = (keys[0].frame, keys[keys.len() - 1].frame);
        let down = keys[keys.len() - 1].value[0] < keys[0].value[0];
        let n = 2000;
        let mut previous: Option<f32> = None;
        for j in 0..=n {
            // A little before the first key to a little after the last.
            let f = first - 1.0 + (last - first + 2.0) * j as f32 / n as f32;
            let y = curve.eval(f)[0];
            if let Some(p) = previous {
                prop_assert!(if down { y <= p } else { y >= p }, "not monotone at frame {f}: {p} then {y}");
            }
            previous = Some(y);
            // Within the two keys around it.
            let i = keys.partition_point(|k| k.frame <= f);
            let (lo, hi) = match i {
                0 => (keys[0].value[0], keys[0].value[0]),
                i if i == keys.len() => (keys[i - 1].value[0], keys[i - 1].value[0]),
                i => (keys[i - 1].value[0], keys[i].value[0]),
            };
            prop_assert!(y >= lo.min(hi) && y <= lo.max(hi), "overshoot at frame {f}: {y} outside [{lo}, {hi}]");
        }
    }

    #[test]
    fn smooth_stays_between_neighbouring_keys_even_when_not_monotone(keys in keys::<1>(), u in 0.0f32..1.0) {
        let curve = Curve::new(keys.clone(), Interpolation::Smooth).unwrap();
        for i in 0..keys.len().saturating_sub(1) {
            let f = between(&keys, i, u);
            let y = curve.eval(f)[0];
            let (a, b) = (keys[i].value[0], keys[i + 1].value[0]);
            prop_assert!(y >= a.min(b) && y <= a.max(b), "frame {f}: {y} outside [{a}, {b}]");
        }
    }

    #[test]
    fn linear_and_smooth_are_continuous(keys in keys::<3>(), smooth in any::<bool>(), x in 0.0f32..1.0, dx in 0.0f32..0.01) {
        let interpolation = if smooth { Interpolation::Smooth } else { Interpolation::Linear };
        let curve = Curve::new(keys.clone(), interpolation).unwrap();
        // Lipschitz: |f(a) - f(b)| <= L |a - b|, L the largest key-to-key
        // slope for linear; a monotone Hermite piece's slope is at most
        // (1.5 + 3·sqrt 2) times its secant's, below 6.
        let lipschitz = max_slope(&keys) * if smooth { 6.0 } else { 1.0 };
        let (first, last) = (keys[0].frame, keys[keys.len() - 1].frame);
        let a = first - 1.0 + (last - first + 2.0) * x;
        let b = a + dx * (last - first + 1.0);
        let (ya, yb) = (curve.eval(a), curve.eval(b));
        for c in 0..3 {
            let jump = (f64::from(ya[c]) - f64::from(yb[c])).abs();
            let bound = lipschitz * f64::from(b - a) + 1e-4;
            prop_assert!(jump <= bound, "frames {a}..{b}: jump {jump} > {bound}");
        }
        // Both sides of each key meet at the key.
        for k in &keys {
            let e = 1e-3;
            for side in [k.frame - e, k.frame + e] {
                let y = curve.eval(side);
                for c in 0..3 {
                    let d = (f64::from(y[c]) - f64::from(k.value[c])).abs();
                    prop_assert!(d <= lipschitz * 2e-3 + 1e-4, "at key {}: {} vs {}", k.frame, y[c], k.value[c]);
                }
            }
        }
    }

    #[test]
    fn frame_ranges_round_trip_through_display(start in -1000i64..1000, len in 0i64..500, step in 1u32..20) {
        let r = FrameRange::new(start, start + len, step).unwrap();
        prop_assert_eq!(FrameRange::parse(&r.to_string()).unwrap(), r);
        let frames: Vec<i64> = r.iter().collect();
        prop_assert_eq!(frames.len() as u64, r.frame_count());
        prop_assert_eq!(r.iter().len(), frames.len());
        prop_assert_eq!(frames[0], start);
        prop_assert_eq!(*frames.last().unwrap(), r.last());
        prop_assert!(r.last() <= r.end() && r.last() + i64::from(step) > r.end());
        for f in start - 3..=start + len + 3 {
            prop_assert_eq!(r.contains(f), frames.contains(&f));
        }
    }
}

#[test]
fn smooth_and_catmull_rom_by_hand() {
    // Keys 0 → 10 → 10 at frames 0, 10, 20. Secants 1 and 0.
    let keys = vec![
        Key::new(0.0, [0.0]),
        Key::new(10.0, [10.0]),
        Key::new(20.0, [10.0]),
    ];
    let at = |i: Interpolation, f: f32| Curve::new(keys.clone(), i).unwrap().eval(f)[0];
    // Smooth: tangents 1, 0 (a flat neighbour), 0. At t = 1/2 the Hermite
    // basis is (1/2, 1/8, 1/2, -1/8): 1/8 · 10 · 1 + 1/2 · 10 = 6.25.
    assert_eq!(at(Interpolation::Smooth, 5.0), 6.25);
    assert_eq!(at(Interpolation::Smooth, 15.0), 10.0);
    // Catmull-Rom: tangents 1, (10 - 0)/20 = 0.5, 0: 1.25 + 5 - 0.625, and
    // past the flat pair it overshoots: 10 + 1/8 · 10 · 0.5.
    assert_eq!(at(Interpolation::CatmullRom, 5.0), 5.625);
    assert_eq!(at(Interpolation::CatmullRom, 15.0), 10.625);
    assert_eq!(at(Interpolation::Linear, 5.0), 5.0);
    assert_eq!(at(Interpolation::Step, 5.0), 0.0);
    assert_eq!(at(Interpolation::Step, 9.999), 0.0);
    assert_eq!(at(Interpolation::Step, 10.0), 10.0);
}

#[test]
fn smooth_has_a_continuous_slope_at_keys() {
    let keys = vec![
        Key::new(0.0, [0.0]),
        Key::new(10.0, [4.0]),
        Key::new(14.0, [9.0]),
        Key::new(30.0, [10.0]),
    ];
    for interpolation in [Interpolation::Smooth, Interpolation::CatmullRom] {
        let c = Curve::new(keys.clone(), interpolation).unwrap();
        for k in &keys[1..3] {
            let e = 0.01;
            let f = |x: f32| f64::from(c.eval(x)[0]);
            let left = (f(k.frame) - f(k.frame - e)) / f64::from(e);
            let right = (f(k.frame + e) - f(k.frame)) / f64::from(e);
            assert!(
                (left - right).abs() < 0.02,
                "{interpolation} at {}: {left} vs {right}",
                k.frame
            );
        }
    }
    // Linear has a kink there (slopes 0.4 and 1.25): the check can fail.
    let c = Curve::new(keys, Interpolation::Linear).unwrap();
    let f = |x: f32| f64::from(c.eval(x)[0]);
    assert!(((f(10.0) - f(9.99)) / 0.01 - (f(10.01) - f(10.0)) / 0.01).abs() > 0.5);
}

#[test]
fn one_key_is_a_constant() {
    for i in ALL {
        let c = Curve::new(vec![Key::new(5.0, [1.0, 2.0])], i).unwrap();
        for f in [-1e6, 0.0, 5.0, 7.5, 1e6, f32::NAN] {
            assert_eq!(c.eval(f), [1.0, 2.0]);
        }
    }
    assert_eq!(Curve::constant([3.0]).eval(99.0), [3.0]);
}

#[test]
fn bad_keys_are_errors() {
    let k = |f: f32, v: f32| Key::new(f, [v]);
    let linear = Interpolation::Linear;
    assert_eq!(Curve::<1>::new(vec![], linear), Err(CurveError::Empty));
    assert_eq!(
        Curve::new(vec![k(1.0, 0.0), k(5.0, 1.0), k(3.0, 2.0)], linear),
        Err(CurveError::Unsorted { index: 2 })
    );
    assert_eq!(
        Curve::new(vec![k(1.0, 0.0), k(1.0, 1.0)], linear),
        Err(CurveError::DuplicateFrame { index: 1 })
    );
    assert_eq!(
        Curve::new(vec![k(1.0, 0.0), k(2.0, f32::NAN)], linear),
        Err(CurveError::NotFinite { index: 1 })
    );
    assert_eq!(
        Curve::new(vec![k(f32::INFINITY, 0.0)], linear),
        Err(CurveError::NotFinite { index: 0 })
    );
}

#[test]
fn interpolation_names() {
    for (name, i) in Interpolation::ALL {
        assert_eq!(i.name(), name);
        assert_eq!(Interpolation::from_name(name), Some(i));
    }
    assert_eq!(Interpolation::from_name("Smooth"), None);
    assert_eq!(Interpolation::default(), Interpolation::Linear);
}

#[test]
fn frame_ranges_parse() {
    let r = FrameRange::parse("1-48").unwrap();
    assert_eq!((r.start(), r.end(), r.step()), (1, 48, 1));
    assert_eq!(r.frame_count(), 48);
    let r = FrameRange::parse("1-48:4").unwrap();
    let frames: Vec<i64> = r.iter().collect();
    assert_eq!(frames, [1, 5, 9, 13, 17, 21, 25, 29, 33, 37, 41, 45]);
    assert_eq!((r.last(), r.end()), (45, 48));
    assert_eq!(r.to_string(), "1-48:4");
    let r: FrameRange = "7".parse().unwrap();
    assert_eq!(r.iter().collect::<Vec<_>>(), [7]);
    assert_eq!(r, FrameRange::single(7).unwrap());
    assert_eq!(r.to_string(), "7");
    assert_eq!(
        FrameRange::parse(" 1 - 10 : 3 ").unwrap(),
        FrameRange::new(1, 10, 3).unwrap()
    );
    assert_eq!(
        FrameRange::parse("-5-3").unwrap(),
        FrameRange::new(-5, 3, 1).unwrap()
    );
    assert_eq!(
        FrameRange::parse("-10--5").unwrap(),
        FrameRange::new(-10, -5, 1).unwrap()
    );
    assert_eq!(FrameRange::parse("-3").unwrap().start(), -3);
    assert_eq!(
        FrameRange::parse(&format!("0-{MAX_FRAME}")).unwrap().end(),
        MAX_FRAME
    );
    // `&FrameRange` iterates too.
    let mut n = 0;
    for f in &FrameRange::parse("3-4").unwrap() {
        n += f;
    }
    assert_eq!(n, 7);
}

#[test]
fn bad_frame_ranges_are_errors() {
    let cases = [
        ("", "empty"),
        ("   ", "empty"),
        ("a", "\"a\" is not a whole frame number"),
        ("1-", "\"\" is not a whole frame number"),
        ("-", "\"-\" is not a whole frame number"),
        ("1.5-3", "\"1.5\" is not a whole frame number"),
        ("1-48:0", "the step \"0\" is not a whole number >= 1"),
        ("1-48:-2", "the step \"-2\""),
        ("1-48:x", "the step \"x\""),
        ("1-48:4:2", "the step \"4:2\""),
        ("48-1", "ends (at 1) before it starts (at 48)"),
        ("7:2", "a step needs a range"),
        ("1-99999999", "too large"),
        ("1..48", "is not a whole frame number"),
    ];
    for (text, wanted) in cases {
        match FrameRange::parse(text) {
            Ok(r) => panic!("{text:?} parsed as {r:?}"),
            Err(e) => assert!(
                e.message().contains(wanted) && e.to_string() == e.message(),
                "{text:?}: {e}\nwanted: {wanted}"
            ),
        }
    }
    assert!(FrameRange::new(1, 2, 0).is_err());
    assert!(FrameRange::single(MAX_FRAME + 1).is_err());
}

#[test]
fn frame_patterns() {
    let p = |s: &str, f: i64| frame_path(Path::new(s), f).to_str().unwrap().to_owned();
    assert_eq!(p("rain.####.png", 7), "rain.0007.png");
    assert_eq!(p("rain.####.png", 12345), "rain.12345.png");
    assert_eq!(p("rain.#.png", 7), "rain.7.png");
    assert_eq!(p("rain.####.png", -7), "rain.-007.png");
    assert_eq!(p("rain.%04d.png", 7), "rain.0007.png");
    assert_eq!(p("rain.%d.png", 7), "rain.7.png");
    assert_eq!(p("rain.%012d.png", 7), "rain.000000000007.png");
    assert_eq!(p("shots/##/leaf.###.exr", 3), "shots/03/leaf.003.exr");
    assert_eq!(p("été.##.png", 5), "été.05.png");
    // Not patterns: kept.
    assert_eq!(p("rain.%4d.png", 7), "rain.%4d.png");
    assert_eq!(p("100%.png", 7), "100%.png");
    assert_eq!(p("a%%d", 7), "a%7");
    assert_eq!(p("still.png", 7), "still.png");
    assert!(has_frame_pattern(Path::new("a.####.png")));
    assert!(has_frame_pattern(Path::new("a.%03d.png")));
    assert!(!has_frame_pattern(Path::new("a.%s.png")));
    assert!(!has_frame_pattern(Path::new("still.png")));
}
