//! The baseline the paper beats (paper §6.2, Table 2): Vögele, Krüger, Klein, "Efficient
//! unsupervised temporal segmentation of human motion", ACM SCA 2014, with the variant of
//! its successor (Krüger, Vögele et al., IEEE Trans. Multimedia 19(4), 2017).
//!
//! It runs on the very same neighbour sets as our method (the full lists of
//! [`crate::segmentation::neighbours`], from the same 75-D stacked features and radius), so only the
//! segmentation logic differs (docs/baselines.md point 1):
//!
//! 1. **Band removal.** Cells `(i, j)` with `|i − j| ≤ band_frames` are ignored: close in
//!    time is always close in pose.
//! 2. **Forward region growing.** A region is seeded at frame `sf`; for each next frame `i`
//!    its *mass* is the number of neighbours inside `[sf, i]²` off the band. When the mass
//!    has not grown for `stall_frames` frames and exceeds `min_mass`, the region is cut
//!    after the last frame that grew it (an activity end) and a new region is seeded
//!    right after. A mass that stalls below `min_mass` does not cut: the region keeps
//!    growing (transitions have no mass of their own and join the next activity).
//! 3. **Backward pass**: the mirror image from the last frame; its regions' first frames
//!    are activity starts.
//! 4. **Cuts = union of both passes**: after each forward end, before each backward start.
//!    Between a forward-only cut and the next backward-only cut lie the frames of a
//!    transition; every other interval of the partition is an activity (a segment).
//! 5. Optional **primitives** inside each activity ([`VoegeleParams::primitives`], off by
//!    default: grasps do not repeat): shortest paths along minor diagonals of the
//!    activity's square, steps (1,1), (1,0), (0,1), node cost = distance; a path starts at
//!    a populated cell without a populated predecessor and ends at one without a
//!    successor. Paths of fewer than `primitive_min_frames` cells or with a mean slope
//!    outside `[primitive_slope_min, primitive_slope_max]` are dropped; each kept path's
//!    start column (the frame where the repetition begins) is a primitive border; of two
//!    borders closer than `primitive_min_gap_frames` (or one that close to the activity's
//!    own borders) the one of the cheaper path (mean distance per cell) is kept.
//!
//! **Growth variants** ([`Growth`]): 2014 counts the whole square `[sf, i]²` afresh per
//! frame, 2017 only the new scan line (one triangle). On symmetric neighbour sets (ours
//! are: `d(i, j) = d(j, i)` bit for bit) the square is twice the triangle, so both are
//! computed from the scan line (`O(log k)` per frame instead of `O(k²)`); a test checks
//! the 2014 variant against a literal recount of the square. The variants therefore
//! differ only in their default band, stall and mass.
//!
//! **Defaults are ours** (the parameters for hand data are not published; docs/baselines.md):
//! - 2014 ([`Growth::Square`], the default): band 15 frames, stall 10 frames, mass 128
//!   neighbours — the values of the authors' older code as docs/baselines.md reports them.
//! - 2017 ([`Growth::Triangle`]): band 60 frames (the paper's ±1 s at GraspDB14's nominal
//!   60 Hz), stall 8 frames (the paper's w), mass 240 (the code's 4·fps at 60 Hz).
//!
//! None of these was tuned on GraspDB14 or on generated trials.
//!
//! **Cost.** The full neighbour lists hold `n² × populated fraction` entries (about 17 %
//! at the defaults on the real annotated trial): some 10⁴ frames (≈ 3 min) is the
//! practical limit (≈ 1.7·10⁷ entries, 140 MB); the passes themselves are `O(n log k)`.
//! The primitive step visits every populated off-band cell of each activity once.
use crate::base::interval::Interval;
use crate::segmentation::method::{MethodInput, MethodOutput, Needs, SegmentMethod};
use crate::segmentation::neighbours::NeighbourLists;
use serde::{Deserialize, Serialize};

/// How a region's mass is counted (module docs).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Growth {
    /// Vögele et al. 2014: neighbours in the whole square `[sf, i]²` (both triangles).
    #[default]
    Square,
    /// Krüger, Vögele et al. 2017: neighbours of the new scan lines only (one triangle).
    Triangle,
}

