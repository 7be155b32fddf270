//! Clustering in the browser (web/src/wasm/core.ts `CoreClusterPart`, `clusterMerge`,
//! `clusterSummary`; paper §5, §6.3): a trial's clustering input, one part of a set's
//! segment pairs (a pool of workers runs the parts), the merge that forms the clusters and
//! Table 3's measures, and which trials form which sets. The decomposition is
//! `cluster::Partition`; the merge sorts the edges, so the pool's result equals one job's
//! and the command line's.
use super::params_from_json;
use super::trial::TrialHandle;
use crate::base::interval::Interval;
use crate::cluster::input::{prepare_trial, PreparedTrial, SegmentSource};
use crate::cluster::measures::{class_cluster_matrix, score_set, summarise, SetScores};
use crate::cluster::path::PathMatch;
use crate::cluster::{merge_parts, ClusterJob, ClusterParams, ClusterPart, Partition, SegmentEdge, SegmentedTrial};
use crate::kinematics::hand_model::HandModel;
use wasm_bindgen::prelude::*;

/// Parses the clustering parameters (JSON of `cluster::ClusterParams`, every field optional).
fn cluster_params_from_json(json: &str) -> Result<ClusterParams, JsError> {
    serde_json::from_str(json).map_err(|e| JsError::new(&format!("clustering parameters: {e}")))
}

#[wasm_bindgen]
impl TrialHandle {
    /// The clustering input of this trial (paper §6.3): its 15-D feature points and its
    /// segments, computed by the pipeline with `params_json` (`source = "computed"`) or the
    /// attached annotation's `.` segments (`"reference"`).
    pub fn cluster_input(&self, params_json: &str, source: &str) -> Result<ClusterInput, JsError> {
        let params = params_from_json(params_json)?;
        let source = match source {
            "computed" => SegmentSource::Computed,
            "reference" => SegmentSource::Reference,
            other => return Err(JsError::new(&format!("unknown segment source '{other}' (computed or reference)"))),
        };
        prepare_trial(&self.trial, self.annotation.as_ref(), &HandModel::graspdb14_default(), &params, source)
            .map(|prepared| ClusterInput { prepared })
            .map_err(|e| JsError::new(&format!("{}: {e}", self.trial.name)))
    }
}

/// One trial's clustering input, copied out of the core.
#[wasm_bindgen]
pub struct ClusterInput {
    prepared: PreparedTrial,
}

#[wasm_bindgen]
impl ClusterInput {
    /// Feature points, frame-major `n_frames × 15`, mm (paper §4.1, before stacking).
    pub fn points_mm(&self) -> Vec<f64> {
        self.prepared.points_mm.clone()
    }

    /// Segments, flat half-open pairs `[start_frame, end_frame)`, 0-based, sorted; `2 × n`.
    pub fn segments(&self) -> Vec<u32> {
        self.prepared.segments.iter().flat_map(|s| [s.start_frame as u32, s.end_frame as u32]).collect()
    }
}

/// Splits a set's flat clustering input: `frames[t]` frames of points per trial in
/// `points_mm` (`15` values each), `segment_counts[t]` half-open pairs per trial in `segments`.
fn split_set(points_mm: &[f64], frames: &[u32], segments: &[u32], segment_counts: &[u32]) -> Result<Vec<PreparedTrial>, JsError> {
    use crate::kinematics::features::POINT_DIM;
    if frames.len() != segment_counts.len() {
        return Err(JsError::new(&format!("{} frame counts for {} segment counts", frames.len(), segment_counts.len())));
    }
    let total_frames: usize = frames.iter().map(|&f| f as usize).sum();
    let total_segments: usize = segment_counts.iter().map(|&c| c as usize).sum();
    if total_frames * POINT_DIM != points_mm.len() || 2 * total_segments != segments.len() {
        return Err(JsError::new("the flat clustering input does not match its counts"));
    }
    let (mut p, mut s) = (0, 0);
    Ok(frames
        .iter()
        .zip(segment_counts)
        .map(|(&f, &c)| {
            let pts = points_mm[p..p + f as usize * POINT_DIM].to_vec();
            let segs = segments[2 * s..2 * (s + c as usize)].chunks_exact(2).map(|w| Interval::new(w[0] as usize, w[1] as usize)).collect();
            p += f as usize * POINT_DIM;
            s += c as usize;
            PreparedTrial { points_mm: pts, segments: segs }
        })
        .collect())
}

/// One part of a set's clustering (paper §5.1; `cluster::Partition`): the segment pairs
/// of part `part` of `parts`, evaluated in steps.
#[wasm_bindgen]
pub struct ClusterPartJob {
    job: ClusterJob,
}

