//! The sparse self-similarity matrix (SSSM, paper §4.2) and its monotone upper and lower
//! contours (docs/method.md §4 step 2).
//!
//! The SSSM is the neighbour sets: cell `(i, j)` is populated when `j ∈ S_i`, holding the
//! distance `d_ij` (mm). Two backings answer the same questions:
//! - [`Sssm::from_lists`]: the full CSR lists of [`crate::segmentation::neighbours`] (kd-tree or brute
//!   force) — what the paper builds; memory grows with n² × density.
//! - [`Sssm::banded`]: only the stacked features; cells are tested on demand with the same
//!   squared-distance test `d² ≤ r²`. Segmentation needs only the run of each row around
//!   the diagonal and a few square counts, so this backing costs O(n·run·N) time and O(n·N)
//!   memory and is what long trials (10⁵ frames) use. Both backings give the same sets
//!   (tested).
//!
//! **Contours.** For each row `i` the *run* is the largest interval `[s_i, e_i] ∋ i` of
//! populated cells. Decision: "contiguous" is a parameter `max_gap` — runs may bridge up
//! to `max_gap` consecutive empty cells; `max_gap = 0` (the paper's default) is strict.
//! The runs are then made monotone ([`Monotone`]); the paper's wording ("we ensure that the
//! sequence found up to t_j is monotonically increasing") admits several readings, all
//! offered.
use crate::base::interval::Interval;
use crate::kinematics::features::POINT_DIM;
use crate::segmentation::neighbours::{squared_distance, NeighbourLists};
use serde::{Deserialize, Serialize};

/// How the raw runs become monotone contours (docs/method.md §4 step 2).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Monotone {
    /// docs/method.md's reading: a forward running maximum on both sequences,
    /// `e_i = max(e_i, e_{i−1})`, `s_i = max(s_i, s_{i−1})`.
    #[default]
    RunningMax,
    /// Time-symmetric "outer" contours: the end sequence by a forward running maximum,
    /// the start sequence by a backward running minimum (`s_i = min(s_i, s_{i+1})`), so each
    /// sequence heals gaps in the direction it is scanned in.
    Outer,
    /// "Inner" contours that hold no empty cell (the paper's "this contour does not contain
    /// any neighbour outside of the search radius"): the end sequence by a backward running
    /// minimum, the start sequence by a forward running maximum.
    Inner,
}

/// The upper (end) and lower (start) contour of the populated region along the diagonal
/// (paper §4.2, Fig. 2 b): `start[i] ≤ i ≤ end[i]`, both inclusive frame indices, both
/// non-decreasing.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Contours {
    /// Lower contour `s_i` per row (0-based frame index, inclusive).
    pub start: Vec<usize>,
    /// Upper contour `e_i` per row (0-based frame index, inclusive).
    pub end: Vec<usize>,
}

impl Contours {
    /// Makes raw runs (`start[i] ≤ i ≤ end[i]`) monotone after `mode`.
    pub fn from_runs(mut start: Vec<usize>, mut end: Vec<usize>, mode: Monotone) -> Contours {
        let forward_max = |v: &mut Vec<usize>| {
            for i in 1..v.len() {
                v[i] = v[i].max(v[i - 1]);
            }
        };
        let backward_min = |v: &mut Vec<usize>| {
            for i in (0..v.len().saturating_sub(1)).rev() {
                v[i] = v[i].min(v[i + 1]);
            }
        };
        match mode {
            Monotone::RunningMax => {
                forward_max(&mut end);
                forward_max(&mut start);
            }
            Monotone::Outer => {
                forward_max(&mut end);
                backward_min(&mut start);
            }
            Monotone::Inner => {
                backward_min(&mut end);
                forward_max(&mut start);
            }
        }
        // The monotone sequences keep the diagonal inside: a forward max of values ≤ i
        // stays ≤ i, a backward min of values ≥ i stays ≥ i; the other two directions only
        // move towards the diagonal, clamped here for safety.
        for (i, (s, e)) in start.iter_mut().zip(end.iter_mut()).enumerate() {
            *s = (*s).min(i);
            *e = (*e).max(i);
        }
        Contours { start, end }
    }
}

