//! Spans of a ray: the intervals of `t` where a light can be non-zero.

/// The whole ray, `[0, +∞)`, for a light that may be non-zero anywhere;
/// [`crate::Fog::integrate`] clips it to `[0, t_max]`.
pub const WHOLE_RAY: &[(f32, f32)] = &[(0.0, f32::INFINITY)];

/// Puts a list of spans `(t0, t1)` in the form [`crate::Fog::integrate`]
/// marches fastest: clipped to `[0, t_max]`, empty and NaN spans dropped,
/// sorted by start, overlapping or touching spans merged. Works in place
/// (no allocation): the result is `spans[..count]`, and the returned value
/// is `count`; the rest of the slice is left in an unspecified order.
///
/// `integrate` itself already clips and tolerates overlaps between spans
/// given in increasing order of `t0`; call this when a light's bound comes
/// as several pieces in no particular order.
///
/// `t_max` may be +∞; a NaN `t_max` clips everything away.
pub fn clip_spans(spans: &mut [(f32, f32)], t_max: f32) -> usize {
    // Clip and compact the non-empty spans to the front.
    let mut count = 0;
    for i in 0..spans.len() {
        let (t0, t1) = spans[i];
        let (a, b) = (t0.max(0.0), t1.min(t_max));
        // Also false when t0, t1 or t_max is NaN (f32::max/min ignore a NaN
        // operand, so test the originals too).
        if b > a && t0 <= t1 && t_max >= 0.0 {
            spans[count] = (a, b);
            count += 1;
        }
    }
    let live = &mut spans[..count];
    live.sort_unstable_by(|x, y| x.0.total_cmp(&y.0));
    // Merge in place.
    let mut merged = 0;
    for i in 0..count {
        let (a, b) = live[i];
        if merged > 0 && a <= live[merged - 1].1 {
            live[merged - 1].1 = live[merged - 1].1.max(b);
        } else {
            live[merged] = (a, b);
            merged += 1;
        }
    }
    merged
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clips_sorts_and_merges() {
        let mut s = [
            (5.0, 7.0),
            (-1.0, 1.0),
            (6.0, 8.0),
            (3.0, 2.0),
            (f32::NAN, 4.0),
            (9.0, 20.0),
            (0.5, 0.75),
            (8.0, 8.5),
        ];
        let n = clip_spans(&mut s, 10.0);
        assert_eq!(&s[..n], &[(0.0, 1.0), (5.0, 8.5), (9.0, 10.0)]);
    }

    #[test]
    fn whole_ray_clips_to_the_segment() {
        let mut s = [WHOLE_RAY[0]];
        assert_eq!(clip_spans(&mut s, 3.0), 1);
        assert_eq!(s[0], (0.0, 3.0));
        assert_eq!(clip_spans(&mut s, f32::NAN), 0);
        let mut s = [(2.0, 3.0)];
        assert_eq!(clip_spans(&mut s, 1.0), 0);
    }
}
