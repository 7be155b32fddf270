//! A trial segmented by the pipeline and scored against its annotation (paper §6.2), and
//! the pooled mean ± std over trials (paper Table 2): what `handseg evaluate` prints.
use crate::base::interval::Interval;
use crate::evaluation::measures::{self, MeanStd, Summary, TrialScores};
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
    /// The trial's sample rate, Hz (60 where its file gives none): frames of the measures
    /// read as time at this rate.
    pub rate_hz: f64,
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
    let rate_hz = if trial.rate_hz > 0.0 { trial.rate_hz } else { 60.0 };
    Ok(TrialEvaluation { name: trial.name.clone(), frames: seg.n_frames(), rate_hz, segments: seg.segments().to_vec(), scores })
}

impl TrialEvaluation {
    /// Cut localisation per reference cut in milliseconds (frames at the trial's rate), so
    /// trials at different rates compare in time.
    pub fn cut_localisation_ms(&self) -> Vec<f64> {
        self.scores.cut_localisation_frames.iter().map(|f| f * 1000.0 / self.rate_hz).collect()
    }
}

/// Cut localisation in milliseconds, pooled over every reference cut of `trials` as
/// [`summarise`] pools the frames.
pub fn cut_localisation_ms(trials: &[TrialEvaluation]) -> MeanStd {
    let ms: Vec<f64> = trials.iter().flat_map(|t| t.cut_localisation_ms()).collect();
    MeanStd::of(&ms)
}

/// Mean ± std of the measures over evaluated trials (paper Table 2).
pub fn summarise(trials: &[TrialEvaluation]) -> Summary {
    let scores: Vec<TrialScores> = trials.iter().map(|t| t.scores.clone()).collect();
    measures::summarise(&scores)
}

