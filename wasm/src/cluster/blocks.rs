//! Cross-trial neighbour blocks (paper §5.1) from the 15-D points, exact and fast.
//!
//! The neighbours of frame `i` of segment `a` among the frames `j` of segment `b` are the
//! cells of the block `a × b` with stacked distance at most `r`. A stacked squared distance
//! is a sum of 15-D point distances over the stacking slots,
//! `S(i, j) = Σ_o ‖p_a(i + o) − p_b(j + o)‖²` (indices clamped to each trial), so one 15-D
//! distance on the block widened by the largest offset serves every slot whose shifted
//! frames meet it — the trick of the segmentation's banded search. The sum is formed in
//! the slots' order exactly as `neighbours::squared_distance_within` forms it, so the
//! cells equal the kd-tree's and the brute force's bit for bit (tested).
//!
//! Cells that cannot be neighbours are skipped without a distance, by the triangle
//! inequality on the stacked vectors (every bound keeps a margin against rounding, so no
//! true neighbour is ever dropped):
//! - a segment's stacked vectors lie in a ball (centre = their mean, radius = the largest
//!   distance to it); when the two balls are more than `r` apart the block is empty;
//! - each segment's centre is a pivot: `‖x_i − y_j‖ ≥ |‖x_i − c‖ − ‖y_j − c‖|` for the centre
//!   `c` of `a` and of `b`, so per row only the columns between the first and the last
//!   that pass both pivots are summed, and the 15-D distances are computed only where
//!   those columns' slots need them.
//!
//! The 15-D distances of one row of the widened block are computed eight columns at a
//! time from `b`'s points stored coordinate-major, each cell's sum still in coordinate
//! order (the compiler can use vector lanes without changing a bit).
use crate::base::interval::Interval;
use crate::segmentation::neighbours::{squared_distance, MEAN_DIM};

/// One segment's points with the stacking margin: what [`block`] needs.
#[derive(Clone, Debug, PartialEq)]
pub struct SegmentPoints {
    /// Frame-major `(n_frames + 2·margin) × 15` points (mm) of the frames
    /// `start − margin .. end + margin`, indices clamped to the trial.
    ext: Vec<f64>,
    /// The same points coordinate-major: `15 × (n_frames + 2·margin)` (mm).
    ext_t: Vec<f64>,
    /// Frames of the segment.
    n_frames: usize,
    /// Mean of the segment's stacked vectors (`15 · offsets` values, mm).
    centre: Vec<f64>,
    /// Largest distance of a stacked vector to `centre` (mm).
    radius_mm: f64,
    /// Distance of each frame's stacked vector to `centre` (mm), `n_frames`.
    centre_dist_mm: Vec<f64>,
}

impl SegmentPoints {
    /// The segment `seg` of a trial with the 15-D `points` (frame-major `n × 15`, mm, `seg`
    /// inside `[0, n)` and non-empty), for the stacking `offsets`, `margin = max |o|`.
    pub fn new(points: &[f64], seg: Interval, offsets: &[i32], margin: usize) -> SegmentPoints {
        let n = points.len() / MEAN_DIM;
        let ext: Vec<f64> = (seg.start_frame as i64 - margin as i64..(seg.end_frame + margin) as i64)
            .flat_map(|t| {
                let t = t.clamp(0, n as i64 - 1) as usize;
                points[t * MEAN_DIM..(t + 1) * MEAN_DIM].iter().copied()
            })
            .collect();
        let width = ext.len() / MEAN_DIM;
        let ext_t: Vec<f64> = (0..MEAN_DIM).flat_map(|d| ext.iter().skip(d).step_by(MEAN_DIM).copied()).collect();
        debug_assert_eq!(ext_t.len(), width * MEAN_DIM);
        let mut s = SegmentPoints {
            ext,
            ext_t,
            n_frames: seg.len(),
            centre: vec![0.0; MEAN_DIM * offsets.len()],
            radius_mm: 0.0,
            centre_dist_mm: Vec::new(),
        };
        let mut centre = vec![0.0; s.centre.len()];
        for i in 0..s.n_frames {
            for (k, &o) in offsets.iter().enumerate() {
                for (c, v) in centre[k * MEAN_DIM..(k + 1) * MEAN_DIM].iter_mut().zip(s.slot(i, o, margin)) {
                    *c += v;
                }
            }
        }
        centre.iter_mut().for_each(|c| *c /= s.n_frames.max(1) as f64);
        s.centre_dist_mm = (0..s.n_frames).map(|i| s.distance_to(i, &centre, offsets, margin)).collect();
        s.radius_mm = s.centre_dist_mm.iter().fold(0.0, |r: f64, &d| r.max(d));
        s.centre = centre;
        s
    }

