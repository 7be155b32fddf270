//! A trial segmented by the pipeline and scored against its annotation (paper §6.2), and
//! the pooled mean ± std over trials (paper Table 2): what `handseg evaluate` prints.
use crate::base::interval::Interval;
use crate::evaluation::measures::{self, Summary, TrialScores};
use crate::io::graspdb14::{reference_segments, Annotation, Trial};
use crate::kinematics::hand_model::HandModel;
use crate::pipeline::{segment_trial, Params, PipelineError};
use serde::{Deserialize, Serialize};

/// One evaluated trial.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TrialEvaluation {
    /// Trial name.
    pub name: String,
    /// Number of frames.
    pub frames: usize,
    /// Computed segments (half-open, 0-based).
    pub segments: Vec<Interval>,
    /// The measures against the annotation.
    pub scores: TrialScores,
}

/// Segments a trial and scores it against its annotation (paper §6.2).
pub fn evaluate_trial(trial: &Trial, annotation: &Annotation, model: &HandModel, params: &Params) -> Result<TrialEvaluation, PipelineError> {
    let seg = segment_trial(trial, model, params)?;
    let reference = reference_segments(annotation);
    let scores = measures::score_trial(&reference, seg.segments(), seg.n_frames(), params.overlap_reading);
    Ok(TrialEvaluation { name: trial.name.clone(), frames: seg.n_frames(), segments: seg.segments().to_vec(), scores })
}

/// Mean ± std of the measures over evaluated trials (paper Table 2).
pub fn summarise(trials: &[TrialEvaluation]) -> Summary {
    let scores: Vec<TrialScores> = trials.iter().map(|t| t.scores.clone()).collect();
    measures::summarise(&scores)
}

