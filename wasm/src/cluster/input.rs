//! From GraspDB14 trials to a clustering input (paper §6.3): each trial's stacked features
//! and segments through [`crate::pipeline`], its class from the file name, and the sets
//! (one per person).
use crate::io::graspdb14::{Annotation, TrialMeta};
use crate::io::graspdb14::Trial;
use crate::kinematics::hand_model::HandModel;
use crate::base::interval::Interval;
use crate::io::graspdb14::reference_segments;
use crate::pipeline::{segment_points, trial_points_mm, Params, PipelineError};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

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

/// What a trial's class is (paper §6.3: "each class in this section represents an object").
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ClassKey {
    /// The GraspDB14 object id (the paper's classes).
    #[default]
    Object,
    /// The Feix grasp id (controlled transport only).
    Grasp,
}

impl ClassKey {
    /// The class of a trial, `None` when its name does not carry one.
    pub fn class_of(self, meta: &TrialMeta) -> Option<u32> {
        match self {
            ClassKey::Object => meta.object_id,
            ClassKey::Grasp => meta.grasp_id,
        }
    }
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

/// The trials (indices into `metas`) of each set, keyed by subject (paper §6.3: "divided
/// into ten sets based on the test person"); trials without a subject are left out.
pub fn sets_by_subject(metas: &[&TrialMeta]) -> BTreeMap<u32, Vec<usize>> {
    let mut sets: BTreeMap<u32, Vec<usize>> = BTreeMap::new();
    for (t, m) in metas.iter().enumerate() {
        if let Some(s) = m.subject {
            sets.entry(s).or_default().push(t);
        }
    }
    sets
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::io::graspdb14::parse_file_name;

    #[test]
    fn classes_and_sets_from_file_names() {
        let names = [
            "01_11_ex03-rad-004-grasp-su04.txt",
            "03_01_ex03-rad-001-grasp-su02.txt",
            "01_28_ex03-rad-002-grasp-su04.txt",
            "00_calib-rad-su01.txt",
        ];
        let metas: Vec<TrialMeta> = names.iter().map(|n| parse_file_name(n)).collect();
        assert_eq!(ClassKey::Object.class_of(&metas[0]), Some(1));
        assert_eq!(ClassKey::Grasp.class_of(&metas[0]), Some(11));
        assert_eq!(ClassKey::Object.class_of(&metas[3]), None);
        let refs: Vec<&TrialMeta> = metas.iter().collect();
        let sets = sets_by_subject(&refs);
        assert_eq!(sets.into_iter().collect::<Vec<_>>(), vec![(1, vec![3]), (2, vec![1]), (4, vec![0, 2])]);
    }
}