    /// Number of frames of the segment.
    pub fn n_frames(&self) -> usize {
        self.n_frames
    }

    /// The 15-D point in stacking slot `o` of local frame `i`.
    fn slot(&self, i: usize, o: i32, margin: usize) -> &[f64] {
        let row = (i + margin) as i64 + o as i64;
        let row = row as usize;
        &self.ext[row * MEAN_DIM..(row + 1) * MEAN_DIM]
    }

    /// Distance (mm) of local frame `i`'s stacked vector to the stacked vector `x`.
    fn distance_to(&self, i: usize, x: &[f64], offsets: &[i32], margin: usize) -> f64 {
        let d2: f64 = offsets.iter().enumerate().map(|(k, &o)| squared_distance(self.slot(i, o, margin), &x[k * MEAN_DIM..(k + 1) * MEAN_DIM])).sum();
        d2.sqrt()
    }

    /// The stacked vector of local frame `i` (as `features::stack` builds it).
    pub fn stacked(&self, i: usize, offsets: &[i32], margin: usize) -> Vec<f64> {
        offsets.iter().flat_map(|&o| self.slot(i, o, margin).iter().copied()).collect()
    }

    fn rows(&self) -> usize {
        self.ext.len() / MEAN_DIM
    }
}

/// The neighbour cells of one block, rows = frames of `a`, columns = local frames of `b`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Block {
    /// `n_rows + 1` offsets into `cols` and `dist_mm`.
    pub row_start: Vec<usize>,
    /// Local column (frame of `b`), ascending per row.
    pub cols: Vec<u32>,
    /// Stacked distance (mm) per cell.
    pub dist_mm: Vec<f32>,
}

impl Block {
    /// Empties the block for `n_rows` rows of nothing.
    pub fn clear(&mut self, n_rows: usize) {
        self.row_start.clear();
        self.row_start.resize(n_rows + 1, 0);
        self.cols.clear();
        self.dist_mm.clear();
    }

    /// Row `i`'s columns and distances.
    pub fn row(&self, i: usize) -> (&[u32], &[f32]) {
        let (s, e) = (self.row_start[i], self.row_start[i + 1]);
        (&self.cols[s..e], &self.dist_mm[s..e])
    }

    /// Number of neighbour cells.
    pub fn n_entries(&self) -> usize {
        self.cols.len()
    }
}

/// Scratch memory of [`block`], reused across pairs.
#[derive(Default)]
pub struct Scratch {
    /// 15-D squared distances of the widened block, `rows(a) × rows(b)`, filled only where
    /// `need` says.
    point_d2: Vec<f64>,
    sums: Vec<f64>,
    /// Distance of each column's stacked vector to `a`'s centre.
    col_pivot: Vec<f64>,
    /// Per row of `a`: the columns `[lo, hi)` to sum (empty: no neighbour possible).
    window: Vec<(usize, usize)>,
    /// Per row of the widened `a`: the columns `[lo, hi)` of `point_d2` needed.
    need: Vec<(usize, usize)>,
}

/// Columns computed together in [`point_row`].
const LANES: usize = 8;

/// `out[l] = ‖pa − b_l‖²` for `l` in `lo..hi`, `b` coordinate-major with `width` points,
/// each sum in coordinate order (as [`squared_distance`]).
fn point_row(pa: &[f64], bt: &[f64], width: usize, lo: usize, hi: usize, out: &mut [f64]) {
    let mut l = lo;
    while l + LANES <= hi {
        let mut acc = [0.0f64; LANES];
        for (k, &x) in pa.iter().enumerate() {
            let col = &bt[k * width + l..k * width + l + LANES];
            for (s, &y) in acc.iter_mut().zip(col) {
                let d = x - y;
                *s += d * d;
            }
        }
        out[l..l + LANES].copy_from_slice(&acc);
        l += LANES;
    }
    for (l, o) in out.iter_mut().enumerate().take(hi).skip(l) {
        let mut s = 0.0;
        for (k, &x) in pa.iter().enumerate() {
            let d = x - bt[k * width + l];
            s += d * d;
        }
        *o = s;
    }
}

/// Fills `out` with the neighbour cells (`S(i, j) ≤ r2`) of the block `a × b`; returns
/// false (and an empty block) when the bounding balls prove it empty without a distance.
pub fn block(a: &SegmentPoints, b: &SegmentPoints, offsets: &[i32], margin: usize, r2: f64, scratch: &mut Scratch, out: &mut Block) -> bool {
    out.clear(a.n_frames);
    sweep(a, b, offsets, margin, r2, scratch, |i, lo, sums| {
        for (j, &s) in sums.iter().enumerate() {
            if s <= r2 {
                out.cols.push((lo + j) as u32);
                out.dist_mm.push(s.sqrt() as f32);
            }
        }
        out.row_start[i + 1] = out.cols.len();
    })
}

