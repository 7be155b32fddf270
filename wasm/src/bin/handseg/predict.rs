//! `handseg predict TRIAL.txt… [options]`: our methods' predictions in the shared
//! JSON-lines format of `handseg::evaluation::scoreboard`, timed (docs/benchmarks.md).
use super::help::{PEERS, SEGMENTATION_OPTIONS};
use super::load;
use super::options::parse_options;
use handseg::base::cuts::segments_to_cuts;
use handseg::base::heap;
use handseg::evaluation::scoreboard::{PredictionLine, REFERENCE};
use handseg::io::graspdb14::reference_segments;
use handseg::kinematics::hand_model::HandModel;
use handseg::pipeline::{trial_points_mm, SegmentationJob};
use std::io::Write;
use std::time::Instant;

/// Seconds to 4 significant digits (the machine is noisier than that).
pub fn seconds(s: f64) -> f64 {
    if s <= 0.0 || !s.is_finite() {
        return s;
    }
    let scale = 10f64.powi(3 - s.log10().floor() as i32);
    (s * scale).round() / scale
}

/// `handseg predict`: one JSON line per trial (see `handseg::evaluation::scoreboard`). Timings start
/// from the 15-D points (file parsing and forward kinematics excluded, as for the Python
/// peers, which get the exported points); the first call is the first segmentation of the
/// trial in this process, the warm time the median of `--repeat` more (default 3).
pub fn predict(args: &[String]) -> Result<(), String> {
    // Live and peak heap bytes (the counting allocator of main.rs).
    let peak = || (heap::live_bytes(), heap::peak_bytes());
    let reset_peak = heap::reset_peak;
    let (mut set, mut label, mut repeat, mut reference) = (String::new(), None::<String>, 3usize, false);
    let mut rest = Vec::new();
    let mut k = 0;
    let take = |k: &mut usize, name: &str| -> Result<String, String> {
        *k += 1;
        args.get(*k).cloned().ok_or(format!("{name} needs a value"))
    };
    while k < args.len() {
        match args[k].as_str() {
            "--set" => set = take(&mut k, "--set")?,
            "--label" => label = Some(take(&mut k, "--label")?),
            "--repeat" => {
                let v = take(&mut k, "--repeat")?;
                repeat = v.parse().map_err(|_| format!("--repeat: '{v}' is not a whole number"))?;
            }
            "--reference" => reference = true,
            other => rest.push(other.to_string()),
        }
        k += 1;
    }
    let o = parse_options(&rest)?;
    if o.files.is_empty() {
        return Err(format!("predict takes trial files\nusage:\n{PEERS}\n{SEGMENTATION_OPTIONS}"));
    }
    let method = if reference { REFERENCE.to_string() } else { label.unwrap_or_else(|| o.params.method.name().to_string()) };
    let model = HandModel::graspdb14_default();
    let out = std::io::stdout();
    let mut out = out.lock();
    for path in &o.files {
        let trial = load::read_trial(path).map_err(|e| e.to_string())?;
        let mut line = PredictionLine {
            set: set.clone(),
            trial: trial.name.clone(),
            method: method.clone(),
            frames: trial.n_frames(),
            cuts: Vec::new(),
            first_call_s: None,
            warm_s: None,
            peak_heap_bytes: None,
            error: None,
        };
        if reference {
            let a = load::require_annotation(path, &trial).map_err(|e| e.to_string())?.annotation;
            line.cuts = segments_to_cuts(&reference_segments(&a), trial.n_frames());
        } else {
            match trial_points_mm(&trial, &model, o.params.wrist) {
                Err(e) => line.error = Some(e.to_string()),
                Ok(points) => {
                    let run = || SegmentationJob::from_points_at(&points, trial.rate_hz, &o.params).map(|j| j.finish());
                    reset_peak();
                    let base = peak().0;
                    let t0 = Instant::now();
                    let first = run();
                    line.first_call_s = Some(seconds(t0.elapsed().as_secs_f64()));
                    line.peak_heap_bytes = Some(peak().1.saturating_sub(base) as u64);
                    match first {
                        Err(e) => line.error = Some(e.to_string()),
                        Ok(seg) => {
                            line.cuts = seg.cuts();
                            drop(seg);
                            let mut warm: Vec<f64> = (0..repeat)
                                .map(|_| {
                                    let t = Instant::now();
                                    let _ = run();
                                    t.elapsed().as_secs_f64()
                                })
                                .collect();
                            warm.sort_by(f64::total_cmp);
                            line.warm_s = warm.get(warm.len() / 2).copied().map(seconds);
                        }
                    }
                }
            }
        }
        let text = serde_json::to_string(&line).map_err(|e| e.to_string())?;
        writeln!(out, "{text}").map_err(|e| format!("writing predictions: {e}"))?;
    }
    Ok(())
}
