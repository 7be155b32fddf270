//! The analysis views (web/src/wasm/core.ts `scoreSegments`, `CoreSweep`): segments of any
//! method, the paper §6.2 measures against any reference, their pooling into paper
//! Table 2's mean ± population std, and the parameter sweep of paper §6.1 in steps.
use super::params_from_json;
use super::trial::TrialHandle;
use crate::io::graspdb14::{self, Annotation};
use crate::kinematics::hand_model::HandModel;
use wasm_bindgen::prelude::*;

#[wasm_bindgen]
impl TrialHandle {
    /// Segments this trial at once with `params_json` (any `pipeline::Method`): the
    /// segments as flat half-open pairs `[start_frame, end_frame, …]`, 0-based, sorted
    /// (`2 × segments` values) — what `handseg evaluate` scores.
    pub fn segments_flat(&self, params_json: &str) -> Result<Vec<u32>, JsError> {
        let params = params_from_json(params_json)?;
        let model = HandModel::graspdb14_default();
        crate::pipeline::segment_trial(&self.trial, &model, &params)
            .map(|s| s.segments_flat())
            .map_err(|e| JsError::new(&format!("{}: {e}", self.trial.name)))
    }
}

/// Half-open intervals from flat `[start, end, …]` pairs, checked against `n_frames`.
fn intervals_from_flat(what: &str, flat: &[u32], n_frames: usize) -> Result<Vec<crate::base::interval::Interval>, JsError> {
    if flat.len() % 2 != 0 {
        return Err(JsError::new(&format!("{what}: {} values are not whole [start, end) pairs", flat.len())));
    }
    flat.chunks_exact(2)
        .map(|p| {
            let (s, e) = (p[0] as usize, p[1] as usize);
            if s < e && e <= n_frames {
                Ok(crate::base::interval::Interval::new(s, e))
            } else {
                Err(JsError::new(&format!("{what}: interval [{s}, {e}) is empty or outside the {n_frames} frames")))
            }
        })
        .collect()
}

/// The paper §6.2 measures (`metrics::score_trial`) of computed segments against a
/// reference annotation of a trial of `n_frames` frames, in both readings of the overlap
/// union ratio. `reference_frames`: flat half-open 0-based pairs, one per label in
/// `reference_labels` (only labels starting with `.` — rests, grasps — are segments, as
/// `graspdb14::reference_segments` takes them); `computed_frames`: flat segment pairs.
/// Returns JSON `{"best_iou": TrialScores, "literal": TrialScores}` (`overlap_union` per
/// reference interval, `cut_localisation_frames` per reference cut, `number_of_cuts`,
/// `reference_number_of_cuts`).
#[wasm_bindgen]
pub fn score_segments_json(reference_frames: Vec<u32>, reference_labels: Vec<String>, computed_frames: Vec<u32>, n_frames: u32) -> Result<String, JsError> {
    use crate::base::cuts::OverlapReading;
    use crate::evaluation::measures::score_trial;
    let n = n_frames as usize;
    let all = intervals_from_flat("reference", &reference_frames, n)?;
    if all.len() != reference_labels.len() {
        return Err(JsError::new(&format!("reference: {} intervals but {} labels", all.len(), reference_labels.len())));
    }
    let reference: Vec<_> = all.into_iter().zip(&reference_labels).filter(|(_, l)| l.starts_with('.')).map(|(iv, _)| iv).collect();
    let computed = intervals_from_flat("segments", &computed_frames, n)?;
    let v = serde_json::json!({
        "best_iou": score_trial(&reference, &computed, n, OverlapReading::BestIou),
        "literal": score_trial(&reference, &computed, n, OverlapReading::LargestSegment),
    });
    Ok(v.to_string())
}

/// The parameter sweep of paper §6.1 / Fig. 3 in steps (`sweep::SweepJob`): push the
/// annotated trials, step until done (one trial at one radius per step), read the cells.
#[wasm_bindgen]
pub struct SweepRun {
    job: crate::evaluation::sweep::SweepJob,
}