enum Backing {
    Lists(NeighbourLists),
    Band(Band),
}

/// The banded backing: per-frame points and the stacking offsets. A stacked squared
/// distance is the sum of the shifted point distances,
/// `D²(i, j) = Σ_k ‖p(c(i + o_k)) − p(c(j + o_k))‖²` with `c` the border clamp of
/// [`crate::kinematics::features::stack`], so the stacked vectors are never stored and one point
/// distance serves every row whose slots meet it (the "sum of shifted distances" trick).
struct Band {
    points: Vec<f64>,
    dim: usize,
    n: usize,
    offsets: Vec<i64>,
    r2: f64,
}

impl Band {
    fn n(&self) -> usize {
        self.n
    }

    /// Squared point distance of frames `a` and `b` (both valid indices).
    fn d2(&self, a: usize, b: usize) -> f64 {
        let (pa, pb) = (&self.points[a * self.dim..(a + 1) * self.dim], &self.points[b * self.dim..(b + 1) * self.dim]);
        match (<&[f64; POINT_DIM]>::try_from(pa), <&[f64; POINT_DIM]>::try_from(pb)) {
            (Ok(x), Ok(y)) => d2_points(x, y),
            _ => squared_distance(pa, pb),
        }
    }

    /// Appends `d2(p, q)` for `q` in `[q0, q1]` to `out` (one row of point distances).
    fn extend_d2_row(&self, p: usize, q0: usize, q1: usize, out: &mut Vec<f64>) {
        let d = self.dim;
        let a = &self.points[p * d..(p + 1) * d];
        let cols = &self.points[q0 * d..(q1 + 1) * d];
        match <&[f64; POINT_DIM]>::try_from(a) {
            Ok(x) => out.extend(cols.chunks_exact(POINT_DIM).map(|b| match <&[f64; POINT_DIM]>::try_from(b) {
                Ok(y) => d2_points(x, y),
                Err(_) => squared_distance(a, b),
            })),
            Err(_) => out.extend(cols.chunks_exact(d.max(1)).map(|b| squared_distance(a, b))),
        }
    }

    fn clamp(&self, t: i64) -> usize {
        crate::kinematics::features::clamp_frame(t, self.n())
    }

    /// Stacked squared distance of frames `i` and `j`.
    fn stacked_d2(&self, i: usize, j: usize) -> f64 {
        self.offsets.iter().map(|&o| self.d2(self.clamp(i as i64 + o), self.clamp(j as i64 + o))).sum()
    }

