//! The motion of one transport: rest → reach (pre-shaping, over-opening, closing) →
//! grasp held during transport → retract (opening) → slow relaxation to the flat hand.
//!
//! A trajectory is the rest posture plus a sum of *submovements* (Flash & Hogan 1985):
//! each moves some columns by a delta along a minimum-jerk profile
//! `s(τ) = 10τ³ − 15τ⁴ + 6τ⁵`, giving the bell-shaped velocity of human reaching;
//! overlapping submovements give the double-peaked speed of opening-then-closing seen in
//! the real `01_11_ex03` reach. The palm's final settling in the rest uses a skewed
//! profile `s(1 − (1 − τ)²)` (fast start, long tail), like the real P-Arch after a retract.
//! Each column has its own onset and duration (the thumb leads, the little finger lags,
//! PIPs follow MCPs), so the hand never moves as one block.
//!
//! What varies: per person ([`Person`]: speed, over-opening, hesitation, hold time, rest
//! offsets, amplitudes), per person and grasp (a posture offset shared by the five
//! consecutive repetitions), per trial (posture jitter, every duration, rest drift, wrist
//! transport, 0–2 in-hand adjustments per second of holding, an optional corrective
//! approach, an optional hesitation before closing, in uncontrolled transport sometimes a
//! regrasp to another plausible grasp while holding).
//!
//! The generator's own phase boundaries ([`PhaseTimes`]) are exact; the reference
//! annotation is placed from them the way a person would (see `annotation.rs`).
use super::drift::{Drift, DriftShape, Warp};
use super::person::Person;
use super::postures::{self, col, is_free, Posture, REST_TRIAL_SD_RAD};
use super::protocol::{plausible_grasps, SynthSetup, TrialSpec};
use super::rng::Rng;
use crate::io::graspdb14::N_SENSORS;

/// Minimum-jerk position profile on `[0, 1]` (clamped outside).
pub fn min_jerk(tau: f64) -> f64 {
    let t = tau.clamp(0.0, 1.0);
    t * t * t * (10.0 + t * (-15.0 + 6.0 * t))
}

/// Skewed minimum-jerk profile (fast start, long tail) for relaxations.
pub fn relax_profile(tau: f64) -> f64 {
    let t = tau.clamp(0.0, 1.0);
    let u = 1.0 - (1.0 - t) * (1.0 - t);
    min_jerk(u)
}

/// Shape of a submovement's position profile.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Profile {
    /// Symmetric minimum jerk (reaching, opening, closing, adjustments).
    MinJerk,
    /// Skewed towards the start (relaxation).
    Relax,
}

/// One submovement: each column `c` moves by `delta[c]` from `onset_s[c]` during
/// `duration_s[c]` seconds.
#[derive(Clone, Debug, PartialEq)]
pub struct Submovement {
    /// Start per column (s from the first frame).
    pub onset_s: [f64; N_SENSORS],
    /// Duration per column (s, > 0).
    pub duration_s: [f64; N_SENSORS],
    /// Displacement per column (rad); 0 for columns that do not take part.
    pub delta: Posture,
    /// Position profile.
    pub profile: Profile,
    /// Whether an annotator waits for this movement to end before marking the next phase
    /// (false for the slow thumb return and the palm's settling, which go unnoticed).
    pub watched: bool,
}

impl Submovement {
    /// Latest end over the columns that move.
    pub fn end_s(&self) -> f64 {
        (0..N_SENSORS)
            .filter(|&c| self.delta[c] != 0.0)
            .map(|c| self.onset_s[c] + self.duration_s[c])
            .fold(f64::NEG_INFINITY, f64::max)
    }

    /// Earliest start over the columns that move.
    pub fn start_s(&self) -> f64 {
        (0..N_SENSORS)
            .filter(|&c| self.delta[c] != 0.0)
            .map(|c| self.onset_s[c])
            .fold(f64::INFINITY, f64::min)
    }

    /// Fraction of the movement done in column `c` at time `t_s`.
    pub fn progress(&self, c: usize, t_s: f64) -> f64 {
        let tau = (t_s - self.onset_s[c]) / self.duration_s[c];
        match self.profile {
            Profile::MinJerk => min_jerk(tau),
            Profile::Relax => relax_profile(tau),
        }
    }
}

