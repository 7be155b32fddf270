//! Clustering of segments and of trials (paper §5, §6.3; docs/method.md §6).
//!
//! A *set* of segmented trials (in the paper: one person's controlled-transport trials)
//! goes in; out come a cluster id per segment (the components of the segment similarity
//! graph, §5.1), each trial as a collapsed sequence of those ids, and a cluster id per
//! trial (§5.2). The quality measures of Table 3 are in [`measures`].
//!
//! The work is a [`ClusterJob`], steppable so that a browser worker can post progress
//! between chunks of segment pairs; [`cluster_set`] runs it in one go. It is pure: no
//! threads, files or clocks. It is also partitionable: [`ClusterJob::new_part`] takes part
//! `k` of `n` (the segments `a` with `a mod n = k`, each against the later trials), several
//! workers run the parts, and [`merge_parts`] forms the same clusters as one job (the edges
//! are sorted, so the merge does not depend on the order the parts finish).
//!
//! Decisions on the open points (each a field of [`ClusterParams`] where a user could
//! want another choice):
//! - **Neighbour sets across trials.** For each pair of segments of different trials, the
//!   cells `(i, j)` (frame `i` of one, `j` of the other) whose stacked features are within
//!   the segmentation's radius `r = R·√N` (`R = 4.25` mm, mm units). Three exact searches
//!   ([`CrossSearch`], equal bit for bit): `blocks` (default) works on the 15-D points, one
//!   point distance serving every stacking slot along a diagonal, and skips pairs whose
//!   bounding balls are more than `r` apart and cells that the segments' centres, as
//!   pivots of the triangle inequality, prove farther than `r`; `kd-tree` is the paper's (one kd-tree over
//!   every segment frame of the set, the frames of each segment searched once among the
//!   later trials' frames; [`PointIndex`] prunes on 15-D block means, as a kd-tree cannot
//!   prune in 75 dimensions); `brute-force` is the oracle. On a 55-trial set `blocks` is
//!   the fastest (docs/benchmarks.md, "Clustering").
//! - **Which pairs.** Every pair of segments from *different* trials (paper §5.1:
//!   "clustering is aimed at inter-trial comparison"); segments of one trial are not
//!   compared with each other (their rests join through other trials' rests).
//! - **Segment area coverage** ([`Criterion::Area`]): `Σ_{i∈I_a} |S_i ∩ I_b| / (|I_a|·|I_b|)`
//!   — the populated fraction of the off-diagonal block — at least `coverage_threshold`
//!   (0.66: the paper prints "0.66 %", the authors' code uses the fraction).
//! - **Path coverage** ([`Criterion::Path`]): the best warping path through the block
//!   ([`path`] for the step set, the skipped-frame cost and the source/sink), valid when
//!   its extent covers at least `coverage_threshold` of both segments and it has at least
//!   `min_path_nodes` nodes (5).
//! - **Graph and components.** Both relations are symmetric (the neighbour relation is,
//!   and the path cost charges both segments alike, so the path of `(b, a)` is the
//!   transpose of that of `(a, b)`), so each unordered pair is evaluated once and gives an
//!   undirected edge; the paper's "strongly connected components" of a graph with edges
//!   both ways are then its connected components ([`components`]).
//! - **Trial sequences.** A trial's segments are taken in order of start frame, mapped to
//!   their cluster ids, runs collapsed (§5.2). A segment similar to nothing is a cluster of
//!   its own and keeps its id in the sequence.
//! - **Trial grouping** (not given by the paper): two trials are joined when their
//!   weighted LCS `LCS / min(len)` is at least `lcs_threshold` and the LCS has at least
//!   `min_common_ids` ids; trial clusters are the connected components. The second rule
//!   keeps a trial whose sequence is a single id (say, only its rests were found) from
//!   joining every trial that holds that id, which would chain all classes into one.
//! - **Classes, majority, singletons** are applied by [`measures`]: a trial cluster takes
//!   its most frequent class (ties: the smallest class id); clusters of one trial are
//!   disregarded and their trials count as unidentified (§5.2).
use crate::base::interval::Interval;
use crate::kinematics::features::POINT_DIM;
use crate::segmentation::neighbours::{search_radius_mm, NeighbourError, PointIndex, SearchMethod};
use serde::{Deserialize, Serialize};
use std::fmt;