    /// Raw runs of rows `[r0, r1)`, lag by lag: at lag Δ every row still scanning upwards
    /// (cell `(i, i+Δ)`) or downwards (cell `(i−Δ, i)`) needs the point distances
    /// `e_Δ(t) = ‖p(t) − p(t+Δ)‖²` at `t = row + o_k`; each is computed once per lag and
    /// shared (slots clamped at the borders are computed directly).
    fn runs(&self, r0: usize, r1: usize, max_gap: usize) -> Vec<(usize, usize)> {
        let n = self.n();
        let mut out: Vec<(usize, usize)> = (r0..r1).map(|i| (i, i)).collect();
        // (row, last neighbour found) of rows still scanning, upwards and downwards.
        let mut up: Vec<(usize, usize)> = (r0..r1).filter(|&i| i + 1 < n).map(|i| (i, i)).collect();
        let mut down: Vec<(usize, usize)> = (r0..r1).filter(|&i| i > 0).map(|i| (i, i)).collect();
        let mut cache = vec![0.0f64; n];
        let mut stamp = vec![0usize; n];
        let mut lag = 0usize;
        while !up.is_empty() || !down.is_empty() {
            lag += 1;
            // e_Δ(t) for the pair (t, t + Δ), memoised for this lag; `None` when clamped.
            let mut cell_d2 = |lo: usize| -> f64 {
                let mut sum = 0.0;
                for &o in &self.offsets {
                    let a = lo as i64 + o;
                    let b = a + lag as i64;
                    if a >= 0 && (b as usize) < n {
                        let a = a as usize;
                        if stamp[a] != lag {
                            stamp[a] = lag;
                            cache[a] = self.d2(a, a + lag);
                        }
                        sum += cache[a];
                    } else {
                        sum += self.d2(self.clamp(a), self.clamp(b));
                    }
                }
                sum
            };
            up.retain_mut(|(i, last)| {
                let j = *i + lag;
                if cell_d2(*i) <= self.r2 {
                    *last = j;
                }
                let keep = j + 1 < n && j + 1 - *last <= max_gap + 1;
                if !keep {
                    out[*i - r0].1 = *last;
                }
                keep
            });
            down.retain_mut(|(i, last)| {
                let j = *i - lag;
                if cell_d2(j) <= self.r2 {
                    *last = j;
                }
                let keep = j > 0 && *last - (j - 1) <= max_gap + 1;
                if !keep {
                    out[*i - r0].0 = *last;
                }
                keep
            });
        }
        out
    }

    /// Populated cells of the strict upper triangle of `[a, b)²`, in blocks of rows: the
    /// point distances a block needs are computed once into a small matrix. With
    /// `Some(need)` it stops as soon as the count is known to reach `need` or not to
    /// (returning a count on the right side of `need`).
    fn upper_count(&self, a: usize, b: usize, need: Option<usize>) -> usize {
        self.upper_count_rows(a, b, b, need)
    }

    /// [`Band::upper_count`] restricted to the rows `[a, rows_end)` (columns up to `b`).
    fn upper_count_rows(&self, a: usize, rows_end: usize, b: usize, need: Option<usize>) -> usize {
        const BLOCK: usize = 64;
        let (omin, omax) = (self.offsets.iter().min().copied().unwrap_or(0), self.offsets.iter().max().copied().unwrap_or(0));
        let mut count = 0;
        let mut remaining = (b - a) * (b - a).saturating_sub(1) / 2;
        let n = self.n();
        let mut acc: Vec<f64> = Vec::new();
        let mut m: Vec<f64> = Vec::new();
        let mut i0 = a;
        while i0 < rows_end {
            let i1 = (i0 + BLOCK).min(rows_end);
            // Point distances of the rows the block's slots touch × the columns theirs touch.
            let lo = self.clamp(i0 as i64 + omin);
            let rhi = self.clamp(i1 as i64 - 1 + omax);
            let chi = self.clamp(b as i64 - 1 + omax);
            let width = chi - lo + 1;
            m.clear();
            m.reserve((rhi - lo + 1) * width);
            for p in lo..=rhi {
                self.extend_d2_row(p, lo, chi, &mut m);
            }
            for i in i0..i1 {
                // Columns j in (i, b); offset o reads point column clamp(j + o): the first
                // frame below j = −o, the last above j = n − 1 − o, contiguous in between.
                let (j0, j1) = (i + 1, b);
                acc.clear();
                acc.resize(j1 - j0, 0.0);
                for &o in &self.offsets {
                    let row = &m[(self.clamp(i as i64 + o) - lo) * width..][..width];
                    let first = ((-o).max(0) as usize).clamp(j0, j1);
                    let past = ((n as i64 - o).max(0) as usize).clamp(first, j1);
                    let (below, rest) = acc.split_at_mut(first - j0);
                    let (inside, above) = rest.split_at_mut(past - first);
                    if !below.is_empty() {
                        let v = row[self.clamp(j0 as i64 + o) - lo];
                        below.iter_mut().for_each(|s| *s += v);
                    }
                    if !inside.is_empty() {
                        let c0 = (first as i64 + o) as usize - lo;
                        let len = inside.len();
                        for (s, &v) in inside.iter_mut().zip(&row[c0..c0 + len]) {
                            *s += v;
                        }
                    }
                    if !above.is_empty() {
                        let v = row[n - 1 - lo];
                        above.iter_mut().for_each(|s| *s += v);
                    }
                }
                count += acc.iter().filter(|&&s| s <= self.r2).count();
                remaining -= acc.len();
                if let Some(need) = need {
                    if count >= need || count + remaining < need {
                        return count;
                    }
                }
            }
            i0 = i1;
        }
        count
    }
}

