//! The still merge (beyond the paper; docs/method.md §4 step 4, §8): two consecutive segments
//! that touch are merged when the hand does not move across the cut between them.
//!
//! A real transition between a rest and a grasp moves the fingers; a held posture that the
//! SSSM splits in two (a rest whose glove drifts slowly, a carried object turned in the
//! hand) does not. So after the neighbour merge, each segment is merged into the one
//! before it (left to right, after earlier merges, as [`crate::segmentation::segment::merge_neighbours`])
//! when
//! - they **touch**: at most `window_frames / 3` frames lie between them, and
//! - the hand is **still at the cut**: the peak of the per-frame speed of the 15-D points
//!   (the mean over the five points of their displacement from the previous frame, times
//!   the rate, mm/s), smoothed by a centred moving average over `2·⌈W/2⌉ + 1` frames
//!   (W = `window_frames`; 7 frames, 0.12 s, at 60 Hz), within W frames of either side of
//!   the gap, is below `speed_mm_s`.
//!
//! Only the frames of the two segments (and the gap) are read, the moving average shrinking
//! at their ends, so the decision depends on nothing outside the pair: the online
//! segmentation folds it exactly as the offline one runs it (`crate::pipeline::online`).
//!
//! **The frame the speed is measured in** ([`SpeedFrame`]): `forearm` reads the points as
//! they are (in the forearm frame when the wrist mode is `full`, so a wrist turn moves
//! them); `hand` takes out, frame to frame, the rotation about the wrist that best carries
//! one frame's five points onto the next's (least squares, Horn's quaternion method), so
//! what is left is the fingers' motion in the hand's own frame. The wrist mode `full` turns
//! every point by the wrist's rotation about the wrist joint (docs/method.md §2), which is
//! exactly such a rotation, so `hand` measures no speed for a wrist turn alone.
use crate::base::interval::Interval;
use crate::base::smooth::smooth;
use crate::kinematics::features::POINT_DIM;
use serde::{Deserialize, Serialize};

/// The frame the still merge measures the fingers' speed in (module docs).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SpeedFrame {
    /// The 15-D points as the features give them.
    #[default]
    Forearm,
    /// The points with each frame-to-frame rotation about the wrist taken out.
    Hand,
}

impl SpeedFrame {
    /// `forearm` or `hand`.
    pub fn parse(name: &str) -> Option<SpeedFrame> {
        match name {
            "forearm" => Some(SpeedFrame::Forearm),
            "hand" => Some(SpeedFrame::Hand),
            _ => None,
        }
    }
}

/// The still merge's parameters (module docs); lengths in frames at the trial's rate.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct StillMerge {
    /// A cut whose smoothed peak speed is below this is merged, mm/s.
    pub speed_mm_s: f64,
    /// The frame the speed is measured in.
    pub frame: SpeedFrame,
    /// W: frames searched on either side of the gap; the moving average spans
    /// `2·⌈W/2⌉ + 1` frames; segments touch when at most `W / 3` frames lie between them.
    pub window_frames: usize,
}

/// Number of 5-point joints in one 15-D point.
const JOINTS: usize = POINT_DIM / 3;

fn point(points_mm: &[f64], i: usize) -> &[f64] {
    &points_mm[i * POINT_DIM..(i + 1) * POINT_DIM]
}

/// The mean displacement (mm) of the five joints from frame `i − 1` to frame `i`, in
/// `frame` (module docs).
pub fn step_mm(points_mm: &[f64], i: usize, frame: SpeedFrame) -> f64 {
    let (a, b) = (point(points_mm, i - 1), point(points_mm, i));
    let r = match frame {
        SpeedFrame::Forearm => IDENTITY,
        SpeedFrame::Hand => best_rotation(a, b),
    };
    let mut sum = 0.0;
    for k in 0..JOINTS {
        let p = &a[3 * k..3 * k + 3];
        let q = &b[3 * k..3 * k + 3];
        let mut d2 = 0.0;
        for (row, &qr) in r.iter().zip(q) {
            let rp = row[0] * p[0] + row[1] * p[1] + row[2] * p[2];
            d2 += (qr - rp) * (qr - rp);
        }
        sum += d2.sqrt();
    }
    sum / JOINTS as f64
}

