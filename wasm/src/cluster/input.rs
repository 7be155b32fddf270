//! From GraspDB14 trials to a clustering input (paper §6.3): each trial's feature points
//! and segments through [`crate::pipeline`] (or from its reference annotation). Which
//! trials form which sets is [`super::sets`].
use crate::base::interval::Interval;
use crate::io::graspdb14::reference_segments;
use crate::io::graspdb14::{Annotation, Trial};
use crate::kinematics::hand_model::HandModel;
use crate::pipeline::{segment_points, trial_points_mm, Params, PipelineError};
use serde::{Deserialize, Serialize};

/// Where a trial's segments come from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SegmentSource {
    /// The pipeline's segmentation with the given [`Params`] (paper §4).
    #[default]
    Computed,
    /// The reference annotation's segments (labels starting with `.`).
    Reference,
}

/// One trial ready for [`super::ClusterJob`]: 15-D points and segments.
#[derive(Clone, Debug, PartialEq)]
pub struct PreparedTrial {
    /// Frame-major `n_frames × 15` feature points, mm (paper §4.1; the job stacks them).
    pub points_mm: Vec<f64>,
    /// Segments (rests and grasps), half-open, sorted.
    pub segments: Vec<Interval>,
}

impl PreparedTrial {
    /// The borrowed view the clustering takes.
    pub fn view(&self) -> super::SegmentedTrial<'_> {
        super::SegmentedTrial { points_mm: &self.points_mm, segments: &self.segments }
    }
}

/// Feature points (hand model, paper §4.1) and segments of one trial, the segments
/// computed by the pipeline or read from `annotation`. Cluster with `params.offsets()`.
pub fn prepare_trial(
    trial: &Trial,
    annotation: Option<&Annotation>,
    model: &HandModel,
    params: &Params,
    source: SegmentSource,
) -> Result<PreparedTrial, PipelineError> {
    let points = trial_points_mm(trial, model, params.wrist)?;
    let segments = match source {
        SegmentSource::Computed => segment_points(&points, params)?.segments().to_vec(),
        SegmentSource::Reference => match annotation {
            Some(a) => reference_segments(a),
            None => return Err(PipelineError::Trial(format!("{}: no reference annotation", trial.name))),
        },
    };
    Ok(PreparedTrial { points_mm: points, segments })
}