/// [`squared_distance`] of two 15-D points with the length known to the compiler (unrolled,
/// no bounds checks; the same sum in the same order, so the same bits).
#[inline(always)]
fn d2_points(a: &[f64; POINT_DIM], b: &[f64; POINT_DIM]) -> f64 {
    let mut sum = 0.0;
    for k in 0..POINT_DIM {
        let t = a[k] - b[k];
        sum += t * t;
    }
    sum
}

/// The sparse SSSM of one trial (paper §4.2), backed by neighbour lists or banded.
pub struct Sssm {
    n_frames: usize,
    radius_mm: f64,
    backing: Backing,
}

impl Sssm {
    /// The SSSM of complete neighbour lists searched with radius `radius_mm`.
    pub fn from_lists(lists: NeighbourLists, radius_mm: f64) -> Sssm {
        Sssm { n_frames: lists.n_frames(), radius_mm, backing: Backing::Lists(lists) }
    }

    /// The banded SSSM of the per-frame points (frame-major `n_frames × dim`, mm) stacked
    /// with `offsets` (as [`crate::kinematics::features::stack`] does, never materialised), radius
    /// `radius_mm`. Cells are tested on demand, `D² ≤ r²`.
    pub fn banded(points: Vec<f64>, dim: usize, offsets: &[i32], radius_mm: f64) -> Sssm {
        let n = if dim == 0 { 0 } else { points.len() / dim };
        let band = Band { points, dim, n, offsets: offsets.iter().map(|&o| o as i64).collect(), r2: radius_mm * radius_mm };
        Sssm { n_frames: band.n(), radius_mm, backing: Backing::Band(band) }
    }

    /// Number of frames (rows = columns).
    pub fn n_frames(&self) -> usize {
        self.n_frames
    }

    /// The search radius r in mm.
    pub fn radius_mm(&self) -> f64 {
        self.radius_mm
    }

    /// The neighbour lists when the SSSM is backed by them.
    pub fn lists(&self) -> Option<&NeighbourLists> {
        match &self.backing {
            Backing::Lists(l) => Some(l),
            Backing::Band(_) => None,
        }
    }

    /// Distance `d_ij` (mm) when cell `(i, j)` is populated, else `None` (also outside).
    pub fn distance_mm(&self, i: usize, j: usize) -> Option<f64> {
        if i >= self.n_frames || j >= self.n_frames {
            return None;
        }
        match &self.backing {
            Backing::Lists(l) => l.distance_mm(i, j).map(f64::from),
            Backing::Band(band) => {
                let d2 = band.stacked_d2(i, j);
                (d2 <= band.r2).then(|| d2.sqrt())
            }
        }
    }

    /// True when `j ∈ S_i`.
    pub fn is_neighbour(&self, i: usize, j: usize) -> bool {
        self.distance_mm(i, j).is_some()
    }

    /// The raw run of row `i` around the diagonal, `(s_i, e_i)` inclusive, bridging up to
    /// `max_gap` consecutive empty cells (module docs). `i` must be a frame index.
    pub fn row_run(&self, i: usize, max_gap: usize) -> (usize, usize) {
        self.row_runs(i, i + 1, max_gap).first().copied().unwrap_or((i, i))
    }

