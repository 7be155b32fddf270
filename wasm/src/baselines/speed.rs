//! A plain speed-threshold segmentation, the simplest baseline for paper §6.2: the hand is
//! *still* (a rest or a grasp segment) where its smoothed fingertip speed is below a
//! threshold and *moving* (a transition) elsewhere; cuts fall where the two switch.
//!
//! Speed: the paper's feature points (thumb tip and the four DIP joints relative to the
//! wrist, §4.1) from the database's forward kinematics ([`crate::kinematics::hand_model`]); per frame
//! the mean over the five points of their displacement from the previous frame, times
//! the sample rate — frame-based like the paper's segmentation, so the recorder's coarse
//! clock (15/16/31/32 ms steps) does not jitter the speed. Then a centred moving average.
//!
//! Decisions (all parameters of [`SpeedParams`]): smoothing over 9 frames (0.15 s),
//! threshold 30 mm/s (the real annotated trial's rests and grasp stay below it, its reach
//! and retract peaks reach 200–300 mm/s), still runs shorter than 8 frames count as
//! moving and moving runs shorter than 4 frames as still (so a single noisy frame does not
//! cut). The first and last run are kept whatever their length.
use crate::base::interval::Interval;
use crate::base::smooth::smooth;
use crate::kinematics::features::{self, POINT_DIM};
use crate::kinematics::hand_model::{self, HandModel, WristMode, FEATURE_JOINTS, N_JOINTS, ROOT};
use crate::segmentation::method::{MethodInput, MethodOutput, Needs, SegmentMethod};
use serde::{Deserialize, Serialize};

/// Parameters of the speed-threshold baseline (serde: every field defaulted; the wrist
/// mode is not serialised — the pipeline takes it from its own parameters).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct SpeedParams {
    /// Centred moving-average window of the speed, frames (1 = no smoothing).
    pub smooth_frames: usize,
    /// Speeds below this are still, mm/s.
    pub threshold_mm_s: f64,
    /// Still runs shorter than this count as moving, frames.
    pub min_still_frames: usize,
    /// Moving runs shorter than this count as still, frames.
    pub min_moving_frames: usize,
    /// Wrist rotations applied in the forward kinematics or not.
    #[serde(skip)]
    pub wrist: WristMode,
}

impl Default for SpeedParams {
    /// 9-frame smoothing, 30 mm/s, still ≥ 8 frames, moving ≥ 4 frames, full wrist.
    fn default() -> SpeedParams {
        SpeedParams { smooth_frames: 9, threshold_mm_s: 30.0, min_still_frames: 8, min_moving_frames: 4, wrist: WristMode::Full }
    }
}

/// Mean speed of the five feature points (paper §4.1) per frame, mm/s, unsmoothed:
/// `angles_rad` frame-major `n_frames × 23` (rad), `rate_hz` the sample rate. Frame 0 gets
/// frame 1's speed (0 for a one-frame trial).
pub fn feature_speed_mm_s(model: &HandModel, angles_rad: &[f64], rate_hz: f64, wrist: WristMode) -> Vec<f64> {
    let pos = hand_model::trial_joint_positions_mm(model, angles_rad, wrist);
    // The joint count and the feature joints are the model's own: this cannot fail.
    let points = features::points_from_joints(&pos, N_JOINTS, &FEATURE_JOINTS, ROOT).unwrap_or_default();
    points_speed_mm_s(&points, rate_hz)
}

/// The same speed from the per-frame 15-D points of the pipeline (frame-major
/// `n_frames × 15`, mm, relative to the wrist): per frame the mean over the five points of
/// their displacement from the previous frame, times `rate_hz`. Frame 0 gets frame 1's
/// speed (0 for a one-frame trial).
pub fn points_speed_mm_s(points_mm: &[f64], rate_hz: f64) -> Vec<f64> {
    let frames: Vec<&[f64]> = points_mm.chunks_exact(POINT_DIM).collect();
    let mut speed = vec![0.0; frames.len()];
    for i in 1..frames.len() {
        let mut s = 0.0;
        for k in 0..5 {
            let d: f64 = (0..3).map(|a| (frames[i][3 * k + a] - frames[i - 1][3 * k + a]).powi(2)).sum();
            s += d.sqrt();
        }
        speed[i] = s / 5.0 * rate_hz;
    }
    if speed.len() > 1 {
        speed[0] = speed[1];
    }
    speed
}