/// The generator's exact phase boundaries, seconds from the first frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PhaseTimes {
    /// The first submovement of the reach starts.
    pub reach_s: f64,
    /// The hand has closed on the object (end of closing and of any correction).
    pub grasp_s: f64,
    /// The release starts.
    pub retract_s: f64,
    /// Opening and relaxation end (only a slow palm settling may go on).
    pub rest_s: f64,
    /// End of the recording.
    pub end_s: f64,
}

/// Which phase a submovement belongs to (for the annotator's view of progress).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Phase {
    /// Rest before the reach or after the retract (slow settling).
    Rest,
    /// Reach: pre-shaping and closing.
    Reach,
    /// Holding and transporting the object.
    Grasp,
    /// Release, opening and relaxation.
    Retract,
}

/// A planned transport: start posture plus submovements, and its ground truth.
#[derive(Clone, Debug, PartialEq)]
pub struct MotionPlan {
    /// Posture at the first frame (rad, derived columns completed).
    pub start: Posture,
    /// Submovements with the phase each belongs to.
    pub submovements: Vec<(Phase, Submovement)>,
    /// Exact phase boundaries.
    pub truth: PhaseTimes,
    /// Whether the reach opens the fingers beyond rest (labels `reach-overopen-closing`).
    pub overopens: bool,
    /// The grasp actually held (a regrasp in uncontrolled transport changes it).
    pub grasp_ids: Vec<u32>,
    /// The small random motion on top of the submovements ([`Drift`]); not watched by
    /// the annotator and not part of any phase.
    pub drift: Drift,
    /// The pulsed pace of the movements ([`Warp`]): the submovements are evaluated at
    /// `warp.at(t)` (the annotation and the ground truth too: [`MotionPlan::movement_time`]).
    pub warp: Warp,
}

impl MotionPlan {
    /// Noise-free posture at time `t_s` (derived columns completed): the planned
    /// submovements plus the drift.
    pub fn posture_at(&self, t_s: f64) -> Posture {
        let mut p = self.planned_at(self.movement_time(t_s));
        self.drift.add_to(&mut p, t_s);
        postures::complete(&mut p);
        p
    }

    /// The movements' time (the submovements' and the phase times' clock) at recording
    /// time `t_s`.
    pub fn movement_time(&self, t_s: f64) -> f64 {
        self.warp.at(t_s)
    }

    /// Posture of the submovements alone at movement time `t_s` (no drift, no warp;
    /// derived columns completed).
    pub fn planned_at(&self, t_s: f64) -> Posture {
        let mut p = self.start;
        for (_, s) in &self.submovements {
            for c in 0..N_SENSORS {
                if s.delta[c] != 0.0 {
                    p[c] += s.delta[c] * s.progress(c, t_s);
                }
            }
        }
        postures::complete(&mut p);
        p
    }

    /// Posture after every submovement has finished.
    fn final_posture(&self) -> Posture {
        let mut p = self.start;
        for (_, s) in &self.submovements {
            for c in 0..N_SENSORS {
                p[c] += s.delta[c];
            }
        }
        postures::complete(&mut p);
        p
    }
}

/// Columns of each finger (MCP, PIP) and their lag behind the index (s).
const FINGER_LAG_S: [f64; 4] = [0.0, 0.015, 0.035, 0.055];

/// Thumb, palm and spread columns that move in one long submovement through the reach.
const THROUGH_COLUMNS: [usize; 8] =
    [col::T_TMCJ, col::T_MCPJ, col::T_IPJ, col::TI_AA, col::P_ARCH, col::MI_AA, col::RM_AA, col::LR_AA];

fn sub(profile: Profile) -> Submovement {
    Submovement { onset_s: [0.0; N_SENSORS], duration_s: [1.0; N_SENSORS], delta: [0.0; N_SENSORS], profile, watched: true }
}

