//! A second, narrower stacking scale in the gaps the segmentation leaves (docs/method.md §4,
//! "The gap scale": stacking at two scales).
//!
//! The wide stacking window (`handseg`: ±8 frames, 17-frame vectors) keeps long segments
//! whole, but a posture held for less than about one window leaves no square: a grasp
//! compressed to 20 frames, a short rest. Such a segment lies in a gap between the wide
//! segments (or between one and the trial's edge). Each gap of at least two narrow windows is
//! segmented again on its own frames with `gap_offsets` (same R, contour and merge choices),
//! and what is found there is added: segments of at least one narrow window that touch no
//! wide segment (a narrow square against a wide segment is that segment's own tail) and are
//! as still as the wide ones: their spread (mean distance of the 15-D points from their
//! centroid, mm) at most `spread_ratio` × the median spread of the wide segments, so a slow
//! stretch of a reach or a return, which makes a narrow square too, is left out. The trial's
//! borders are candidates only where the gap reaches them. The wide segments are never
//! changed, so the scale can only add segments.
use super::params::Resolved;
use crate::base::interval::Interval;
use crate::kinematics::features::POINT_DIM;
use crate::segmentation::method::segment_contours_with_points;
use crate::segmentation::neighbours::search_radius_mm;
use crate::segmentation::segment::FramePoints;
use crate::segmentation::spread::spread_mm;
use crate::segmentation::sssm::{Contours, Sssm};
use std::collections::HashMap;

/// The frames one stacked vector of `offsets` spans: `max − min + 1`.
pub fn window_frames(offsets: &[i32]) -> usize {
    let hi = offsets.iter().copied().max().unwrap_or(0);
    let lo = offsets.iter().copied().min().unwrap_or(0);
    (i64::from(hi) - i64::from(lo) + 1) as usize
}