const IDENTITY: [[f64; 3]; 3] = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];

/// The rotation about the origin that carries the five joints of `a` closest onto those of
/// `b` in least squares (Horn 1987: the eigenvector of the largest eigenvalue of a 4 × 4
/// symmetric matrix is the rotation's unit quaternion).
fn best_rotation(a: &[f64], b: &[f64]) -> [[f64; 3]; 3] {
    let mut s = [[0.0; 3]; 3];
    for k in 0..JOINTS {
        for (x, row) in s.iter_mut().enumerate() {
            for (y, v) in row.iter_mut().enumerate() {
                *v += a[3 * k + x] * b[3 * k + y];
            }
        }
    }
    let [[sxx, sxy, sxz], [syx, syy, syz], [szx, szy, szz]] = s;
    let n = [
        [sxx + syy + szz, syz - szy, szx - sxz, sxy - syx],
        [syz - szy, sxx - syy - szz, sxy + syx, szx + sxz],
        [szx - sxz, sxy + syx, -sxx + syy - szz, syz + szy],
        [sxy - syx, szx + sxz, syz + szy, -sxx - syy + szz],
    ];
    let [w, x, y, z] = largest_eigenvector(n);
    [
        [w * w + x * x - y * y - z * z, 2.0 * (x * y - w * z), 2.0 * (x * z + w * y)],
        [2.0 * (x * y + w * z), w * w - x * x + y * y - z * z, 2.0 * (y * z - w * x)],
        [2.0 * (x * z - w * y), 2.0 * (y * z + w * x), w * w - x * x - y * y + z * z],
    ]
}

/// The unit eigenvector of the largest eigenvalue of a symmetric 4 × 4 matrix (cyclic
/// Jacobi rotations; deterministic, so the online and offline segmentations agree).
fn largest_eigenvector(mut m: [[f64; 4]; 4]) -> [f64; 4] {
    let mut v = [[0.0; 4]; 4];
    for (i, row) in v.iter_mut().enumerate() {
        row[i] = 1.0;
    }
    let scale: f64 = m.iter().flatten().map(|x| x * x).sum::<f64>().sqrt();
    if scale == 0.0 {
        return [1.0, 0.0, 0.0, 0.0];
    }
    for _ in 0..64 {
        let off: f64 = (0..4).flat_map(|p| (p + 1..4).map(move |q| (p, q))).map(|(p, q)| m[p][q] * m[p][q]).sum();
        if off.sqrt() <= 1e-15 * scale {
            break;
        }
        for p in 0..4 {
            for q in p + 1..4 {
                if m[p][q] == 0.0 {
                    continue;
                }
                let theta = (m[q][q] - m[p][p]) / (2.0 * m[p][q]);
                let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
                let t = if theta == 0.0 { 1.0 } else { t };
                let c = 1.0 / (t * t + 1.0).sqrt();
                let s = t * c;
                for row in m.iter_mut() {
                    let (mkp, mkq) = (row[p], row[q]);
                    row[p] = c * mkp - s * mkq;
                    row[q] = s * mkp + c * mkq;
                }
                let (rp, rq) = (m[p], m[q]);
                m[p] = std::array::from_fn(|k| c * rp[k] - s * rq[k]);
                m[q] = std::array::from_fn(|k| s * rp[k] + c * rq[k]);
                for row in v.iter_mut() {
                    let (vp, vq) = (row[p], row[q]);
                    row[p] = c * vp - s * vq;
                    row[q] = s * vp + c * vq;
                }
            }
        }
    }
    let best = (0..4).fold(0, |b, k| if m[k][k] > m[b][b] { k } else { b });
    let e = [v[0][best], v[1][best], v[2][best], v[3][best]];
    let norm = e.iter().map(|x| x * x).sum::<f64>().sqrt();
    if norm > 0.0 {
        e.map(|x| x / norm)
    } else {
        [1.0, 0.0, 0.0, 0.0]
    }
}