/// Highest speed (rad/s) a single submovement reaches per column, from the real
/// recordings' frame steps: finger MCPs change by exactly one dead band (4 grid steps)
/// nearly always, so they move under ≈ 2.5 steps a frame; PIPs reach 7–10 steps, the
/// wrist 5–6. Faster joints exist, but a glove wearer moving objects does not make them.
pub fn peak_speed_rad_s(c: usize) -> f64 {
    match c {
        col::I_MCPJ | col::M_MCPJ | col::R_MCPJ | col::L_MCPJ => 2.2,
        col::I_PIPJ | col::M_PIPJ | col::R_PIPJ | col::L_PIPJ => 5.5,
        col::T_MCPJ | col::T_IPJ => 6.0,
        col::T_TMCJ => 4.5,
        col::TI_AA | col::P_ARCH => 3.5,
        col::W_FE => 2.4,
        col::W_AA => 1.1,
        _ => 3.0, // abductions
    }
}

/// Lengthens each column's duration so that its minimum-jerk peak speed
/// (1.875·|Δ|/T) stays under [`peak_speed_rad_s`].
fn cap_speed(mut s: Submovement) -> Submovement {
    for c in 0..N_SENSORS {
        if s.delta[c] != 0.0 {
            let least = 1.875 * s.delta[c].abs() / peak_speed_rad_s(c);
            s.duration_s[c] = s.duration_s[c].max(least);
        }
    }
    s
}

/// The grasp posture person `p` adopts for `feix_id` in this trial: their rest plus the
/// grasp delta, varied per person-and-grasp (shared by the five repetitions) and per trial.
fn grasp_target(person: &Person, feix_id: u32, seed: u64, rng: &mut Rng) -> Posture {
    let mut d = postures::grasp_posture_delta(feix_id).unwrap_or([0.0; 18]);
    let mut style = Rng::for_keys(seed, &[0x4752_4153, u64::from(person.subject), u64::from(feix_id)]);
    for (i, x) in d.iter_mut().enumerate() {
        // Spread and wrist vary less between repetitions than flexion.
        let (sd_person, sd_trial) = match i {
            12 => (1.5, 0.8), // the index spreads little in every real recording
            13 | 14 => (3.0, 1.5),
            16 | 17 => (1.5, 1.0),
            _ => (4.0, 2.5),
        };
        *x += style.gauss(0.0, sd_person) + rng.gauss(0.0, sd_trial);
    }
    // Holding an object the glove reads ring and little spread and more wrist abduction
    // than at rest, whatever the grasp (real 01_11_ex03 grasp: RM-AA +0.37, LR-AA +0.5,
    // W-AA +0.06 rad from rest; 01_ex01: +0.23, +0.44, +0.02). The abduction's range is
    // fitted to the three fitted recordings' W-AA over the whole trial, a median 0.043 rad
    // above the first rest (docs/synthetic.md, "The realism test").
    let held = style.range(5.0, 20.0);
    d[13] += held;
    d[14] += 1.3 * held;
    d[17] += style.range(1.5, 5.5);
    let mut delta = postures::delta_rad(&d, 1.0);
    for c in 0..N_SENSORS {
        let a = match c {
            col::T_TMCJ | col::T_MCPJ | col::T_IPJ | col::TI_AA => person.amplitude[0],
            col::MI_AA | col::RM_AA | col::LR_AA => person.amplitude[2],
            _ => person.amplitude[1],
        };
        delta[c] *= a;
    }
    postures::add(&person.rest_rad, &delta)
}

