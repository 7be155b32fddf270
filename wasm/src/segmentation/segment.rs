//! Segments from the contours (paper §4.2–4.3, docs/method.md §4 steps 3–6): candidate intervals
//! with the ignoreband, the merge within and across the two candidate lists, the
//! reprojection test, and two optional steps beyond the paper (§7's over-segmentation).
//!
//! Decisions on the open points (each a field of [`SegmentParams`] where a user could want
//! the other choice):
//! - **Candidates** (step 3): with the upper contour `e`, row `i` gives `[i, e_i]` when
//!   `e_i − e_{i−1} > B`; with the lower contour `s`, scanned back to front, row `i` gives
//!   `[s_i, i]` when `s_{i+1} − s_i > B`. At the borders the virtual neighbours are
//!   `e_{−1} = −1` and `s_n = n` (a square that starts at frame 0 is a jump from "nothing"),
//!   so a rest at the very start or end of a trial appears in both lists. The jump is taken
//!   over `k` rows (`ignoreband_span_rows`, 1 in the paper): `e_i − e_{i−k} > B` and
//!   `s_{i+k} − s_i > B`, the window clipped at the trial's first and last row (row 0 still
//!   compares with `e_{−1}`, row `n − 1` with `s_n`). A trial at 120 Hz takes `k = 2`, the
//!   rows one frame at 60 Hz spans: a jump the paper sees between two rows is spread over the
//!   interpolated rows between them, each step within `B` (docs/method.md §4, "Lengths in
//!   time").
//! - **Overlap rule** (step 4, "overlap one another by more than half their widths"):
//!   [`OverlapRule::Each`] (the overlap exceeds half of each width — the literal plural,
//!   default) or [`OverlapRule::Smaller`] (half of the smaller width).
//! - **Merging within a list**: intervals sorted by start frame; each is merged with the
//!   last kept interval when the rule holds (and reprojection accepts), the pass repeated
//!   until nothing merges. The merge of two intervals is their hull.
//! - **Merging the two lists** ("keep every interval that existed in both lists"): every
//!   pair (end-list interval, start-list interval) that satisfies the overlap rule yields
//!   its hull, if reprojection accepts it (an identical pair is kept as it is); intervals
//!   without a partner are dropped.
//! - **Keeping the agreed part** (beyond the paper, `keep_agreed_frames`): where
//!   reprojection refuses a pair's hull, the paper drops the pair, and with it a rest or
//!   grasp whose posture drifts (its square is populated below 95 % as a whole, though both
//!   lists found it). With the option the pair's common part is kept instead, when it is
//!   at least that many frames long and its own square passes reprojection.
//! - **Short still parts** (beyond the paper, `short_agreed_frames`, `short_agreed_spread`):
//!   a refused pair whose common part is shorter than `keep_agreed_frames` but at least
//!   `short_agreed_frames` long, its own square passing, is kept after the merges where no
//!   segment overlaps it and its points are as still as the segments found (spread at most
//!   `short_agreed_spread` × their median spread): a grasp the moving hand breaks into short
//!   squares is found in part instead of lost, and a slow stretch of a reach or a return,
//!   which moves more than the rests and grasps do, is not.
//! - **Reprojection** (step 5, the "extended" merge): a merge is performed only if the hull
//!   square `[a, b]²` is populated by at least `reprojection_threshold` (0.95),
//!   `Σ_{i∈[a,b]} |S_i ∩ [a,b]| / (b − a + 1)²`, diagonal included.
//! - **Result**: the kept intervals are merged once more by the same rule; where two still
//!   overlap, both are cut at the middle of the overlap (an interval inside another is
//!   dropped), so segments are disjoint and sorted.
//! - **Beyond the paper** (docs/method.md §8, all off for `paper`): `merge_neighbours_density`
//!   merges consecutive segments whose hull square is populated at least that much (heals a
//!   rest or grasp that a gap split); `still_merge` then merges consecutive segments that
//!   touch where the hand is still at the cut ([`crate::segmentation::still`]); `refine_frames` moves each segment border to where the
//!   unstacked points leave the segment ([`crate::segmentation::refine`]);
//!   `min_segment_frames` drops shorter segments.
//! - **Border candidates** (beyond the paper, `border_candidates`): the virtual borders give
//!   a square at the trial's first frame its end-list candidate and one at its last frame its
//!   start-list candidate, but the other list needs a contour jump at the square's far side,
//!   which a short edge rest followed by a gradual start of motion does not show (the start
//!   contour leaves frame 0 in steps of 1–3 frames, each within the ignoreband). With the
//!   option the last row whose run reaches frame 0 gives the start-list candidate `[0, i]`,
//!   and the first row whose run reaches frame n − 1 the end-list candidate `[i, n − 1]`
//!   (each only when wider than the ignoreband), so an edge square is found as an interior
//!   one is.
use crate::base::interval::Interval;
use crate::segmentation::spread::spread_mm;
use crate::segmentation::still::{self, StillMerge};
use serde::{Deserialize, Serialize};