/// Parameters of the baseline; `None` fields take the [`Growth`] variant's default
/// (module docs: the defaults are ours).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct VoegeleParams {
    /// Mass counting, and the variant whose defaults fill the `None` fields.
    pub growth: Growth,
    /// Diagonal band half-width in frames: cells with `|i − j| ≤ band` are ignored
    /// (2014: 15; 2017: 60 = 1 s at 60 Hz).
    pub band_frames: Option<usize>,
    /// Frames without growth before a region is cut (2014: 10; 2017: 8).
    pub stall_frames: Option<usize>,
    /// A region is cut only when its mass exceeds this, in the variant's own cells
    /// (2014: 128 in the square; 2017: 240 in the triangle).
    pub min_mass: Option<usize>,
    /// Split activities into primitives (module docs, point 5). Default off.
    pub primitives: bool,
    /// Shortest primitive path kept, in cells (default 5).
    pub primitive_min_frames: usize,
    /// Least mean slope of a primitive path (default 0.5).
    pub primitive_slope_min: f64,
    /// Largest mean slope of a primitive path (default 2).
    pub primitive_slope_max: f64,
    /// Primitive borders closer than this (frames) compete; the cheaper path's is kept
    /// (default 5).
    pub primitive_min_gap_frames: usize,
}

impl Default for VoegeleParams {
    fn default() -> VoegeleParams {
        VoegeleParams {
            growth: Growth::Square,
            band_frames: None,
            stall_frames: None,
            min_mass: None,
            primitives: false,
            primitive_min_frames: 5,
            primitive_slope_min: 0.5,
            primitive_slope_max: 2.0,
            primitive_min_gap_frames: 5,
        }
    }
}

/// The parameters after applying the variant's defaults.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Resolved {
    /// Mass counting.
    pub growth: Growth,
    /// Band half-width, frames.
    pub band_frames: usize,
    /// Stall, frames.
    pub stall_frames: usize,
    /// Least mass (exclusive) for a cut.
    pub min_mass: usize,
    /// Primitive step on or off.
    pub primitives: bool,
    /// Shortest primitive path, cells.
    pub primitive_min_frames: usize,
    /// Mean slope range of primitive paths.
    pub primitive_slope: (f64, f64),
    /// Least distance of primitive borders, frames.
    pub primitive_min_gap_frames: usize,
}

impl VoegeleParams {
    /// The parameters with the defaults of `growth`'s variant.
    pub fn variant(growth: Growth) -> VoegeleParams {
        VoegeleParams { growth, ..VoegeleParams::default() }
    }

    /// Fills the `None` fields from the variant (module docs).
    pub fn resolved(&self) -> Resolved {
        let (band, stall, mass) = match self.growth {
            Growth::Square => (15, 10, 128),
            Growth::Triangle => (60, 8, 240),
        };
        Resolved {
            growth: self.growth,
            band_frames: self.band_frames.unwrap_or(band),
            stall_frames: self.stall_frames.unwrap_or(stall),
            min_mass: self.min_mass.unwrap_or(mass),
            primitives: self.primitives,
            primitive_min_frames: self.primitive_min_frames,
            primitive_slope: (self.primitive_slope_min, self.primitive_slope_max),
            primitive_min_gap_frames: self.primitive_min_gap_frames,
        }
    }
}

/// Everything one run produced: both passes, the cuts, the primitive borders and the
/// segments (activities and primitives; the gaps are transitions).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct VoegeleTrace {
    /// Last frames (0-based, inclusive) of the forward regions that were cut, ascending.
    pub forward_ends: Vec<usize>,
    /// First frames (0-based) of the backward regions that were cut, ascending.
    pub backward_starts: Vec<usize>,
    /// Activity cuts: boundary positions in `(0, n_frames)` (a cut `p` lies between
    /// frames `p − 1` and `p`), the union of both passes, ascending.
    pub activity_cuts: Vec<usize>,
    /// Primitive borders added inside activities (boundary positions), ascending.
    pub primitive_borders: Vec<usize>,
    /// Segments: activities, split at primitive borders; sorted, disjoint, half-open.
    pub segments: Vec<Interval>,
}

/// Vögele et al. as a pipeline method: region growing on the full neighbour lists.
impl SegmentMethod for Resolved {
    /// Both passes, cuts and primitive borders.
    type Trace = VoegeleTrace;

    fn needs(&self) -> Needs {
        Needs::FullLists
    }