#[wasm_bindgen]
impl ClusterPartJob {
    /// The set's trials flat (see the worker): `points_mm` holds `frames[t] × 15` values
    /// (mm) per trial in turn, `segments` holds `segment_counts[t]` half-open pairs per
    /// trial; `offsets` is the stacking, `params_json` the `cluster::ClusterParams`.
    #[wasm_bindgen(constructor)]
    #[allow(clippy::too_many_arguments)]
    pub fn new(points_mm: &[f64], frames: &[u32], segments: &[u32], segment_counts: &[u32], offsets: &[i32], params_json: &str, part: u32, parts: u32) -> Result<ClusterPartJob, JsError> {
        let params = cluster_params_from_json(params_json)?;
        let trials = split_set(points_mm, frames, segments, segment_counts)?;
        let views: Vec<SegmentedTrial> = trials.iter().map(PreparedTrial::view).collect();
        ClusterJob::new_part(&views, offsets, &params, Partition { index: part as usize, count: parts as usize })
            .map(|job| ClusterPartJob { job })
            .map_err(|e| JsError::new(&e.to_string()))
    }

    /// Evaluates at least `max_pairs` more segment pairs (whole segments); true when done.
    pub fn step(&mut self, max_pairs: u32) -> Result<bool, JsError> {
        self.job.step(max_pairs as usize).map_err(|e| JsError::new(&e.to_string()))?;
        Ok(self.job.is_done())
    }

    /// Segment pairs evaluated so far.
    pub fn done(&self) -> f64 {
        self.job.progress().pairs_done as f64
    }

    /// Segment pairs of this part.
    pub fn total(&self) -> f64 {
        self.job.progress().total_pairs as f64
    }

    /// Finishes the part; the job is consumed.
    pub fn finish(self) -> Result<ClusterPartResult, JsError> {
        self.job.finish_part().map(|part| ClusterPartResult { part }).map_err(|e| JsError::new(&e.to_string()))
    }
}

/// What one part found, as flat arrays to send to the merging worker.
#[wasm_bindgen]
pub struct ClusterPartResult {
    part: ClusterPart,
}

/// Values per edge in [`ClusterPartResult::edge_paths`].
const PATH_VALUES: usize = 6;

#[wasm_bindgen]
impl ClusterPartResult {
    /// Edges as segment index pairs `[a, b]` (indices into the set's segments, trials in
    /// turn), sorted; `2 × n_edges`.
    pub fn edge_pairs(&self) -> Vec<u32> {
        self.part.edges.iter().flat_map(|e| [e.a, e.b]).collect()
    }

    /// Segment area coverage per edge (a fraction); `n_edges`.
    pub fn edge_areas(&self) -> Vec<f64> {
        self.part.edges.iter().map(|e| e.area).collect()
    }

    /// Warping path per edge: `[cost, first_row, first_col, last_row, last_col, nodes]`
    /// (cost in mm·frames, local 0-based frames), all NaN for the area criterion;
    /// `6 × n_edges`.
    pub fn edge_paths(&self) -> Vec<f64> {
        self.part
            .edges
            .iter()
            .flat_map(|e| match e.path {
                Some(m) => [m.cost, m.first.0 as f64, m.first.1 as f64, m.last.0 as f64, m.last.1 as f64, m.nodes as f64],
                None => [f64::NAN; PATH_VALUES],
            })
            .collect()
    }

    /// Segment pairs evaluated.
    pub fn pairs_compared(&self) -> f64 {
        self.part.pairs_compared as f64
    }

    /// Cross-trial neighbour pairs of frames found.
    pub fn neighbour_entries(&self) -> f64 {
        self.part.neighbour_entries as f64
    }
}

