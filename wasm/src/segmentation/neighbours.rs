//! Fixed-radius neighbour sets (paper §4.2, docs/method.md §4 step 1):
//! `S_i = { j : ‖F_i − F_j‖ ≤ r }` with `r = R·√N`, by kd-tree (the crate `kiddo`; this is
//! the only file that uses it) or by brute force, as sorted CSR lists.
//!
//! - Units: features in mm, so `R = 4.25` gives `r ≈ 36.8 mm` for N = 75 (docs/method.md §3).
//! - The boundary is inclusive (`≤ r`); the test is done on squared distances,
//!   `‖F_i − F_j‖² ≤ r²`, for the kd-tree (kiddo's `SquaredEuclidean` metric takes the
//!   squared radius) and for the brute force alike.
//! - kiddo's trees take the dimension as a const generic. Supported stacked dimensions
//!   are `15·k` for `k = 1..=9` offsets (15 … 135); other dimensions get a
//!   [`NeighbourError`] naming the supported list. The brute force takes any dimension.
//! - Lists are sorted by column, so the output is deterministic whatever order the tree
//!   reports; every row holds its own diagonal (distance 0).
//! - The search runs in row chunks ([`NeighbourSearch::step`]) so a worker can report
//!   progress between chunks.
//! - [`PointIndex`] searches arbitrary query points against a fixed point set (clustering,
//!   paper §5.1: the frames of one set of trials against the segment frames of the set).
use kiddo::{ImmutableKdTree, SquaredEuclidean};
use std::fmt;

/// The stacked feature dimensions the kd-tree supports (15·k for k = 1..=9 offsets).
pub const KD_TREE_DIMS: [usize; 9] = [15, 30, 45, 60, 75, 90, 105, 120, 135];

/// A neighbour search that cannot run.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct NeighbourError(pub String);

impl fmt::Display for NeighbourError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "neighbour search: {}", self.0)
    }
}

impl std::error::Error for NeighbourError {}

/// The search radius `r = R·√N` (paper §4.2) for the radius constant `R` (mm) and the
/// stacked feature dimension `N`.
pub fn search_radius_mm(radius_const_mm: f64, dim: usize) -> f64 {
    radius_const_mm * (dim as f64).sqrt()
}

/// Squared Euclidean distance of two equally long feature vectors (mm²).
pub fn squared_distance(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum()
}

/// How the neighbour sets are searched.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SearchMethod {
    /// kiddo kd-tree, as the paper (dimensions [`KD_TREE_DIMS`]).
    #[default]
    KdTree,
    /// Every pair, O(n²·N): the oracle, and a fallback for other dimensions.
    BruteForce,
}

/// The neighbour sets as compressed sparse rows (paper §4.2: "the SSSM is these sets").
///
/// Row `i` holds the columns `cols[row_start[i]..row_start[i+1]]` (ascending frame
/// indices) and their distances `dist_mm[..]` (mm, same range).
#[derive(Clone, Debug, PartialEq)]
pub struct NeighbourLists {
    /// `n_frames + 1` offsets into `cols` / `dist_mm`.
    pub row_start: Vec<usize>,
    /// Column (frame) indices, ascending within each row.
    pub cols: Vec<u32>,
    /// Distances ‖F_i − F_j‖ in mm, one per entry of `cols`.
    pub dist_mm: Vec<f32>,
}

impl NeighbourLists {
    /// Number of rows (frames).
    pub fn n_frames(&self) -> usize {
        self.row_start.len().saturating_sub(1)
    }

    /// Number of populated cells of the SSSM.
    pub fn n_entries(&self) -> usize {
        self.cols.len()
    }

    /// Populated cells over all `n²` cells (0 for an empty trial).
    pub fn populated_fraction(&self) -> f64 {
        let n = self.n_frames() as f64;
        if n == 0.0 {
            0.0
        } else {
            self.n_entries() as f64 / (n * n)
        }
    }

    /// Columns and distances (mm) of row `i`; empty for `i` outside the matrix.
    pub fn row(&self, i: usize) -> (&[u32], &[f32]) {
        match (self.row_start.get(i), self.row_start.get(i + 1)) {
            (Some(&a), Some(&b)) => (&self.cols[a..b], &self.dist_mm[a..b]),
            _ => (&[], &[]),
        }
    }