/// When two intervals overlap "by more than half their widths" (paper §4.3).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum OverlapRule {
    /// The overlap exceeds half the width of each interval.
    #[default]
    Each,
    /// The overlap exceeds half the width of the smaller interval.
    Smaller,
}

impl OverlapRule {
    /// True when `a` and `b` overlap enough to be merged.
    pub fn holds(self, a: &Interval, b: &Interval) -> bool {
        let o2 = 2 * a.overlap(b);
        match self {
            OverlapRule::Each => o2 > a.len() && o2 > b.len(),
            OverlapRule::Smaller => o2 > a.len().min(b.len()),
        }
    }
}

/// Parameters of the segmentation from contours (paper §4.2–4.3; module docs).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct SegmentParams {
    /// Ignoreband B in frames: contour jumps of at most B are ignored (paper: 4).
    pub ignoreband_frames: usize,
    /// The rows a contour jump is measured over (paper: 1, consecutive rows; module docs,
    /// "Candidates").
    pub ignoreband_span_rows: usize,
    /// Which overlap counts as "more than half their widths".
    pub overlap_rule: OverlapRule,
    /// Check merges against the SSSM (the paper's extended merge step).
    pub reprojection: bool,
    /// Minimum populated fraction of a merged square (paper: 0.95).
    pub reprojection_threshold: f64,
    /// Merge consecutive segments whose hull square is populated at least this much
    /// (beyond the paper; `None` = off).
    pub merge_neighbours_density: Option<f64>,
    /// Drop segments shorter than this many frames (beyond the paper; 0 = off).
    pub min_segment_frames: usize,
    /// The trial's borders as candidate ends (beyond the paper; module docs, "Border
    /// candidates"): a square at the trial's first frame also gives a start-list
    /// candidate, one at its last frame an end-list candidate.
    pub border_candidates: bool,
    /// Border refinement window in frames (beyond the paper; 0 = off;
    /// [`crate::segmentation::refine`]).
    pub refine_frames: usize,
    /// Where reprojection refuses a pair's hull in the merge across the lists, keep the
    /// pair's common part when it is at least this many frames long and its square passes
    /// (beyond the paper; 0 = off, the pair is dropped; module docs).
    pub keep_agreed_frames: usize,
    /// Where reprojection refuses a pair's hull and its common part is shorter than
    /// `keep_agreed_frames`, keep the part when it is at least this many frames long, its
    /// square passes, no segment overlaps it and it is as still as the segments found
    /// (beyond the paper; 0 = off; module docs, "Short still parts"; needs the points).
    pub short_agreed_frames: usize,
    /// A short part is kept only if its spread is at most this times the median spread of
    /// the segments ([`spread_mm`]); 0 or below: no such test.
    pub short_agreed_spread: f64,
    /// The one-frame radius of the border refinement, mm
    /// ([`crate::segmentation::refine`]).
    pub refine_radius_mm: f64,
    /// After the neighbour merge, merge consecutive segments that touch where the hand is
    /// still at the cut (beyond the paper; `None` = off; [`crate::segmentation::still`]).
    pub still_merge: Option<StillMerge>,
}

impl Default for SegmentParams {
    fn default() -> SegmentParams {
        SegmentParams {
            ignoreband_frames: 4,
            ignoreband_span_rows: 1,
            overlap_rule: OverlapRule::Each,
            reprojection: true,
            reprojection_threshold: 0.95,
            merge_neighbours_density: None,
            min_segment_frames: 0,
            border_candidates: false,
            refine_frames: 0,
            refine_radius_mm: 0.0,
            keep_agreed_frames: 0,
            short_agreed_frames: 0,
            short_agreed_spread: 1.0,
            still_merge: None,
        }
    }
}

