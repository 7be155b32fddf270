//! The hand is never still: a small, slow random motion on top of the planned movements,
//! in every phase, holds and rests included.
//!
//! A real glove wearer's thumb and wrist wander while the arm carries the hand, the
//! fingers shift on the object, the resting hand settles: in the real GraspDB14 recordings
//! thumb MCP and wrist flexion change value about five times a second and turn back often
//! (a third of the changes reverse the previous one), where a sum of one-way planned
//! movements would change them once or twice a second, always the same way. There is no
//! tremor to model at the glove's quantisation (a 4-step dead band of 0.035–0.07 rad hides
//! anything of physiological-tremor size); what shows is this wandering of one to two dead
//! bands at 1–4 Hz.
//!
//! Per free column the drift is a random sequence of knots (time, offset) joined by
//! minimum-jerk segments: knot spacing 0.08–0.3 s on thumb and wrist, 0.1–0.4 s elsewhere (half-cycles of
//! 1.25–6 Hz), offsets
//! normal with a per-column sd of a fraction of that column's dead band, scaled by an
//! envelope that is lower at rest and while the object is held than while the hand
//! moves (a held grasp varies little between repetitions: the paper's real repetitions
//! of a grasp cluster together, Table 3). Only `+ − × /` (no `sin`), so the bytes stay
//! the same on every platform.
use super::motion::min_jerk;
use super::postures::{col, is_free, Posture};
use super::rng::Rng;
use super::sensor::{ABDUCTION_DIFF_STEP_RAD, DEADBAND_STEPS, GRID_STEP_RAD};
use crate::io::graspdb14::N_SENSORS;

/// Drift sd per column in dead bands of that column (while the hand moves), fitted on
/// the real recordings `01_11_ex03`, `01_ex01` and `02_i_r_ex02` (docs/synthetic.md): thumb
/// and PIPs wander most (real: thumb MCP/IP and PIPs change on 10–15 % of frame steps, a
/// quarter to a third of the changes reversing the previous one), the palm and wrist a
/// dead band, the MCPs and the abduction sensors little (real MCPs change less often than
/// PIPs, LR-AA rarely more than three times a second).
pub fn drift_deadbands(c: usize) -> f64 {
    match c {
        col::T_MCPJ | col::T_IPJ => 1.3,
        col::T_TMCJ => 0.8,
        col::TI_AA => 0.45,
        col::W_FE => 0.9,
        col::W_AA => 0.65,
        col::P_ARCH => 1.0,
        col::MI_AA | col::RM_AA | col::LR_AA => 0.2,
        col::I_MCPJ | col::M_MCPJ | col::R_MCPJ | col::L_MCPJ => 0.3,
        _ => 1.0, // finger PIPs
    }
}

/// How much one column's drift differs between trials, as the `spread` of
/// [`Rng::log_uniform_factor`]: each trial scales each column's drift sd by 0.10–2.5 (mean
/// square 1, so the fitted [`drift_deadbands`] stay the average), and in one trial the
/// thumb wanders while the little finger lies still, in the next the other way round.
/// The real recordings differ column by column: against one drift sd per column for every
/// trial, `04_ex01` and `10_ex01` move their ring and little PIPs and their wrist less,
/// `02_i_r_ex02` its wrist more, `01_ex01` its thumb more (docs/synthetic.md, "The
/// realism test").
pub const COLUMN_SPREAD: f64 = 1.6;

/// Dead band (rad) of column `c`: [`DEADBAND_STEPS`] grid steps (for the abductions, of
/// the relative sensor that moves them).
pub fn deadband_rad(c: usize) -> f64 {
    let step = match c {
        col::MI_AA => ABDUCTION_DIFF_STEP_RAD[1],
        col::RM_AA => ABDUCTION_DIFF_STEP_RAD[1],
        col::LR_AA => ABDUCTION_DIFF_STEP_RAD[2],
        _ => GRID_STEP_RAD[c],
    };
    step * DEADBAND_STEPS as f64
}

/// One layer of knots of one column.
#[derive(Clone, Debug, PartialEq, Default)]
struct Knots {
    t: Vec<f64>,
    v: Vec<f64>,
}