    /// Distance (mm) of cell `(i, j)` when `j ∈ S_i`, else `None`.
    pub fn distance_mm(&self, i: usize, j: usize) -> Option<f32> {
        let (cols, dist) = self.row(i);
        let j = u32::try_from(j).ok()?;
        cols.binary_search(&j).ok().map(|k| dist[k])
    }

    /// `|S_i ∩ [a, b)|`: how many neighbours of row `i` lie in the column range.
    pub fn count_in(&self, i: usize, a: usize, b: usize) -> usize {
        let (cols, _) = self.row(i);
        let lo = cols.partition_point(|&c| (c as usize) < a);
        let hi = cols.partition_point(|&c| (c as usize) < b);
        hi.saturating_sub(lo)
    }
}

/// One row's search, object-safe so the const-generic kd-trees can sit behind one type.
trait RowSearch {
    /// Appends `(j, ‖F_i − F_j‖²)` for every neighbour `j` of row `i`, any order.
    fn search(&self, i: usize, r2: f64, out: &mut Vec<(u32, f64)>);
}

struct BruteRows {
    features: Vec<f64>,
    dim: usize,
}

impl RowSearch for BruteRows {
    fn search(&self, i: usize, r2: f64, out: &mut Vec<(u32, f64)>) {
        let q = &self.features[i * self.dim..(i + 1) * self.dim];
        for (j, f) in self.features.chunks_exact(self.dim).enumerate() {
            let d2 = squared_distance(q, f);
            if d2 <= r2 {
                out.push((j as u32, d2));
            }
        }
    }
}

struct KdRows<const K: usize> {
    points: Vec<[f64; K]>,
    tree: ImmutableKdTree<f64, K>,
}

impl<const K: usize> KdRows<K> {
    fn build(features: &[f64]) -> Result<KdRows<K>, NeighbourError> {
        let points: Vec<[f64; K]> = features
            .chunks_exact(K)
            .map(|c| {
                let mut p = [0.0; K];
                p.copy_from_slice(c);
                p
            })
            .collect();
        let tree = ImmutableKdTree::<f64, K>::new_from_slice(&points)
            .map_err(|e| NeighbourError(format!("kd-tree construction failed: {e:?}")))?;
        Ok(KdRows { points, tree })
    }
}

impl<const K: usize> RowSearch for KdRows<K> {
    fn search(&self, i: usize, r2: f64, out: &mut Vec<(u32, f64)>) {
        self.tree
            .query(&self.points[i])
            .within::<SquaredEuclidean<f64>>(r2)
            .unsorted()
            .visit(|r| out.push((r.item, r.distance)));
    }
}

/// Builds the kd-tree searcher for one of [`KD_TREE_DIMS`].
macro_rules! kd_rows_for_dim {
    ($dim:expr, $features:expr, [$($k:literal),*]) => {
        match $dim {
            $($k => Ok(Box::new(KdRows::<$k>::build($features)?) as Box<dyn RowSearch>),)*
            other => Err(NeighbourError(format!(
                "the kd-tree supports stacked dimensions {:?} (15 × 1..=9 offsets), not {other}; \
                 use the brute-force search for other dimensions",
                KD_TREE_DIMS
            ))),
        }
    };
}

/// A neighbour search in progress: call [`step`](Self::step) until it reports all rows
/// done, then [`finish`](Self::finish). Steppable so a browser worker can post progress.
pub struct NeighbourSearch {
    searcher: Option<Box<dyn RowSearch>>,
    n_frames: usize,
    r2: f64,
    next_row: usize,
    lists: NeighbourLists,
    scratch: Vec<(u32, f64)>,
}