/// Every intermediate list of one segmentation, for display and debugging.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct SegmentTrace {
    /// Candidates from the upper contour (`[i, e_i]`), by start frame.
    pub end_candidates: Vec<Interval>,
    /// Candidates from the lower contour (`[s_i, i]`), by start frame.
    pub start_candidates: Vec<Interval>,
    /// The end-list candidates after merging within the list.
    pub end_merged: Vec<Interval>,
    /// The start-list candidates after merging within the list.
    pub start_merged: Vec<Interval>,
    /// The final segments: sorted, disjoint.
    pub segments: Vec<Interval>,
}

/// Candidate intervals (paper §4.2; docs/method.md §4 step 3) from the contours `start`/`end`
/// (inclusive frame indices, see [`crate::segmentation::sssm::Contours`]): `(end list, start list)`,
/// each sorted by start frame, half-open.
pub fn candidates(start: &[usize], end: &[usize], ignoreband_frames: usize) -> (Vec<Interval>, Vec<Interval>) {
    candidates_with(start, end, ignoreband_frames, 1, false)
}

/// The upper contour's value row `i` is compared with, over a span of `k` rows (module
/// docs, "Candidates"): `e_{i−k}`, clipped to `e_0`, and `−1` for row 0.
pub fn end_jump_base(end: &[usize], i: usize, k: usize) -> i64 {
    match i {
        0 => -1,
        _ => end[i.saturating_sub(k.max(1))] as i64,
    }
}

/// The lower contour's value row `i` is compared with, over a span of `k` rows (module
/// docs, "Candidates"): `s_{i+k}`, clipped to `s_{n−1}`, and `n` for row `n − 1`.
pub fn start_jump_base(start: &[usize], i: usize, k: usize) -> i64 {
    let n = start.len();
    if i + 1 >= n {
        n as i64
    } else {
        start[(i + k.max(1)).min(n - 1)] as i64
    }
}

/// [`candidates`], with the jump taken over `span_rows` rows and the trial's borders as
/// candidate ends when `border` is set (module docs, "Candidates", "Border candidates").
pub fn candidates_with(start: &[usize], end: &[usize], ignoreband_frames: usize, span_rows: usize, border: bool) -> (Vec<Interval>, Vec<Interval>) {
    let b = ignoreband_frames as i64;
    let mut from_end = Vec::new();
    for (i, &e) in end.iter().enumerate() {
        if e as i64 - end_jump_base(end, i, span_rows) > b || (border && is_end_border_row(end, i, b)) {
            from_end.push(Interval::inclusive(i, e));
        }
    }
    let mut from_start = Vec::new();
    for (i, &s) in start.iter().enumerate() {
        if start_jump_base(start, i, span_rows) - s as i64 > b || (border && is_start_border_row(start, i, b)) {
            from_start.push(Interval::inclusive(s, i));
        }
    }
    from_start.sort();
    (from_end, from_start)
}

/// Row `i` is the last whose run reaches the trial's first frame (`s_i = 0 < s_{i+1}`) and
/// the square `[0, i]` is wider than the ignoreband `b`: a start-list border candidate.
pub fn is_start_border_row(start: &[usize], i: usize, b: i64) -> bool {
    start[i] == 0 && start.get(i + 1).is_some_and(|&s| s > 0) && i as i64 + 1 > b
}

/// Row `i` is the first whose run reaches the trial's last frame (`e_{i−1} < n − 1 = e_i`)
/// and the square `[i, n − 1]` is wider than the ignoreband `b`: an end-list border candidate.
pub fn is_end_border_row(end: &[usize], i: usize, b: i64) -> bool {
    let n = end.len();
    end[i] + 1 == n && i > 0 && end[i - 1] + 1 < n && (n - i) as i64 > b
}

/// Merges intervals of one list that satisfy `rule` and that `accept` allows (module docs):
/// sorted by start, each merged into the last kept one, repeated until nothing merges.
pub fn merge_within(list: &[Interval], rule: OverlapRule, accept: &mut dyn FnMut(Interval) -> bool) -> Vec<Interval> {
    let mut v: Vec<Interval> = list.to_vec();
    v.sort();
    v.dedup();
    loop {
        let mut changed = false;
        let mut out: Vec<Interval> = Vec::with_capacity(v.len());
        for q in v {
            if let Some(p) = out.last_mut() {
                if rule.holds(p, &q) {
                    let h = p.hull(&q);
                    if accept(h) {
                        *p = h;
                        changed = true;
                        continue;
                    }
                }
            }
            out.push(q);
        }
        out.sort();
        out.dedup();
        v = out;
        if !changed {
            return v;
        }
    }
}

