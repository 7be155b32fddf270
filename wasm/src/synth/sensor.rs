//! The CyberGlove as the database recorded it: quantised, dead-banded sensor values, the
//! database's derived columns, and timestamps from a coarse clock.
//!
//! Everything here is measured on the database's real recordings (kept beside the
//! repository, not in it; the integration test `synth_realism` re-measures it):
//! - **Grid**: each measured sensor's value is an exact multiple of a per-sensor step
//!   ([`GRID_STEP_RAD`], e.g. T-TMCJ 0.01584 rad: `-0.68112 = −43 × 0.01584`).
//! - **Dead band**: between consecutive frames a value changes by 4 grid steps (≈ 75 % of
//!   all changes), 5 (≈ 20 %), rarely more (fast motion) or 1–3 (≈ 2.5 %). So the
//!   recorded value holds until the signal has moved [`DEADBAND_STEPS`] steps away; sensor
//!   noise below that is invisible, and a ±1-step flicker (a change and back within 3
//!   frames) is rare: 0–0.3 per 1000 sensor-frames in the real transports. A reading far
//!   behind a fast signal follows it a band a frame, and jumps now and then
//!   ([`JUMP_STEPS`]).
//! - **Abductions**: MI-AA, RM-AA, LR-AA and I-AA are not on a grid themselves, but their
//!   differences are — `I−MI`, `MI−RM`, `RM−LR` are exact multiples of
//!   [`ABDUCTION_DIFF_STEP_RAD`] (0.00449, 0.00612, 0.00596) and change in steps of 4 like
//!   the others — and `I-AA + 2.03226·MI-AA + RM-AA = 0`. So the database computed the
//!   four columns from three relative abduction sensors; we do the same.
//! - **DIPs** are `0.32·PIP·|PIP + 0.53124|` of the recorded PIP (no DIP sensors).
//! - **Zero** is written `-0.00000` in every real file (never `0.00000`).
//! - **Clock**: the glove is read on the ticks of a 15.625 ms clock (64 Hz, the Windows
//!   timer), 60 times a second, and each sample is stamped with its tick truncated to ms.
//!   That gives the real files' steps of 15 and 16 ms and, every 14–15 frames, one of
//!   31–32 ms (≈ 6.8 % of steps). Those long steps span two ticks of motion: over the five
//!   real recordings a sensor changes by 9 or more grid steps 7.6 times as often across a
//!   31–32 ms step as across a 15–16 ms one (5.6–20 times in four of them; `04_ex01`, with
//!   20 long steps, shows no difference), and by one dead band 1.3–2.0 times as often.
//!   So a sample is taken at its tick, not at an even 60 Hz time. Real losses beyond that
//!   are rarer ([`DROP_P`]).
use super::postures::{dip_from_pip, col, Posture, ABDUCTION_COUPLING};
use super::rng::Rng;
use crate::io::graspdb14::N_SENSORS;

/// Grid step per column (rad) measured on the real files; 0 for the columns that are not
/// on a grid of their own (DIPs, the four abductions).
pub const GRID_STEP_RAD: [f64; N_SENSORS] = [
    0.01584, 0.01459, 0.01427, 0.00502, 0.01616, 0.01459, 0.0, 0.0, 0.01725, 0.01804, 0.0, 0.0,
    0.01757, 0.01788, 0.0, 0.0, 0.01663, 0.01820, 0.0, 0.0, 0.00910, 0.00863, 0.00392,
];

/// Grid steps (rad) of the abduction differences `I-AA − MI-AA`, `MI-AA − RM-AA`,
/// `RM-AA − LR-AA` (exact on every real frame).
pub const ABDUCTION_DIFF_STEP_RAD: [f64; 3] = [0.00449, 0.00612, 0.00596];

/// Grid steps a signal must move before the recorded value follows (the modal change
/// between consecutive real frames).
pub const DEADBAND_STEPS: i64 = 4;

/// A reading more than a dead band (and a step) behind its signal mostly moves one dead
/// band towards it; it catches up at once with chance [`CATCH_UP_P`] per frame, and always
/// from [`JUMP_STEPS`] behind. In the real recordings a change of exactly 6 grid steps is
/// 2 of 1 411 isolated finger-MCP changes (isolated: no change the frame before or after),
/// while fast motion runs in consecutive changes of 4–5 steps broken by jumps of 9 or more.
/// Snapping to the signal on every exceedance gives 6–8-step changes wherever a joint
/// moves at 2–4 steps a frame (0.08–0.17 of the fingers' changes against 0.03–0.06 real).
/// The two constants are fitted to the three fitted recordings' change sizes (docs/synthetic.md).
pub const JUMP_STEPS: i64 = 9;