pub mod blocks;
pub mod components;
pub mod input;
pub mod measures;
pub mod path;
pub mod sequence;
pub mod sets;

use blocks::{Block, SegmentPoints};
use components::UnionFind;
use path::{best_path, PathMatch};

/// Which similarity of two segments adds an edge to the graph (paper §5.1).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Criterion {
    /// Segment area coverage: the populated fraction of the off-diagonal block.
    Area,
    /// Path coverage: a valid warping path through the block (the paper's better one).
    #[default]
    Path,
}

impl Criterion {
    /// Parses `area` or `path`.
    pub fn parse(name: &str) -> Option<Criterion> {
        match name {
            "area" => Some(Criterion::Area),
            "path" => Some(Criterion::Path),
            _ => None,
        }
    }
}

/// How the cross-trial neighbour sets are found (module docs); the three are exact and give
/// the same cells bit for bit.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum CrossSearch {
    /// Per pair of segments, 15-D point distances shared by the stacking slots, far pairs
    /// skipped by bounding balls ([`blocks`]; the fastest).
    #[default]
    Blocks,
    /// One kd-tree over every segment frame of the set, a query per frame (the paper's).
    KdTree,
    /// Every pair of frames (the oracle).
    BruteForce,
}

/// Parameters of the clustering (module docs; paper §5, §6.3).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct ClusterParams {
    /// Segment similarity criterion.
    pub criterion: Criterion,
    /// Radius constant R in mm; the search radius is `r = R·√N` (paper §4.2; 4.25).
    pub radius_const_mm: f64,
    /// How the cross-trial neighbours are found (all three give the same cells).
    pub search: CrossSearch,
    /// Least covered fraction for an edge: of the block's area, or of both segments'
    /// extents by the path (paper §6.3: 0.66).
    pub coverage_threshold: f64,
    /// Least number of nodes of a valid path (5, the authors' later paper).
    pub min_path_nodes: usize,
    /// Cost of a frame outside the path's extent, in units of r (1: as dear as the
    /// farthest neighbour; see [`path`]).
    pub outside_cost_r: f64,
    /// Least weighted LCS `LCS / min(len)` that joins two trials (paper §5.2; our choice).
    pub lcs_threshold: f64,
    /// Least LCS length (ids in common) that joins two trials.
    pub min_common_ids: usize,
}

impl Default for ClusterParams {
    fn default() -> ClusterParams {
        ClusterParams {
            criterion: Criterion::Path,
            radius_const_mm: 4.25,
            search: CrossSearch::Blocks,
            coverage_threshold: 0.66,
            min_path_nodes: 5,
            outside_cost_r: 1.0,
            lcs_threshold: 0.75,
            min_common_ids: 2,
        }
    }
}

/// A clustering input that does not fit; the message names the trial (by index into the
/// input) or the parameter.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ClusterError(pub String);

impl fmt::Display for ClusterError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "clustering: {}", self.0)
    }
}

impl std::error::Error for ClusterError {}

impl From<NeighbourError> for ClusterError {
    fn from(e: NeighbourError) -> ClusterError {
        ClusterError(e.to_string())
    }
}

/// One segmented trial of a set: its 15-D feature points and its segments (rests and
/// grasps).
#[derive(Clone, Copy, Debug)]
pub struct SegmentedTrial<'a> {
    /// Frame-major `n_frames × 15` feature points, mm (paper §4.1, before stacking).
    pub points_mm: &'a [f64],
    /// Segments, half-open frame intervals inside `[0, n_frames)`, non-empty, any order.
    pub segments: &'a [Interval],
}

/// An edge of the segment similarity graph (paper §5.1) between segments `a < b`
/// (indices into [`ClusterResult::segment_cluster`]).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct SegmentEdge {
    /// The first segment.
    pub a: u32,
    /// The second segment (of another trial).
    pub b: u32,
    /// Segment area coverage of the pair (a fraction, paper §5.1).
    pub area: f64,
    /// The best warping path (rows: frames of `a`, columns: frames of `b`), path
    /// criterion only.
    pub path: Option<PathMatch>,
}

/// Progress of a [`ClusterJob`]: segment pairs evaluated out of all pairs.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct ClusterProgress {
    /// Pairs of segments (of different trials) evaluated so far.
    pub pairs_done: usize,
    /// Pairs in total.
    pub total_pairs: usize,
}

