//! Border refinement (beyond the paper; docs/method.md §4 step 5, §8): each segment border
//! placed from the unstacked points.
//!
//! Time stacking (paper §4.1) moves a square's border inwards: frame `i`'s stacked vector
//! holds frame `i + o_max`, so a rest followed by a quick reach leaves the SSSM's square
//! about `o_max` frames before the hand starts to move (the real annotated trial's first
//! rest ends at frame 24, the `handseg` square at 16 with ±8 stacking, the paper's at 17
//! with ±6), and a short rest at a trial's edge keeps too few frames to be found.
//!
//! The refinement moves each border outwards over the frames whose own 15-D point (paper
//! §4.1, offset 0 alone) still belongs to the segment: frame `j` **belongs** when its point
//! is within `radius_mm` of at least half of the `window` frames of the segment next to the
//! border (the unstacked SSSM's row `j` covers at least half of that part of the square).
//! A border moves by at most `window` frames, never into the previous or next segment
//! (as found before refinement), nor past the trial's borders; two segments that then
//! overlap are cut at the middle of the overlap. Borders only move outwards, so no segment
//! is lost or shortened. The radius is the segmentation's R per dimension: R·√15 for the
//! 15-D point, as r = R·√N for the N-D stacked vector (paper §4.2), times a factor.
//!
//! Each border depends only on its segment, the points within `window` frames of it and
//! the neighbouring segments' extent, so the online segmentation refines a segment once
//! the next one is known (`crate::pipeline::online`).
use crate::base::interval::Interval;
use crate::kinematics::features::POINT_DIM;
use crate::segmentation::neighbours::squared_distance;

/// Whether frame `j` belongs to the reference frames `[c0, c1)` (module docs).
fn belongs(points: &[f64], j: usize, c0: usize, c1: usize, r2: f64) -> bool {
    let p = &points[j * POINT_DIM..(j + 1) * POINT_DIM];
    let near = (c0..c1).filter(|&k| squared_distance(p, &points[k * POINT_DIM..(k + 1) * POINT_DIM]) <= r2).count();
    2 * near >= c1 - c0
}

/// The borders of segment `seg` moved outwards (module docs), not below `lo` nor to or
/// above `hi` (the neighbouring segments' ends, or the trial's borders).
pub fn refine_one(points: &[f64], seg: Interval, lo: usize, hi: usize, window: usize, radius_mm: f64) -> Interval {
    let (a, b) = (seg.start_frame, seg.end_frame);
    if window == 0 || b <= a {
        return seg;
    }
    let r2 = radius_mm * radius_mm;
    let w = window.min(b - a);
    let (mut a2, mut b2) = (a, b);
    let start_floor = lo.max(a.saturating_sub(window));
    while a2 > start_floor && belongs(points, a2 - 1, a, a + w, r2) {
        a2 -= 1;
    }
    let end_ceiling = hi.min(b + window);
    while b2 < end_ceiling && belongs(points, b2, b - w, b, r2) {
        b2 += 1;
    }
    Interval::new(a2, b2)
}

/// Every segment's borders refined (module docs): `segments` sorted and disjoint, `points`
/// the trial's 15-D points (frame-major, mm). Sorted and disjoint again.
pub fn refine_borders(points: &[f64], segments: &[Interval], window: usize, radius_mm: f64) -> Vec<Interval> {
    let n = points.len() / POINT_DIM;
    let mut out: Vec<Interval> = (0..segments.len())
        .map(|k| {
            let lo = if k == 0 { 0 } else { segments[k - 1].end_frame };
            let hi = segments.get(k + 1).map_or(n, |s| s.start_frame);
            refine_one(points, segments[k], lo, hi, window, radius_mm)
        })
        .collect();
    cut_overlaps(&mut out);
    out
}

/// Cuts consecutive refined segments that overlap at the middle of the overlap (each pair
/// on its own: a cut moves one segment's end and the next one's start).
pub fn cut_overlaps(segments: &mut [Interval]) {
    for k in 1..segments.len() {
        if segments[k - 1].end_frame > segments[k].start_frame {
            let mid = (segments[k - 1].end_frame + segments[k].start_frame) / 2;
            segments[k - 1].end_frame = mid;
            segments[k].start_frame = mid;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Points of a 1-D walk (the first coordinate), 15-D.
    fn walk(xs: &[f64]) -> Vec<f64> {
        xs.iter().flat_map(|&x| std::iter::once(x).chain(std::iter::repeat(0.0).take(POINT_DIM - 1))).collect()
    }

    #[test]
    fn borders_move_out_to_where_the_points_leave() {
        // Rest at 0 for frames 0..10, a ramp of 3 mm per frame, rest at 60 from frame 30.
        let mut xs = vec![0.0; 10];
        xs.extend((1..20).map(|k| 3.0 * k as f64));
        xs.extend(vec![60.0; 10]);
        let pts = walk(&xs);
        // Segments found 4 frames inside the rests.
        let segs = [Interval::new(0, 6), Interval::new(34, 39)];
        // Radius 5 mm: the first rest grows over frames 6–10 (frame 10 is 3 mm off, frame 11
        // 6 mm), the second back to frame 28 (57 mm, 3 mm from 60; frame 27 is 6 mm off).
        let r = refine_borders(&pts, &segs, 8, 5.0);
        assert_eq!(r, vec![Interval::new(0, 11), Interval::new(28, 39)]);
        // A window of 2 frames limits the moves.
        assert_eq!(refine_borders(&pts, &segs, 2, 5.0), vec![Interval::new(0, 8), Interval::new(32, 39)]);
        // Off, or nothing near: unchanged.
        assert_eq!(refine_borders(&pts, &segs, 0, 5.0), segs.to_vec());
        assert_eq!(refine_borders(&pts, &segs, 8, 0.1)[0], Interval::new(0, 10));
    }

    #[test]
    fn neighbours_are_not_crossed_and_overlaps_are_cut_in_the_middle() {
        // All frames alike: each border moves as far as allowed.
        let pts = walk(&[0.0; 30]);
        let segs = [Interval::new(2, 8), Interval::new(12, 20)];
        // Window 8: the first may go to 0 and up to 12, the second down to 8 and up to 28:
        // overlap [8, 12) is cut at 10.
        assert_eq!(refine_borders(&pts, &segs, 8, 1.0), vec![Interval::new(0, 10), Interval::new(10, 28)]);
    }
}