/// Chance per frame that a reading behind by less than [`JUMP_STEPS`] catches up at once.
pub const CATCH_UP_P: f64 = 0.3;

/// Sensor noise before the dead band, in grid steps (sd); with the dead band it gives the
/// real files' rare flicker.
pub const NOISE_SD_STEPS: f64 = 0.45;

/// Chance that a sub-dead-band difference of 1–3 steps is passed through, per crossing of
/// a grid line by the moving signal (not per frame: a still signal next to its held value
/// never leaks). The real files' 1–3-step changes are ≈ 1–3 % of a sensor's changes and
/// never on the wrist, whose smallest real change is 3 grid steps.
pub const SMALL_CHANGE_P: f64 = 0.02;

/// Glove sample period (s): 60 Hz (paper §3).
pub const SAMPLE_PERIOD_S: f64 = 1.0 / 60.0;

/// Period of the clock that stamps the samples (ms): 1/64 s.
pub const CLOCK_TICK_MS: f64 = 15.625;

/// Chance per frame that the glove loses a sample (a real extra gap).
pub const DROP_P: f64 = 0.001;

/// The 18 channels the glove quantises: the 15 measured columns and the 3 abduction
/// differences (channel 15 + k is difference k).
const DIRECT: [usize; 15] = [
    col::T_TMCJ, col::T_MCPJ, col::T_IPJ, col::TI_AA, col::I_MCPJ, col::I_PIPJ, col::M_MCPJ,
    col::M_PIPJ, col::R_MCPJ, col::R_PIPJ, col::L_MCPJ, col::L_PIPJ, col::P_ARCH, col::W_FE,
    col::W_AA,
];

/// Rounds to the files' 5 decimals (the in-memory trial then equals what is read back).
pub fn round5(v: f64) -> f64 {
    let r = (v * 1e5).round() / 1e5;
    if r == 0.0 {
        -0.0
    } else {
        r
    }
}

/// One quantised channel: grid, noise, dead band.
#[derive(Clone, Debug)]
struct Channel {
    step: f64,
    /// Chance of a sub-dead-band change per grid-line crossing.
    small_p: f64,
    held: Option<i64>,
    /// The noise-free signal's grid cell at the previous frame.
    cell: i64,
}

impl Channel {
    fn new(step: f64, small_p: f64) -> Channel {
        Channel { step, small_p, held: None, cell: 0 }
    }

    fn sample(&mut self, value: f64, rng: &mut Rng) -> i64 {
        let cell = (value / self.step).round() as i64;
        let k = (value / self.step + rng.gauss(0.0, NOISE_SD_STEPS)).round() as i64;
        let held = match self.held {
            None => k,
            Some(h) => {
                let d = (k - h).abs();
                let crossed = cell != self.cell;
                if d > DEADBAND_STEPS + 1 && d < JUMP_STEPS && !rng.chance(CATCH_UP_P) {
                    // Behind by more than a band: one band towards the signal.
                    h + (k - h).signum() * DEADBAND_STEPS
                } else if d >= DEADBAND_STEPS || (d > 0 && crossed && rng.chance(self.small_p)) {
                    k
                } else {
                    h
                }
            }
        };
        self.cell = cell;
        self.held = Some(held);
        held
    }
}