/// Which share of a set's segment pairs a [`ClusterJob`] evaluates: part `index` of
/// `count`, the segments `a` with `a mod count = index`, each against every segment of the
/// later trials. Interleaving balances the parts (early segments have more partners).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Partition {
    /// This part, `0..count`.
    pub index: usize,
    /// Number of parts, at least 1.
    pub count: usize,
}

impl Partition {
    /// The whole set in one part.
    pub const WHOLE: Partition = Partition { index: 0, count: 1 };
}

/// What one part of a set found (see [`Partition`]): merge the parts with [`merge_parts`].
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ClusterPart {
    /// The part's edges, sorted by `(a, b)`.
    pub edges: Vec<SegmentEdge>,
    /// Segment pairs evaluated.
    pub pairs_compared: usize,
    /// Cross-trial neighbour pairs of frames found.
    pub neighbour_entries: usize,
}

/// The clustering of one set (flat, for the CLI and the browser).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ClusterResult {
    /// Segment-cluster id per segment, trials in input order, each trial's segments in
    /// input order; ids are numbered in order of first appearance.
    pub segment_cluster: Vec<u32>,
    /// `n_trials + 1` offsets: trial `t`'s segments are `segment_cluster[s[t]..s[t+1]]`.
    pub trial_segment_start: Vec<usize>,
    /// Number of segment clusters (singletons included).
    pub n_segment_clusters: usize,
    /// Per trial, its collapsed sequence of segment-cluster ids (segments by start frame).
    pub sequences: Vec<Vec<u32>>,
    /// Trial-cluster id per trial, numbered in order of first appearance.
    pub trial_cluster: Vec<u32>,
    /// Number of trial clusters (singletons included).
    pub n_trial_clusters: usize,
    /// The edges of the segment graph, sorted by `(a, b)`.
    pub edges: Vec<SegmentEdge>,
    /// Segment pairs evaluated.
    pub pairs_compared: usize,
    /// Cross-trial neighbour pairs of frames found (each unordered pair once).
    pub neighbour_entries: usize,
}

/// The clustering of one set in progress. [`new`](Self::new) prepares the segments,
/// [`step`](Self::step) evaluates segment pairs in chunks, [`finish`](Self::finish) runs
/// what remains and forms the clusters.
pub struct ClusterJob {
    params: ClusterParams,
    offsets: Vec<i32>,
    margin: usize,
    radius_mm: f64,
    /// Each segment's points with the stacking margin.
    segments: Vec<SegmentPoints>,
    /// Trial index of each segment.
    seg_trial: Vec<usize>,
    /// `n_trials + 1` offsets into the segments.
    trial_seg_start: Vec<usize>,
    /// Start frame of each segment, for the sequences.
    seg_start_frame: Vec<usize>,
    /// The kd-tree or brute-force index over every segment frame's stacked vector, and
    /// `n_segments + 1` offsets (in frames) into it; `None` for [`CrossSearch::Blocks`].
    index: Option<(PointIndex, Vec<usize>)>,
    scratch: blocks::Scratch,
    block: Block,
    /// Step between this part's segments (the partition's count).
    stride: usize,
    next_segment: usize,
    pairs_done: usize,
    total_pairs: usize,
    neighbour_entries: usize,
    edges: Vec<SegmentEdge>,
}