/// Plans the motion of trial `spec` performed by `person`; `seed` is the database seed
/// (for the person-and-grasp style), `rng` the trial's own stream.
pub fn plan_motion(spec: &TrialSpec, person: &Person, seed: u64, rng: &mut Rng) -> MotionPlan {
    let speed = person.speed * rng.range(0.9, 1.1);
    let uncontrolled = spec.setup == SynthSetup::Uncontrolled;

    // Rest before and after, each drifting from the person's rest.
    let mut start = person.rest_rad;
    let mut rest_end = person.rest_rad;
    for c in 0..N_SENSORS {
        if is_free(c) {
            start[c] += rng.gauss(0.0, REST_TRIAL_SD_RAD[c]);
            rest_end[c] += rng.gauss(0.0, REST_TRIAL_SD_RAD[c]);
        }
    }
    postures::complete(&mut start);
    postures::complete(&mut rest_end);
    let grasp = grasp_target(person, spec.grasp_id, seed, rng);
    let aperture = postures::aperture_need(spec.grasp_id);

    let mut plan = MotionPlan {
        start,
        submovements: Vec::new(),
        truth: PhaseTimes { reach_s: 0.0, grasp_s: 0.0, retract_s: 0.0, rest_s: 0.0, end_s: 0.0 },
        overopens: false,
        grasp_ids: vec![spec.grasp_id],
        drift: Drift::default(),
        warp: Warp::default(),
    };

    // ---- Reach: open (pre-shape, over-open) then close; thumb and palm move through.
    // The arm carries the hand to the object: the fingers open early, stay open on the
    // way and close at the end (real 01_11_ex03: open frames 18–36, closing 54–80).
    let t_reach = person.rest_before_s * rng.range(0.7, 1.4);
    let reach_len = rng.range(0.85, 1.25) * (0.8 + 0.2 * aperture) / speed;
    let t_open = reach_len * rng.range(0.35, 0.5);
    let t_close = reach_len * rng.range(0.3, 0.45);
    let hesitation = if rng.chance(person.hesitation_p) { rng.range(0.15, 0.45) } else { 0.0 };
    let close_at = t_reach + reach_len - t_close + hesitation;
    let hyper = 0.45 * person.overopen * aperture * rng.range(0.7, 1.3);
    plan.overopens = hyper > 0.12;

    let mut open = sub(Profile::MinJerk);
    let mut close = sub(Profile::MinJerk);
    for f in 0..4 {
        let lag = FINGER_LAG_S[f] * rng.range(0.5, 1.5);
        let (m, p) = (col::MCP[f], col::PIP[f]);
        let open_mcp = start[m] + hyper * rng.range(0.8, 1.2);
        let open_pip = (start[p] + 0.1 * hyper * rng.range(0.5, 1.2)).min(0.05);
        for (c, target) in [(m, open_mcp), (p, open_pip)] {
            open.onset_s[c] = t_reach + lag + rng.range(0.0, 0.04);
            open.duration_s[c] = t_open * rng.range(0.85, 1.15);
            open.delta[c] = target - start[c];
            let pip_lag = if c == p { rng.range(0.01, 0.05) } else { 0.0 };
            close.onset_s[c] = close_at + lag + pip_lag;
            close.duration_s[c] = t_close * rng.range(0.85, 1.15);
            close.delta[c] = grasp[c] - target;
        }
    }
    let mut through = sub(Profile::MinJerk);
    let through_len = close_at + t_close - t_reach;
    for c in THROUGH_COLUMNS {
        through.onset_s[c] = t_reach - rng.range(0.0, 0.06);
        through.duration_s[c] = through_len * rng.range(0.85, 1.05);
        through.delta[c] = grasp[c] - start[c];
    }
    // Pre-shaping spreads ring and little beyond the grasp, closing brings them back
    // (real 01_11_ex03: RM-AA −0.11 → +0.34 → +0.26).
    let spread = 0.25 * rng.range(0.5, 1.3) * aperture * person.overopen.min(1.2);
    if spread > 0.0 {
        let mut s_open = sub(Profile::MinJerk);
        let mut s_close = sub(Profile::MinJerk);
        for (c, k) in [(col::RM_AA, 1.0), (col::LR_AA, 1.3), (col::MI_AA, -0.15)] {
            s_open.onset_s[c] = t_reach + rng.range(0.0, 0.06);
            s_open.duration_s[c] = t_open * rng.range(0.85, 1.15);
            s_open.delta[c] = k * spread;
            s_close.onset_s[c] = close_at + rng.range(0.0, 0.04);
            s_close.duration_s[c] = t_close * rng.range(0.85, 1.15);
            s_close.delta[c] = -k * spread;
        }
        plan.submovements.push((Phase::Reach, cap_speed(s_open)));
        plan.submovements.push((Phase::Reach, cap_speed(s_close)));
    }
    let mut reach_wrist = sub(Profile::MinJerk);
    for c in [col::W_FE, col::W_AA] {
        reach_wrist.onset_s[c] = t_reach + rng.range(0.0, 0.1);
        reach_wrist.duration_s[c] = through_len * rng.range(0.6, 1.0);
        reach_wrist.delta[c] = (grasp[c] - start[c]) + rng.gauss(0.0, 0.02);
    }
    plan.submovements.push((Phase::Reach, cap_speed(open)));
    plan.submovements.push((Phase::Reach, cap_speed(close)));
    plan.submovements.push((Phase::Reach, cap_speed(through)));
    plan.submovements.push((Phase::Reach, cap_speed(reach_wrist)));
    // The thumb MCP extends while the hand opens and gives most of it back on closing
    // (real 01_11_ex03: T-MCPJ 0.39 → 0.66 → 0.60; 01_ex01: −0.12 → 0.47 → 0.28).
    // The thumb IP opens with it and closes on the object.
    let thumb_ext = rng.range(0.15, 0.5) * (0.4 + 0.6 * aperture) * person.overopen.min(1.2);
    let mut thumb_open = sub(Profile::MinJerk);
    thumb_open.onset_s[col::T_MCPJ] = t_reach + rng.range(0.0, 0.05);
    thumb_open.duration_s[col::T_MCPJ] = t_open * rng.range(0.5, 0.9);
    thumb_open.delta[col::T_MCPJ] = thumb_ext;
    thumb_open.onset_s[col::T_IPJ] = t_reach + rng.range(0.0, 0.08);
    thumb_open.duration_s[col::T_IPJ] = t_open * rng.range(0.5, 0.9);
    thumb_open.delta[col::T_IPJ] = 0.5 * thumb_ext * rng.range(0.3, 1.2);
    let mut thumb_close = sub(Profile::MinJerk);
    thumb_close.onset_s[col::T_MCPJ] = close_at;
    thumb_close.duration_s[col::T_MCPJ] = t_close * rng.range(0.7, 1.1);
    thumb_close.delta[col::T_MCPJ] = -thumb_ext * rng.range(0.3, 1.0);
    thumb_close.onset_s[col::T_IPJ] = close_at + rng.range(0.0, 0.05);
    thumb_close.duration_s[col::T_IPJ] = t_close * rng.range(0.7, 1.1);
    thumb_close.delta[col::T_IPJ] = -thumb_open.delta[col::T_IPJ];
    plan.submovements.push((Phase::Reach, cap_speed(thumb_open)));
    plan.submovements.push((Phase::Reach, cap_speed(thumb_close)));
    let mut contact = plan
        .submovements
        .iter()
        .filter(|(ph, s)| *ph == Phase::Reach && s.delta[col::W_FE] == 0.0)
        .map(|(_, s)| s.end_s())
        .fold(f64::NEG_INFINITY, f64::max);
    // Occasional corrective approach at the end of the reach.
    if rng.chance(0.25) {
        let mut fix = sub(Profile::MinJerk);
        let dur = rng.range(0.15, 0.3) / speed;
        for _ in 0..3 {
            let c = col::MCP[rng.below(4)];
            fix.onset_s[c] = contact - 0.05;
            fix.duration_s[c] = dur;
            fix.delta[c] += rng.gauss(0.0, 0.05);
        }
        let fix = cap_speed(fix);
        contact = contact.max(fix.end_s());
        plan.submovements.push((Phase::Reach, fix));
    }
    let reach_start = plan
        .submovements
        .iter()
        .map(|(_, s)| s.start_s())
        .fold(f64::INFINITY, f64::min);

    // ---- Grasp: squeeze, wrist transport, in-hand adjustments, maybe a regrasp.
    let mut hold = person.hold_s * rng.range(0.75, 1.3) / speed.sqrt();
    if uncontrolled {
        hold *= rng.range(0.9, 1.3);
    }
    let mut squeeze = sub(Profile::MinJerk);
    let tighten = rng.range(0.01, 0.06);
    for f in 0..4 {
        for c in [col::MCP[f], col::PIP[f]] {
            squeeze.onset_s[c] = contact - 0.03 + FINGER_LAG_S[f];
            squeeze.duration_s[c] = rng.range(0.2, 0.35);
            squeeze.delta[c] = -tighten * rng.range(0.5, 1.5);
        }
    }
    plan.submovements.push((Phase::Grasp, cap_speed(squeeze)));
    // Regrasp (uncontrolled): the hand changes to another plausible grasp while holding.
    if uncontrolled && rng.chance(0.15) {
        let options: Vec<(u32, f64)> =
            plausible_grasps(spec.object_id).iter().copied().filter(|&(g, _)| g != spec.grasp_id).collect();
        if !options.is_empty() {
            let weights: Vec<f64> = options.iter().map(|&(_, w)| w).collect();
            let g2 = options[rng.weighted(&weights)].0;
            let target = grasp_target(person, g2, seed, rng);
            let now = plan.final_posture();
            let mut re = sub(Profile::MinJerk);
            let at = contact + hold * rng.range(0.3, 0.6);
            for c in 0..N_SENSORS {
                if is_free(c) && c != col::W_FE && c != col::W_AA {
                    re.onset_s[c] = at + rng.range(0.0, 0.08);
                    re.duration_s[c] = rng.range(0.45, 0.8) / speed;
                    re.delta[c] = target[c] - now[c];
                }
            }
            hold += rng.range(0.6, 1.0);
            plan.submovements.push((Phase::Grasp, cap_speed(re)));
            plan.grasp_ids.push(g2);
        }
    }
    let release = contact + hold;
    // Wrist during transport: lift and carry, then put down. In uncontrolled transport
    // the forearm turns the object on the way (real 01_ex01: W-FE changes 4 times a
    // second), in controlled transport it is carried steadier (01_11_ex03: nearly still).
    let (sd_fe, sd_aa) = if uncontrolled { (0.15, 0.06) } else { (0.05, 0.03) };
    let (fe, aa) = (rng.gauss(0.0, sd_fe), rng.gauss(0.0, sd_aa));
    let back = rng.range(0.5, 1.0);
    for (at, k, len) in [(contact + rng.range(0.05, 0.2), 1.0, 0.45), (contact + hold * 0.5, -back, 0.4)] {
        let mut w = sub(Profile::MinJerk);
        for (c, a) in [(col::W_FE, fe), (col::W_AA, aa)] {
            w.onset_s[c] = at;
            w.duration_s[c] = (hold * len).max(0.2);
            w.delta[c] = k * a;
        }
        plan.submovements.push((Phase::Grasp, cap_speed(w)));
    }
    if uncontrolled {
        for _ in 0..1 + rng.below(3) {
            let mut w = sub(Profile::MinJerk);
            let at = rng.range(contact, (release - 0.3).max(contact + 0.05));
            for (c, sd) in [(col::W_FE, sd_fe), (col::W_AA, sd_aa)] {
                w.onset_s[c] = at + rng.range(0.0, 0.1);
                w.duration_s[c] = rng.range(0.25, 0.6);
                w.delta[c] = rng.gauss(0.0, sd);
            }
            plan.submovements.push((Phase::Grasp, cap_speed(w)));
        }
    }
    // Small in-hand adjustments: the grasp is held, not frozen.
    let n_adjust = (hold * rng.range(0.0, 2.0)) as usize;
    for _ in 0..n_adjust {
        let mut a = sub(Profile::MinJerk);
        let at = rng.range(contact + 0.2, (release - 0.3).max(contact + 0.25));
        let dur = rng.range(0.2, 0.5);
        for _ in 0..1 + rng.below(3) {
            let c = [
                col::T_TMCJ, col::T_MCPJ, col::T_IPJ, col::TI_AA, col::I_MCPJ, col::I_PIPJ, col::M_PIPJ, col::R_PIPJ,
                col::L_PIPJ, col::P_ARCH, col::W_FE, col::W_AA,
            ][rng.below(12)];
            let sd = match c {
                col::T_MCPJ | col::T_IPJ => 0.1,
                col::W_AA => 0.03,
                _ => 0.05,
            };
            a.onset_s[c] = at;
            a.duration_s[c] = dur;
            a.delta[c] += rng.gauss(0.0, sd);
        }
        plan.submovements.push((Phase::Grasp, cap_speed(a)));
    }

    // ---- Retract: fingers open (partly beyond rest), then relax; thumb and palm relax slowly.
    let now = plan.final_posture();
    let t_ro = 0.9 * rng.range(0.8, 1.3) / speed;
    let hyper2 = hyper * rng.range(0.3, 0.8);
    let pause = if rng.chance(0.1) { rng.range(0.1, 0.3) } else { 0.0 };
    let relax_at = release + t_ro * rng.range(0.7, 1.0) + pause;
    let relax_len = rng.range(0.45, 0.8) / speed;
    let mut ropen = sub(Profile::MinJerk);
    let mut relax = sub(Profile::MinJerk);
    for f in 0..4 {
        let lag = FINGER_LAG_S[f] * rng.range(0.5, 1.5);
        let (m, p) = (col::MCP[f], col::PIP[f]);
        let open_mcp = rest_end[m] + hyper2 * rng.range(0.8, 1.2);
        let open_pip = (rest_end[p] + 0.1 * hyper2).min(0.05);
        for (c, target) in [(m, open_mcp), (p, open_pip)] {
            ropen.onset_s[c] = release + lag + rng.range(0.0, 0.04);
            ropen.duration_s[c] = t_ro * rng.range(0.85, 1.15);
            ropen.delta[c] = target - now[c];
            relax.onset_s[c] = relax_at + lag;
            relax.duration_s[c] = relax_len * rng.range(0.85, 1.15);
            relax.delta[c] = rest_end[c] - target;
        }
    }
    // Thumb, palm and spread return slowly and late (real 01_11_ex03: T-TMCJ and TI-AA
    // take ~80 frames, still moving when the fingers are back).
    let tail = rng.range(0.02, 0.1);
    let mut slow = sub(Profile::MinJerk);
    slow.watched = false;
    let slow_len = rng.range(1.2, 2.0) / speed;
    for c in THROUGH_COLUMNS.iter().copied().chain([col::W_FE, col::W_AA]) {
        slow.onset_s[c] = release + rng.range(0.05, 0.3);
        slow.duration_s[c] = slow_len * rng.range(0.85, 1.1);
        let target = if c == col::P_ARCH { rest_end[c] - tail } else { rest_end[c] };
        slow.delta[c] = target - now[c];
    }
    // The thumb lets go of the object too: it extends and comes back with the slow
    // return (real 01_11_ex03: T-MCPJ 0.60 → 0.66 → rest).
    let mut thumb_release = sub(Profile::MinJerk);
    let let_go = rng.range(0.05, 0.3) * (0.4 + 0.6 * aperture);
    for (c, k) in [(col::T_MCPJ, 1.0), (col::T_IPJ, 0.5)] {
        thumb_release.onset_s[c] = release + rng.range(0.0, 0.08);
        thumb_release.duration_s[c] = t_ro * rng.range(0.4, 0.7);
        thumb_release.delta[c] = k * let_go * rng.range(0.5, 1.2);
    }
    let ropen = cap_speed(ropen);
    let relax = cap_speed(relax);
    // The retract ends when the fingers are back; thumb and palm may still be settling
    // (the slow relaxation to the flat hand belongs to the rest).
    let rest_s = ropen.end_s().max(relax.end_s());
    for c in [col::T_MCPJ, col::T_IPJ] {
        slow.delta[c] -= thumb_release.delta[c];
    }
    plan.submovements.push((Phase::Retract, ropen));
    plan.submovements.push((Phase::Retract, relax));
    plan.submovements.push((Phase::Retract, cap_speed(thumb_release)));
    plan.submovements.push((Phase::Retract, cap_speed(slow)));
    // ---- Rest: the palm arch settles slowly while the hand lies flat.
    let mut settle = sub(Profile::Relax);
    settle.watched = false;
    settle.onset_s[col::P_ARCH] = rest_s - rng.range(0.1, 0.4);
    settle.duration_s[col::P_ARCH] = rng.range(1.0, 2.0);
    settle.delta[col::P_ARCH] = tail;
    plan.submovements.push((Phase::Rest, settle));

    let end_s = rest_s + person.rest_after_s * rng.range(0.6, 1.5);
    plan.truth = PhaseTimes { reach_s: reach_start.max(0.05), grasp_s: contact, retract_s: release, rest_s, end_s };
    let shape = DriftShape {
        reach_s: plan.truth.reach_s,
        grasp_s: contact,
        retract_s: release,
        rest_s,
        end_s,
        // From a hand lying still (the held-out real recordings have quiet seconds with
        // a few value changes) to one that keeps settling.
        rest_gain: rng.range(0.05, 0.6),
        hold_gain: rng.range(0.05, 0.5),
        // People and moments differ: from a still hand to a restless one.
        gain: person.steadiness * rng.range(0.5, 1.4),
        // Uncontrolled transport: from a steady forearm to one that turns the object on
        // the way (real 01_ex01, 02_i_r_ex02); controlled: steadier (01_11_ex03).
        wrist_gain: if uncontrolled { rng.range(0.3, 1.6) } else { rng.range(0.1, 0.9) },
    };
    plan.drift = Drift::draw(&shape, rng);
    // Its own stream, so the other draws stay as they were.
    let mut pace = Rng::for_keys(seed, &[0x5741_5250, uncontrolled as u64, u64::from(spec.subject), u64::from(spec.trial)]);
    let sd = WARP_SD_S * pace.range(0.5, 1.5);
    plan.warp = Warp::draw(end_s, sd, &mut pace);
    plan
}

