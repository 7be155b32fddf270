//! Path coverage (paper §5.1, §6.3; docs/method.md §6): the best warping path between two
//! segments through their cross neighbour sets, a subsequence DTW on the neighbourhood
//! graph of Krüger et al. 2010.
//!
//! The grid has one row per frame of segment `a` and one column per frame of segment `b`;
//! its nodes are the cells `(i, j)` with `j ∈ S_i` (the two frames are within the search
//! radius `r`), and node `(i, j)` costs `d_ij`, the feature distance (mm). A path moves by
//! the steps [`STEPS`] = {(1,1), (1,2), (2,1), (1,4), (4,1)} (paper §6.3), from node to node.
//!
//! Decisions on the open points:
//! - **Skipped frames.** Every frame of both segments is charged exactly once. A step
//!   `(p, q)` charges its landing node's distance for each of the `p + q` frames it
//!   advances (the symmetric step weight of classical DTW), the first node charges
//!   `2·d` (its row and its column). So a frame that a (1,4) or (4,1) step jumps over costs
//!   as much as a frame that is walked: jumps are taken to avoid holes and far cells, not
//!   to save cost, and no extra penalty is added.
//! - **Source and sink.** The virtual source connects to every node and every node to the
//!   virtual sink; the frames of either segment that lie outside the path's extent (before
//!   its first or after its last node) cost `outside_cost_mm` each (default `r`, the largest
//!   possible node cost). With that default, extending a path over a further node is never
//!   dearer than leaving its frames out, so the best path covers as much of both segments
//!   as their neighbour sets allow. Krüger's source on the first row and sink on the last
//!   row is the limit of an infinite cost on rows and none on columns; we charge rows and
//!   columns alike, which makes the measure symmetric (the path of `(b, a)` is the
//!   transpose of the path of `(a, b)`) and gives the paper's "coverage in the horizontal
//!   and vertical extent" (§6.3) a meaning on both axes.
//! - **Validity.** The path is valid when its extent covers at least the coverage
//!   threshold (0.66) of both segments, `(last − first + 1) / len` per axis, and it has at
//!   least `min_nodes` nodes (5, as in the authors' later work).
//! - **Ties** (equal total cost) go to the path found first: starting at the node beats
//!   arriving, then the steps in [`STEPS`] order, then nodes in row-major order.

/// The warping steps `(rows, columns)` (paper §6.3).
pub const STEPS: [(usize, usize); 5] = [(1, 1), (1, 2), (2, 1), (1, 4), (4, 1)];

/// The largest row advance of a step: the DP keeps this many previous rows plus one.
const RING: usize = 5;

/// The best warping path between two segments (module docs): its total cost and extent.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct PathMatch {
    /// Total cost (mm·frames): node distances weighted by the frames each step advances,
    /// plus the outside cost of the frames outside the extent.
    pub cost: f64,
    /// First node `(row, column)`, local to the two segments (0-based).
    pub first: (usize, usize),
    /// Last node `(row, column)`, local (0-based, inclusive).
    pub last: (usize, usize),
    /// Number of nodes on the path.
    pub nodes: usize,
}

impl PathMatch {
    /// Fraction of the `n_rows` frames of the row segment inside the path's extent.
    pub fn row_coverage(&self, n_rows: usize) -> f64 {
        (self.last.0 + 1 - self.first.0) as f64 / n_rows.max(1) as f64
    }

    /// Fraction of the `n_cols` frames of the column segment inside the path's extent.
    pub fn col_coverage(&self, n_cols: usize) -> f64 {
        (self.last.1 + 1 - self.first.1) as f64 / n_cols.max(1) as f64
    }

    /// True when the path covers at least `threshold` of both segments and has at least
    /// `min_nodes` nodes (module docs, "Validity").
    pub fn is_valid(&self, n_rows: usize, n_cols: usize, threshold: f64, min_nodes: usize) -> bool {
        self.nodes >= min_nodes && self.row_coverage(n_rows) >= threshold && self.col_coverage(n_cols) >= threshold
    }
}

/// Columns of padding left of each ring row: a step's source column `j − q` (q ≤ 4) is
/// then never negative, and the padding, never written, costs +∞.
const PAD: usize = 4;