impl NeighbourSearch {
    /// Prepares the search (builds the kd-tree). `features`: frame-major
    /// `n_frames × dim`, mm; `radius_mm`: the search radius r (not R).
    pub fn new(features: &[f64], dim: usize, radius_mm: f64, method: SearchMethod) -> Result<NeighbourSearch, NeighbourError> {
        if dim == 0 || features.len() % dim != 0 {
            return Err(NeighbourError(format!("{} values are not a whole number of {dim}-D features", features.len())));
        }
        if !(radius_mm.is_finite() && radius_mm >= 0.0) {
            return Err(NeighbourError(format!("search radius {radius_mm} mm is not a finite non-negative number")));
        }
        if let Some(bad) = features.iter().find(|v| !v.is_finite()) {
            return Err(NeighbourError(format!("feature value {bad} is not finite")));
        }
        let n_frames = features.len() / dim;
        if n_frames > u32::MAX as usize {
            return Err(NeighbourError(format!("{n_frames} frames exceed the u32 index range")));
        }
        let searcher: Option<Box<dyn RowSearch>> = if n_frames == 0 {
            None
        } else {
            Some(match method {
                SearchMethod::BruteForce => Box::new(BruteRows { features: features.to_vec(), dim }),
                SearchMethod::KdTree => kd_rows_for_dim!(dim, features, [15, 30, 45, 60, 75, 90, 105, 120, 135])?,
            })
        };
        let mut row_start = Vec::with_capacity(n_frames + 1);
        row_start.push(0);
        Ok(NeighbourSearch {
            searcher,
            n_frames,
            r2: radius_mm * radius_mm,
            next_row: 0,
            lists: NeighbourLists { row_start, cols: Vec::new(), dist_mm: Vec::new() },
            scratch: Vec::new(),
        })
    }

    /// Searches up to `max_rows` more rows (at least one); returns the rows done so far.
    pub fn step(&mut self, max_rows: usize) -> usize {
        let Some(searcher) = self.searcher.as_ref() else {
            return self.next_row;
        };
        let end = self.next_row.saturating_add(max_rows.max(1)).min(self.n_frames);
        for i in self.next_row..end {
            self.scratch.clear();
            searcher.search(i, self.r2, &mut self.scratch);
            self.scratch.sort_unstable_by_key(|&(j, _)| j);
            for &(j, d2) in &self.scratch {
                self.lists.cols.push(j);
                self.lists.dist_mm.push(d2.sqrt() as f32);
            }
            self.lists.row_start.push(self.lists.cols.len());
        }
        self.next_row = end;
        self.next_row
    }

    /// Rows searched so far.
    pub fn rows_done(&self) -> usize {
        self.next_row
    }

    /// Number of rows (frames) in total.
    pub fn n_frames(&self) -> usize {
        self.n_frames
    }

    /// True when every row has been searched.
    pub fn is_done(&self) -> bool {
        self.next_row >= self.n_frames
    }

    /// Runs the remaining rows and returns the lists.
    pub fn finish(mut self) -> NeighbourLists {
        while !self.is_done() {
            self.step(usize::MAX);
        }
        self.lists
    }
}

/// All neighbour sets at once (see [`NeighbourSearch`] for the arguments).
pub fn neighbour_lists(features: &[f64], dim: usize, radius_mm: f64, method: SearchMethod) -> Result<NeighbourLists, NeighbourError> {
    Ok(NeighbourSearch::new(features, dim, radius_mm, method)?.finish())
}

/// A fixed set of points searched by arbitrary query points (paper §5.1: for clustering,
/// the neighbourhoods are built across trials, "for each pair of primitives"; one index
/// over all segment frames of a set answers every pair). Built once, queried many times.
///
/// The kd-tree variant does not index the `dim`-D points themselves (a kd-tree cannot
/// prune in 75 dimensions): it indexes their *block means* `m = (1/√k)·Σ_b x_b` over the
/// `k = dim / 15` consecutive 15-D blocks (the time-stacking slots). That map has
/// orthonormal rows, so `‖m_i − m_j‖ ≤ ‖x_i − x_j‖`: every neighbour within `r` has its
/// mean within `r`, and the 15-D tree's candidates are checked with the exact distance.
/// The result is exact (tested equal to the brute force); for the near-static frames of
/// rests and grasps the bound is nearly tight (equal slots: `‖m_i − m_j‖ = ‖x_i − x_j‖`).
pub struct PointIndex {
    points: Vec<f64>,
    dim: usize,
    /// The 15-D block means and their tree (kd-tree method); `None`: brute force.
    means: Option<(Vec<[f64; MEAN_DIM]>, ImmutableKdTree<f64, MEAN_DIM>)>,
    candidates: Vec<(u32, f64)>,
}

/// Dimension of the block means [`PointIndex`] indexes (one stacking slot).
pub const MEAN_DIM: usize = 15;