/// The peak smoothed speed (mm/s) at the cut between the consecutive segments `a` and `b`
/// (module docs), reading only the frames `[a.start, b.end)` of `points_mm` (frame-major
/// `n × 15`, mm) sampled at `rate_hz`. 0 when there are fewer than two frames to read.
pub fn peak_speed_at_cut_mm_s(points_mm: &[f64], rate_hz: f64, a: Interval, b: Interval, p: &StillMerge) -> f64 {
    let n = points_mm.len() / POINT_DIM;
    let w = p.window_frames;
    let h = w.div_ceil(2);
    let (lo, hi) = (a.start_frame, b.end_frame.min(n));
    // Peak searched over the speed frames [c0, c1) around the gap [a.end, b.start); the
    // moving average reads h frames beyond them; every speed frame j needs frame j − 1.
    let c0 = a.end_frame.saturating_sub(w).max(lo + 1);
    let c1 = (b.start_frame + w + 1).min(hi);
    if c0 >= c1 {
        return 0.0;
    }
    let v0 = c0.saturating_sub(h).max(lo + 1);
    let v1 = (c1 + h).min(hi);
    let speed: Vec<f64> = (v0..v1).map(|j| step_mm(points_mm, j, p.frame) * rate_hz).collect();
    smooth(&speed, 2 * h + 1)[c0 - v0..c1 - v0].iter().copied().fold(0.0, f64::max)
}

/// Whether `a` and `b` (consecutive, `a` first) touch and the hand is still at the cut
/// between them (module docs).
pub fn still_across(points_mm: &[f64], rate_hz: f64, a: Interval, b: Interval, p: &StillMerge) -> bool {
    let gap = b.start_frame.saturating_sub(a.end_frame);
    gap <= p.window_frames / 3 && b.start_frame >= a.end_frame && peak_speed_at_cut_mm_s(points_mm, rate_hz, a, b, p) < p.speed_mm_s
}