/// The best path (module docs) through the block whose row `i` lists the neighbours of
/// row frame `i` among the column frames: `rows[i] = (cols, dist_mm)`, columns ascending
/// and given as `col_start + local column`, local columns in `0..n_cols`, distances in mm.
/// Columns outside the block are ignored. `None` when the block has no node.
///
/// Runs in O(nodes · |STEPS| + rows · n_cols) time and O(n_cols) memory: only the last
/// five rows are kept, each as plain arrays (cost, and first node and node count per
/// column; a column without a node costs +∞, which no step can improve on).
pub fn best_path(rows: &[(&[u32], &[f32])], col_start: u32, n_cols: usize, outside_cost_mm: f64) -> Option<PathMatch> {
    let n_rows = rows.len();
    if n_rows >= u32::MAX as usize || n_cols >= u32::MAX as usize {
        return None;
    }
    let stride = n_cols + PAD;
    // RING row slots, and one more never written (+∞ throughout): the source of the steps
    // that would start before the first row.
    let mut cost = vec![f64::INFINITY; (RING + 1) * stride];
    // Per cell: first row, first column, nodes.
    let mut meta = vec![[0u32; 3]; (RING + 1) * stride];
    let mut best: Option<PathMatch> = None;
    let mut best_cost = f64::INFINITY;
    for (i, (cols, dist)) in rows.iter().enumerate() {
        // Each step: where its source column j − q sits in the ring (less j), and its
        // weight p + q; a step from before the first row reads the +∞ slot.
        let sources = STEPS.map(|(p, q)| (if i >= p { (i - p) % RING } else { RING } * stride + PAD - q, (p + q) as f64));
        let here = (i % RING) * stride + PAD;
        cost[here..here + n_cols].fill(f64::INFINITY);
        for (&c, &d) in cols.iter().zip(dist.iter()) {
            let Some(j) = c.checked_sub(col_start).map(|j| j as usize).filter(|&j| j < n_cols) else {
                continue;
            };
            let d = f64::from(d);
            // Starting here, then arriving by the steps in order; ties keep the earlier.
            let mut c_best = outside_cost_mm * (i + j) as f64 + 2.0 * d;
            let mut from = usize::MAX;
            for &(base, w) in &sources {
                let k = base + j;
                let c = cost[k] + w * d;
                if c < c_best {
                    c_best = c;
                    from = k;
                }
            }
            let m = if from == usize::MAX { [i as u32, j as u32, 1] } else { let p = meta[from]; [p[0], p[1], p[2] + 1] };
            cost[here + j] = c_best;
            meta[here + j] = m;
            let total = c_best + outside_cost_mm * ((n_rows - 1 - i) + (n_cols - 1 - j)) as f64;
            if best.is_none() || total < best_cost {
                best_cost = total;
                best = Some(PathMatch { cost: total, first: (m[0] as usize, m[1] as usize), last: (i, j), nodes: m[2] as usize });
            }
        }
    }
    best
}