/// `segments` (sorted, disjoint, half-open, of a trial of `points_mm.len() / 15` frames at
/// `rate_hz`) with the segments the narrow scale finds in their gaps added, sorted.
/// `offsets` (the wide scale's) and `gap_offsets` are frames at the trial's rate;
/// `radius_const_mm` is the segmentation's R (adapted to the trial where the method adapts
/// it); `resolved` its choices at this rate. The least agreed part (docs/method.md §4 step 4),
/// about one wide window, is scaled to the narrow window. `spread_ratio`: see the module docs
/// (0 or below: no stillness test).
#[allow(clippy::too_many_arguments)]
pub fn fill_gaps(
    points_mm: &[f64],
    rate_hz: f64,
    segments: &[Interval],
    offsets: &[i32],
    gap_offsets: &[i32],
    radius_const_mm: f64,
    resolved: &Resolved,
    spread_ratio: f64,
) -> Vec<Interval> {
    let n_frames = points_mm.len() / POINT_DIM;
    // The stillness test: at most `spread_ratio` × the wide segments' median spread.
    let most_spread = if spread_ratio > 0.0 && !segments.is_empty() {
        let mut wide: Vec<f64> = segments.iter().map(|s| spread_mm(points_mm, *s)).collect();
        wide.sort_by(f64::total_cmp);
        let n = wide.len();
        spread_ratio * 0.5 * (wide[(n - 1) / 2] + wide[n / 2])
    } else {
        f64::INFINITY
    };
    let window = window_frames(gap_offsets);
    let scale = window as f64 / window_frames(offsets) as f64;
    let radius_mm = search_radius_mm(radius_const_mm, POINT_DIM * gap_offsets.len());
    let mut out = segments.to_vec();
    let mut from = 0;
    for next in segments.iter().map(|s| Some(*s)).chain([None]) {
        let to = next.map_or(n_frames, |s| s.start_frame);
        let gap = Interval::new(from, to.max(from));
        from = next.map_or(n_frames, |s| s.end_frame);
        if gap.len() < 2 * window {
            continue;
        }
        let (at_start, at_end) = (gap.start_frame == 0, gap.end_frame == n_frames);
        let mut p = resolved.segment;
        p.border_candidates &= at_start || at_end;
        p.keep_agreed_frames = (p.keep_agreed_frames as f64 * scale).round() as usize;
        let sub = &points_mm[gap.start_frame * POINT_DIM..gap.end_frame * POINT_DIM];
        let sssm = Sssm::banded(sub.to_vec(), POINT_DIM, gap_offsets, radius_mm);
        let (start, end): (Vec<usize>, Vec<usize>) = sssm.row_runs(0, gap.len(), resolved.max_gap).into_iter().unzip();
        let contours = Contours::from_runs(start, end, resolved.monotone);
        let mut memo = HashMap::new();
        let points = FramePoints { points_mm: sub, rate_hz };
        let found = segment_contours_with_points(&sssm, &contours, &p, &mut memo, Some(points)).segments;
        for s in found {
            let s = Interval::new(s.start_frame + gap.start_frame, s.end_frame + gap.start_frame);
            let touches_wide = (s.start_frame == gap.start_frame && !at_start) || (s.end_frame == gap.end_frame && !at_end);
            if s.len() >= window && !touches_wide && spread_mm(points_mm, s) <= most_spread {
                out.push(s);
            }
        }
    }
    out.sort_by_key(|s| s.start_frame);
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pipeline::{segment_points, Params};

    /// 15-D points (mm) holding each pose `v` for `hold` frames, then moving linearly to the
    /// next one over `moving` frames; every coordinate jitters by up to 1 mm, as a glove's do.
    fn poses(spec: &[(f64, usize, usize)]) -> Vec<f64> {
        let mut track = Vec::new();
        for w in 0..spec.len() {
            let (v, hold, moving) = spec[w];
            track.extend(std::iter::repeat(v).take(hold));
            let next = spec.get(w + 1).map_or(v, |s| s.0);
            track.extend((0..moving).map(|k| v + (next - v) * (k as f64 + 1.0) / (moving as f64 + 1.0)));
        }
        let jitter = |i: usize, d: usize| (i as f64 * 1.7 + d as f64 * 0.9).sin();
        track.iter().enumerate().flat_map(|(i, x)| (0..POINT_DIM).map(move |d| x + jitter(i, d))).collect()
    }

    #[test]
    fn the_window_of_an_offset_list() {
        assert_eq!(window_frames(&[-8, -1, 0, 1, 8]), 17);
        assert_eq!(window_frames(&[-4, 0, 4]), 9);
        assert_eq!(window_frames(&[0]), 1);
    }

    #[test]
    fn a_short_hold_between_two_rests_is_found_only_with_the_gap_scale() {
        // Rest 60 frames, a 30-frame move, a 12-frame hold, a 30-frame move, rest 60 frames.
        // With ±8 stacking the 12-frame hold is shorter than one vector and leaves no square.
        let pts = poses(&[(0.0, 60, 30), (40.0, 12, 30), (0.0, 60, 0)]);
        let base = Params { radius_adapt_gain: Some(0.0), ..Params::default() };
        let wide = segment_points(&pts, &base).unwrap().trace.segments;
        assert!(wide.iter().all(|s| s.start_frame >= 120 || s.end_frame <= 90), "{wide:?}");
        let gap = Params { gap_offsets: Some(vec![-3, 0, 3]), gap_spread_ratio: 1.25, ..base.clone() };
        let with_gap = segment_points(&pts, &gap).unwrap().trace.segments;
        let hold = Interval::new(90, 102);
        assert_eq!(with_gap.len(), wide.len() + 1, "{with_gap:?}");
        let found = with_gap.iter().find(|s| s.overlap(&hold) > 0).expect("the hold is found");
        assert!(found.overlap(&hold) * 2 > hold.len(), "{found:?}");
        // The wide segments are kept as they were.
        assert!(wide.iter().all(|w| with_gap.contains(w)));
        // Its spread (a frame of the moves on either side) is 1.1 × the rests': a tighter
        // stillness test leaves it out.
        let spread = spread_mm(&pts, *found) / spread_mm(&pts, wide[0]);
        assert!((1.0..1.25).contains(&spread), "{spread}");
        assert_eq!(segment_points(&pts, &Params { gap_spread_ratio: 1.0, ..gap }).unwrap().trace.segments, wide);
    }

    #[test]
    fn a_slow_stretch_is_left_out_by_the_stillness_test() {
        // Rest, a quick move, a slow drift of 4 mm per coordinate over 20 frames (too short for
        // a square of the wide scale), a quick move back, rest: the drift makes a narrow
        // square, but it is 1.7 × as spread as a rest.
        let pts = poses(&[(0.0, 60, 15), (30.0, 0, 20), (34.0, 0, 15), (0.0, 60, 0)]);
        let base = Params { radius_adapt_gain: Some(0.0), ..Params::default() };
        let wide = segment_points(&pts, &base).unwrap().trace.segments;
        let any = Params { gap_offsets: Some(vec![-3, 0, 3]), gap_spread_ratio: 0.0, ..base.clone() };
        let found = segment_points(&pts, &any).unwrap().trace.segments;
        assert!(found.len() > wide.len(), "{found:?}");
        let still = Params { gap_spread_ratio: 1.25, ..any };
        assert_eq!(segment_points(&pts, &still).unwrap().trace.segments, wide);
    }

    #[test]
    fn the_gap_scale_is_in_time_offline_only_and_checked() {
        let p = Params { gap_offsets: Some(vec![-4, -1, 0, 1, 4]), ..Params::default() };
        assert_eq!(p.at_rate(120.0).gap_offsets, Some(vec![-8, -2, 0, 2, 8]));
        assert_eq!(p.at_rate(30.0).gap_offsets, Some(vec![-2, -1, 0, 1, 2]));
        let err = crate::pipeline::online::OnlineSegmenter::new(&p).err().unwrap();
        assert!(err.to_string().contains("gap scale"), "{err}");
        let empty = Params { gap_offsets: Some(Vec::new()), ..Params::default() };
        assert!(empty.check().is_err());
    }

    #[test]
    fn nothing_is_added_where_the_gaps_hold_no_posture() {
        let pts = poses(&[(0.0, 60, 40), (40.0, 60, 0)]);
        let base = Params { radius_adapt_gain: Some(0.0), ..Params::default() };
        let wide = segment_points(&pts, &base).unwrap().trace.segments;
        let with_gap = segment_points(&pts, &Params { gap_offsets: Some(vec![-3, 0, 3]), ..base }).unwrap().trace.segments;
        assert_eq!(wide, with_gap);
    }
}
