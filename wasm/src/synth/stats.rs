//! Statistics of a set of trials, for comparing generated with real ones side by side
//! (docs/synthetic.md, "Evidence"): per-sensor ranges and steps, how often and by how much values
//! change, fingertip speeds through the hand model, annotated phase durations, sampling
//! steps, and how well the database's derived-column rules hold.
use super::postures::{col, dip_from_pip, ABDUCTION_COUPLING};
use super::sensor::GRID_STEP_RAD;
use crate::base::smooth::smooth;
use crate::baselines::speed::feature_speed_mm_s;
use crate::io::graspdb14::{Annotation, Trial, N_SENSORS};
use crate::kinematics::hand_model::{HandModel, WristMode};

/// Percentiles reported for speeds.
pub const SPEED_PERCENTILES: [f64; 6] = [10.0, 25.0, 50.0, 75.0, 90.0, 99.0];

/// Classes of a value change between consecutive frames, in grid steps: 1–3, 4, 5, 6–8, ≥ 9.
pub const CHANGE_CLASSES: [&str; 5] = ["1-3", "4", "5", "6-8", ">=9"];

/// Statistics of one set of trials.
#[derive(Clone, Debug, PartialEq)]
pub struct SetStats {
    /// Number of trials.
    pub trials: usize,
    /// Number of frames over all trials.
    pub frames: usize,
    /// Per sensor: lowest and highest value (rad).
    pub range_rad: [(f64, f64); N_SENSORS],
    /// Per sensor: smallest positive gap between distinct values (rad): the grid step.
    pub grid_rad: [f64; N_SENSORS],
    /// Per sensor: the most frequent change between consecutive frames (rad).
    pub modal_change_rad: [f64; N_SENSORS],
    /// Share of values of the gridded sensors that are a whole number of
    /// [`GRID_STEP_RAD`] steps.
    pub on_grid_share: f64,
    /// Changes of gridded sensors by [`CHANGE_CLASSES`], as shares of all changes.
    pub change_classes: [f64; 5],
    /// Value changes per 1000 sensor-frames (gridded sensors).
    pub changes_per_1000: f64,
    /// ±1-step flickers (a change undone within 3 frames) per 1000 sensor-frames.
    pub flicker_per_1000: f64,
    /// Largest |DIP − 0.32·PIP·|PIP + 0.53124|| over the four fingers (rad).
    pub dip_rule_max_rad: f64,
    /// Largest |I-AA + c·MI-AA + RM-AA| (rad).
    pub abduction_rule_max_rad: f64,
    /// Mean fingertip speed (five feature points, 5-frame smoothing) percentiles, mm/s.
    pub speed_mm_s: [f64; 6],
    /// Sampling steps: shares of 15, 16, 31, 32 ms and of anything else.
    pub step_ms_shares: [f64; 5],
    /// Mean estimated sample rate (Hz).
    pub rate_hz: f64,
    /// Dropped samples (reader's estimate) per 1000 frames.
    pub dropped_per_1000: f64,
    /// Annotated trials.
    pub annotated: usize,
    /// Frames per annotated phase (5-phase annotations only), per phase in order.
    pub phase_frames: [Vec<usize>; 5],
}

fn percentile(sorted: &[f64], p: f64) -> f64 {
    if sorted.is_empty() {
        return 0.0;
    }
    let k = ((p / 100.0) * (sorted.len() - 1) as f64).round() as usize;
    sorted[k.min(sorted.len() - 1)]
}

/// Rounds rad to the files' 5 decimals as an integer (for exact comparisons).
fn units5(v: f64) -> i64 {
    (v * 1e5).round() as i64
}