impl ClusterJob {
    /// Prepares the segments of `trials` for the stacking `offsets` (the feature vector of
    /// frame `i` is `[p(i + o) for o in offsets]`, indices clamped to the trial; paper §4.1).
    pub fn new(trials: &[SegmentedTrial<'_>], offsets: &[i32], params: &ClusterParams) -> Result<ClusterJob, ClusterError> {
        ClusterJob::new_part(trials, offsets, params, Partition::WHOLE)
    }

    /// As [`new`](Self::new), for part `part` of the set's pairs only (see [`Partition`]);
    /// finish it with [`finish_part`](Self::finish_part).
    pub fn new_part(trials: &[SegmentedTrial<'_>], offsets: &[i32], params: &ClusterParams, part: Partition) -> Result<ClusterJob, ClusterError> {
        check_params(params)?;
        if part.count == 0 || part.index >= part.count {
            return Err(ClusterError(format!("part {} of {} does not exist", part.index, part.count)));
        }
        if offsets.is_empty() {
            return Err(ClusterError("the offset list is empty".into()));
        }
        let margin = offsets.iter().map(|o| o.unsigned_abs() as usize).max().unwrap_or(0);
        let dim = POINT_DIM * offsets.len();
        let mut segments = Vec::new();
        let mut seg_trial = Vec::new();
        let mut trial_seg_start = vec![0];
        let mut seg_start_frame = Vec::new();
        for (t, trial) in trials.iter().enumerate() {
            if trial.points_mm.len() % POINT_DIM != 0 {
                return Err(ClusterError(format!("trial {t}: {} values are not a whole number of 15-D points", trial.points_mm.len())));
            }
            if let Some(bad) = trial.points_mm.iter().find(|v| !v.is_finite()) {
                return Err(ClusterError(format!("trial {t}: point value {bad} is not finite")));
            }
            let n_frames = trial.points_mm.len() / POINT_DIM;
            for s in trial.segments {
                if s.is_empty() || s.end_frame > n_frames {
                    return Err(ClusterError(format!(
                        "trial {t}: segment [{}, {}) is empty or outside its {n_frames} frames",
                        s.start_frame, s.end_frame
                    )));
                }
                segments.push(SegmentPoints::new(trial.points_mm, *s, offsets, margin));
                seg_trial.push(t);
                seg_start_frame.push(s.start_frame);
            }
            trial_seg_start.push(seg_trial.len());
        }
        let index = match params.search {
            CrossSearch::Blocks => None,
            CrossSearch::KdTree | CrossSearch::BruteForce => {
                let method = if params.search == CrossSearch::KdTree { SearchMethod::KdTree } else { SearchMethod::BruteForce };
                let mut frames = Vec::new();
                let mut starts = vec![0];
                for seg in &segments {
                    for i in 0..seg.n_frames() {
                        frames.extend(seg.stacked(i, offsets, margin));
                    }
                    starts.push(frames.len() / dim);
                }
                Some((PointIndex::new(&frames, dim, method)?, starts))
            }
        };
        let n_segments = seg_trial.len();
        let total_pairs = (part.index..n_segments).step_by(part.count).map(|a| n_segments - trial_seg_start[seg_trial[a] + 1]).sum();
        Ok(ClusterJob {
            params: *params,
            offsets: offsets.to_vec(),
            margin,
            radius_mm: search_radius_mm(params.radius_const_mm, dim),
            segments,
            seg_trial,
            trial_seg_start,
            seg_start_frame,
            index,
            scratch: blocks::Scratch::default(),
            block: Block::default(),
            stride: part.count,
            next_segment: part.index,
            pairs_done: 0,
            total_pairs,
            neighbour_entries: 0,
            edges: Vec::new(),
        })
    }

    /// Number of segments in the set.
    pub fn n_segments(&self) -> usize {
        self.seg_trial.len()
    }

    /// Pairs evaluated so far and in total.
    pub fn progress(&self) -> ClusterProgress {
        ClusterProgress { pairs_done: self.pairs_done, total_pairs: self.total_pairs }
    }

    /// True when every pair has been evaluated.
    pub fn is_done(&self) -> bool {
        self.next_segment >= self.n_segments()
    }

    /// Evaluates the pairs of the next segments, whole segments at a time, until at least
    /// `max_pairs` pairs (and at least one segment) are done; returns the progress.
    pub fn step(&mut self, max_pairs: usize) -> Result<ClusterProgress, ClusterError> {
        let target = self.pairs_done.saturating_add(max_pairs.max(1));
        while !self.is_done() && self.pairs_done < target {
            self.compare_segment(self.next_segment)?;
            self.next_segment += self.stride;
        }
        Ok(self.progress())
    }

    /// Evaluates segment `a` against every segment of the later trials.
    fn compare_segment(&mut self, a: usize) -> Result<(), ClusterError> {
        let first_partner = self.trial_seg_start[self.seg_trial[a] + 1];
        let n_segments = self.n_segments();
        if first_partner >= n_segments {
            return Ok(());
        }
        let r2 = self.radius_mm * self.radius_mm;
        // With an index: one search of a's frames among the later trials' segment frames,
        // cut into the blocks below.
        let lists = match &mut self.index {
            None => None,
            Some((index, starts)) => {
                let seg = &self.segments[a];
                let queries: Vec<f64> = (0..seg.n_frames()).flat_map(|i| seg.stacked(i, &self.offsets, self.margin)).collect();
                let range = starts[first_partner] as u32..starts[n_segments] as u32;
                Some(index.search_rows_in(&queries, self.radius_mm, range)?)
            }
        };
        for b in first_partner..n_segments {
            let n_rows = self.segments[a].n_frames();
            let count = match (&lists, &self.index) {
                (Some(lists), Some((_, starts))) => {
                    let (b0, b1) = (starts[b] as u32, starts[b + 1] as u32);
                    self.block.clear(n_rows);
                    for i in 0..n_rows {
                        let (cols, dist) = lists.row(i);
                        let (lo, hi) = (cols.partition_point(|&c| c < b0), cols.partition_point(|&c| c < b1));
                        self.block.cols.extend(cols[lo..hi].iter().map(|c| c - b0));
                        self.block.dist_mm.extend_from_slice(&dist[lo..hi]);
                        self.block.row_start[i + 1] = self.block.cols.len();
                    }
                    self.block.n_entries()
                }
                // Area coverage needs only the number of cells, not the cells.
                _ if self.params.criterion == Criterion::Area => {
                    blocks::count(&self.segments[a], &self.segments[b], &self.offsets, self.margin, r2, &mut self.scratch)
                }
                _ => {
                    blocks::block(&self.segments[a], &self.segments[b], &self.offsets, self.margin, r2, &mut self.scratch, &mut self.block);
                    self.block.n_entries()
                }
            };
            self.pairs_done += 1;
            self.neighbour_entries += count;
            if count == 0 {
                continue;
            }
            let n_cols = self.segments[b].n_frames();
            let area = count as f64 / (n_rows * n_cols) as f64;
            let p = &self.params;
            let edge = match p.criterion {
                Criterion::Area => (area >= p.coverage_threshold).then_some(SegmentEdge { a: a as u32, b: b as u32, area, path: None }),
                Criterion::Path => {
                    let rows: Vec<(&[u32], &[f32])> = (0..n_rows).map(|i| self.block.row(i)).collect();
                    // No path can cover more than the block's populated extent.
                    let (row_span, col_span) = path::extent_bound(&rows);
                    let reachable = row_span as f64 >= p.coverage_threshold * n_rows as f64
                        && col_span as f64 >= p.coverage_threshold * n_cols as f64;
                    reachable
                        .then(|| best_path(&rows, 0, n_cols, p.outside_cost_r * self.radius_mm))
                        .flatten()
                        .filter(|m| m.is_valid(n_rows, n_cols, p.coverage_threshold, p.min_path_nodes))
                        .map(|m| SegmentEdge { a: a as u32, b: b as u32, area, path: Some(m) })
                }
            };
            self.edges.extend(edge);
        }
        Ok(())
    }

    /// Evaluates the remaining pairs and forms the segment and trial clusters (a job made
    /// by [`new`](Self::new); for a part, this is its share of the graph only).
    pub fn finish(self) -> Result<ClusterResult, ClusterError> {
        let (starts, trial_seg_start, params) = (self.seg_start_frame.clone(), self.trial_seg_start.clone(), self.params);
        let part = self.finish_part()?;
        Ok(assemble(&starts, trial_seg_start, &params, vec![part]))
    }

    /// Evaluates the remaining pairs of this part and returns what it found.
    pub fn finish_part(mut self) -> Result<ClusterPart, ClusterError> {
        while !self.is_done() {
            self.step(usize::MAX)?;
        }
        Ok(ClusterPart { edges: self.edges, pairs_compared: self.pairs_done, neighbour_entries: self.neighbour_entries })
    }
}

/// Forms the clusters of a set from its parts (see [`Partition`]): the same result as one
/// [`ClusterJob`] over the whole set when the parts are `0..n` of one `n`, in any order.
/// `segments` are the trials' segments as given to [`ClusterJob::new_part`].
pub fn merge_parts(segments: &[&[Interval]], params: &ClusterParams, parts: Vec<ClusterPart>) -> Result<ClusterResult, ClusterError> {
    let mut starts = Vec::new();
    let mut trial_seg_start = vec![0];
    for segs in segments {
        starts.extend(segs.iter().map(|s| s.start_frame));
        trial_seg_start.push(starts.len());
    }
    if let Some(e) = parts.iter().flat_map(|p| &p.edges).find(|e| e.a.max(e.b) as usize >= starts.len()) {
        return Err(ClusterError(format!("edge ({}, {}) is outside the set's {} segments", e.a, e.b, starts.len())));
    }
    Ok(assemble(&starts, trial_seg_start, params, parts))
}

/// The segment components, sequences and trial clusters from the parts' edges.
fn assemble(seg_start_frame: &[usize], trial_seg_start: Vec<usize>, params: &ClusterParams, parts: Vec<ClusterPart>) -> ClusterResult {
    let pairs_compared = parts.iter().map(|p| p.pairs_compared).sum();
    let neighbour_entries = parts.iter().map(|p| p.neighbour_entries).sum();
    let mut edges: Vec<SegmentEdge> = parts.into_iter().flat_map(|p| p.edges).collect();
    edges.sort_by_key(|e| (e.a, e.b));
    let n_segments = seg_start_frame.len();
    let mut uf = UnionFind::new(n_segments);
    for e in &edges {
        uf.union(e.a as usize, e.b as usize);
    }
    let (segment_cluster, n_segment_clusters) = uf.labels();
    let n_trials = trial_seg_start.len() - 1;
    let sequences: Vec<Vec<u32>> = (0..n_trials)
        .map(|t| {
            let mut segs: Vec<usize> = (trial_seg_start[t]..trial_seg_start[t + 1]).collect();
            segs.sort_by_key(|&s| (seg_start_frame[s], s));
            let ids: Vec<u32> = segs.iter().map(|&s| segment_cluster[s]).collect();
            sequence::collapse_runs(&ids)
        })
        .collect();
    let (trial_cluster, n_trial_clusters) = group_trials(&sequences, params.lcs_threshold, params.min_common_ids);
    ClusterResult {
        segment_cluster,
        trial_segment_start: trial_seg_start,
        n_segment_clusters,
        sequences,
        trial_cluster,
        n_trial_clusters,
        edges,
        pairs_compared,
        neighbour_entries,
    }
}

fn check_params(p: &ClusterParams) -> Result<(), ClusterError> {
    let fraction = |name: &str, v: f64| {
        if (0.0..=1.0).contains(&v) {
            Ok(())
        } else {
            Err(ClusterError(format!("{name} = {v} is not a fraction in [0, 1]")))
        }
    };
    fraction("coverage_threshold", p.coverage_threshold)?;
    fraction("lcs_threshold", p.lcs_threshold)?;
    if !(p.radius_const_mm.is_finite() && p.radius_const_mm > 0.0) {
        return Err(ClusterError(format!("radius_const_mm = {} is not a positive number", p.radius_const_mm)));
    }
    if !(p.outside_cost_r.is_finite() && p.outside_cost_r >= 0.0) {
        return Err(ClusterError(format!("outside_cost_r = {} is not a non-negative number", p.outside_cost_r)));
    }
    Ok(())
}

/// Trial clusters (paper §5.2; module docs): components of the graph joining trials whose
/// weighted LCS is at least `lcs_threshold` with at least `min_common_ids` ids in common.
/// Returns the cluster id per trial (numbered by first trial) and the number of clusters.
pub fn group_trials(sequences: &[Vec<u32>], lcs_threshold: f64, min_common_ids: usize) -> (Vec<u32>, usize) {
    let mut uf = UnionFind::new(sequences.len());
    for (s, a) in sequences.iter().enumerate() {
        for (t, b) in sequences.iter().enumerate().skip(s + 1) {
            let common = sequence::lcs_len(a, b);
            let shorter = a.len().min(b.len());
            if shorter > 0 && common >= min_common_ids && common as f64 >= lcs_threshold * shorter as f64 {
                uf.union(s, t);
            }
        }
    }
    uf.labels()
}

/// Clusters one set in one go (see [`ClusterJob`]).
pub fn cluster_set(trials: &[SegmentedTrial<'_>], offsets: &[i32], params: &ClusterParams) -> Result<ClusterResult, ClusterError> {
    ClusterJob::new(trials, offsets, params)?.finish()
}

#[cfg(test)]
mod tests;