impl PointIndex {
    /// Indexes `points`: frame-major `n_points × dim`, mm. The kd-tree takes dimensions
    /// that are multiples of 15 (any number of stacking slots), the brute force any.
    pub fn new(points: &[f64], dim: usize, method: SearchMethod) -> Result<PointIndex, NeighbourError> {
        if dim == 0 || points.len() % dim != 0 {
            return Err(NeighbourError(format!("{} values are not a whole number of {dim}-D points", points.len())));
        }
        if let Some(bad) = points.iter().find(|v| !v.is_finite()) {
            return Err(NeighbourError(format!("point value {bad} is not finite")));
        }
        let n_points = points.len() / dim;
        if n_points > u32::MAX as usize {
            return Err(NeighbourError(format!("{n_points} points exceed the u32 index range")));
        }
        if method == SearchMethod::KdTree && dim % MEAN_DIM != 0 {
            return Err(NeighbourError(format!(
                "the kd-tree index takes dimensions that are multiples of {MEAN_DIM}, not {dim}; use the brute force"
            )));
        }
        let means = match method {
            // An empty index has nothing to search: the brute force over no points.
            _ if n_points == 0 => None,
            SearchMethod::BruteForce => None,
            SearchMethod::KdTree => {
                let means: Vec<[f64; MEAN_DIM]> = points.chunks_exact(dim).map(block_mean).collect();
                let tree = ImmutableKdTree::<f64, MEAN_DIM>::new_from_slice(&means)
                    .map_err(|e| NeighbourError(format!("kd-tree construction failed: {e:?}")))?;
                Some((means, tree))
            }
        };
        Ok(PointIndex { points: points.to_vec(), dim, means, candidates: Vec::new() })
    }

    /// Number of indexed points.
    pub fn n_points(&self) -> usize {
        self.points.len() / self.dim
    }

    /// Dimension of the points.
    pub fn dim(&self) -> usize {
        self.dim
    }

    /// Neighbour lists of the query points `queries` (frame-major `n_queries × dim`, mm)
    /// among all indexed points: row `q` holds the indices `j` (ascending) of the points
    /// with `‖queries_q − points_j‖ ≤ radius_mm`, and their distances (mm).
    pub fn search_rows(&mut self, queries: &[f64], radius_mm: f64) -> Result<NeighbourLists, NeighbourError> {
        let n = self.n_points() as u32;
        self.search_rows_in(queries, radius_mm, 0..n)
    }

    /// As [`search_rows`](Self::search_rows), among the indexed points `range` only
    /// (indices stay those of the whole index).
    pub fn search_rows_in(&mut self, queries: &[f64], radius_mm: f64, range: std::ops::Range<u32>) -> Result<NeighbourLists, NeighbourError> {
        if queries.len() % self.dim != 0 {
            return Err(NeighbourError(format!("{} query values are not a whole number of {}-D points", queries.len(), self.dim)));
        }
        if !(radius_mm.is_finite() && radius_mm >= 0.0) {
            return Err(NeighbourError(format!("search radius {radius_mm} mm is not a finite non-negative number")));
        }
        if let Some(bad) = queries.iter().find(|v| !v.is_finite()) {
            return Err(NeighbourError(format!("query value {bad} is not finite")));
        }
        let r2 = radius_mm * radius_mm;
        let lo = range.start as usize;
        let hi = (range.end as usize).min(self.n_points());
        let mut lists = NeighbourLists { row_start: vec![0], cols: Vec::new(), dist_mm: Vec::new() };
        for q in queries.chunks_exact(self.dim) {
            self.candidates.clear();
            match &self.means {
                None => {
                    for j in lo..hi {
                        if let Some(d2) = squared_distance_within(q, &self.points[j * self.dim..(j + 1) * self.dim], r2) {
                            self.candidates.push((j as u32, d2));
                        }
                    }
                }
                Some((_, tree)) => {
                    let (points, dim, out) = (&self.points, self.dim, &mut self.candidates);
                    tree.query(&block_mean(q)).within::<SquaredEuclidean<f64>>(r2).unsorted().visit(|c| {
                        let j = c.item as usize;
                        if (lo..hi).contains(&j) {
                            if let Some(d2) = squared_distance_within(q, &points[j * dim..(j + 1) * dim], r2) {
                                out.push((c.item, d2));
                            }
                        }
                    });
                    self.candidates.sort_unstable_by_key(|&(j, _)| j);
                }
            }
            for &(j, d2) in &self.candidates {
                lists.cols.push(j);
                lists.dist_mm.push(d2.sqrt() as f32);
            }
            lists.row_start.push(lists.cols.len());
        }
        Ok(lists)
    }
}