    /// [`segment`] on the input's full lists (the pipeline builds them for
    /// [`Needs::FullLists`]; without lists there is nothing to grow, so no segment).
    fn segment(&self, input: &MethodInput<'_>) -> MethodOutput<VoegeleTrace> {
        let trace = input.sssm.lists().map(|lists| segment(lists, self)).unwrap_or_default();
        MethodOutput { segments: trace.segments.clone(), trace }
    }
}

/// Runs the baseline on the full neighbour lists of one trial (module docs).
pub fn segment(lists: &NeighbourLists, p: &Resolved) -> VoegeleTrace {
    let n = lists.n_frames();
    let forward_ends = grow(n, &|i, a, b| lists.count_in(i, a, b), p);
    // Backward: frame i' of the reversed motion is frame n − 1 − i'; [a', b') is [n − b', n − a').
    let mut backward_starts: Vec<usize> =
        grow(n, &|i, a, b| lists.count_in(n - 1 - i, n - b, n - a), p).into_iter().map(|e| n - 1 - e).collect();
    backward_starts.sort_unstable();
    let fwd: Vec<usize> = forward_ends.iter().map(|&e| e + 1).filter(|&c| c < n).collect();
    let bwd: Vec<usize> = backward_starts.iter().copied().filter(|&c| c > 0).collect();
    let mut activity_cuts: Vec<usize> = fwd.iter().chain(&bwd).copied().collect();
    activity_cuts.sort_unstable();
    activity_cuts.dedup();
    let activities = activities(&activity_cuts, &fwd, &bwd, n);
    let mut segments = Vec::new();
    let mut primitive_borders = Vec::new();
    for act in activities {
        let borders = if p.primitives { primitive_borders_in(lists, act, p) } else { Vec::new() };
        let mut from = act.start_frame;
        for &b in &borders {
            segments.push(Interval::new(from, b));
            from = b;
        }
        segments.push(Interval::new(from, act.end_frame));
        primitive_borders.extend(borders);
    }
    primitive_borders.sort_unstable();
    VoegeleTrace { forward_ends, backward_starts, activity_cuts, primitive_borders, segments }
}

/// One region-growing pass over `n` frames in the pass's own time order.
/// `line(i, a, b)` is `|S_i ∩ [a, b)|`. Returns the last frames of the regions that were
/// cut, ascending.
fn grow(n: usize, line: &dyn Fn(usize, usize, usize) -> usize, p: &Resolved) -> Vec<usize> {
    let factor = match p.growth {
        Growth::Square => 2,
        Growth::Triangle => 1,
    };
    let mut ends = Vec::new();
    let mut seed = 0;
    'regions: while seed < n {
        let mut mass = 0usize;
        let mut last = seed;
        for i in seed..n {
            // Off-band cells of the new scan line: j ∈ [seed, i − band), i.e. i − j > band.
            if i > seed + p.band_frames {
                let k = line(i, seed, i - p.band_frames);
                if k > 0 {
                    mass += factor * k;
                    last = i;
                }
            }
            if mass > p.min_mass && i - last >= p.stall_frames {
                ends.push(last);
                seed = last + 1;
                continue 'regions;
            }
        }
        break;
    }
    ends
}

/// The activities between the cuts: an interval is a transition when it starts at a cut
/// only the forward pass made and ends at one only the backward pass made (module docs).
fn activities(cuts: &[usize], fwd: &[usize], bwd: &[usize], n: usize) -> Vec<Interval> {
    let fwd_only = |c: usize| fwd.binary_search(&c).is_ok() && bwd.binary_search(&c).is_err();
    let bwd_only = |c: usize| bwd.binary_search(&c).is_ok() && fwd.binary_search(&c).is_err();
    let mut bounds = vec![0];
    bounds.extend_from_slice(cuts);
    bounds.push(n);
    bounds
        .windows(2)
        .filter(|w| w[0] < w[1])
        .filter(|w| !(fwd_only(w[0]) && bwd_only(w[1])))
        .map(|w| Interval::new(w[0], w[1]))
        .collect()
}

/// A shortest path along a minor diagonal (module docs, point 5).
#[derive(Clone, Copy, Debug, PartialEq)]
struct Path {
    start: (usize, usize),
    end: (usize, usize),
    cells: usize,
    cost: f64,
}