    /// The raw runs of rows `[r0, r1)` (see [`Sssm::row_run`]); `r1` is clamped to the
    /// matrix. Banded, a chunk of rows shares its point distances, so larger chunks are
    /// faster.
    pub fn row_runs(&self, r0: usize, r1: usize, max_gap: usize) -> Vec<(usize, usize)> {
        let r1 = r1.min(self.n_frames);
        if r0 >= r1 {
            return Vec::new();
        }
        match &self.backing {
            Backing::Lists(l) => (r0..r1)
                .map(|i| {
                    let (cols, _) = l.row(i);
                    let Ok(k) = cols.binary_search(&(i as u32)) else {
                        return (i, i);
                    };
                    let mut hi = k;
                    while hi + 1 < cols.len() && (cols[hi + 1] - cols[hi]) as usize <= max_gap + 1 {
                        hi += 1;
                    }
                    let mut lo = k;
                    while lo > 0 && (cols[lo] - cols[lo - 1]) as usize <= max_gap + 1 {
                        lo -= 1;
                    }
                    (cols[lo] as usize, cols[hi] as usize)
                })
                .collect(),
            Backing::Band(band) => band.runs(r0, r1, max_gap),
        }
    }

    /// The monotone contours of every row (see [`Sssm::row_runs`], [`Contours::from_runs`]).
    pub fn contours(&self, max_gap: usize, mode: Monotone) -> Contours {
        let (start, end) = self.row_runs(0, self.n_frames, max_gap).into_iter().unzip();
        Contours::from_runs(start, end, mode)
    }

    /// `Σ_{i∈I} |S_i ∩ I|`: the populated cells of the square `I × I`, diagonal included.
    pub fn square_count(&self, iv: Interval) -> usize {
        let a = iv.start_frame.min(self.n_frames);
        let b = iv.end_frame.min(self.n_frames);
        match &self.backing {
            Backing::Lists(l) => (a..b).map(|i| l.count_in(i, a, b)).sum(),
            // Symmetric: the strict upper triangle twice, plus the diagonal.
            Backing::Band(band) => 2 * band.upper_count(a, b, None) + (b - a),
        }
    }

    /// True when the square `I × I` is populated by at least the fraction `threshold`
    /// (paper §4.3 reprojection): `square_density(I) ≥ threshold`, deciding early when
    /// banded (it stops counting once the answer is certain). True for an empty interval.
    pub fn square_at_least(&self, iv: Interval, threshold: f64) -> bool {
        let a = iv.start_frame.min(self.n_frames);
        let b = iv.end_frame.min(self.n_frames);
        let len = b.saturating_sub(a);
        if len == 0 {
            return true;
        }
        match &self.backing {
            Backing::Lists(_) => self.square_density(iv) >= threshold,
            Backing::Band(band) => {
                // populated = 2·upper + len ≥ threshold·len² ⇔ upper ≥ need.
                // The least populated count k with k / len² ≥ threshold, exactly as
                // `square_density` compares (so both backings agree at the boundary).
                let cells = len * len;
                let ratio = |k: usize| k as f64 / cells as f64;
                let mut need = ((threshold * cells as f64).ceil().max(0.0) as usize).min(cells + 1);
                while need > 0 && ratio(need - 1) >= threshold {
                    need -= 1;
                }
                while need <= cells && ratio(need) < threshold {
                    need += 1;
                }
                if need > cells {
                    return false;
                }
                let upper = band.upper_count(a, b, Some(need.saturating_sub(len).div_ceil(2)));
                2 * upper + len >= need
            }
        }
    }

