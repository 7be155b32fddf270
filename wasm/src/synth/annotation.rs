//! Reference annotations placed the way a person annotates a trial, not at the
//! generator's exact switch points.
//!
//! A person watching the hand marks a phase change where the change *looks* begun or
//! done. We model that with the share of the phase's planned movement that is visible:
//! the weighted joint displacement of the phase's submovements completed so far (finger
//! flexion and thumb weigh 1, spread 0.5, palm arch and wrist 0.3). The annotator marks
//! - the reach start when 3–12 % of the reach is done (motion is visible a little after
//!   it starts: in the real `01_11_ex03` the thumb moves from frame 8, the annotation
//!   says 25),
//! - the grasp start when 90–99 % of the reach is done (the hand looks closed before the
//!   last degrees and the squeeze),
//! - the grasp end when 2–10 % of the retract is done,
//! - the final rest when 85–97 % of the retract is done (the slow tail and the settling of
//!   the palm go unnoticed),
//!
//! each then moved by a normally distributed error of sd 1.5 frames (hand placement of a
//! cursor). Labels are the real file's: `.rest`, `reach-overopen-closing` (or
//! `reach-closing` when the hand does not open beyond rest), `.grasp`,
//! `retract-opening`, `.rest`.
use super::motion::{MotionPlan, Phase, Profile};
use super::postures::col;
use super::rng::Rng;
use crate::graspdb14::{AnnotatedInterval, Annotation, N_SENSORS};

/// How much a column's motion catches the eye (weights of the visible displacement).
fn visibility(c: usize) -> f64 {
    match c {
        col::MI_AA | col::RM_AA | col::LR_AA => 0.5,
        col::P_ARCH | col::W_FE | col::W_AA => 0.3,
        _ => 1.0,
    }
}

/// Share (0…1) of `phase`'s planned visible movement done at time `t_s`.
pub fn visible_progress(plan: &MotionPlan, phase: Phase, t_s: f64) -> f64 {
    let (mut done, mut total) = (0.0, 0.0);
    for (ph, s) in &plan.submovements {
        if *ph != phase {
            continue;
        }
        for c in 0..N_SENSORS {
            let w = visibility(c) * s.delta[c].abs();
            if w == 0.0 {
                continue;
            }
            let tau = (t_s - s.onset_s[c]) / s.duration_s[c];
            let prog = match s.profile {
                Profile::MinJerk => super::motion::min_jerk(tau),
                Profile::Relax => super::motion::relax_profile(tau),
            };
            done += w * prog;
            total += w;
        }
    }
    if total > 0.0 {
        done / total
    } else {
        0.0
    }
}

/// First frame whose sample time reaches `share` of `phase` (the last frame if never).
fn frame_at_share(plan: &MotionPlan, phase: Phase, share: f64, sample_s: &[f64]) -> usize {
    sample_s
        .iter()
        .position(|&t| visible_progress(plan, phase, t) >= share)
        .unwrap_or(sample_s.len().saturating_sub(1))
}

/// First frame at or after time `t_s`.
pub fn frame_at_time(t_s: f64, sample_s: &[f64]) -> usize {
    sample_s.iter().position(|&t| t >= t_s).unwrap_or(sample_s.len())
}

/// The generator's exact boundaries as frames: the first frame of reach, grasp, retract
/// and the final rest (0-based; the phases are the half-open intervals between them).
pub fn truth_frames(plan: &MotionPlan, sample_s: &[f64]) -> [usize; 4] {
    let t = plan.truth;
    [t.reach_s, t.grasp_s, t.retract_s, t.rest_s].map(|x| frame_at_time(x, sample_s))
}

/// Puts the four boundaries in order inside `(0, n)` with phases of at least 2 frames.
fn order_boundaries(mut b: [usize; 4], n: usize) -> [usize; 4] {
    const MIN: usize = 2;
    for i in 0..4 {
        let lo = if i == 0 { MIN } else { b[i - 1] + MIN };
        b[i] = b[i].max(lo);
    }
    for i in (0..4).rev() {
        let hi = if i == 3 { n.saturating_sub(MIN) } else { b[i + 1].saturating_sub(MIN) };
        b[i] = b[i].min(hi);
    }
    b
}

/// The reference annotation of a generated trial with `sample_s` sample times.
pub fn annotate(plan: &MotionPlan, sample_s: &[f64], rng: &mut Rng) -> Annotation {
    let n = sample_s.len();
    let shares = [
        (Phase::Reach, rng.range(0.03, 0.12)),
        (Phase::Reach, rng.range(0.90, 0.99)),
        (Phase::Retract, rng.range(0.02, 0.10)),
        (Phase::Retract, rng.range(0.85, 0.97)),
    ];
    let mut b = [0usize; 4];
    for (slot, &(phase, share)) in b.iter_mut().zip(shares.iter()) {
        let f = frame_at_share(plan, phase, share, sample_s) as i64 + rng.gauss(0.0, 1.5).round() as i64;
        *slot = f.clamp(0, n as i64) as usize;
    }
    let b = order_boundaries(b, n);
    let reach = if plan.overopens { "reach-overopen-closing" } else { "reach-closing" };
    let labels = [".rest", reach, ".grasp", "retract-opening", ".rest"];
    let edges = [0, b[0], b[1], b[2], b[3], n];
    Annotation {
        intervals: (0..5)
            .map(|i| AnnotatedInterval { start_frame: edges[i], end_frame: edges[i + 1], label: labels[i].to_string() })
            .collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ordering_keeps_every_phase_at_least_two_frames() {
        assert_eq!(order_boundaries([10, 20, 30, 40], 50), [10, 20, 30, 40]);
        assert_eq!(order_boundaries([0, 0, 0, 0], 50), [2, 4, 6, 8]);
        assert_eq!(order_boundaries([45, 49, 50, 50], 50), [42, 44, 46, 48]);
        assert_eq!(order_boundaries([20, 18, 30, 29], 50), [20, 22, 30, 32]);
    }
}