impl Knots {
    /// Knots from before 0 to past `end_s`, spacing uniform in `[lo, hi)` s, offsets
    /// normal with sd `sd · gain(t)`.
    fn draw(end_s: f64, lo: f64, hi: f64, sd: f64, gain: &dyn Fn(f64) -> f64, rng: &mut Rng) -> Knots {
        let mut k = Knots::default();
        let mut t = -rng.range(0.0, hi);
        while t < end_s + hi {
            k.t.push(t);
            k.v.push(rng.gauss(0.0, sd * gain(t)));
            t += rng.range(lo, hi);
        }
        k.t.push(t);
        k.v.push(rng.gauss(0.0, sd * gain(t)));
        k
    }

    fn at(&self, t_s: f64) -> f64 {
        // First knot after t_s (knots are sorted and span every frame time).
        let i = self.t.partition_point(|&x| x <= t_s);
        if i == 0 {
            return self.v[0];
        }
        if i >= self.t.len() {
            return *self.v.last().unwrap_or(&0.0);
        }
        let (t0, t1) = (self.t[i - 1], self.t[i]);
        let s = min_jerk((t_s - t0) / (t1 - t0));
        self.v[i - 1] + (self.v[i] - self.v[i - 1]) * s
    }
}

/// A trial's drift: offsets per free column as a function of time.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Drift {
    layers: Vec<(usize, Knots)>,
}

/// How the drift varies over a trial: the phase boundaries (s) and the gain at rest.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DriftShape {
    /// Reach start (s).
    pub reach_s: f64,
    /// Grasp start (s).
    pub grasp_s: f64,
    /// Retract start (s).
    pub retract_s: f64,
    /// Final rest start (s).
    pub rest_s: f64,
    /// End of the recording (s).
    pub end_s: f64,
    /// Gain before the reach and after the retract (the hand lies on the table).
    pub rest_gain: f64,
    /// Gain while the object is held (from 0.2 s after the grasp starts to 0.1 s before
    /// the release).
    pub hold_gain: f64,
    /// Overall gain of this trial (person and moment).
    pub gain: f64,
    /// Wrist gain of this trial (the forearm moves more when the object is carried freely).
    pub wrist_gain: f64,
}

impl Drift {
    /// Draws the drift of one trial.
    pub fn draw(shape: &DriftShape, rng: &mut Rng) -> Drift {
        let s = *shape;
        let envelope = move |t: f64| -> f64 {
            // 1 from shortly before the reach to shortly after the retract, rest_gain
            // outside, hold_gain while holding, linear ramps of 0.3 s.
            let up = ((t - (s.reach_s - 0.3)) / 0.3).clamp(0.0, 1.0);
            let down = ((s.rest_s + 0.3 - t) / 0.3).clamp(0.0, 1.0);
            let moving = s.rest_gain + (1.0 - s.rest_gain) * up.min(down);
            // Lower while the object is held still between lift and release.
            let into = ((t - (s.grasp_s + 0.2)) / 0.3).clamp(0.0, 1.0);
            let out = (((s.retract_s - 0.1) - t) / 0.3).clamp(0.0, 1.0);
            moving * (1.0 - (1.0 - s.hold_gain) * into.min(out))
        };
        let mut layers = Vec::new();
        for c in 0..N_SENSORS {
            if !is_free(c) {
                continue;
            }
            let wrist = c == col::W_FE || c == col::W_AA;
            let g = s.gain * if wrist { s.wrist_gain } else { 1.0 };
            let sd = drift_deadbands(c) * deadband_rad(c) * g * rng.log_uniform_factor(COLUMN_SPREAD);
            let (lo, hi) = match c {
                col::T_MCPJ | col::T_IPJ | col::W_FE | col::W_AA => (0.08, 0.3),
                _ => (0.1, 0.4),
            };
            layers.push((c, Knots::draw(s.end_s, lo, hi, sd, &envelope, rng)));
        }
        Drift { layers }
    }

    /// Adds the drift at `t_s` to the free columns of `p` (derived columns untouched).
    pub fn add_to(&self, p: &mut Posture, t_s: f64) {
        for (c, k) in &self.layers {
            p[*c] += k.at(t_s);
        }
    }
}