/// Runs of equal state: `(still, start, end)` half-open.
fn runs(still: &[bool]) -> Vec<(bool, usize, usize)> {
    let mut out: Vec<(bool, usize, usize)> = Vec::new();
    for (i, &s) in still.iter().enumerate() {
        match out.last_mut() {
            Some(r) if r.0 == s => r.2 = i + 1,
            _ => out.push((s, i, i + 1)),
        }
    }
    out
}

/// Still segments (rests and grasps) of a smoothed speed curve (mm/s per frame), sorted,
/// half-open; the gaps between them are the transitions.
pub fn still_segments(smoothed_mm_s: &[f64], p: &SpeedParams) -> Vec<Interval> {
    let mut still: Vec<bool> = smoothed_mm_s.iter().map(|&v| v < p.threshold_mm_s).collect();
    // Short moving runs become still first (noise), then short still runs become moving.
    for (want, min) in [(false, p.min_moving_frames), (true, p.min_still_frames)] {
        let r = runs(&still);
        let last = r.len().saturating_sub(1);
        for (k, &(s, a, b)) in r.iter().enumerate() {
            if s == want && b - a < min && k != 0 && k != last {
                still[a..b].iter_mut().for_each(|x| *x = !want);
            }
        }
    }
    runs(&still).into_iter().filter(|r| r.0).map(|(_, a, b)| Interval::new(a, b)).collect()
}

/// The baseline on one trial: still segments from `angles_rad` (frame-major
/// `n_frames × 23`, rad) sampled at `rate_hz`.
pub fn segment_by_speed(model: &HandModel, angles_rad: &[f64], rate_hz: f64, p: &SpeedParams) -> Vec<Interval> {
    let speed = feature_speed_mm_s(model, angles_rad, rate_hz, p.wrist);
    still_segments(&smooth(&speed, p.smooth_frames), p)
}

/// The speed threshold as a pipeline method: on the per-frame points alone.
impl SegmentMethod for SpeedParams {
    /// The smoothed mean feature-point speed per frame, mm/s, `n_frames` values.
    type Trace = Vec<f64>;

    fn needs(&self) -> Needs {
        Needs::Points
    }

    fn segment(&self, input: &MethodInput<'_>) -> MethodOutput<Vec<f64>> {
        let smoothed = smooth(&points_speed_mm_s(input.points_mm, input.rate_hz), self.smooth_frames);
        MethodOutput { segments: still_segments(&smoothed, self), trace: smoothed }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn still_runs_become_segments_and_short_blips_are_ignored() {
        let p = SpeedParams { min_still_frames: 3, min_moving_frames: 2, ..SpeedParams::default() };
        let mut v = vec![0.0; 10];
        v.extend(vec![100.0; 10]);
        v.extend(vec![0.0; 10]);
        v[25] = 100.0; // one-frame blip inside the second rest
        v.extend(vec![100.0; 5]);
        v.extend([0.0, 0.0]); // too short a pause inside motion …
        v.extend(vec![100.0; 5]);
        v.extend(vec![0.0; 6]);
        let s = still_segments(&v, &p);
        assert_eq!(s, vec![Interval::new(0, 10), Interval::new(20, 30), Interval::new(42, 48)]);
    }

    #[test]
    fn a_still_hand_has_no_speed_and_a_closing_hand_has_some() {
        let model = HandModel::graspdb14_default();
        let mut frames = vec![0.0; 23 * 60];
        for i in 30..60 {
            frames[i * 23 + 9] = -0.05 * (i - 29) as f64; // middle PIP closes 0.05 rad/frame
        }
        let v = feature_speed_mm_s(&model, &frames, 60.0, WristMode::Full);
        assert!(v[..30].iter().all(|&x| x == 0.0));
        // The middle DIP joint sits 28 mm from the PIP: 0.05 rad/frame ≈ 1.4 mm per frame,
        // ≈ 84 mm/s for that point, a fifth of it on average over five points.
        assert!((v[40] - 84.0 / 5.0).abs() < 2.0, "{}", v[40]);
        let seg = segment_by_speed(&model, &frames, 60.0, &SpeedParams { threshold_mm_s: 10.0, ..SpeedParams::default() });
        assert_eq!(seg.first().map(|s| s.start_frame), Some(0));
        assert!(seg[0].end_frame >= 26 && seg[0].end_frame <= 31, "{seg:?}");
    }
}