    /// Populated cells `(i, j)` with `r0 ≤ i < r1` and `i < j < n` (strict upper triangle,
    /// rows `[r0, r1)`): summed over row chunks `U`, the whole matrix holds `2U + n`
    /// populated cells. Lets the browser count the populated fraction in steps.
    pub fn upper_populated_rows(&self, r0: usize, r1: usize) -> usize {
        let n = self.n_frames;
        let r1 = r1.min(n);
        if r0 >= r1 {
            return 0;
        }
        match &self.backing {
            Backing::Lists(l) => (r0..r1).map(|i| l.count_in(i, i + 1, n)).sum(),
            Backing::Band(band) => band.upper_count_rows(r0, r1, n, None),
        }
    }

    /// Populated fraction of the square `I × I` (paper §4.3 reprojection), in `[0, 1]`;
    /// 1 for an empty interval.
    pub fn square_density(&self, iv: Interval) -> f64 {
        let len = iv.end_frame.min(self.n_frames).saturating_sub(iv.start_frame);
        if len == 0 {
            return 1.0;
        }
        self.square_count(iv) as f64 / (len * len) as f64
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::segmentation::neighbours::{neighbour_lists, SearchMethod};

    /// Neighbour lists of a hand-drawn symmetric matrix: `#` populated, `.` empty; the
    /// distance of a populated cell is 1 mm.
    pub(crate) fn lists_from_picture(rows: &[&str]) -> NeighbourLists {
        let mut l = NeighbourLists { row_start: vec![0], cols: vec![], dist_mm: vec![] };
        for (i, row) in rows.iter().enumerate() {
            for (j, c) in row.chars().enumerate() {
                assert_eq!(c == '#', rows[j].as_bytes()[i] == b'#', "picture not symmetric at ({i}, {j})");
                if c == '#' {
                    l.cols.push(j as u32);
                    l.dist_mm.push(1.0);
                }
            }
            l.row_start.push(l.cols.len());
        }
        l
    }

    const PICTURE: [&str; 8] = [
        "##......", //
        "####....", //
        ".####.#.", //
        ".####...", //
        "..###.#.", //
        ".....###", //
        "..#.####", //
        ".....###",
    ];

    #[test]
    fn runs_strict_and_with_gaps() {
        let s = Sssm::from_lists(lists_from_picture(&PICTURE), 1.0);
        assert_eq!(s.row_run(0, 0), (0, 1));
        assert_eq!(s.row_run(2, 0), (1, 4));
        assert_eq!(s.row_run(2, 1), (1, 6));
        assert_eq!(s.row_run(4, 0), (2, 4));
        assert_eq!(s.row_run(4, 1), (2, 6));
        assert_eq!(s.row_run(6, 0), (4, 7));
        assert_eq!(s.row_run(6, 1), (2, 7));
        assert_eq!(s.square_count(Interval::new(1, 4)), 9);
        assert_eq!(s.square_count(Interval::new(4, 7)), 7);
        assert!((s.square_density(Interval::new(4, 7)) - 7.0 / 9.0).abs() < 1e-12);
    }

    #[test]
    fn monotone_readings() {
        // Raw runs with a dip in the end sequence and a bump in the start sequence.
        let start = vec![0, 0, 2, 1, 4];
        let end = vec![3, 3, 2, 4, 4];
        let rm = Contours::from_runs(start.clone(), end.clone(), Monotone::RunningMax);
        assert_eq!(rm.end, vec![3, 3, 3, 4, 4]);
        assert_eq!(rm.start, vec![0, 0, 2, 2, 4]);
        let outer = Contours::from_runs(start.clone(), end.clone(), Monotone::Outer);
        assert_eq!(outer.end, vec![3, 3, 3, 4, 4]);
        assert_eq!(outer.start, vec![0, 0, 1, 1, 4]);
        let inner = Contours::from_runs(start, end, Monotone::Inner);
        assert_eq!(inner.end, vec![2, 2, 2, 4, 4]);
        assert_eq!(inner.start, vec![0, 0, 2, 2, 4]);
    }

    #[test]
    fn banded_equals_lists() {
        // A 1-D "motion": rest, ramp, rest with a glitch, ramp back.
        let mut x: Vec<f64> = Vec::new();
        x.extend(std::iter::repeat(0.0).take(20));
        x.extend((0..15).map(|k| k as f64 * 2.0));
        x.extend(std::iter::repeat(30.0).take(25));
        x[45] = 33.5;
        x.extend((0..15).map(|k| 30.0 - k as f64 * 2.0));
        let r = 3.0;
        let lists = neighbour_lists(&x, 1, r, SearchMethod::BruteForce).unwrap();
        let full = Sssm::from_lists(lists, r);
        let band = Sssm::banded(x.clone(), 1, &[0], r);
        for gap in [0, 1, 2] {
            for mode in [Monotone::RunningMax, Monotone::Outer, Monotone::Inner] {
                assert_eq!(full.contours(gap, mode), band.contours(gap, mode));
            }
        }
        for iv in [Interval::new(0, 20), Interval::new(35, 60), Interval::new(10, 50)] {
            assert_eq!(full.square_count(iv), band.square_count(iv));
        }
        assert_eq!(full.distance_mm(40, 41), band.distance_mm(40, 41));
        assert_eq!(full.distance_mm(0, 40), None);
        assert_eq!(band.distance_mm(0, 400), None);
        // Stacked with offsets: the banded SSSM sums shifted point distances.
        let offsets = [-2, 0, 3];
        let stacked = crate::kinematics::features::stack(&x, 1, &offsets).unwrap();
        let lists = neighbour_lists(&stacked, 3, 4.0, SearchMethod::BruteForce).unwrap();
        let full3 = Sssm::from_lists(lists, 4.0);
        let band3 = Sssm::banded(x.clone(), 1, &offsets, 4.0);
        for gap in [0, 1, 3] {
            assert_eq!(full3.contours(gap, Monotone::Outer), band3.contours(gap, Monotone::Outer));
        }
        assert_eq!(full3.row_runs(10, 50, 1), band3.row_runs(10, 50, 1));
        for iv in [Interval::new(0, 75), Interval::new(3, 40), Interval::new(70, 75), Interval::new(35, 60)] {
            assert_eq!(full3.square_count(iv), band3.square_count(iv), "{iv:?}");
            let d = full3.square_density(iv);
            for t in [0.0, 0.3, d - 1e-9, d, d + 1e-9, 0.95, 1.0] {
                assert_eq!(full3.square_at_least(iv, t), band3.square_at_least(iv, t), "{iv:?} at {t} (density {d})");
                assert_eq!(band3.square_at_least(iv, t), d >= t, "{iv:?} at {t} (density {d})");
            }
        }
        for (i, j) in [(0, 1), (0, 4), (44, 45), (74, 71), (60, 2)] {
            assert_eq!(full3.distance_mm(i, j).map(|d| d as f32), band3.distance_mm(i, j).map(|d| d as f32), "({i}, {j})");
        }
        // Populated cells counted in row chunks: 2·U + n is the whole matrix, both backings,
        // whatever the chunking (chunks straddle the 64-row blocks of the band count).
        let n3 = full3.n_frames();
        let total = full3.lists().unwrap().n_entries();
        for chunk in [1, 7, 64, 100] {
            for s in [&full3, &band3] {
                let u: usize = (0..n3).step_by(chunk).map(|r0| s.upper_populated_rows(r0, r0 + chunk)).sum();
                assert_eq!(2 * u + n3, total, "chunk {chunk}");
            }
        }
        assert_eq!(band3.upper_populated_rows(10, 20), full3.upper_populated_rows(10, 20));
        assert_eq!(band3.upper_populated_rows(70, 70), 0);
        // The glitch at frame 45 splits the strict run of row 44 but not the tolerant one.
        assert_eq!(full.row_run(44, 0), (34, 44));
        assert_eq!(full.row_run(44, 1), (34, 61));
    }
}
