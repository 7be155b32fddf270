//! Trials and their annotations for the browser (web/src/wasm/core.ts `CoreTrial`,
//! `parseAnnotation`, `importAnnotations`, `exportAnnotations`): one parsed GraspDB14 trial
//! held on the Rust side ([`TrialHandle`]), the skeleton the 3D view draws (paper §4.1,
//! Fig. 4), and annotation sets in every format (docs/formats.md). Annotation sets cross as
//! `handseg-annotations/1` JSON (frames 1-based inclusive), one shape for every format.
use crate::io::graspdb14::{self, AngleUnits, Annotation, Setup, Trial};
use crate::kinematics::hand_model::{self, HandModel, WristMode as CoreWristMode, FEATURE_JOINTS, JOINT_NAMES};
use wasm_bindgen::prelude::*;

/// Whether the wrist rotations are applied when computing joint positions (docs/method.md §2).
#[wasm_bindgen]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum WristMode {
    /// Wrist flexion and abduction applied (the default).
    Full = 0,
    /// Wrist rotations skipped: the hand's root stays fixed.
    FixedRoot = 1,
}

impl From<WristMode> for CoreWristMode {
    fn from(m: WristMode) -> CoreWristMode {
        match m {
            WristMode::Full => CoreWristMode::Full,
            WristMode::FixedRoot => CoreWristMode::FixedRoot,
        }
    }
}

/// Joint names in skeleton order (`root`, `th-tmc`, …, `lf-tip`), one per joint.
#[wasm_bindgen]
pub fn joint_names() -> Vec<String> {
    JOINT_NAMES.iter().map(|s| s.to_string()).collect()
}

/// Parent joint index per joint of the default GraspDB14 skeleton, −1 for the root;
/// one per joint. Draw a bone from every joint to its parent.
#[wasm_bindgen]
pub fn skeleton_parents() -> Vec<i32> {
    HandModel::graspdb14_default()
        .parents()
        .iter()
        .map(|p| p.map_or(-1, |i| i as i32))
        .collect()
}

/// The five feature joints (th-tip, if-dip, mf-dip, rf-dip, lf-dip; paper §4.1), as joint
/// indices.
#[wasm_bindgen]
pub fn feature_joints() -> Vec<u32> {
    FEATURE_JOINTS.iter().map(|&j| j as u32).collect()
}

/// One GraspDB14 trial held on the Rust side, with its reference annotation if one was
/// set. Free it with `free()` when done.
#[wasm_bindgen]
pub struct TrialHandle {
    pub(super) trial: Trial,
    pub(super) annotation: Option<Annotation>,
}

#[wasm_bindgen]
impl TrialHandle {
    /// Parses GraspDB14 trial text; `name` is the file name (it carries the metadata).
    /// Errors name the file, the 1-based line and the problem.
    pub fn parse(name: &str, text: &str) -> Result<TrialHandle, JsError> {
        let trial = graspdb14::parse_trial(name, text).map_err(|e| JsError::new(&e.to_string()))?;
        Ok(TrialHandle { trial, annotation: None })
    }

    /// The file name as given to [`TrialHandle::parse`].
    pub fn name(&self) -> String {
        self.trial.name.clone()
    }

    /// Number of frames.
    pub fn n_frames(&self) -> u32 {
        self.trial.n_frames() as u32
    }

    /// Estimated sample rate (median timestamp step), Hz.
    pub fn rate_hz(&self) -> f64 {
        self.trial.rate_hz
    }

    /// Time of the last frame after the first, seconds.
    pub fn duration_s(&self) -> f64 {
        self.trial.time_s.last().copied().unwrap_or(0.0)
    }

    /// Number of dropped samples (timestamp gaps of about 1.5 nominal steps or more).
    pub fn dropped_samples(&self) -> u32 {
        self.trial.dropped_samples as u32
    }

    /// True when the file holds raw sensor counts instead of radians.
    pub fn raw_counts(&self) -> bool {
        matches!(self.trial.units, AngleUnits::RawCounts)
    }

    /// Set-up from the file name: `controlled` (ex03), `uncontrolled` (ex01),
    /// `single-action` (ex02), `calibration` or `unknown`.
    pub fn setup(&self) -> String {
        match self.trial.meta.setup {
            Setup::Controlled => "controlled",
            Setup::Uncontrolled => "uncontrolled",
            Setup::SingleAction => "single-action",
            Setup::Calibration => "calibration",
            Setup::Unknown => "unknown",
        }
        .to_string()
    }

    /// GraspDB14 object id (1…16), if the name has one.
    pub fn object_id(&self) -> Option<u32> {
        self.trial.meta.object_id
    }

    /// Object name for [`TrialHandle::object_id`].
    pub fn object_name(&self) -> Option<String> {
        self.trial.meta.object_name.clone()
    }

    /// Feix taxonomy grasp id (controlled transport only).
    pub fn grasp_id(&self) -> Option<u32> {
        self.trial.meta.grasp_id
    }

    /// Feix grasp name for [`TrialHandle::grasp_id`].
    pub fn grasp_name(&self) -> Option<String> {
        self.trial.meta.grasp_name.clone()
    }