/// Intermittency of voluntary movement: a planned movement does not unfold at the smooth
/// pace of its minimum-jerk profile but in pulses of a few hundred ms (in the real
/// recordings' moving windows the summed speed has two to four times the power share at
/// 3–5 Hz that smooth minimum-jerk submovements give). Modelled as a
/// small, smooth, monotone warp of the movements' time: the plan is evaluated at
/// `t + offset(t)`, the offset a knot sequence at 0.08–0.2 s (half-cycles of 2.5–6 Hz)
/// whose slope stays under [`WARP_MAX_SLOPE`], so time never runs backwards.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Warp {
    knots: Option<Knots>,
}

/// Largest slope of a warp segment's straight line (the minimum-jerk joint's peak slope is
/// 1.875 times that, under 1).
pub const WARP_MAX_SLOPE: f64 = 0.5;

impl Warp {
    /// Draws a warp over `[0, end_s]` with offsets of sd `sd_s` seconds.
    pub fn draw(end_s: f64, sd_s: f64, rng: &mut Rng) -> Warp {
        let mut k = Knots::default();
        let (lo, hi) = (0.08, 0.2);
        let mut t = -rng.range(0.0, hi);
        let mut v = 0.0;
        while t < end_s + hi {
            k.t.push(t);
            k.v.push(v);
            let dt = rng.range(lo, hi);
            let lim = WARP_MAX_SLOPE * dt;
            v = (v + rng.gauss(0.0, sd_s)).clamp(-2.0 * sd_s, 2.0 * sd_s);
            v = v.clamp(k.v[k.v.len() - 1] - lim, k.v[k.v.len() - 1] + lim);
            t += dt;
        }
        k.t.push(t);
        k.v.push(v);
        Warp { knots: Some(k) }
    }

    /// The movements' time at clock time `t_s`.
    pub fn at(&self, t_s: f64) -> f64 {
        match &self.knots {
            Some(k) => t_s + k.at(t_s),
            None => t_s,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn shape() -> DriftShape {
        DriftShape { reach_s: 0.5, grasp_s: 1.5, retract_s: 2.5, rest_s: 3.5, end_s: 4.5, rest_gain: 0.4, hold_gain: 0.5, gain: 1.0, wrist_gain: 1.0 }
    }

    #[test]
    fn drift_is_smooth_small_and_turns_back() {
        let d = Drift::draw(&shape(), &mut Rng::new(3));
        let n = 270;
        let xs: Vec<f64> = (0..n)
            .map(|i| {
                let mut p = [0.0; N_SENSORS];
                d.add_to(&mut p, i as f64 / 60.0);
                p[col::W_FE]
            })
            .collect();
        // Small: within a few dead bands; smooth: no jump over a frame bigger than a
        // fraction of a dead band.
        let band = deadband_rad(col::W_FE);
        assert!(xs.iter().all(|x| x.abs() < 6.0 * band), "{xs:?}");
        assert!(xs.windows(2).all(|w| (w[1] - w[0]).abs() < 0.5 * band));
        // It turns back: the sign of its slope changes several times in 4.5 s.
        let turns = xs.windows(3).filter(|w| (w[1] - w[0]) * (w[2] - w[1]) < 0.0).count();
        assert!(turns >= 4, "{turns}");
        // Derived columns are untouched.
        let mut p = [0.0; N_SENSORS];
        d.add_to(&mut p, 1.0);
        assert_eq!(p[col::I_DIPJ], 0.0);
        assert_eq!(p[col::I_AA], 0.0);
    }

    #[test]
    fn warp_is_small_and_monotone() {
        let w = Warp::draw(10.0, 0.02, &mut Rng::new(4));
        let ts: Vec<f64> = (0..6000).map(|i| w.at(i as f64 / 600.0)).collect();
        assert!(ts.windows(2).all(|p| p[1] > p[0]));
        assert!((0..6000).all(|i| (ts[i] - i as f64 / 600.0).abs() <= 0.04 + 1e-12));
        assert_eq!(Warp::default().at(1.25), 1.25);
    }

    #[test]
    fn same_stream_same_drift() {
        assert_eq!(Drift::draw(&shape(), &mut Rng::new(9)), Drift::draw(&shape(), &mut Rng::new(9)));
    }
}