/// Merges the two (already merged) lists: every overlapping pair's hull that `accept`
/// allows; unpaired intervals are dropped (paper §4.3, module docs). Where `accept`
/// refuses the hull, the pair's common part is kept if it is at least `keep_agreed_frames`
/// long (0: never) and `accept` allows it.
pub fn merge_lists(a: &[Interval], b: &[Interval], rule: OverlapRule, keep_agreed_frames: usize, accept: &mut dyn FnMut(Interval) -> bool) -> Vec<Interval> {
    let mut out = Vec::new();
    for p in a {
        for q in b {
            if rule.holds(p, q) {
                let h = p.hull(q);
                if p == q || accept(h) {
                    out.push(h);
                } else if keep_agreed_frames > 0 {
                    let common = p.intersection(q);
                    if common.len() >= keep_agreed_frames && accept(common) {
                        out.push(common);
                    }
                }
            }
        }
    }
    out.sort();
    out.dedup();
    out
}

/// The common parts of the pairs across the two merged lists (`a`: end list, `b`: start
/// list) that satisfy `rule`, whose hull `accept` refuses and whose common part is at least
/// `least` frames long, shorter than `keep_agreed_frames` (when that is on: a longer part
/// is a segment already) and accepted itself: the candidates of the short still parts
/// (module docs), sorted.
pub fn short_agreed_parts(a: &[Interval], b: &[Interval], rule: OverlapRule, keep_agreed_frames: usize, least: usize, accept: &mut dyn FnMut(Interval) -> bool) -> Vec<Interval> {
    let mut out = Vec::new();
    for p in a {
        for q in b {
            if p == q || !rule.holds(p, q) {
                continue;
            }
            let common = p.intersection(q);
            let short = keep_agreed_frames == 0 || common.len() < keep_agreed_frames;
            if short && common.len() >= least.max(1) && !accept(p.hull(q)) && accept(common) {
                out.push(common);
            }
        }
    }
    out.sort();
    out.dedup();
    out
}

/// Adds to `segments` (sorted, disjoint) each of `parts` (sorted) that overlaps no segment
/// (nor a part added before it) and whose spread is at most `ratio` × the median spread of
/// `segments` (`ratio` ≤ 0: no such test); `spread(I)` is the spread of frames `I` in mm.
/// With no segments there is nothing to be as still as, and nothing is added.
pub fn add_still_parts(mut segments: Vec<Interval>, parts: &[Interval], ratio: f64, spread: &dyn Fn(Interval) -> f64) -> Vec<Interval> {
    if segments.is_empty() || parts.is_empty() {
        return segments;
    }
    let mut spreads: Vec<f64> = segments.iter().map(|&s| spread(s)).collect();
    spreads.sort_by(f64::total_cmp);
    let median = spreads[spreads.len() / 2];
    for &c in parts {
        if segments.iter().any(|s| s.overlap(&c) > 0) {
            continue;
        }
        if ratio > 0.0 && spread(c) > ratio * median {
            continue;
        }
        let at = segments.partition_point(|s| s.start_frame < c.start_frame);
        segments.insert(at, c);
    }
    segments
}

/// Cuts overlapping sorted intervals at the middle of each overlap; drops intervals
/// inside the previous one and empty ones.
fn make_disjoint(list: Vec<Interval>) -> Vec<Interval> {
    let mut out: Vec<Interval> = Vec::with_capacity(list.len());
    for mut q in list {
        if let Some(p) = out.last_mut() {
            if q.end_frame <= p.end_frame {
                continue;
            }
            if q.start_frame < p.end_frame {
                let mid = (q.start_frame + p.end_frame) / 2;
                p.end_frame = mid;
                q.start_frame = mid;
            }
        }
        out.push(q);
    }
    out.retain(|s| !s.is_empty());
    out
}

