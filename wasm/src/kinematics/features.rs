//! Feature vectors (paper §4.1, docs/method.md §2): per frame the positions of the thumb tip
//! and the four DIP joints minus the wrist (root) position, in mm — 15 numbers — then
//! stacked in time, `[f(i+o_1), …, f(i+o_k)]` for the offsets `o` (default −6, −1, 0, 1, 6,
//! giving N = 75 dimensions).
//!
//! Decision (docs/method.md §2, "clamp the index"): at the trial borders the frame index
//! `i + o` is clamped to `[0, n_frames − 1]`, so the first frames repeat frame 0 in their
//! past slots and the last frames repeat the last frame in their future slots. This keeps
//! one feature vector per frame (no frame is dropped) and treats the motion as resting
//! before its first and after its last frame, which matches GraspDB14 trials (the hand lies
//! flat on the table at both ends).
use std::fmt;

/// Dimension of one frame's feature point: 5 joints × 3 coordinates (mm).
pub const POINT_DIM: usize = 15;

/// The paper's stacking offsets in frames (paper §6.2): `[f(i−6), f(i−1), f(i), f(i+1), f(i+6)]`.
pub const DEFAULT_OFFSETS: [i32; 5] = [-6, -1, 0, 1, 6];

/// A feature-building input that does not fit.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct FeatureError(pub String);

impl fmt::Display for FeatureError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "features: {}", self.0)
    }
}

impl std::error::Error for FeatureError {}

/// Per-frame 15-D feature points (paper §4.1) from joint positions.
///
/// `joint_positions_mm`: frame-major `n_frames × n_joints × 3`, mm. `joints`: the 5 joint
/// indices to take (th-tip, if-dip, mf-dip, rf-dip, lf-dip: `hand_model::FEATURE_JOINTS`),
/// `root`: the wrist joint index (0). Returns frame-major `n_frames × 15`, mm, each point
/// relative to the root of its frame.
pub fn points_from_joints(joint_positions_mm: &[f64], n_joints: usize, joints: &[usize; 5], root: usize) -> Result<Vec<f64>, FeatureError> {
    let stride = n_joints * 3;
    if stride == 0 || joint_positions_mm.len() % stride != 0 {
        return Err(FeatureError(format!(
            "{} joint coordinates are not a whole number of frames of {n_joints} joints",
            joint_positions_mm.len()
        )));
    }
    if let Some(&bad) = joints.iter().chain([&root]).find(|&&j| j >= n_joints) {
        return Err(FeatureError(format!("joint index {bad} outside the {n_joints} joints")));
    }
    let mut out = Vec::with_capacity(joint_positions_mm.len() / stride * POINT_DIM);
    for frame in joint_positions_mm.chunks_exact(stride) {
        let r = &frame[root * 3..root * 3 + 3];
        for &j in joints {
            let p = &frame[j * 3..j * 3 + 3];
            out.extend([p[0] - r[0], p[1] - r[1], p[2] - r[2]]);
        }
    }
    Ok(out)
}

/// Stacks per-frame points in time (paper §4.1): row `i` of the result is the
/// concatenation of the points of frames `clamp(i + o)` for each offset `o` in order,
/// indices clamped to `[0, n_frames − 1]` (module docs).
///
/// `points`: frame-major `n_frames × dim`. Returns frame-major `n_frames × (dim · k)` with
/// `k = offsets.len()`, same unit. Errors on an empty offset list or a ragged input.
pub fn stack(points: &[f64], dim: usize, offsets: &[i32]) -> Result<Vec<f64>, FeatureError> {
    if offsets.is_empty() {
        return Err(FeatureError("the offset list is empty".into()));
    }
    if dim == 0 || points.len() % dim != 0 {
        return Err(FeatureError(format!("{} values are not a whole number of {dim}-D points", points.len())));
    }
    let n = points.len() / dim;
    let mut out = Vec::with_capacity(n * dim * offsets.len());
    for i in 0..n {
        for &o in offsets {
            let t = clamp_frame(i as i64 + o as i64, n);
            out.extend_from_slice(&points[t * dim..(t + 1) * dim]);
        }
    }
    Ok(out)
}

/// `t` clamped to a valid frame index of an `n_frames`-frame trial (`n_frames > 0`).
pub fn clamp_frame(t: i64, n_frames: usize) -> usize {
    t.clamp(0, n_frames.saturating_sub(1) as i64) as usize
}

/// Parses an offset list such as `-6,-1,0,1,6` (CLI and UI form).
pub fn parse_offsets(text: &str) -> Result<Vec<i32>, FeatureError> {
    let offsets = text
        .split(',')
        .map(|s| s.trim().parse::<i32>().map_err(|_| FeatureError(format!("'{s}' in offsets '{text}' is not an integer"))))
        .collect::<Result<Vec<_>, _>>()?;
    if offsets.is_empty() {
        return Err(FeatureError("the offset list is empty".into()));
    }
    Ok(offsets)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn points_are_relative_to_the_root() {
        // Two frames, 3 joints: root, a, b; take joints [1, 2, 1, 2, 1].
        let pos = vec![
            1.0, 2.0, 3.0, 11.0, 12.0, 13.0, 0.0, 0.0, 0.0, //
            -1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 5.0, 5.0, 5.0,
        ];
        let p = points_from_joints(&pos, 3, &[1, 2, 1, 2, 1], 0).unwrap();
        assert_eq!(p.len(), 30);
        assert_eq!(&p[0..6], &[10.0, 10.0, 10.0, -1.0, -2.0, -3.0]);
        assert_eq!(&p[15..21], &[1.0, 0.0, 0.0, 6.0, 5.0, 5.0]);
        assert!(points_from_joints(&pos[..10], 3, &[1, 2, 1, 2, 1], 0).is_err());
        assert!(points_from_joints(&pos, 3, &[1, 2, 3, 2, 1], 0).is_err());
    }

    #[test]
    fn stacking_clamps_at_the_borders() {
        // 1-D points 0, 10, 20, 30 stacked with offsets -2, 0, 1.
        let s = stack(&[0.0, 10.0, 20.0, 30.0], 1, &[-2, 0, 1]).unwrap();
        assert_eq!(s, vec![0.0, 0.0, 10.0, 0.0, 10.0, 20.0, 0.0, 20.0, 30.0, 10.0, 30.0, 30.0]);
        // The default offsets on a 15-D trial give 75 dims per frame.
        let pts: Vec<f64> = (0..20 * POINT_DIM).map(|v| v as f64).collect();
        let s = stack(&pts, POINT_DIM, &DEFAULT_OFFSETS).unwrap();
        assert_eq!(s.len(), 20 * 75);
        // Frame 10, slot 0 is frame 4; slot 4 is frame 16.
        assert_eq!(s[10 * 75], (4 * POINT_DIM) as f64);
        assert_eq!(s[10 * 75 + 60], (16 * POINT_DIM) as f64);
        assert!(stack(&pts, POINT_DIM, &[]).is_err());
        assert!(stack(&pts[..7], POINT_DIM, &[0]).is_err());
    }

    #[test]
    fn offsets_parse() {
        assert_eq!(parse_offsets("-6,-1,0,1,6").unwrap(), DEFAULT_OFFSETS.to_vec());
        assert_eq!(parse_offsets(" 0 ").unwrap(), vec![0]);
        assert!(parse_offsets("1,,2").is_err());
        assert!(parse_offsets("a").is_err());
    }
}