/// Turns noise-free postures (one per frame) into recorded glove values: frame-major
/// `n_frames × 23`, rad, rounded to 5 decimals, derived columns as the database computes
/// them.
pub fn record(postures: &[Posture], rng: &mut Rng) -> Vec<f64> {
    let small = |c: usize| if c == col::W_FE || c == col::W_AA || c == col::TI_AA { 0.0 } else { SMALL_CHANGE_P };
    let mut direct: Vec<Channel> = DIRECT.iter().map(|&c| Channel::new(GRID_STEP_RAD[c], small(c))).collect();
    let mut abd: Vec<Channel> = ABDUCTION_DIFF_STEP_RAD.iter().map(|&s| Channel::new(s, SMALL_CHANGE_P)).collect();
    let mut out = Vec::with_capacity(postures.len() * N_SENSORS);
    for p in postures {
        let mut row = [0.0; N_SENSORS];
        for (ch, &c) in direct.iter_mut().zip(DIRECT.iter()) {
            let k = ch.sample(p[c], rng);
            row[c] = round5(k as f64 * ch.step);
        }
        // The glove's relative abduction sensors, from the absolute abductions.
        let i_aa = -ABDUCTION_COUPLING * p[col::MI_AA] - p[col::RM_AA];
        let diffs = [i_aa - p[col::MI_AA], p[col::MI_AA] - p[col::RM_AA], p[col::RM_AA] - p[col::LR_AA]];
        let mut d = [0.0; 3];
        for k in 0..3 {
            d[k] = round5(abd[k].sample(diffs[k], rng) as f64 * abd[k].step);
        }
        let mi = round5(-(d[0] - d[1]) / (2.0 + ABDUCTION_COUPLING));
        row[col::MI_AA] = mi;
        row[col::I_AA] = round5(mi + d[0]);
        row[col::RM_AA] = round5(mi - d[1]);
        row[col::LR_AA] = round5(row[col::RM_AA] - d[2]);
        for (dip, pip) in col::DIP.iter().zip(col::PIP) {
            row[*dip] = round5(dip_from_pip(row[pip]));
        }
        out.extend_from_slice(&row);
    }
    out
}

/// Sample and stamp times of a recording.
#[derive(Clone, Debug, PartialEq)]
pub struct Clock {
    /// When each kept sample was taken (s from the first), for evaluating the motion.
    pub sample_s: Vec<f64>,
    /// Its stamp, ms after midnight (the 15.625 ms clock, truncated to ms).
    pub stamp_ms: Vec<i64>,
}