/// DP state of one populated off-band cell.
#[derive(Clone, Copy)]
struct Cell {
    j: usize,
    cost: f64,
    cells: usize,
    start: (usize, usize),
}

/// The shortest paths of the off-band upper triangle of `act × act`, one per end cell.
fn paths_in(lists: &NeighbourLists, act: Interval, band: usize) -> Vec<Path> {
    let (a, b) = (act.start_frame, act.end_frame);
    let find = |row: &[Cell], j: usize| row.binary_search_by_key(&j, |c| c.j).ok().map(|k| row[k]);
    let mut out = Vec::new();
    let mut prev: Vec<Cell> = Vec::new();
    let mut prev_i = a;
    for i in a..=b {
        let mut cur: Vec<Cell> = Vec::new();
        if i < b {
            let (cols, dist) = lists.row(i);
            for (&j, &d) in cols.iter().zip(dist) {
                let j = j as usize;
                if j <= i + band || j >= b {
                    continue;
                }
                // Predecessors by step: (1,1), (1,0) from the previous row; (0,1) from this row.
                let diag = if i > a && j > 0 { find(&prev, j - 1) } else { None };
                let down = if i > a { find(&prev, j) } else { None };
                let right = cur.last().copied().filter(|c| c.j + 1 == j);
                let best = [diag, down, right].into_iter().flatten().fold(None, |best: Option<Cell>, c| match best {
                    Some(b) if b.cost <= c.cost => Some(b),
                    _ => Some(c),
                });
                let d = f64::from(d);
                cur.push(match best {
                    Some(pc) => Cell { j, cost: pc.cost + d, cells: pc.cells + 1, start: pc.start },
                    None => Cell { j, cost: d, cells: 1, start: (i, j) },
                });
            }
        }
        // Cells of the previous row without a successor end a path.
        if i > a {
            for (k, c) in prev.iter().enumerate() {
                let right = prev.get(k + 1).is_some_and(|n| n.j == c.j + 1);
                let succ = right || find(&cur, c.j).is_some() || find(&cur, c.j + 1).is_some();
                if !succ {
                    out.push(Path { start: c.start, end: (prev_i, c.j), cells: c.cells, cost: c.cost });
                }
            }
        }
        prev = cur;
        prev_i = i;
    }
    out
}