/// Merges the parts of one set (`cluster::merge_parts`) and scores it (paper Table 3).
/// `segments`/`segment_counts` are the set's segments as given to the parts; the edge
/// arrays are the parts' [`ClusterPartResult`] arrays concatenated (any order);
/// `pairs_compared`, `neighbour_entries` their sums; `classes` one class id per trial.
/// Returns JSON: `segment_cluster`, `trial_segment_start`, `n_segment_clusters`,
/// `sequences`, `trial_cluster`, `n_trial_clusters`, `n_edges`, `pairs_compared`,
/// `neighbour_entries`, `scores` (`measures::SetScores`) and `matrix`
/// (`measures::ClassClusterMatrix`, Fig. 7).
#[wasm_bindgen]
#[allow(clippy::too_many_arguments)]
pub fn cluster_merge(
    segments: &[u32],
    segment_counts: &[u32],
    params_json: &str,
    edge_pairs: &[u32],
    edge_areas: &[f64],
    edge_paths: &[f64],
    pairs_compared: f64,
    neighbour_entries: f64,
    classes: &[u32],
) -> Result<String, JsError> {
    let params = cluster_params_from_json(params_json)?;
    let n_edges = edge_areas.len();
    if edge_pairs.len() != 2 * n_edges || edge_paths.len() != PATH_VALUES * n_edges {
        return Err(JsError::new("the edge arrays do not match"));
    }
    if classes.len() != segment_counts.len() {
        return Err(JsError::new(&format!("{} classes for {} trials", classes.len(), segment_counts.len())));
    }
    let mut trial_segments: Vec<Vec<Interval>> = Vec::new();
    let mut s = 0;
    for &c in segment_counts {
        let end = s + 2 * c as usize;
        let flat = segments.get(s..end).ok_or_else(|| JsError::new("fewer segments than counted"))?;
        trial_segments.push(flat.chunks_exact(2).map(|w| Interval::new(w[0] as usize, w[1] as usize)).collect());
        s = end;
    }
    let edges = (0..n_edges)
        .map(|k| {
            let p = &edge_paths[PATH_VALUES * k..PATH_VALUES * (k + 1)];
            let path = (!p[0].is_nan()).then(|| PathMatch {
                cost: p[0],
                first: (p[1] as usize, p[2] as usize),
                last: (p[3] as usize, p[4] as usize),
                nodes: p[5] as usize,
            });
            SegmentEdge { a: edge_pairs[2 * k], b: edge_pairs[2 * k + 1], area: edge_areas[k], path }
        })
        .collect();
    let part = ClusterPart { edges, pairs_compared: pairs_compared as usize, neighbour_entries: neighbour_entries as usize };
    let views: Vec<&[Interval]> = trial_segments.iter().map(Vec::as_slice).collect();
    let r = merge_parts(&views, &params, vec![part]).map_err(|e| JsError::new(&e.to_string()))?;
    let scores = score_set(&r.trial_cluster, classes).map_err(|e| JsError::new(&e.to_string()))?;
    let matrix = class_cluster_matrix(&r.trial_cluster, classes).map_err(|e| JsError::new(&e.to_string()))?;
    let out = serde_json::json!({
        "segment_cluster": r.segment_cluster,
        "trial_segment_start": r.trial_segment_start,
        "n_segment_clusters": r.n_segment_clusters,
        "sequences": r.sequences,
        "trial_cluster": r.trial_cluster,
        "n_trial_clusters": r.n_trial_clusters,
        "n_edges": r.edges.len(),
        "pairs_compared": r.pairs_compared,
        "neighbour_entries": r.neighbour_entries,
        "scores": scores,
        "matrix": matrix,
    });
    Ok(out.to_string())
}

/// Table 3's mean/total column (`measures::summarise`) of the sets' scores, given as a
/// JSON array of `SetScores` (the `scores` of [`cluster_merge`]); returns the JSON of
/// `measures::Summary`.
#[wasm_bindgen]
pub fn cluster_summary(scores_json: &str) -> Result<String, JsError> {
    let sets: Vec<SetScores> = serde_json::from_str(scores_json).map_err(|e| JsError::new(&format!("set scores: {e}")))?;
    serde_json::to_string(&summarise(&sets)).map_err(|e| JsError::new(&e.to_string()))
}

/// Which trials form which sets (paper §6.3; `cluster::sets::choose_sets`, the selection
/// `handseg cluster` makes): `names` are the trials' file names (their metadata comes from
/// the names; pass them sorted by name, as the command line reads a directory);
/// `choice_json` is `cluster::sets::SetChoice`, every field optional:
/// `{"setup": "all"|"controlled"|"uncontrolled"|"single-action"|"calibration"|"unknown",
/// "subject": n|null, "object": n|null, "excerpt": bool, "grouping": "person"|"one",
/// "class": "object"|"grasp"}` (defaults all, null, null, false, person, object).
/// Returns JSON `{"sets": [{"subject": n|null, "members": [indices into names],
/// "classes": [class per member]}, …], "left": n}`: sets by person ascending (one set with
/// `subject` null for `"one"`), members in the order given; `left` counts the trials that
/// passed the filters but have no person or no class.
#[wasm_bindgen]
pub fn choose_cluster_sets_json(names: Vec<String>, choice_json: &str) -> Result<String, JsError> {
    use crate::cluster::sets::{choose_sets, SetChoice};
    use crate::io::graspdb14::{parse_file_name, TrialMeta};
    let choice: SetChoice = serde_json::from_str(choice_json).map_err(|e| JsError::new(&format!("set choice: {e}")))?;
    let metas: Vec<TrialMeta> = names.iter().map(|n| parse_file_name(n)).collect();
    let refs: Vec<&TrialMeta> = metas.iter().collect();
    serde_json::to_string(&choose_sets(&refs, &choice)).map_err(|e| JsError::new(&e.to_string()))
}