/// The block mean `(1/√k)·Σ_b x_b` of a point of `k` 15-D blocks ([`PointIndex`]).
fn block_mean(x: &[f64]) -> [f64; MEAN_DIM] {
    let mut m = [0.0; MEAN_DIM];
    let mut k = 0usize;
    for block in x.chunks_exact(MEAN_DIM) {
        for (mi, v) in m.iter_mut().zip(block) {
            *mi += v;
        }
        k += 1;
    }
    let scale = 1.0 / (k.max(1) as f64).sqrt();
    m.map(|v| v * scale)
}

/// `‖a − b‖²` when it is at most `r2` (else `None`), summed block by block: the squared
/// distances of consecutive 15-D blocks (each summed in coordinate order) added in block
/// order, stopping once the partial sum exceeds `r2`. [`PointIndex`] (both methods) and
/// the clustering's block search (`cluster::blocks`) use this arithmetic, so they agree
/// bit for bit.
pub fn squared_distance_within(a: &[f64], b: &[f64], r2: f64) -> Option<f64> {
    let mut sum = 0.0;
    for (xa, xb) in a.chunks(MEAN_DIM).zip(b.chunks(MEAN_DIM)) {
        sum += squared_distance(xa, xb);
        if sum > r2 {
            return None;
        }
    }
    Some(sum)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Deterministic pseudo-random numbers (xorshift), no dependency.
    fn random(seed: u64, n: usize) -> Vec<f64> {
        let mut s = seed;
        (0..n)
            .map(|_| {
                s ^= s << 13;
                s ^= s >> 7;
                s ^= s << 17;
                (s >> 11) as f64 / (1u64 << 53) as f64
            })
            .collect()
    }

    fn assert_same(a: &NeighbourLists, b: &NeighbourLists) {
        assert_eq!(a.row_start, b.row_start);
        assert_eq!(a.cols, b.cols);
        for (x, y) in a.dist_mm.iter().zip(&b.dist_mm) {
            assert!((x - y).abs() <= 1e-4 * x.max(1.0), "{x} vs {y}");
        }
    }

    #[test]
    fn kd_tree_equals_brute_force_on_random_data() {
        for (k, dim) in KD_TREE_DIMS.iter().enumerate().step_by(2) {
            // Clustered random walk so that densities vary like motion data.
            let n = 300;
            let noise = random(7 + k as u64, n * dim);
            let mut f = vec![0.0; n * dim];
            for i in 0..n {
                for d in 0..*dim {
                    let prev = if i == 0 { 0.0 } else { f[(i - 1) * dim + d] };
                    f[i * dim + d] = prev + (noise[i * dim + d] - 0.5) * 3.0;
                }
            }
            let r = search_radius_mm(4.25, *dim);
            let kd = neighbour_lists(&f, *dim, r, SearchMethod::KdTree).unwrap();
            let bf = neighbour_lists(&f, *dim, r, SearchMethod::BruteForce).unwrap();
            assert_same(&kd, &bf);
            let frac = kd.populated_fraction();
            assert!(frac > 0.01 && frac < 0.9, "dim {dim}: fraction {frac} makes a weak test");
        }
    }

    #[test]
    fn point_index_equals_brute_force_and_row_search() {
        let dim = 45;
        let n = 200;
        let noise = random(99, n * dim);
        let mut f = vec![0.0; n * dim];
        for i in 0..n {
            for d in 0..dim {
                let prev = if i == 0 { 0.0 } else { f[(i - 1) * dim + d] };
                f[i * dim + d] = prev + (noise[i * dim + d] - 0.5) * 3.0;
            }
        }
        let r = search_radius_mm(4.25, dim);
        // Index the first 120 points, query with the last 100 (overlapping range 100..120).
        let mut kd = PointIndex::new(&f[..120 * dim], dim, SearchMethod::KdTree).unwrap();
        let mut bf = PointIndex::new(&f[..120 * dim], dim, SearchMethod::BruteForce).unwrap();
        assert_eq!((kd.n_points(), kd.dim()), (120, dim));
        let a = kd.search_rows(&f[100 * dim..], r).unwrap();
        let b = bf.search_rows(&f[100 * dim..], r).unwrap();
        assert_same(&a, &b);
        assert_eq!(a.n_frames(), 100);
        assert!(a.n_entries() > 100, "weak test: {} entries", a.n_entries());
        // Queries that are indexed points find themselves, as the self-search does.
        let all = neighbour_lists(&f, dim, r, SearchMethod::KdTree).unwrap();
        for q in 0..20 {
            let (cols, _) = a.row(q);
            let want: Vec<u32> = all.row(100 + q).0.iter().copied().filter(|&j| j < 120).collect();
            assert_eq!(cols, &want[..]);
        }
        // A range: only indexed points 30..90 are reported, with their global indices.
        let ranged = kd.search_rows_in(&f[100 * dim..], r, 30..90).unwrap();
        let ranged_bf = bf.search_rows_in(&f[100 * dim..], r, 30..90).unwrap();
        assert_same(&ranged, &ranged_bf);
        for q in 0..100 {
            let want: Vec<u32> = a.row(q).0.iter().copied().filter(|j| (30..90).contains(j)).collect();
            assert_eq!(ranged.row(q).0, &want[..]);
        }
        assert!(ranged.n_entries() > 0 && ranged.n_entries() < a.n_entries());
        assert!(kd.search_rows(&f[..dim + 1], r).is_err());
        assert!(kd.search_rows(&f[..dim], -1.0).is_err());
        assert!(PointIndex::new(&f[..7], dim, SearchMethod::KdTree).is_err());
        assert!(PointIndex::new(&f[..20 * 20], 20, SearchMethod::KdTree).is_err());
        assert!(PointIndex::new(&f[..20 * 20], 20, SearchMethod::BruteForce).is_ok());
        let mut empty = PointIndex::new(&[], dim, SearchMethod::KdTree).unwrap();
        assert_eq!(empty.search_rows(&f[..2 * dim], r).unwrap().n_entries(), 0);
    }

    #[test]
    fn boundary_is_inclusive() {
        // Integer points on a line in 15-D: distances are exact, r = 3 exactly.
        let dim = 15;
        let mut f = vec![0.0; 8 * dim];
        for i in 0..8 {
            f[i * dim] = i as f64;
            f[i * dim + 7] = 2.0;
        }
        for method in [SearchMethod::KdTree, SearchMethod::BruteForce] {
            let l = neighbour_lists(&f, dim, 3.0, method).unwrap();
            assert_eq!(l.row(0).0, &[0, 1, 2, 3]);
            assert_eq!(l.row(4).0, &[1, 2, 3, 4, 5, 6, 7]);
            assert_eq!(l.distance_mm(4, 1), Some(3.0));
            assert_eq!(l.distance_mm(4, 0), None);
            assert_eq!(l.count_in(4, 2, 6), 4);
        }
    }

    #[test]
    fn duplicates_steps_and_errors() {
        // 100 identical frames then 100 others: two full blocks.
        let dim = 30;
        let mut f = vec![1.0; 200 * dim];
        for v in &mut f[100 * dim..] {
            *v = 50.0;
        }
        let mut s = NeighbourSearch::new(&f, dim, 1.0, SearchMethod::KdTree).unwrap();
        assert_eq!(s.step(7), 7);
        assert_eq!(s.step(0), 8);
        assert!(!s.is_done());
        let l = s.finish();
        assert_eq!(l.n_entries(), 2 * 100 * 100);
        assert_eq!(l.row(150).0.first(), Some(&100));
        assert_eq!(l.populated_fraction(), 0.5);
        assert!(NeighbourSearch::new(&f[..40 * 20], 20, 1.0, SearchMethod::KdTree).is_err());
        assert!(NeighbourSearch::new(&f[..40 * 20], 20, 1.0, SearchMethod::BruteForce).is_ok());
        assert!(NeighbourSearch::new(&f, dim, f64::NAN, SearchMethod::KdTree).is_err());
        assert!(NeighbourSearch::new(&f[..7], dim, 1.0, SearchMethod::KdTree).is_err());
        let empty = neighbour_lists(&[], dim, 1.0, SearchMethod::KdTree).unwrap();
        assert_eq!(empty.n_frames(), 0);
        assert_eq!(empty.populated_fraction(), 0.0);
    }
}