/// Each segment merged into the one before it (after earlier merges, left to right) while
/// they touch and the hand is still at the cut (module docs). `segments` sorted, disjoint.
pub fn merge_still(mut segments: Vec<Interval>, points_mm: &[f64], rate_hz: f64, p: &StillMerge) -> Vec<Interval> {
    let mut k = 0;
    while k + 1 < segments.len() {
        if still_across(points_mm, rate_hz, segments[k], segments[k + 1], p) {
            segments[k] = segments[k].hull(&segments[k + 1]);
            segments.remove(k + 1);
        } else {
            k += 1;
        }
    }
    segments
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A hand of five joints 30–50 mm beyond knuckles 50 mm from the wrist, the four
    /// fingers flexed at the knuckles by `bend` (rad; the thumb, joint 0, stays), the whole
    /// hand turned about the wrist's x axis by `turn` (rad).
    fn hand(bend: f64, turn: f64) -> Vec<f64> {
        let mut out = Vec::with_capacity(POINT_DIM);
        for k in 0..5 {
            let x = 20.0 * (k as f64 - 2.0);
            let len = 30.0 + 5.0 * k as f64;
            let b = if k == 0 { 0.0 } else { bend };
            let (y, z) = (-50.0 - len * b.cos(), -len * b.sin());
            let (c, s) = (turn.cos(), turn.sin());
            out.extend([x, c * y - s * z, s * y + c * z]);
        }
        out
    }

    fn trial(frames: impl Iterator<Item = (f64, f64)>) -> Vec<f64> {
        frames.flat_map(|(bend, turn)| hand(bend, turn)).collect()
    }

    const P: StillMerge = StillMerge { speed_mm_s: 20.0, frame: SpeedFrame::Forearm, window_frames: 6 };

    #[test]
    fn a_rotation_about_the_wrist_is_no_motion_of_the_hand() {
        let pts = trial([(0.3, 0.0), (0.3, 0.05), (0.3, 0.1)].into_iter());
        assert!(step_mm(&pts, 1, SpeedFrame::Forearm) > 3.0);
        assert!(step_mm(&pts, 1, SpeedFrame::Hand) < 1e-9, "{}", step_mm(&pts, 1, SpeedFrame::Hand));
        // A bend of the fingers stays a motion in the hand's frame, though the best rotation
        // takes up part of it when the fingers bend alike.
        let pts = trial([(0.3, 0.0), (0.35, 0.0)].into_iter());
        let (f, h) = (step_mm(&pts, 1, SpeedFrame::Forearm), step_mm(&pts, 1, SpeedFrame::Hand));
        assert!(f > 1.5 && h > 0.3 * f, "forearm {f}, hand {h}");
    }

    #[test]
    fn a_hold_split_by_slow_drift_is_merged() {
        // 120 frames (2 s at 60 Hz) of a hold drifting by 0.002 rad per frame (~5 mm/s),
        // split at frame 60 into two touching segments.
        let pts = trial((0..120).map(|i| (0.2 + 0.002 * i as f64, 0.0)));
        let segs = vec![Interval::new(0, 60), Interval::new(60, 120)];
        let peak = peak_speed_at_cut_mm_s(&pts, 60.0, segs[0], segs[1], &P);
        assert!(peak > 2.0 && peak < 20.0, "{peak}");
        assert_eq!(merge_still(segs.clone(), &pts, 60.0, &P), vec![Interval::new(0, 120)]);
        // A gap of 2 frames still touches, 3 does not.
        let two = vec![Interval::new(0, 59), Interval::new(61, 120)];
        assert_eq!(merge_still(two, &pts, 60.0, &P), vec![Interval::new(0, 120)]);
        let three = vec![Interval::new(0, 59), Interval::new(62, 120)];
        assert_eq!(merge_still(three.clone(), &pts, 60.0, &P), three);
    }

    #[test]
    fn a_real_transition_is_not_merged() {
        // A rest, a 10-frame flexion by 1 rad (~240 mm/s), a grasp; the segments touch at
        // the middle of the flexion (as a split square would place them).
        let pose = |i: usize| if i < 60 { 0.0 } else if i < 70 { (i - 60) as f64 * 0.1 } else { 1.0 };
        let pts = trial((0..130).map(|i| (pose(i), 0.0)));
        let segs = vec![Interval::new(0, 65), Interval::new(65, 130)];
        assert!(peak_speed_at_cut_mm_s(&pts, 60.0, segs[0], segs[1], &P) > 150.0);
        assert_eq!(merge_still(segs.clone(), &pts, 60.0, &P), segs);
    }

    #[test]
    fn a_wrist_turn_counts_only_in_the_forearm_frame() {
        // A held grasp whose hand turns by 0.6 rad over 20 frames while carried.
        let turn = |i: usize| if i < 50 { 0.0 } else if i < 70 { (i - 50) as f64 * 0.03 } else { 0.6 };
        let pts = trial((0..120).map(|i| (0.8, turn(i))));
        let segs = vec![Interval::new(0, 60), Interval::new(60, 120)];
        assert_eq!(merge_still(segs.clone(), &pts, 60.0, &P), segs);
        let hand = StillMerge { frame: SpeedFrame::Hand, ..P };
        assert_eq!(merge_still(segs, &pts, 60.0, &hand), vec![Interval::new(0, 120)]);
    }

    #[test]
    fn only_the_pair_is_read() {
        // Motion outside [a.start, b.end) does not count.
        let pose = |i: usize| if i < 10 { i as f64 * 0.1 } else { 1.0 };
        let pts = trial((0..80).map(|i| (pose(i), 0.0)));
        let segs = [Interval::new(12, 20), Interval::new(20, 80)];
        assert_eq!(peak_speed_at_cut_mm_s(&pts, 60.0, segs[0], segs[1], &P), 0.0);
    }
}