    /// Subject number (`suNN`).
    pub fn subject(&self) -> Option<u32> {
        self.trial.meta.subject
    }

    /// Trial number.
    pub fn trial_number(&self) -> Option<u32> {
        self.trial.meta.trial
    }

    /// Timestamps: `n_frames` values, seconds since the first frame.
    pub fn time_s(&self) -> Vec<f64> {
        self.trial.time_s.clone()
    }

    /// Joint positions of every frame from the default GraspDB14 skeleton (docs/method.md §2):
    /// frame-major `[frame][joint][xyz]`, `n_frames * joint_names().length * 3` values, mm, in the
    /// root (wrist) frame. These are the positions the segmentation's features use.
    pub fn joint_positions_mm(&self, mode: WristMode) -> Vec<f32> {
        let model = HandModel::graspdb14_default();
        hand_model::trial_joint_positions_mm(&model, &self.trial.angles_rad, mode.into())
            .into_iter()
            .map(|v| v as f32)
            .collect()
    }

    /// Parses and attaches a GraspDB14 `_annot.txt` (checked against this trial's frame
    /// count), replacing any earlier one, and returns its intervals. Errors name the file,
    /// line and problem.
    pub fn set_annotation(&mut self, name: &str, text: &str) -> Result<AnnotationIntervals, JsError> {
        let a = graspdb14::parse_annotation(name, text, Some(self.trial.n_frames()))
            .map_err(|e| JsError::new(&e.to_string()))?;
        let out = AnnotationIntervals::from(&a);
        self.annotation = Some(a);
        Ok(out)
    }
}

/// The intervals of a reference annotation, copied out of the core.
#[wasm_bindgen]
pub struct AnnotationIntervals {
    frames: Vec<u32>,
    labels: Vec<String>,
}

impl From<&Annotation> for AnnotationIntervals {
    fn from(a: &Annotation) -> AnnotationIntervals {
        AnnotationIntervals {
            frames: a.intervals.iter().flat_map(|iv| [iv.start_frame as u32, iv.end_frame as u32]).collect(),
            labels: a.intervals.iter().map(|iv| iv.label.clone()).collect(),
        }
    }
}

#[wasm_bindgen]
impl AnnotationIntervals {
    /// Flat half-open pairs `[start_frame, end_frame)`, 0-based, `2 * n` values in file order.
    pub fn frames(&self) -> Vec<u32> {
        self.frames.clone()
    }

    /// One label per interval of [`AnnotationIntervals::frames`] (`.rest`, `reach-…`, `.grasp`, …).
    pub fn labels(&self) -> Vec<String> {
        self.labels.clone()
    }
}

/// Parses a GraspDB14 `_annot.txt` (1-based inclusive in the file) for a trial of
/// `n_frames` frames. Errors name the file, line and problem (out of range, overlapping…).
#[wasm_bindgen]
pub fn parse_annotation(name: &str, text: &str, n_frames: u32) -> Result<AnnotationIntervals, JsError> {
    graspdb14::parse_annotation(name, text, Some(n_frames as usize))
        .map(|a| AnnotationIntervals::from(&a))
        .map_err(|e| JsError::new(&e.to_string()))
}

fn annotation_format(name: &str, format: &str) -> Result<crate::io::annotation_io::Format, JsError> {
    use crate::io::annotation_io::Format;
    let f = if format.is_empty() { Format::from_file_name(name) } else { Format::parse(format) };
    f.ok_or_else(|| JsError::new(&format!("{name}: unknown annotation format '{format}' (graspdb14, json, csv or eaf; or name the file .txt, .json, .csv, .eaf)")))
}

/// Reads the annotation file `name` in `format` (`graspdb14`, `json`, `csv`, `eaf`, or
/// empty: guessed from the name) and returns it as `handseg-annotations/1` JSON.
/// `default_rate_hz` applies where the file carries no rate; `n_frames` (0 = unknown) checks
/// a GraspDB14 file's intervals against its trial's length. Errors are `file:line: message`.
#[wasm_bindgen]
pub fn import_annotations(name: &str, text: &str, format: &str, default_rate_hz: f64, n_frames: u32) -> Result<String, JsError> {
    use crate::io::annotation_io::{import, write_json, Format};
    let format = annotation_format(name, format)?;
    if format == Format::GraspDb14 && n_frames > 0 {
        graspdb14::parse_annotation(name, text, Some(n_frames as usize)).map_err(|e| JsError::new(&e.to_string()))?;
    }
    let trials = import(name, text, format, default_rate_hz).map_err(|e| JsError::new(&e.to_string()))?;
    Ok(write_json(&trials))
}

/// Writes the annotation sets given as `handseg-annotations/1` JSON in `format`
/// (`graspdb14`: one trial with one set; `eaf`: one trial; `json`, `csv`: any number).
#[wasm_bindgen]
pub fn export_annotations(json: &str, format: &str) -> Result<String, JsError> {
    use crate::io::annotation_io::{export, read_json};
    let format = annotation_format("export", format)?;
    let trials = read_json("export", json).map_err(|e| JsError::new(&e.to_string()))?;
    export(&trials, format).map_err(|e| JsError::new(&e))
}