/// An upper bound on the extents any path through the block can reach: the rows from the
/// first to the last non-empty row, the columns from the smallest to the largest column
/// (local). A path can be valid only if both reach the coverage threshold.
pub fn extent_bound(rows: &[(&[u32], &[f32])]) -> (usize, usize) {
    let nonempty = || rows.iter().enumerate().filter(|(_, (c, _))| !c.is_empty());
    let (Some((first, _)), Some((last, _))) = (nonempty().next(), nonempty().last()) else {
        return (0, 0);
    };
    let lo = nonempty().filter_map(|(_, (c, _))| c.first()).min();
    let hi = nonempty().filter_map(|(_, (c, _))| c.last()).max();
    match (lo, hi) {
        (Some(&lo), Some(&hi)) => (last + 1 - first, (hi - lo) as usize + 1),
        _ => (0, 0),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cluster::tests::Rng;

    /// A dense grid: `Some(d)` for a node, `None` for a cell outside the neighbour sets.
    type Grid = Vec<Vec<Option<f32>>>;

    /// The plain dynamic-programming DTW over the full `n × m` grid, restricted to the
    /// same cells, with the same costs, steps and ends (the oracle). Returns the total
    /// cost and the whole path by backtracking.
    fn plain_dtw(grid: &Grid, m: usize, e: f64) -> Option<(f64, Vec<(usize, usize)>)> {
        let n = grid.len();
        let mut acc = vec![vec![f64::INFINITY; m]; n];
        let mut back: Vec<Vec<Option<(usize, usize)>>> = vec![vec![None; m]; n];
        for i in 0..n {
            for j in 0..m {
                let Some(d) = grid[i][j] else { continue };
                let d = f64::from(d);
                acc[i][j] = e * (i + j) as f64 + 2.0 * d;
                for &(p, q) in &STEPS {
                    if i >= p && j >= q && acc[i - p][j - q].is_finite() {
                        let c = acc[i - p][j - q] + (p + q) as f64 * d;
                        if c < acc[i][j] {
                            acc[i][j] = c;
                            back[i][j] = Some((i - p, j - q));
                        }
                    }
                }
            }
        }
        let mut best: Option<(f64, (usize, usize))> = None;
        for i in 0..n {
            for j in 0..m {
                if acc[i][j].is_finite() {
                    let t = acc[i][j] + e * ((n - 1 - i) + (m - 1 - j)) as f64;
                    if best.is_none_or(|(b, _)| t < b) {
                        best = Some((t, (i, j)));
                    }
                }
            }
        }
        let (cost, mut at) = best?;
        let mut path = vec![at];
        while let Some(prev) = back[at.0][at.1] {
            path.push(prev);
            at = prev;
        }
        path.reverse();
        Some((cost, path))
    }

    /// Every path through the grid by exhaustive enumeration (tiny grids only): the
    /// minimum total cost, computed straight from the definition.
    fn brute_force_cost(grid: &Grid, m: usize, e: f64) -> Option<f64> {
        fn extend(grid: &Grid, m: usize, e: f64, at: (usize, usize), cost: f64, best: &mut Option<f64>) {
            let n = grid.len();
            let end = cost + e * ((n - 1 - at.0) + (m - 1 - at.1)) as f64;
            if best.is_none_or(|b| end < b) {
                *best = Some(end);
            }
            for &(p, q) in &STEPS {
                let (i, j) = (at.0 + p, at.1 + q);
                if i < n && j < m {
                    if let Some(d) = grid[i][j] {
                        extend(grid, m, e, (i, j), cost + (p + q) as f64 * f64::from(d), best);
                    }
                }
            }
        }
        let mut best = None;
        for (i, row) in grid.iter().enumerate() {
            for (j, cell) in row.iter().enumerate() {
                if let Some(d) = cell {
                    extend(grid, m, e, (i, j), e * (i + j) as f64 + 2.0 * f64::from(*d), &mut best);
                }
            }
        }
        best
    }

    /// The grid as CSR rows with columns shifted by `col_start`, for [`best_path`].
    fn csr(grid: &Grid, col_start: u32) -> Vec<(Vec<u32>, Vec<f32>)> {
        grid.iter()
            .map(|row| {
                let mut cols = Vec::new();
                let mut dist = Vec::new();
                for (j, cell) in row.iter().enumerate() {
                    if let Some(d) = cell {
                        cols.push(col_start + j as u32);
                        dist.push(*d);
                    }
                }
                (cols, dist)
            })
            .collect()
    }

    fn sparse(grid: &Grid, m: usize, e: f64) -> Option<PathMatch> {
        let rows = csr(grid, 1000);
        let view: Vec<(&[u32], &[f32])> = rows.iter().map(|(c, d)| (&c[..], &d[..])).collect();
        best_path(&view, 1000, m, e)
    }

    fn random_grid(rng: &mut Rng, n: usize, m: usize, density: f64) -> Grid {
        (0..n).map(|_| (0..m).map(|_| (rng.next() < density).then(|| (rng.next() * 30.0) as f32)).collect()).collect()
    }

    fn transpose(grid: &Grid, m: usize) -> Grid {
        (0..m).map(|j| grid.iter().map(|row| row[j]).collect()).collect()
    }

    #[derive(Clone, Copy)]
    struct Cell {
        row: u32,
        first_row: u32,
        first_col: u32,
        nodes: u32,
        cost: f64,
    }

    /// The DP as first written (a ring of tagged cells): the oracle of [`best_path`]'s
    /// arrays, which must give the same match bit for bit.
    fn reference_best_path(rows: &[(&[u32], &[f32])], col_start: u32, n_cols: usize, outside_cost_mm: f64) -> Option<PathMatch> {
        const EMPTY: Cell = Cell { row: u32::MAX, first_row: 0, first_col: 0, nodes: 0, cost: 0.0 };
        let n_rows = rows.len();
        let mut ring = vec![EMPTY; RING * n_cols];
        let mut best: Option<PathMatch> = None;
        for (i, (cols, dist)) in rows.iter().enumerate() {
            let sources = STEPS.map(|(p, q)| (i >= p).then(|| (((i - p) % RING) * n_cols, (i - p) as u32, p, q)));
            let here = (i % RING) * n_cols;
            for (&c, &d) in cols.iter().zip(dist.iter()) {
                let Some(j) = c.checked_sub(col_start).map(|j| j as usize).filter(|&j| j < n_cols) else {
                    continue;
                };
                let d = f64::from(d);
                let mut cell = Cell { row: i as u32, first_row: i as u32, first_col: j as u32, nodes: 1, cost: outside_cost_mm * (i + j) as f64 + 2.0 * d };
                for &(base, tag, p, q) in sources.iter().flatten() {
                    if j < q {
                        continue;
                    }
                    let prev = ring[base + j - q];
                    if prev.row != tag {
                        continue;
                    }
                    let cost = prev.cost + (p + q) as f64 * d;
                    if cost < cell.cost {
                        cell = Cell { row: i as u32, first_row: prev.first_row, first_col: prev.first_col, nodes: prev.nodes + 1, cost };
                    }
                }
                ring[here + j] = cell;
                let total = cell.cost + outside_cost_mm * ((n_rows - 1 - i) + (n_cols - 1 - j)) as f64;
                if best.is_none_or(|b| total < b.cost) {
                    best = Some(PathMatch { cost: total, first: (cell.first_row as usize, cell.first_col as usize), last: (i, j), nodes: cell.nodes as usize });
                }
            }
        }
        best
    }

    #[test]
    fn equals_the_first_dp_bit_for_bit() {
        // Random grids of every density, with equal distances (ties) in some, and with the
        // columns shifted; the cost must be the same f64, not just close.
        let mut rng = Rng(0xdeadbeefcafef00d);
        let mut found = 0;
        for case in 0..600 {
            let n = 1 + (rng.next() * 60.0) as usize;
            let m = 1 + (rng.next() * 60.0) as usize;
            let density = [0.05, 0.3, 0.7, 1.0][case % 4];
            let mut grid = random_grid(&mut rng, n, m, density);
            if case % 3 == 0 {
                grid.iter_mut().flatten().flatten().for_each(|d| *d = (*d / 10.0).round());
            }
            let e = [36.8, 5.0, 0.0, 100.0][case % 4];
            let rows = csr(&grid, 7);
            let view: Vec<(&[u32], &[f32])> = rows.iter().map(|(c, d)| (&c[..], &d[..])).collect();
            let got = best_path(&view, 7, m, e);
            let want = reference_best_path(&view, 7, m, e);
            assert_eq!(got.map(|p| (p.cost.to_bits(), p.first, p.last, p.nodes)), want.map(|p| (p.cost.to_bits(), p.first, p.last, p.nodes)), "case {case}");
            found += usize::from(got.is_some());
        }
        assert!(found > 500, "{found}");
    }

    #[test]
    fn equals_the_plain_dp_on_random_grids() {
        let mut rng = Rng(0x9e3779b97f4a7c15);
        let mut found = 0;
        for case in 0..400 {
            let n = 1 + (rng.next() * 25.0) as usize;
            let m = 1 + (rng.next() * 25.0) as usize;
            let density = [0.1, 0.3, 0.6, 0.9][case % 4];
            let e = [30.0, 5.0, 0.0, 100.0][case % 4 / 2 + case % 2];
            let grid = random_grid(&mut rng, n, m, density);
            let got = sparse(&grid, m, e);
            let want = plain_dtw(&grid, m, e);
            match (got, want) {
                (None, None) => {}
                (Some(g), Some((cost, path))) => {
                    found += 1;
                    assert!((g.cost - cost).abs() <= 1e-9 * cost.max(1.0), "case {case}: {} vs {cost}", g.cost);
                    assert_eq!(g.first, path[0], "case {case}");
                    assert_eq!(g.last, *path.last().unwrap(), "case {case}");
                    assert_eq!(g.nodes, path.len(), "case {case}");
                    // The oracle's path only uses allowed steps through nodes.
                    for w in path.windows(2) {
                        assert!(STEPS.contains(&(w[1].0 - w[0].0, w[1].1 - w[0].1)));
                        assert!(grid[w[1].0][w[1].1].is_some());
                    }
                }
                (g, w) => panic!("case {case}: sparse {g:?} vs plain {w:?}"),
            }
        }
        assert!(found > 300, "only {found} grids had a path");
    }

    #[test]
    fn the_dp_equals_exhaustive_enumeration_on_tiny_grids() {
        let mut rng = Rng(12345);
        for case in 0..300 {
            let n = 1 + (rng.next() * 6.0) as usize;
            let m = 1 + (rng.next() * 6.0) as usize;
            let grid = random_grid(&mut rng, n, m, 0.7);
            let e = 10.0 + 20.0 * rng.next();
            let got = sparse(&grid, m, e).map(|p| p.cost);
            let want = brute_force_cost(&grid, m, e);
            match (got, want) {
                (None, None) => {}
                (Some(g), Some(w)) => assert!((g - w).abs() < 1e-9, "case {case}: {g} vs {w}"),
                other => panic!("case {case}: {other:?}"),
            }
        }
    }

    #[test]
    fn symmetric_under_transposition() {
        let mut rng = Rng(777);
        for _ in 0..100 {
            let n = 2 + (rng.next() * 20.0) as usize;
            let m = 2 + (rng.next() * 20.0) as usize;
            let grid = random_grid(&mut rng, n, m, 0.5);
            let (Some(a), Some(b)) = (sparse(&grid, m, 30.0), sparse(&transpose(&grid, m), n, 30.0)) else {
                panic!("dense random grids have paths");
            };
            assert!((a.cost - b.cost).abs() < 1e-9);
            assert_eq!((a.first, a.last), ((b.first.1, b.first.0), (b.last.1, b.last.0)));
            assert!((a.row_coverage(n) - b.col_coverage(n)).abs() < 1e-12);
        }
    }

    #[test]
    fn full_diagonal_and_length_mismatch() {
        // A 10 × 10 block full of equal distances: the diagonal covers both fully.
        let full: Grid = vec![vec![Some(1.0); 10]; 10];
        let p = sparse(&full, 10, 30.0).unwrap();
        assert_eq!((p.first, p.last, p.nodes), ((0, 0), (9, 9), 10));
        assert_eq!(p.cost, 20.0);
        assert!(p.is_valid(10, 10, 0.66, 5));
        // A 10-frame segment against a 37-frame one: the path reaches (9, 36) with nine
        // (1,4) steps; a (1,1)-only path would cover only 10 of 37 columns.
        let wide: Grid = vec![vec![Some(1.0); 37]; 10];
        let p = sparse(&wide, 37, 30.0).unwrap();
        assert_eq!((p.first, p.last, p.nodes), ((0, 0), (9, 36), 10));
        assert_eq!(p.cost, 47.0);
        assert_eq!(p.col_coverage(37), 1.0);
        // Only a band of the first 12 columns is near: extent 12/40 < 0.66, invalid.
        let band: Grid = (0..10).map(|_| (0..40).map(|j| (j < 12).then_some(1.0)).collect()).collect();
        let p = sparse(&band, 40, 30.0).unwrap();
        assert_eq!(p.last.1, 11);
        assert!(!p.is_valid(10, 40, 0.66, 5));
        // A hole row that a (2,1) step jumps: still one path over all rows.
        let mut holed: Grid = vec![vec![Some(2.0); 10]; 10];
        holed[5] = vec![None; 10];
        let p = sparse(&holed, 10, 30.0).unwrap();
        assert_eq!((p.first, p.last), ((0, 0), (9, 9)));
        assert_eq!(p.nodes, 9);
        // Too short: a 4-frame pair covers fully but has fewer than 5 nodes.
        let short: Grid = vec![vec![Some(1.0); 4]; 4];
        let p = sparse(&short, 4, 30.0).unwrap();
        assert!(!p.is_valid(4, 4, 0.66, 5));
        assert!(p.is_valid(4, 4, 0.66, 4));
        // The extent bound: rows 2..=4 non-empty, columns 1..=7.
        let rows: Vec<(&[u32], &[f32])> = vec![(&[], &[]), (&[], &[]), (&[3], &[1.0]), (&[1, 7], &[1.0, 1.0]), (&[2], &[1.0]), (&[], &[])];
        assert_eq!(extent_bound(&rows), (3, 7));
        assert_eq!(extent_bound(&rows[..2]), (0, 0));
        // No node, no path; columns outside the block are ignored.
        assert!(sparse(&vec![vec![None; 3]; 3], 3, 30.0).is_none());
        let stray: Vec<(&[u32], &[f32])> = vec![(&[5, 999], &[1.0, 1.0])];
        assert!(best_path(&stray, 10, 3, 30.0).is_none());
    }
}