/// Primitive borders inside one activity (module docs, point 5), ascending.
fn primitive_borders_in(lists: &NeighbourLists, act: Interval, p: &Resolved) -> Vec<usize> {
    let (lo, hi) = p.primitive_slope;
    // Per start cell the cheapest kept path (mean distance per cell).
    let mut by_start: Vec<((usize, usize), f64)> = Vec::new();
    for path in paths_in(lists, act, p.band_frames) {
        let di = path.end.0.saturating_sub(path.start.0);
        let dj = path.end.1.saturating_sub(path.start.1);
        if path.cells < p.primitive_min_frames || di == 0 {
            continue;
        }
        let slope = dj as f64 / di as f64;
        if !(lo..=hi).contains(&slope) {
            continue;
        }
        let mean = path.cost / path.cells as f64;
        match by_start.iter_mut().find(|(s, _)| *s == path.start) {
            Some((_, m)) => *m = m.min(mean),
            None => by_start.push((path.start, mean)),
        }
    }
    // Cheapest first (ties: earlier border); keep those far enough from the kept ones.
    let mut candidates: Vec<(usize, f64)> = by_start.into_iter().map(|((_, j), m)| (j, m)).collect();
    candidates.sort_by(|x, y| x.1.total_cmp(&y.1).then(x.0.cmp(&y.0)));
    let gap = p.primitive_min_gap_frames;
    let mut kept: Vec<usize> = Vec::new();
    for (border, _) in candidates {
        let far = |q: usize| border.abs_diff(q) >= gap.max(1);
        if far(act.start_frame) && far(act.end_frame) && kept.iter().all(|&k| far(k)) {
            kept.push(border);
        }
    }
    kept.sort_unstable();
    kept
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::segmentation::neighbours::{neighbour_lists, SearchMethod};

    /// Neighbour lists of 1-D points with radius `r` (brute force).
    fn lists_1d(x: &[f64], r: f64) -> NeighbourLists {
        neighbour_lists(x, 1, r, SearchMethod::BruteForce).unwrap()
    }

    /// Block pictures: frame `i` has pose `poses[i]`; equal poses are neighbours, and so
    /// are frames one apart (the band). `None` is a moving frame (only its band).
    fn lists_from_poses(poses: &[Option<u32>]) -> NeighbourLists {
        let mut l = NeighbourLists { row_start: vec![0], cols: vec![], dist_mm: vec![] };
        for (i, pi) in poses.iter().enumerate() {
            for (j, pj) in poses.iter().enumerate() {
                if i.abs_diff(j) <= 1 || (pi.is_some() && pi == pj) {
                    l.cols.push(j as u32);
                    l.dist_mm.push(if i == j { 0.0 } else { 1.0 });
                }
            }
            l.row_start.push(l.cols.len());
        }
        l
    }

    fn params(band: usize, stall: usize, mass: usize) -> Resolved {
        VoegeleParams { band_frames: Some(band), stall_frames: Some(stall), min_mass: Some(mass), ..VoegeleParams::default() }.resolved()
    }

    /// rest 0–7, moving 8–11, grasp 12–19, moving 20–22, rest 23–29 (the rests alike).
    fn five_phases(rest1: usize) -> Vec<Option<u32>> {
        let mut v = vec![Some(0); rest1];
        v.extend([None; 4]);
        v.extend([Some(1); 8]);
        v.extend([None; 3]);
        v.extend([Some(0); 7]);
        v
    }

    #[test]
    fn five_phases_give_four_cuts_and_two_transitions() {
        let lists = lists_from_poses(&five_phases(8));
        let t = segment(&lists, &params(1, 2, 4));
        // Worked by hand: forward regions grow through the rest and the grasp and stall
        // two frames after them; backward likewise from the end.
        assert_eq!(t.forward_ends, vec![7, 19]);
        assert_eq!(t.backward_starts, vec![12, 23]);
        assert_eq!(t.activity_cuts, vec![8, 12, 20, 23]);
        assert_eq!(t.segments, vec![Interval::new(0, 8), Interval::new(12, 20), Interval::new(23, 30)]);
        assert!(t.primitive_borders.is_empty());
    }

    #[test]
    fn a_short_first_rest_is_missed() {
        // A 3-frame first rest has mass 2·1 (one off-band pair): below the minimum, so
        // the forward region runs on through the reach into the grasp, and backward the
        // region from the grasp's start swallows it too (paper Table 2: Vögele et al.
        // miss short segments).
        let poses = five_phases(3);
        let lists = lists_from_poses(&poses);
        let t = segment(&lists, &params(1, 2, 4));
        assert_eq!(t.forward_ends, vec![14]);
        assert_eq!(t.backward_starts, vec![7, 18]);
        assert_eq!(t.activity_cuts, vec![7, 15, 18]);
        // [15, 18) is the only transition: the backward cut at 7 starts the "activity"
        // that is really the grasp, so [0, 7) holds the rest and the reach.
        assert_eq!(t.segments, vec![Interval::new(0, 7), Interval::new(7, 15), Interval::new(18, 25)]);
        // With a small enough minimum mass it is found.
        let t = segment(&lists, &params(1, 2, 1));
        assert_eq!(t.activity_cuts, vec![3, 7, 15, 18]);
    }

    #[test]
    fn square_is_twice_the_triangle() {
        // A wandering 1-D motion: same cuts when the square's minimum is twice the triangle's.
        let x: Vec<f64> = (0..240).map(|i| (i as f64 * 0.05).sin() * 20.0 + (i as f64 * 0.011).cos() * 35.0).collect();
        let lists = lists_1d(&x, 3.0);
        for (band, stall, mass) in [(5, 4, 20), (15, 10, 64), (10, 3, 0)] {
            let sq = segment(&lists, &Resolved { growth: Growth::Square, ..params(band, stall, 2 * mass) });
            let tri = segment(&lists, &Resolved { growth: Growth::Triangle, ..params(band, stall, mass) });
            assert_eq!(sq, tri, "band {band} stall {stall} mass {mass}");
            assert!(!sq.activity_cuts.is_empty(), "band {band}: the test motion has structure");
        }
    }

    /// The 2014 description literally: recount the off-band square `[sf, i]²` per frame.
    fn grow_recount(lists: &NeighbourLists, p: &Resolved) -> Vec<usize> {
        let n = lists.n_frames();
        let square = |sf: usize, i: usize| -> usize {
            (sf..=i)
                .map(|r| lists.row(r).0.iter().filter(|&&c| (c as usize) >= sf && (c as usize) <= i && r.abs_diff(c as usize) > p.band_frames).count())
                .sum()
        };
        let mut ends = Vec::new();
        let mut seed = 0;
        'regions: while seed < n {
            let (mut mass, mut last) = (0, seed);
            for i in seed..n {
                let m = square(seed, i);
                if m > mass {
                    mass = m;
                    last = i;
                }
                if mass > p.min_mass && i - last >= p.stall_frames {
                    ends.push(last);
                    seed = last + 1;
                    continue 'regions;
                }
            }
            break;
        }
        ends
    }

    #[test]
    fn incremental_square_equals_a_recount() {
        let x: Vec<f64> = (0..180).map(|i| ((i / 30) % 3) as f64 * 10.0 + (i as f64 * 0.7).sin() * 1.5).collect();
        let lists = lists_1d(&x, 2.0);
        for (band, stall, mass) in [(2, 3, 10), (5, 10, 40), (15, 10, 128), (8, 1, 0)] {
            let p = params(band, stall, mass);
            let t = segment(&lists, &p);
            assert_eq!(t.forward_ends, grow_recount(&lists, &p), "band {band} stall {stall} mass {mass}");
        }
        // On this 3-level staircase (levels of 30 frames) the defaults find every level change.
        let t = segment(&lists, &VoegeleParams::default().resolved());
        assert_eq!(t.activity_cuts, vec![30, 60, 90, 120, 150], "{t:?}");
    }

    #[test]
    fn primitives_split_a_repeated_pattern() {
        // A B A B, 20 frames each: the path along the lag-40 diagonal starts at (0, 40).
        let mut x = Vec::new();
        for _ in 0..2 {
            x.extend((0..20).map(|k| k as f64));
            x.extend((0..20).map(|k| 100.0 + k as f64));
        }
        let lists = lists_1d(&x, 0.5);
        let off = VoegeleParams { band_frames: Some(2), ..VoegeleParams::default() }.resolved();
        assert_eq!(segment(&lists, &off).segments, vec![Interval::new(0, 80)]);
        let on = Resolved { primitives: true, ..off };
        let t = segment(&lists, &on);
        assert_eq!(t.primitive_borders, vec![40], "{t:?}");
        assert_eq!(t.segments, vec![Interval::new(0, 40), Interval::new(40, 80)]);
        // Slope filter: a repetition 2.5 times slower than the original (mean slope
        // 49/20) is dropped by the default range and kept by a wider one.
        let mut y: Vec<f64> = (0..50).map(|k| k as f64).collect();
        y.extend((0..50).map(|k| k as f64 * 0.4));
        let lists = lists_1d(&y, 0.5);
        let act = Interval::new(0, 100);
        let paths = paths_in(&lists, act, 2);
        assert_eq!(paths.len(), 1, "{paths:?}");
        assert_eq!((paths[0].start, paths[0].end), ((0, 50), (20, 99)), "{paths:?}");
        assert!(primitive_borders_in(&lists, act, &on).is_empty());
        let wide = Resolved { primitive_slope: (0.2, 3.0), ..on };
        assert_eq!(primitive_borders_in(&lists, act, &wide), vec![50]);
        assert_eq!(segment(&lists, &wide).segments, vec![Interval::new(0, 50), Interval::new(50, 100)]);
    }

    #[test]
    fn serde_and_variants() {
        let p: VoegeleParams = serde_json::from_str(r#"{"growth": "triangle", "stall_frames": 5}"#).unwrap();
        let r = p.resolved();
        assert_eq!((r.growth, r.band_frames, r.stall_frames, r.min_mass), (Growth::Triangle, 60, 5, 240));
        let r = VoegeleParams::default().resolved();
        assert_eq!((r.band_frames, r.stall_frames, r.min_mass, r.primitives), (15, 10, 128, false));
        // Degenerate inputs: no frames, one frame.
        let empty = NeighbourLists { row_start: vec![0], cols: vec![], dist_mm: vec![] };
        assert_eq!(segment(&empty, &r), VoegeleTrace::default());
        let one = lists_1d(&[0.0], 1.0);
        assert_eq!(segment(&one, &r).segments, vec![Interval::new(0, 1)]);
    }
}
