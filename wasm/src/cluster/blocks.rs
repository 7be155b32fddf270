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
//! Far blocks are skipped without a distance: a segment's stacked vectors lie in a ball
//! (centre = their mean, radius = the largest distance to it), and when the two balls are
//! more than `r` apart no cell can be a neighbour.
use crate::interval::Interval;
use crate::neighbours::{squared_distance, MEAN_DIM};

/// One segment's points with the stacking margin: what [`block`] needs.
#[derive(Clone, Debug, PartialEq)]
pub struct SegmentPoints {
    /// Frame-major `(n_frames + 2·margin) × 15` points (mm) of the frames
    /// `start − margin .. end + margin`, indices clamped to the trial.
    ext: Vec<f64>,
    /// Frames of the segment.
    n_frames: usize,
    /// Mean of the segment's stacked vectors (`15 · offsets` values, mm).
    centre: Vec<f64>,
    /// Largest distance of a stacked vector to `centre` (mm).
    radius_mm: f64,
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
        let mut s = SegmentPoints { ext, n_frames: seg.len(), centre: vec![0.0; MEAN_DIM * offsets.len()], radius_mm: 0.0 };
        let mut centre = vec![0.0; s.centre.len()];
        for i in 0..s.n_frames {
            for (k, &o) in offsets.iter().enumerate() {
                for (c, v) in centre[k * MEAN_DIM..(k + 1) * MEAN_DIM].iter_mut().zip(s.slot(i, o, margin)) {
                    *c += v;
                }
            }
        }
        centre.iter_mut().for_each(|c| *c /= s.n_frames.max(1) as f64);
        let mut r2: f64 = 0.0;
        for i in 0..s.n_frames {
            let d2: f64 = offsets.iter().enumerate().map(|(k, &o)| squared_distance(s.slot(i, o, margin), &centre[k * MEAN_DIM..(k + 1) * MEAN_DIM])).sum();
            r2 = r2.max(d2);
        }
        s.centre = centre;
        s.radius_mm = r2.sqrt();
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
    point_d2: Vec<f64>,
    sums: Vec<f64>,
}

/// Fills `out` with the neighbour cells (`S(i, j) ≤ r2`) of the block `a × b`; returns
/// false (and an empty block) when the bounding balls prove it empty without a distance.
pub fn block(a: &SegmentPoints, b: &SegmentPoints, offsets: &[i32], margin: usize, r2: f64, scratch: &mut Scratch, out: &mut Block) -> bool {
    out.clear(a.n_frames);
    let r = r2.sqrt();
    let gap = squared_distance(&a.centre, &b.centre).sqrt() - a.radius_mm - b.radius_mm;
    // The margin absorbs rounding: pruning must never drop a true neighbour.
    if gap > r + 1e-6 * (1.0 + r) {
        return false;
    }
    let (rows, width) = (a.rows(), b.rows());
    scratch.point_d2.clear();
    for k in 0..rows {
        let pa = &a.ext[k * MEAN_DIM..(k + 1) * MEAN_DIM];
        scratch.point_d2.extend(b.ext.chunks_exact(MEAN_DIM).map(|pb| squared_distance(pa, pb)));
    }
    let m = margin as i64;
    let n_cols = b.n_frames;
    for i in 0..a.n_frames {
        scratch.sums.clear();
        scratch.sums.resize(n_cols, 0.0);
        for &o in offsets {
            let start = ((i as i64 + m + o as i64) as usize) * width + (m + o as i64) as usize;
            for (s, d) in scratch.sums.iter_mut().zip(&scratch.point_d2[start..start + n_cols]) {
                *s += d;
            }
        }
        for (j, &s) in scratch.sums.iter().enumerate() {
            if s <= r2 {
                out.cols.push(j as u32);
                out.dist_mm.push(s.sqrt() as f32);
            }
        }
        out.row_start[i + 1] = out.cols.len();
    }
    true
}