/// Typical sd (s) of the movements' time warp ([`Warp`]).
pub const WARP_SD_S: f64 = 0.04;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::synth::protocol::{SynthSetup, TrialSpec};

    fn spec(grasp: u32, object: u32) -> TrialSpec {
        TrialSpec { setup: SynthSetup::Controlled, subject: 1, trial: 1, object_id: object, grasp_id: grasp, repetition: 1 }
    }

    #[test]
    fn profiles_are_smooth_monotone_and_end_at_one() {
        let mut prev = 0.0;
        for i in 0..=100 {
            let t = i as f64 / 100.0;
            let (a, b) = (min_jerk(t), relax_profile(t));
            assert!(a >= prev - 1e-12 && (0.0..=1.0).contains(&b));
            prev = a;
        }
        assert_eq!((min_jerk(0.0), min_jerk(1.0), relax_profile(1.0)), (0.0, 1.0, 1.0));
        assert!((min_jerk(0.5) - 0.5).abs() < 1e-12);
        assert!(relax_profile(0.5) > 0.8, "relaxation is front-loaded");
    }

    #[test]
    fn phases_are_ordered_and_reach_ends_in_the_grasp_posture() {
        let person = Person::new(4, 1);
        for k in 0..50 {
            let mut rng = Rng::new(k);
            let plan = plan_motion(&spec(11, 1), &person, 4, &mut rng);
            let t = plan.truth;
            assert!(0.0 < t.reach_s && t.reach_s < t.grasp_s && t.grasp_s < t.retract_s && t.retract_s < t.rest_s && t.rest_s < t.end_s, "{t:?}");
            let reach = t.grasp_s - t.reach_s;
            assert!((0.5..2.5).contains(&reach), "reach {reach}");
            // At grasp onset the fingers are closed on the ball (PIPs well flexed) …
            let g = plan.posture_at(t.grasp_s);
            assert!(g[col::M_PIPJ] < person.rest_rad[col::M_PIPJ] - 0.6, "{g:?}");
            // … and at the end the hand is back near rest.
            let r = plan.posture_at(t.end_s + 5.0);
            for c in 0..N_SENSORS {
                assert!((r[c] - person.rest_rad[c]).abs() < 0.25, "column {c}");
            }
        }
    }

    #[test]
    fn reach_over_opens_beyond_rest_for_a_ball() {
        let person = Person { overopen: 1.2, ..Person::new(4, 1) };
        let mut rng = Rng::new(3);
        let plan = plan_motion(&spec(11, 1), &person, 4, &mut rng);
        assert!(plan.overopens);
        let t = plan.truth;
        let most_open = (0..100)
            .map(|i| plan.posture_at(t.reach_s + (t.grasp_s - t.reach_s) * i as f64 / 100.0)[col::M_MCPJ])
            .fold(f64::NEG_INFINITY, f64::max);
        assert!(most_open > plan.start[col::M_MCPJ] + 0.2, "{most_open}");
    }
}
