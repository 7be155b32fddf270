//! The sparse self-similarity matrix (SSSM, paper §4.2) and its monotone upper and lower
//! contours (method.md §4 step 2).
//!
//! The SSSM is the neighbour sets: cell `(i, j)` is populated when `j ∈ S_i`, holding the
//! distance `d_ij` (mm). Two backings answer the same questions:
//! - [`Sssm::from_lists`]: the full CSR lists of [`crate::neighbours`] (kd-tree or brute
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
use crate::interval::Interval;
use crate::neighbours::{squared_distance, NeighbourLists};
use serde::{Deserialize, Serialize};

/// How the raw runs become monotone contours (method.md §4 step 2).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Monotone {
    /// method.md's reading: a forward running maximum on both sequences,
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
    Band { features: Vec<f64>, dim: usize },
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

    /// The banded SSSM: cells tested on demand from the stacked features (frame-major
    /// `n_frames × dim`, mm) with radius `radius_mm`. `dim` must divide the length.
    pub fn banded(features: Vec<f64>, dim: usize, radius_mm: f64) -> Sssm {
        let n_frames = if dim == 0 { 0 } else { features.len() / dim };
        Sssm { n_frames, radius_mm, backing: Backing::Band { features, dim } }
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
            Backing::Band { .. } => None,
        }
    }

    /// Distance `d_ij` (mm) when cell `(i, j)` is populated, else `None` (also outside).
    pub fn distance_mm(&self, i: usize, j: usize) -> Option<f64> {
        if i >= self.n_frames || j >= self.n_frames {
            return None;
        }
        match &self.backing {
            Backing::Lists(l) => l.distance_mm(i, j).map(f64::from),
            Backing::Band { features, dim } => {
                let d2 = squared_distance(&features[i * dim..(i + 1) * dim], &features[j * dim..(j + 1) * dim]);
                (d2 <= self.radius_mm * self.radius_mm).then(|| d2.sqrt())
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
        match &self.backing {
            Backing::Lists(l) => {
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
            }
            Backing::Band { .. } => {
                let mut e = i;
                let mut j = i + 1;
                while j < self.n_frames && j - e <= max_gap + 1 {
                    if self.is_neighbour(i, j) {
                        e = j;
                    }
                    j += 1;
                }
                let mut s = i;
                let mut j = i;
                while j > 0 && s - (j - 1) <= max_gap + 1 {
                    j -= 1;
                    if self.is_neighbour(i, j) {
                        s = j;
                    }
                }
                (s, e)
            }
        }
    }

    /// The monotone contours of every row (see [`Sssm::row_run`], [`Contours::from_runs`]).
    pub fn contours(&self, max_gap: usize, mode: Monotone) -> Contours {
        let (start, end) = (0..self.n_frames).map(|i| self.row_run(i, max_gap)).unzip();
        Contours::from_runs(start, end, mode)
    }

    /// `Σ_{i∈I} |S_i ∩ I|`: the populated cells of the square `I × I`, diagonal included.
    pub fn square_count(&self, iv: Interval) -> usize {
        let a = iv.start_frame.min(self.n_frames);
        let b = iv.end_frame.min(self.n_frames);
        match &self.backing {
            Backing::Lists(l) => (a..b).map(|i| l.count_in(i, a, b)).sum(),
            Backing::Band { .. } => {
                // Symmetric: count the strict upper triangle twice, plus the diagonal.
                let upper: usize = (a..b).map(|i| (i + 1..b).filter(|&j| self.is_neighbour(i, j)).count()).sum();
                2 * upper + (b - a)
            }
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
    use crate::neighbours::{neighbour_lists, SearchMethod};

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
        let band = Sssm::banded(x.clone(), 1, r);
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
        // The glitch at frame 45 splits the strict run of row 44 but not the tolerant one.
        assert_eq!(full.row_run(44, 0), (34, 44));
        assert_eq!(full.row_run(44, 1), (34, 61));
    }
}