/// The merges of paper §4.3 after the candidates: within each list, across the lists
/// (keeping a refused pair's common part of at least `keep_agreed_frames`, 0 = never),
/// once more, then disjoint (module docs). `accept(I)` allows a merge into `I` (the
/// reprojection test, or always). Returns `(end_merged, start_merged, segments)`. Lists
/// that fall apart at a frame no candidate crosses are merged independently on each side
/// (no step joins intervals that do not overlap), which the online segmentation uses.
pub fn merge_candidates(
    end_candidates: &[Interval],
    start_candidates: &[Interval],
    rule: OverlapRule,
    keep_agreed_frames: usize,
    accept: &mut dyn FnMut(Interval) -> bool,
) -> (Vec<Interval>, Vec<Interval>, Vec<Interval>) {
    let end_merged = merge_within(end_candidates, rule, accept);
    let start_merged = merge_within(start_candidates, rule, accept);
    let both = merge_lists(&end_merged, &start_merged, rule, keep_agreed_frames, accept);
    let segments = make_disjoint(merge_within(&both, rule, accept));
    (end_merged, start_merged, segments)
}

/// Beyond the paper: merges each segment into the one before it (after earlier merges)
/// while their hull square is populated at least `threshold` (`populated`, see
/// [`segment`]), left to right.
pub fn merge_neighbours(mut segments: Vec<Interval>, populated: &mut dyn FnMut(Interval, f64) -> bool, threshold: f64) -> Vec<Interval> {
    let mut k = 0;
    while k + 1 < segments.len() {
        let h = segments[k].hull(&segments[k + 1]);
        if populated(h, threshold) {
            segments[k] = h;
            segments.remove(k + 1);
        } else {
            k += 1;
        }
    }
    segments
}

/// The whole step from contours to segments (paper §4.2–4.3). `populated(I, t)` tells
/// whether the square `I × I` of the SSSM is populated by at least the fraction `t` (for
/// reprojection and the neighbour merge; see [`crate::segmentation::sssm::Sssm::square_at_least`]).
pub fn segment(start: &[usize], end: &[usize], populated: &mut dyn FnMut(Interval, f64) -> bool, p: &SegmentParams) -> SegmentTrace {
    segment_with_points(start, end, populated, p, None)
}

/// The per-frame 15-D points (frame-major `n × 15`, mm) and their rate (Hz), which the
/// border refinement and the still merge read.
#[derive(Clone, Copy, Debug)]
pub struct FramePoints<'a> {
    /// Frame-major `n × 15`, mm.
    pub points_mm: &'a [f64],
    /// Sample rate, Hz.
    pub rate_hz: f64,
}