#[wasm_bindgen]
impl SweepRun {
    /// A sweep around `params_json` (method, offsets, wrist…) over radius constants
    /// `radii_mm` (R, mm) × ignorebands `ignorebands_frames` (B, frames) × reprojection
    /// `reproject` (0 = off, 1 = on, in that order of the cells).
    #[wasm_bindgen(constructor)]
    pub fn new(params_json: &str, radii_mm: Vec<f64>, ignorebands_frames: Vec<u32>, reproject: Vec<u8>) -> Result<SweepRun, JsError> {
        let base = params_from_json(params_json)?;
        let grid = crate::evaluation::sweep::SweepGrid {
            radii_mm,
            ignorebands_frames: ignorebands_frames.into_iter().map(|b| b as usize).collect(),
            reproject: reproject.into_iter().map(|r| r != 0).collect(),
        };
        crate::evaluation::sweep::SweepJob::new(&base, grid).map(|job| SweepRun { job }).map_err(|e| JsError::new(&format!("sweep: {e}")))
    }

    /// Queues an annotated trial: GraspDB14 trial text and its reference annotation as
    /// flat half-open 0-based pairs `reference_frames`, one per label in
    /// `reference_labels` (as [`score_segments_json`] takes them). Errors name the file,
    /// line and problem.
    pub fn push_trial(&mut self, name: &str, text: &str, reference_frames: Vec<u32>, reference_labels: Vec<String>) -> Result<(), JsError> {
        let trial = graspdb14::parse_trial(name, text).map_err(|e| JsError::new(&e.to_string()))?;
        let intervals = intervals_from_flat(name, &reference_frames, trial.n_frames())?;
        if intervals.len() != reference_labels.len() {
            return Err(JsError::new(&format!("{name}: {} reference intervals but {} labels", intervals.len(), reference_labels.len())));
        }
        let annotation = Annotation {
            intervals: intervals
                .into_iter()
                .zip(reference_labels)
                .map(|(iv, label)| graspdb14::AnnotatedInterval { start_frame: iv.start_frame, end_frame: iv.end_frame, label })
                .collect(),
        };
        self.job.push_trial(trial, annotation).map_err(|e| JsError::new(&format!("{name}: {e}")))
    }

    /// Runs one trial at one radius; true when nothing is left queued.
    pub fn step(&mut self) -> Result<bool, JsError> {
        self.job.step().map_err(|e| JsError::new(&format!("sweep: {e}")))
    }

    /// `[units done, units queued]` (a unit: one trial at one radius).
    pub fn progress(&self) -> Vec<f64> {
        let (d, t) = self.job.progress();
        vec![d as f64, t as f64]
    }

    /// Trials finished.
    pub fn trials_done(&self) -> u32 {
        self.job.trials_done() as u32
    }

    /// JSON `[{"radius", "ignoreband", "reproject", "overlap_union", "cut_localisation",
    /// "number_of_cuts"}, …]`: means over the finished trials (as `handseg sweep --json`),
    /// cells ordered reprojection, then radius, then ignoreband.
    pub fn cells_json(&self) -> String {
        serde_json::to_string(&self.job.cells()).unwrap_or_else(|_| "[]".into())
    }
}

/// Paper Table 2's pooling (`evaluation::measures::table2_row`) of trials' measures as
/// [`score_segments_json`] returns them: `scores_json` is a JSON array of
/// `{"best_iou": TrialScores, "literal": TrialScores}`, one per trial, in the order to pool.
/// Returns JSON `{"trials": n, "overlap_union": {"mean", "std"}, "overlap_union_literal":
/// {…}, "cut_localisation": {…}, "number_of_cuts": {…}}`: mean ± population std over all
/// reference intervals (overlap union, both readings), all reference cuts (cut
/// localisation, frames) and all trials (number of cuts); all 0 for no trials.
#[wasm_bindgen]
pub fn table2_row_json(scores_json: &str) -> Result<String, JsError> {
    use crate::evaluation::measures::{table2_row, BothReadings};
    let trials: Vec<BothReadings> = serde_json::from_str(scores_json).map_err(|e| JsError::new(&format!("trial scores: {e}")))?;
    serde_json::to_string(&table2_row(&trials)).map_err(|e| JsError::new(&e.to_string()))
}

/// Mean and population standard deviation of `values` (`evaluation::measures::MeanStd`, the
/// pooling of paper Table 2): `[mean, std]`, both 0 for no values.
#[wasm_bindgen]
pub fn mean_std(values: Vec<f64>) -> Vec<f64> {
    let m = crate::evaluation::measures::MeanStd::of(&values);
    vec![m.mean, m.std]
}