/// The number of neighbour cells of the block `a × b` ([`block`]'s `n_entries`), without
/// listing them (segment area coverage needs only the count).
pub fn count(a: &SegmentPoints, b: &SegmentPoints, offsets: &[i32], margin: usize, r2: f64, scratch: &mut Scratch) -> usize {
    let mut n = 0;
    sweep(a, b, offsets, margin, r2, scratch, |_, _, sums| n += sums.iter().filter(|&&s| s <= r2).count());
    n
}

/// The stacked squared distances of the block's cells that may be neighbours: calls
/// `row(i, lo, sums)` for every row `i` in order, `sums[t]` being `S(i, lo + t)` (empty
/// when no cell of the row can be a neighbour; cells outside are farther than `r`).
/// Returns false, calling nothing, when the bounding balls prove the block empty.
fn sweep(a: &SegmentPoints, b: &SegmentPoints, offsets: &[i32], margin: usize, r2: f64, scratch: &mut Scratch, mut row: impl FnMut(usize, usize, &[f64])) -> bool {
    let r = r2.sqrt();
    // The margin absorbs rounding: pruning must never drop a true neighbour.
    let reach = r + 1e-6 * (1.0 + r);
    let gap = squared_distance(&a.centre, &b.centre).sqrt() - a.radius_mm - b.radius_mm;
    if gap > reach {
        return false;
    }
    let (n_rows, n_cols) = (a.n_frames, b.n_frames);
    let (rows, width) = (a.rows(), b.rows());
    // The columns' distances to a's centre; per row the window of columns passing both pivots.
    scratch.col_pivot.clear();
    scratch.col_pivot.extend((0..n_cols).map(|j| b.distance_to(j, &a.centre, offsets, margin)));
    let col_pivot: &[f64] = &scratch.col_pivot;
    scratch.window.clear();
    for i in 0..n_rows {
        let (to_b, to_a) = (a.distance_to(i, &b.centre, offsets, margin), a.centre_dist_mm[i]);
        let ok = |j: &usize| (to_b - b.centre_dist_mm[*j]).abs() <= reach && (to_a - col_pivot[*j]).abs() <= reach;
        let window = if to_b - b.radius_mm > reach {
            (0, 0)
        } else {
            match (0..n_cols).find(ok) {
                Some(lo) => (lo, (lo..n_cols).rev().find(ok).unwrap_or(lo) + 1),
                None => (0, 0),
            }
        };
        scratch.window.push(window);
    }
    // The 15-D distances each widened row needs: the union of its slots' windows.
    let m = margin as i64;
    scratch.need.clear();
    scratch.need.resize(rows, (usize::MAX, 0));
    for (i, &(lo, hi)) in scratch.window.iter().enumerate() {
        if lo >= hi {
            continue;
        }
        for &o in offsets {
            let (k, shift) = ((i as i64 + m + o as i64) as usize, (m + o as i64) as usize);
            let need = &mut scratch.need[k];
            *need = (need.0.min(lo + shift), need.1.max(hi + shift));
        }
    }
    if scratch.point_d2.len() < rows * width {
        scratch.point_d2.resize(rows * width, 0.0);
    }
    for (k, &(lo, hi)) in scratch.need.iter().enumerate() {
        if lo < hi {
            point_row(&a.ext[k * MEAN_DIM..(k + 1) * MEAN_DIM], &b.ext_t, width, lo, hi, &mut scratch.point_d2[k * width..(k + 1) * width]);
        }
    }
    for i in 0..n_rows {
        let (lo, hi) = scratch.window[i];
        scratch.sums.clear();
        if lo < hi {
            scratch.sums.resize(hi - lo, 0.0);
            for &o in offsets {
                let start = ((i as i64 + m + o as i64) as usize) * width + (m + o as i64) as usize + lo;
                for (s, d) in scratch.sums.iter_mut().zip(&scratch.point_d2[start..start + (hi - lo)]) {
                    *s += d;
                }
            }
        }
        row(i, lo, &scratch.sums);
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cluster::tests::Rng;

    /// The block as first written (every 15-D distance of the widened block, every cell
    /// summed): the oracle of the pruned, lane-wise [`block`].
    fn reference_block(a: &SegmentPoints, b: &SegmentPoints, offsets: &[i32], margin: usize, r2: f64) -> Block {
        let mut out = Block::default();
        out.clear(a.n_frames);
        let (rows, width) = (a.rows(), b.rows());
        let mut point_d2 = Vec::new();
        for k in 0..rows {
            let pa = &a.ext[k * MEAN_DIM..(k + 1) * MEAN_DIM];
            point_d2.extend(b.ext.chunks_exact(MEAN_DIM).map(|pb| squared_distance(pa, pb)));
        }
        let m = margin as i64;
        for i in 0..a.n_frames {
            let mut sums = vec![0.0; b.n_frames];
            for &o in offsets {
                let start = ((i as i64 + m + o as i64) as usize) * width + (m + o as i64) as usize;
                for (s, d) in sums.iter_mut().zip(&point_d2[start..start + b.n_frames]) {
                    *s += d;
                }
            }
            for (j, &s) in sums.iter().enumerate() {
                if s <= r2 {
                    out.cols.push(j as u32);
                    out.dist_mm.push(s.sqrt() as f32);
                }
            }
            out.row_start[i + 1] = out.cols.len();
        }
        out
    }

    /// A random walk of `n` 15-D points (mm), steps up to `step` mm per coordinate, with
    /// still stretches (postures held) and jumps.
    fn walk(rng: &mut Rng, n: usize, step: f64) -> Vec<f64> {
        let mut p = [0.0f64; MEAN_DIM];
        let mut out = Vec::with_capacity(n * MEAN_DIM);
        for _ in 0..n {
            let s = if rng.next() < 0.3 { 0.1 * step } else { step };
            for v in p.iter_mut() {
                *v += (rng.next() - 0.5) * 2.0 * s;
            }
            out.extend_from_slice(&p);
        }
        out
    }

    #[test]
    fn pruned_blocks_equal_the_full_computation_bit_for_bit() {
        let mut rng = Rng(0x2545f4914f6cdd1d);
        let (mut cells, mut empty, mut partial) = (0usize, 0usize, 0usize);
        for case in 0..300 {
            let offsets: &[i32] = [&[0][..], &[-3, 3], &[-6, -1, 0, 1, 6], &[-8, -1, 0, 1, 8]][case % 4];
            let margin = offsets.iter().map(|o| o.unsigned_abs() as usize).max().unwrap_or(0);
            let step = [0.5, 2.0, 5.0][case % 3];
            let (na, nb) = (rng.range(20, 160), rng.range(20, 160));
            let pa = walk(&mut rng, na, step);
            let pb = walk(&mut rng, nb, step);
            let sa = Interval::new(rng.range(0, na / 2), na - rng.range(0, na / 3));
            let sb = Interval::new(rng.range(0, nb / 2), nb - rng.range(0, nb / 3));
            let (a, b) = (SegmentPoints::new(&pa, sa, offsets, margin), SegmentPoints::new(&pb, sb, offsets, margin));
            // Radii from none of the block's cells (half the nearest) through quantiles of
            // its distances to all of them.
            let mut all = reference_block(&a, &b, offsets, margin, f64::INFINITY).dist_mm;
            all.sort_by(f32::total_cmp);
            let r = match case % 5 {
                0 => 0.5 * f64::from(all[0]),
                k => 1.0001 * f64::from(all[((all.len() - 1) as f64 * [0.0, 0.05, 0.3, 0.7, 1.0][k]) as usize]),
            };
            let r2 = r * r;
            let want = reference_block(&a, &b, offsets, margin, r2);
            let mut got = Block::default();
            let mut scratch = Scratch::default();
            // Twice with the same scratch: stale scratch values must not leak.
            for _ in 0..2 {
                block(&a, &b, offsets, margin, r2, &mut scratch, &mut got);
                assert_eq!(got.row_start, want.row_start, "case {case}");
                assert_eq!(got.cols, want.cols, "case {case}");
                let bits = |d: &[f32]| d.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
                assert_eq!(bits(&got.dist_mm), bits(&want.dist_mm), "case {case}");
                assert_eq!(count(&a, &b, offsets, margin, r2, &mut scratch), want.n_entries(), "case {case}");
                block(&b, &a, offsets, margin, r2, &mut scratch, &mut got);
                assert_eq!(got.n_entries(), want.n_entries(), "case {case}: the relation is symmetric");
                block(&a, &b, offsets, margin, r2, &mut scratch, &mut got);
            }
            cells += want.n_entries();
            let full = sa.len() * sb.len();
            match want.n_entries() {
                0 => empty += 1,
                n if n < full => partial += 1,
                _ => {}
            }
        }
        // The cases cover empty, partial and full blocks.
        assert!(cells > 100_000 && empty >= 60 && partial > 150, "{cells} cells, {empty} empty, {partial} partial");
    }
}