/// Statistics of `trials` (each with its annotation if any), fingertips through `model`.
pub fn set_stats(trials: &[(&Trial, Option<&Annotation>)], model: &HandModel) -> SetStats {
    let gridded: Vec<usize> = (0..N_SENSORS).filter(|&c| GRID_STEP_RAD[c] > 0.0).collect();
    let mut range = [(f64::INFINITY, f64::NEG_INFINITY); N_SENSORS];
    let mut values: Vec<Vec<i64>> = vec![Vec::new(); N_SENSORS];
    let mut change_counts: Vec<std::collections::BTreeMap<i64, usize>> = vec![Default::default(); N_SENSORS];
    let (mut on_grid, mut gridded_values) = (0usize, 0usize);
    let mut classes = [0usize; 5];
    let (mut changes, mut flickers, mut sensor_frames) = (0usize, 0usize, 0usize);
    let (mut dip_max, mut abd_max) = (0.0f64, 0.0f64);
    let mut speeds = Vec::new();
    let mut steps = [0usize; 5];
    let (mut rate_sum, mut dropped, mut frames) = (0.0, 0usize, 0usize);
    let mut phase_frames: [Vec<usize>; 5] = Default::default();
    let mut annotated = 0;
    for (t, annotation) in trials {
        let n = t.n_frames();
        frames += n;
        rate_sum += t.rate_hz;
        dropped += t.dropped_samples;
        for i in 0..n {
            let f = t.frame(i);
            for c in 0..N_SENSORS {
                range[c] = (range[c].0.min(f[c]), range[c].1.max(f[c]));
                values[c].push(units5(f[c]));
            }
            for (dip, pip) in col::DIP.iter().zip(col::PIP) {
                dip_max = dip_max.max((f[*dip] - dip_from_pip(f[pip])).abs());
            }
            abd_max = abd_max.max((f[col::I_AA] + ABDUCTION_COUPLING * f[col::MI_AA] + f[col::RM_AA]).abs());
        }
        for &c in &gridded {
            let step = GRID_STEP_RAD[c];
            let k: Vec<i64> = (0..n).map(|i| (t.frame(i)[c] / step).round() as i64).collect();
            for i in 0..n {
                gridded_values += 1;
                if (t.frame(i)[c] / step - k[i] as f64).abs() < 1e-3 {
                    on_grid += 1;
                }
            }
            sensor_frames += n;
            for w in k.windows(2) {
                let d = (w[1] - w[0]).abs();
                if d > 0 {
                    changes += 1;
                    classes[match d {
                        1..=3 => 0,
                        4 => 1,
                        5 => 2,
                        6..=8 => 3,
                        _ => 4,
                    }] += 1;
                }
            }
            // Flicker: a run of ≤ 3 frames between two runs of the same value.
            let mut runs: Vec<(i64, usize)> = Vec::new();
            for &v in &k {
                match runs.last_mut() {
                    Some(r) if r.0 == v => r.1 += 1,
                    _ => runs.push((v, 1)),
                }
            }
            flickers += runs.windows(3).filter(|w| w[0].0 == w[2].0 && w[1].1 <= 3).count();
        }
        for c in 0..N_SENSORS {
            for i in 1..n {
                let d = (units5(t.frame(i)[c]) - units5(t.frame(i - 1)[c])).abs();
                if d > 0 {
                    *change_counts[c].entry(d).or_insert(0) += 1;
                }
            }
        }
        let rate = if t.rate_hz > 0.0 { t.rate_hz } else { 60.0 };
        speeds.extend(smooth(&feature_speed_mm_s(model, &t.angles_rad, rate, WristMode::Full), 5));
        for w in t.time_s.windows(2) {
            let ms = ((w[1] - w[0]) * 1000.0).round() as i64;
            steps[match ms {
                15 => 0,
                16 => 1,
                31 => 2,
                32 => 3,
                _ => 4,
            }] += 1;
        }
        if let Some(a) = annotation {
            if a.intervals.len() == 5 {
                annotated += 1;
                for (k, iv) in a.intervals.iter().enumerate() {
                    phase_frames[k].push(iv.end_frame - iv.start_frame);
                }
            }
        }
    }
    let mut grid = [0.0; N_SENSORS];
    for c in 0..N_SENSORS {
        let v = &mut values[c];
        v.sort_unstable();
        v.dedup();
        grid[c] = v.windows(2).map(|w| w[1] - w[0]).min().unwrap_or(0) as f64 * 1e-5;
    }
    let mut modal = [0.0; N_SENSORS];
    for c in 0..N_SENSORS {
        // Most frequent change; ties go to the smaller one.
        let best = change_counts[c].iter().fold((0i64, 0usize), |b, (&d, &n)| if n > b.1 { (d, n) } else { b });
        modal[c] = best.0 as f64 * 1e-5;
    }
    speeds.sort_by(f64::total_cmp);
    let n_changes = changes.max(1) as f64;
    let n_steps = steps.iter().sum::<usize>().max(1) as f64;
    let sf = sensor_frames.max(1) as f64;
    for r in range.iter_mut() {
        if !r.0.is_finite() {
            *r = (0.0, 0.0);
        }
    }
    SetStats {
        trials: trials.len(),
        frames,
        range_rad: range,
        grid_rad: grid,
        modal_change_rad: modal,
        on_grid_share: on_grid as f64 / gridded_values.max(1) as f64,
        change_classes: classes.map(|c| c as f64 / n_changes),
        changes_per_1000: 1000.0 * changes as f64 / sf,
        flicker_per_1000: 1000.0 * flickers as f64 / sf,
        dip_rule_max_rad: dip_max,
        abduction_rule_max_rad: abd_max,
        speed_mm_s: SPEED_PERCENTILES.map(|p| percentile(&speeds, p)),
        step_ms_shares: steps.map(|s| s as f64 / n_steps),
        rate_hz: rate_sum / trials.len().max(1) as f64,
        dropped_per_1000: 1000.0 * dropped as f64 / frames.max(1) as f64,
        annotated,
        phase_frames,
    }
}

/// Median of a list (0 when empty).
pub fn median(values: &[usize]) -> f64 {
    let mut v = values.to_vec();
    v.sort_unstable();
    match v.len() {
        0 => 0.0,
        n if n % 2 == 1 => v[n / 2] as f64,
        n => 0.5 * (v[n / 2 - 1] + v[n / 2]) as f64,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::synth::{generate_trial, plan_database, SetupChoice, SynthConfig};

    #[test]
    fn generated_trials_obey_the_database_rules() {
        let plan = plan_database(&SynthConfig { subjects: 1, setup: SetupChoice::Both, seed: 3 });
        let trials: Vec<_> = (0..plan.len()).step_by(20).filter_map(|k| generate_trial(&plan, k)).collect();
        let pairs: Vec<_> = trials.iter().map(|t| (&t.trial, Some(&t.annotation))).collect();
        let s = set_stats(&pairs, &HandModel::graspdb14_default());
        assert_eq!(s.trials, trials.len());
        assert_eq!(s.annotated, trials.len());
        assert_eq!(s.on_grid_share, 1.0);
        assert!(s.dip_rule_max_rad < 1e-5, "{}", s.dip_rule_max_rad);
        assert!(s.abduction_rule_max_rad < 3e-5, "{}", s.abduction_rule_max_rad);
        // The grid of T-TMCJ is its step; its modal change the dead band (4 steps).
        assert!((s.grid_rad[0] - 0.01584).abs() < 1e-9, "{}", s.grid_rad[0]);
        assert!((s.modal_change_rad[0] - 4.0 * 0.01584).abs() < 1e-9, "{}", s.modal_change_rad[0]);
        assert!((s.rate_hz - 60.0).abs() < 0.5);
        assert!(s.speed_mm_s[5] > s.speed_mm_s[2]);
    }
}
