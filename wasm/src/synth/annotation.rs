//! Reference annotations placed the way a person annotates a trial, not at the
//! generator's exact switch points.
//!
//! A person watching the hand marks a phase change where the change *looks* begun or
//! done. We model what is visible per submovement: the share of its weighted joint
//! displacement done so far (finger flexion and thumb weigh 1, spread 0.5, palm arch and
//! wrist 0.3). The annotator marks
//! - the reach start when some reach movement is 5–20 % done (motion is visible a little
//!   after it starts: in the real `01_11_ex03` the thumb moves from frame 8, the
//!   annotation says 25),
//! - the grasp start when every watched reach movement is 85–97 % done (the hand looks
//!   closed before the last degrees and the squeeze),
//! - the grasp end when some retract movement is 3–12 % done,
//! - the final rest when every watched retract movement is 85–97 % done (the slow return
//!   of the thumb and the settling of the palm are not watched: in the real trial TI-AA
//!   and P-Arch still move after the annotated rest start),
//!
//! each then moved by a normally distributed error of sd 1.5 frames (hand placement of a
//! cursor). Labels are the real file's: `.rest`, `reach-overopen-closing` (or
//! `reach-closing` when the hand does not open beyond rest), `.grasp`,
//! `retract-opening`, `.rest`.
use super::motion::{MotionPlan, Phase, Submovement};
use super::postures::col;
use super::rng::Rng;
use crate::io::graspdb14::{AnnotatedInterval, Annotation, N_SENSORS};

/// How much a column's motion catches the eye (weights of the visible displacement).
fn visibility(c: usize) -> f64 {
    match c {
        col::MI_AA | col::RM_AA | col::LR_AA => 0.5,
        col::P_ARCH | col::W_FE | col::W_AA => 0.3,
        _ => 1.0,
    }
}

/// Share (0…1) of submovement `s`'s visible displacement done at time `t_s` (1 for a
/// submovement that moves nothing).
pub fn visible_progress(s: &Submovement, t_s: f64) -> f64 {
    let (mut done, mut total) = (0.0, 0.0);
    for c in 0..N_SENSORS {
        let w = visibility(c) * s.delta[c].abs();
        if w > 0.0 {
            done += w * s.progress(c, t_s);
            total += w;
        }
    }
    if total > 0.0 {
        done / total
    } else {
        1.0
    }
}

/// When the annotator sees a phase begin (`Begun`: some movement of the phase this far
/// done) or finish (`Done`: every watched movement this far done).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Seen {
    Begun,
    Done,
}

/// First frame at which `phase` looks `seen` at `share` (the last frame if never).
fn frame_seen(plan: &MotionPlan, phase: Phase, seen: Seen, share: f64, sample_s: &[f64]) -> usize {
    let subs: Vec<&Submovement> = plan
        .submovements
        .iter()
        .filter(|(ph, s)| *ph == phase && (seen == Seen::Begun || s.watched))
        .map(|(_, s)| s)
        .collect();
    sample_s
        .iter()
        .position(|&t| {
            let mut p = subs.iter().map(|s| visible_progress(s, t));
            match seen {
                Seen::Begun => p.any(|x| x >= share),
                Seen::Done => p.all(|x| x >= share),
            }
        })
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
    let marks = [
        (Phase::Reach, Seen::Begun, rng.range(0.05, 0.2)),
        (Phase::Reach, Seen::Done, rng.range(0.85, 0.97)),
        (Phase::Retract, Seen::Begun, rng.range(0.03, 0.12)),
        (Phase::Retract, Seen::Done, rng.range(0.85, 0.97)),
    ];
    let mut b = [0usize; 4];
    for (slot, &(phase, seen, share)) in b.iter_mut().zip(marks.iter()) {
        let f = frame_seen(plan, phase, seen, share, sample_s) as i64 + rng.gauss(0.0, 1.5).round() as i64;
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