/// [`segment`], with the per-frame 15-D points the border refinement
/// ([`crate::segmentation::refine`]) and the still merge ([`crate::segmentation::still`])
/// read (without them neither runs).
pub fn segment_with_points(
    start: &[usize],
    end: &[usize],
    populated: &mut dyn FnMut(Interval, f64) -> bool,
    p: &SegmentParams,
    points: Option<FramePoints<'_>>,
) -> SegmentTrace {
    let (end_candidates, start_candidates) = candidates_with(start, end, p.ignoreband_frames, p.ignoreband_span_rows, p.border_candidates);
    let mut accept = |iv: Interval| !p.reprojection || populated(iv, p.reprojection_threshold);
    let (end_merged, start_merged, mut segments) = merge_candidates(&end_candidates, &start_candidates, p.overlap_rule, p.keep_agreed_frames, &mut accept);
    if let Some(f) = points.filter(|_| p.short_agreed_frames > 0) {
        let parts = short_agreed_parts(&end_merged, &start_merged, p.overlap_rule, p.keep_agreed_frames, p.short_agreed_frames, &mut accept);
        segments = add_still_parts(segments, &parts, p.short_agreed_spread, &|iv| spread_mm(f.points_mm, iv));
    }
    if let Some(threshold) = p.merge_neighbours_density {
        segments = merge_neighbours(segments, populated, threshold);
    }
    if let (Some(sm), Some(f)) = (&p.still_merge, points) {
        segments = still::merge_still(segments, f.points_mm, f.rate_hz, sm);
    }
    if p.refine_frames > 0 {
        if let Some(f) = points {
            segments = crate::segmentation::refine::refine_borders(f.points_mm, &segments, p.refine_frames, p.refine_radius_mm);
        }
    }
    if p.min_segment_frames > 0 {
        segments.retain(|s| s.len() >= p.min_segment_frames);
    }
    SegmentTrace { end_candidates, start_candidates, end_merged, start_merged, segments }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::segmentation::sssm::tests::lists_from_picture;
    use crate::segmentation::sssm::{Monotone, Sssm};

    fn iv(a: usize, b: usize) -> Interval {
        Interval::new(a, b)
    }

    #[test]
    fn overlap_rules() {
        // [0,10) and [6,20): overlap 4; half of 10 is 5, of 14 is 7.
        assert!(!OverlapRule::Each.holds(&iv(0, 10), &iv(6, 20)));
        assert!(!OverlapRule::Smaller.holds(&iv(0, 10), &iv(6, 20)));
        // [0,10) and [4,30): overlap 6 > 5 but not > 13.
        assert!(!OverlapRule::Each.holds(&iv(0, 10), &iv(4, 30)));
        assert!(OverlapRule::Smaller.holds(&iv(0, 10), &iv(4, 30)));
        assert!(OverlapRule::Each.holds(&iv(0, 10), &iv(2, 11)));
        assert!(!OverlapRule::Each.holds(&iv(0, 10), &iv(10, 20)));
    }

    #[test]
    fn candidates_with_the_ignoreband() {
        // Two ideal squares [0,5] and [8,13] in 14 frames, band ±1 outside them.
        let end = vec![5, 5, 5, 5, 5, 5, 7, 8, 13, 13, 13, 13, 13, 13];
        let start = vec![0, 0, 0, 0, 0, 0, 5, 6, 8, 8, 8, 8, 8, 8];
        let (e, s) = candidates(&start, &end, 2);
        assert_eq!(e, vec![iv(0, 6), iv(8, 14)]);
        assert_eq!(s, vec![iv(0, 6), iv(8, 14)]);
        // The inner jumps are 5 frames (8 → 13 up, 5 → 0 down); the border jumps are the
        // square widths (−1 → 5 and 14 → 8, i.e. 6). B = 4 keeps all, B = 5 only the borders.
        let (e, s) = candidates(&start, &end, 4);
        assert_eq!(e, vec![iv(0, 6), iv(8, 14)]);
        assert_eq!(s, vec![iv(0, 6), iv(8, 14)]);
        let (e, s) = candidates(&start, &end, 5);
        assert_eq!(e, vec![iv(0, 6)]);
        assert_eq!(s, vec![iv(8, 14)]);
    }

    #[test]
    fn a_jump_spread_over_interpolated_rows_needs_the_span() {
        // The squares of `candidates_with_the_ignoreband` at twice the rate: each row's
        // contour doubled (inclusive ends 2e + 1), every odd row the midpoint of its two
        // neighbours, as interpolated frames give. B scales to 8; the inner jumps of 5 rows
        // become 10 rows spread over two steps of 5.
        let end60 = [5usize, 5, 5, 5, 5, 5, 7, 8, 13, 13, 13, 13, 13, 13];
        let start60 = [0usize, 0, 0, 0, 0, 0, 5, 6, 8, 8, 8, 8, 8, 8];
        let up = |c: &[usize], map: fn(usize) -> usize| -> Vec<usize> {
            let even: Vec<usize> = c.iter().map(|&v| map(v)).collect();
            (0..2 * c.len()).map(|r| if r % 2 == 0 || r + 1 == 2 * c.len() { even[r / 2] } else { (even[r / 2] + even[r / 2 + 1]) / 2 }).collect()
        };
        let end = up(&end60, |e| 2 * e + 1);
        let start = up(&start60, |s| 2 * s);
        assert_eq!(&end[10..18], &[11, 13, 15, 16, 17, 22, 27, 27]);
        // Between consecutive rows only the border squares remain.
        let (e, s) = candidates_with(&start, &end, 8, 1, false);
        assert_eq!((e, s), (vec![iv(0, 12)], vec![iv(16, 28)]));
        // Over two rows (one frame at the original rate) both squares are found again, the
        // start-list one of the first square a row short.
        let (e, s) = candidates_with(&start, &end, 8, 2, false);
        assert_eq!(e, vec![iv(0, 12), iv(16, 28)]);
        assert_eq!(s, vec![iv(0, 11), iv(16, 28)]);
    }

    #[test]
    fn merge_within_and_across() {
        let mut yes = |_: Interval| true;
        // [0,10) and [2,12) merge; [11,20) overlaps the hull [0,12) by 1 only.
        let m = merge_within(&[iv(2, 12), iv(0, 10), iv(11, 20), iv(0, 10)], OverlapRule::Each, &mut yes);
        assert_eq!(m, vec![iv(0, 12), iv(11, 20)]);
        // Chained merges need the repeated pass: [0,10)+[3,14) → [0,14), then [6,16).
        let m = merge_within(&[iv(0, 10), iv(3, 14), iv(6, 16)], OverlapRule::Each, &mut yes);
        assert_eq!(m, vec![iv(0, 16)]);
        // A refusing reprojection keeps them apart.
        let mut no = |_: Interval| false;
        let m = merge_within(&[iv(0, 10), iv(2, 12)], OverlapRule::Each, &mut no);
        assert_eq!(m, vec![iv(0, 10), iv(2, 12)]);
        // Across: [0,10)~[1,10) → [0,10); [20,30) has no partner; [40,50)=[40,50).
        let a = [iv(0, 10), iv(20, 30), iv(40, 50)];
        let b = [iv(1, 10), iv(40, 50), iv(60, 70)];
        assert_eq!(merge_lists(&a, &b, OverlapRule::Each, 0, &mut yes), vec![iv(0, 10), iv(40, 50)]);
        assert_eq!(merge_lists(&a, &b, OverlapRule::Each, 0, &mut no), vec![iv(40, 50)]);
        assert_eq!(make_disjoint(vec![iv(0, 10), iv(6, 20), iv(8, 12), iv(20, 20)]), vec![iv(0, 8), iv(8, 20)]);
    }

    #[test]
    fn a_refused_pair_keeps_its_agreed_part() {
        // [0,30) and [6,36) overlap by 24 frames; reprojection allows only squares within [4,32).
        let a = [iv(0, 30)];
        let b = [iv(6, 36)];
        let mut inside = |x: Interval| x.start_frame >= 4 && x.end_frame <= 32;
        assert_eq!(merge_lists(&a, &b, OverlapRule::Each, 0, &mut inside), vec![], "the paper drops the pair");
        assert_eq!(merge_lists(&a, &b, OverlapRule::Each, 24, &mut inside), vec![iv(6, 30)]);
        assert_eq!(merge_lists(&a, &b, OverlapRule::Each, 25, &mut inside), vec![], "shorter than asked");
        let mut no = |_: Interval| false;
        assert_eq!(merge_lists(&a, &b, OverlapRule::Each, 1, &mut no), vec![], "the part's own square must pass");
    }

    #[test]
    fn short_still_parts_fill_where_nothing_was_found() {
        // Two pairs reprojection refuses: [10,30)~[16,36) share 14 frames, [48,62)~[54,66)
        // share 8; a third pair [0,8)~[0,8) is identical (a segment already).
        let ends = [iv(0, 8), iv(10, 30), iv(48, 62)];
        let starts = [iv(0, 8), iv(16, 36), iv(54, 66)];
        let mut accept = |x: Interval| x.len() <= 14;
        let parts = short_agreed_parts(&ends, &starts, OverlapRule::Each, 20, 6, &mut accept);
        assert_eq!(parts, vec![iv(16, 30), iv(54, 62)]);
        assert_eq!(short_agreed_parts(&ends, &starts, OverlapRule::Each, 20, 10, &mut accept), vec![iv(16, 30)], "shorter than asked");
        assert_eq!(short_agreed_parts(&ends, &starts, OverlapRule::Each, 14, 6, &mut accept), vec![iv(54, 62)], "14 frames is an agreed part already");
        // Added where no segment overlaps them and as still as the segments: a spread of 1 mm
        // per frame of the interval's start, so [54,62) (54 mm) is restless against the
        // median of [0,8) and [40,46) (40 mm) unless the test is off.
        let spread = |x: Interval| x.start_frame as f64;
        let segments = vec![iv(0, 8), iv(40, 46)];
        assert_eq!(add_still_parts(segments.clone(), &parts, 1.0, &spread), vec![iv(0, 8), iv(16, 30), iv(40, 46)]);
        assert_eq!(add_still_parts(segments.clone(), &parts, 0.0, &spread), vec![iv(0, 8), iv(16, 30), iv(40, 46), iv(54, 62)]);
        assert_eq!(add_still_parts(vec![iv(0, 8), iv(20, 46)], &parts, 0.0, &spread), vec![iv(0, 8), iv(20, 46), iv(54, 62)], "overlaps a segment");
        assert_eq!(add_still_parts(Vec::new(), &parts, 0.0, &spread), Vec::<Interval>::new(), "nothing to be as still as");
    }

    /// A symmetric picture: band |i − j| ≤ 1, full squares `blocks`, minus the `holes`
    /// (and their mirror cells).
    fn picture(n: usize, blocks: &[(usize, usize)], holes: &[(usize, usize)]) -> Vec<String> {
        (0..n)
            .map(|i| {
                (0..n)
                    .map(|j| {
                        let hole = holes.iter().any(|&(a, b)| (a, b) == (i, j) || (b, a) == (i, j));
                        let on = i.abs_diff(j) <= 1 || blocks.iter().any(|&(a, b)| (a..b).contains(&i) && (a..b).contains(&j));
                        if on && !hole { '#' } else { '.' }
                    })
                    .collect()
            })
            .collect()
    }

    fn run(holes: &[(usize, usize)], p: &SegmentParams, mode: Monotone, gap: usize) -> SegmentTrace {
        let pic = picture(30, &[(0, 8), (13, 21), (25, 30)], holes);
        let rows: Vec<&str> = pic.iter().map(String::as_str).collect();
        let s = Sssm::from_lists(lists_from_picture(&rows), 1.0);
        let c = s.contours(gap, mode);
        segment(&c.start, &c.end, &mut |iv, t| s.square_at_least(iv, t), p)
    }

    const ALL: [Monotone; 3] = [Monotone::RunningMax, Monotone::Outer, Monotone::Inner];

    #[test]
    fn ideal_squares_are_found_by_every_reading() {
        let p = SegmentParams { ignoreband_frames: 2, ..SegmentParams::default() };
        for mode in ALL {
            let t = run(&[], &p, mode, 0);
            assert_eq!(t.end_candidates, vec![iv(0, 8), iv(13, 21), iv(25, 30)], "{mode:?}");
            assert_eq!(t.start_candidates, t.end_candidates, "{mode:?}");
            assert_eq!(t.segments, vec![iv(0, 8), iv(13, 21), iv(25, 30)], "{mode:?}");
        }
    }

    #[test]
    fn a_hole_in_the_grasp_square() {
        // Cells (16,17)/(17,16) empty: the strict row runs of rows 16 and 17 break there.
        let holes = [(16, 17)];
        let each = SegmentParams { ignoreband_frames: 2, ..SegmentParams::default() };
        // docs/method.md's running max heals the upper contour but not the lower one: the start
        // list splits the grasp into [13,17) + [17,21), neither overlaps [13,21) by more than
        // half of each width, so the grasp is lost under the `Each` rule ...
        let t = run(&holes, &each, Monotone::RunningMax, 0);
        assert_eq!(t.start_candidates, vec![iv(0, 8), iv(13, 17), iv(17, 21), iv(25, 30)]);
        assert_eq!(t.end_candidates, vec![iv(0, 8), iv(13, 21), iv(25, 30)]);
        assert_eq!(t.segments, vec![iv(0, 8), iv(25, 30)]);
        // ... and kept under `Smaller`, the hull [13,21) being 62/64 ≥ 95 % populated.
        let smaller = SegmentParams { overlap_rule: OverlapRule::Smaller, ..each };
        let t = run(&holes, &smaller, Monotone::RunningMax, 0);
        assert_eq!(t.segments, vec![iv(0, 8), iv(13, 21), iv(25, 30)]);
        // At a 97 % threshold the reprojection refuses that merge.
        let strict = SegmentParams { reprojection_threshold: 0.97, ..smaller };
        assert_eq!(run(&holes, &strict, Monotone::RunningMax, 0).segments, vec![iv(0, 8), iv(25, 30)]);
        // The outer contours heal both sequences.
        assert_eq!(run(&holes, &each, Monotone::Outer, 0).segments, vec![iv(0, 8), iv(13, 21), iv(25, 30)]);
        // The inner contours split the grasp in two (the over-segmentation of paper §7) ...
        let t = run(&holes, &each, Monotone::Inner, 0);
        assert_eq!(t.segments, vec![iv(0, 8), iv(13, 17), iv(17, 21), iv(25, 30)]);
        // ... which the neighbour merge heals, and so does tolerating single missing cells.
        let heal = SegmentParams { merge_neighbours_density: Some(0.9), ..each };
        assert_eq!(run(&holes, &heal, Monotone::Inner, 0).segments, vec![iv(0, 8), iv(13, 21), iv(25, 30)]);
        for mode in ALL {
            assert_eq!(run(&holes, &each, mode, 1).segments, vec![iv(0, 8), iv(13, 21), iv(25, 30)], "{mode:?}");
        }
        // A minimum length drops the short pieces.
        let min = SegmentParams { min_segment_frames: 5, ..each };
        assert_eq!(run(&holes, &min, Monotone::Inner, 0).segments, vec![iv(0, 8), iv(25, 30)]);
    }
}