/// Samples covering `duration_s` from `start_ms` (ms after midnight): 60 a second on the
/// ticks of the coarse clock (the first tick at or after each even 60 Hz time, with tiny
/// jitter), a rare lost sample, each stamped with its tick.
pub fn clock(duration_s: f64, start_ms: f64, rng: &mut Rng) -> Clock {
    let period = SAMPLE_PERIOD_S * rng.range(0.9995, 1.0005);
    let phase_ms = rng.range(0.0, CLOCK_TICK_MS);
    let n = (duration_s / period).floor() as usize + 1;
    let mut sample_s = Vec::with_capacity(n);
    let mut stamp_ms = Vec::with_capacity(n);
    let mut j = 0usize;
    while sample_s.len() < n {
        let t = j as f64 * period + rng.gauss(0.0, 0.0003);
        j += 1;
        if j > 1 && rng.chance(DROP_P) {
            continue;
        }
        let abs_ms = start_ms + t.max(0.0) * 1000.0;
        let tick_ms = phase_ms + ((abs_ms - phase_ms) / CLOCK_TICK_MS).ceil() * CLOCK_TICK_MS;
        let stamp = tick_ms.floor() as i64;
        if let Some(&last) = stamp_ms.last() {
            if stamp <= last {
                continue; // one sample per tick; jitter cannot reorder them
            }
        }
        sample_s.push(((tick_ms - start_ms) / 1000.0).max(0.0));
        stamp_ms.push(stamp);
    }
    Clock { sample_s, stamp_ms }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::synth::postures::{complete, REST_MEAN_RAD};

    #[test]
    fn values_sit_on_the_grid_and_abductions_follow_the_coupling() {
        let mut rng = Rng::new(1);
        let mut frames = Vec::new();
        for i in 0..300 {
            let mut p = REST_MEAN_RAD;
            let s = i as f64 / 300.0;
            p[col::I_PIPJ] -= 1.2 * s;
            p[col::RM_AA] += 0.3 * s;
            p[col::T_TMCJ] -= s;
            complete(&mut p);
            frames.push(p);
        }
        let rec = record(&frames, &mut rng);
        for row in rec.chunks(N_SENSORS) {
            for &c in DIRECT.iter() {
                let k = row[c] / GRID_STEP_RAD[c];
                assert!((k - k.round()).abs() < 1e-6, "column {c}: {}", row[c]);
            }
            assert!((row[col::I_AA] + ABDUCTION_COUPLING * row[col::MI_AA] + row[col::RM_AA]).abs() < 3e-5);
            let d = (row[col::RM_AA] - row[col::LR_AA]) / ABDUCTION_DIFF_STEP_RAD[2];
            assert!((d - d.round()).abs() < 1e-6);
            assert!((row[col::I_DIPJ] - dip_from_pip(row[col::I_PIPJ])).abs() < 6e-6);
        }
        // Slow motion moves in dead-band steps of 4.
        let ks: Vec<i64> = rec.chunks(N_SENSORS).map(|r| (r[col::I_PIPJ] / GRID_STEP_RAD[col::I_PIPJ]).round() as i64).collect();
        let changes: Vec<i64> = ks.windows(2).map(|w| (w[1] - w[0]).abs()).filter(|&d| d > 0).collect();
        let fours = changes.iter().filter(|&&d| d == 4 || d == 5).count();
        assert!(fours * 10 >= changes.len() * 9, "{changes:?}");
    }

    #[test]
    fn a_fast_joint_moves_a_band_a_frame_and_jumps_now_and_then() {
        let mut rng = Rng::new(3);
        let step = GRID_STEP_RAD[col::I_MCPJ];
        // 3 grid steps a frame for 2 s and back, the speed that snapping turned into 6s.
        let frames: Vec<Posture> = (0..240)
            .map(|i| {
                let mut p = REST_MEAN_RAD;
                p[col::I_MCPJ] -= step * 3.0 * (if i < 120 { i } else { 240 - i }) as f64;
                complete(&mut p);
                p
            })
            .collect();
        let rec = record(&frames, &mut rng);
        let ks: Vec<i64> = rec.chunks(N_SENSORS).map(|r| (r[col::I_MCPJ] / step).round() as i64).collect();
        let changes: Vec<i64> = ks.windows(2).map(|w| (w[1] - w[0]).abs()).filter(|&d| d > 0).collect();
        let bands = changes.iter().filter(|&&d| d == 4 || d == 5).count();
        let middle = changes.iter().filter(|&&d| (6..JUMP_STEPS).contains(&d)).count();
        assert!(bands * 10 >= changes.len() * 7, "{changes:?}");
        assert!(middle * 4 <= changes.len(), "{changes:?}");
        // The reading never falls more than a jump behind the signal.
        let true_k: Vec<f64> = frames.iter().map(|p| p[col::I_MCPJ] / step).collect();
        assert!(ks.iter().zip(&true_k).all(|(&k, &t)| (k as f64 - t).abs() < (JUMP_STEPS + 3) as f64));
    }

    #[test]
    fn a_still_hand_rarely_flickers() {
        let mut rng = Rng::new(2);
        let mut p = REST_MEAN_RAD;
        complete(&mut p);
        let rec = record(&vec![p; 2000], &mut rng);
        let mut changes = 0;
        for c in 0..N_SENSORS {
            for w in rec.chunks(N_SENSORS).collect::<Vec<_>>().windows(2) {
                if w[0][c] != w[1][c] {
                    changes += 1;
                }
            }
        }
        // Real rests: a few changes per 1000 sensor-frames, never a constant jitter.
        assert!(changes < 200, "{changes}");
    }

    #[test]
    fn zero_is_written_negative_like_the_real_files() {
        assert_eq!(format!("{:8.5}", round5(0.000001)), "-0.00000");
        assert_eq!(format!("{:8.5}", round5(0.123456)), " 0.12346");
    }

    #[test]
    fn clock_steps_are_15_16_ms_with_one_31_32_ms_every_15_frames() {
        let mut rng = Rng::new(5);
        let c = clock(60.0, 8.0 * 3_600_000.0, &mut rng);
        let mut hist = std::collections::BTreeMap::new();
        for w in c.stamp_ms.windows(2) {
            *hist.entry(w[1] - w[0]).or_insert(0usize) += 1;
        }
        let n = c.stamp_ms.len() - 1;
        let small = hist.get(&15).unwrap_or(&0) + hist.get(&16).unwrap_or(&0);
        let big = hist.get(&31).unwrap_or(&0) + hist.get(&32).unwrap_or(&0);
        assert!(small + big + 8 >= n, "{hist:?}");
        let frac = big as f64 / n as f64;
        assert!((0.055..0.08).contains(&frac), "{hist:?}");
        let mean_ms = (c.stamp_ms[n] - c.stamp_ms[0]) as f64 / n as f64;
        assert!((mean_ms - 16.67).abs() < 0.1, "{mean_ms}");
        // Each sample is taken at its tick: a 31–32 ms step spans two ticks of motion.
        for (&t, &stamp) in c.sample_s.iter().zip(&c.stamp_ms) {
            let lag_ms = 8.0 * 3_600_000.0 + t * 1000.0 - stamp as f64;
            assert!((0.0..1.0).contains(&lag_ms), "{lag_ms}");
        }
    }
}
