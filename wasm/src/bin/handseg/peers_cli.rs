//! `handseg features`, `handseg predict` and `handseg score` (issue 7): the command-line
//! side of the peer harness in `bench/`. `features` exports the very features our
//! methods use, `predict` writes our methods' predictions in the shared JSON-lines format
//! of `handseg::evaluation::scoreboard`, `score` is the one scorer every method goes through.
use crate::segment_cli::{parse_options, read_trial, OPTIONS_HELP};
use handseg::kinematics::features::{stack, POINT_DIM};
use handseg::io::graspdb14::{annotation_file_name, parse_annotation};
use handseg::kinematics::hand_model::{HandModel, FEATURE_JOINTS, JOINT_NAMES};
use handseg::base::cuts::segments_to_cuts;
use handseg::io::graspdb14::reference_segments;
use handseg::pipeline::{trial_points_mm, SegmentationJob};
use handseg::evaluation::scoreboard::{markdown, score_jsonl, PredictionLine, REFERENCE};
use serde_json::json;
use std::io::Write;
use std::path::Path;
use std::time::Instant;

/// Help for the three subcommands.
pub const HELP: &str = "\
  features TRIAL.txt… (--json | --csv) [--stacked] [--offsets …] [--method M] [--wrist …]
                             the 15-D feature points (paper §4.1, mm, relative to the wrist)
                             or, with --stacked, the time-stacked vectors our methods search
                             (the method's offsets unless --offsets: handseg ±8, paper ±6);
                             --json: one object per trial per line; --csv: one trial
  predict TRIAL.txt… [--method M] [--set NAME] [--label NAME] [--repeat K] [--reference]
                             predictions in the shared JSON-lines format of bench/ (cuts,
                             first-call and warm seconds from the 15-D points, peak heap);
                             --reference: the annotations' cuts instead
  score PREDICTIONS.jsonl… [--json OUT.json] [--per-trial] [--markdown OUT.md]
                             the one scorer: paper §6.2 measures (both overlap readings),
                             covering, F1 at 5 frames and 1 %, Hausdorff, time, memory;
                             --per-trial: every trial's measures in the JSON too
";

/// Seconds to 4 significant digits (the machine is noisier than that).
fn seconds(s: f64) -> f64 {
    if s <= 0.0 || !s.is_finite() {
        return s;
    }
    let scale = 10f64.powi(3 - s.log10().floor() as i32);
    (s * scale).round() / scale
}

/// Rounds to 0.1 µm for export (the file is text; the features are mm).
fn fixed(v: f64) -> String {
    let s = format!("{v:.4}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" { "0".to_string() } else { s.to_string() }
}

/// `handseg features`.
pub fn features(args: &[String]) -> Result<(), String> {
    let mut stacked = false;
    let mut csv = false;
    let rest: Vec<String> = args
        .iter()
        .filter(|a| match a.as_str() {
            "--stacked" => {
                stacked = true;
                false
            }
            "--csv" => {
                csv = true;
                false
            }
            _ => true,
        })
        .cloned()
        .collect();
    let o = parse_options(&rest)?;
    if o.files.is_empty() || csv == o.json || (csv && o.files.len() != 1) {
        return Err(format!("usage:\n{HELP}"));
    }
    let model = HandModel::graspdb14_default();
    let out = std::io::stdout();
    let mut out = std::io::BufWriter::new(out.lock());
    let mut names: Vec<String> =
        FEATURE_JOINTS.iter().flat_map(|&j| ["x", "y", "z"].map(|a| format!("{}_{a}_mm", JOINT_NAMES[j]))).collect();
    if stacked {
        let base = names.clone();
        names = o.params.offsets().iter().flat_map(|off| base.iter().map(move |n| format!("t{off:+}_{n}"))).collect();
    }
    for path in &o.files {
        let trial = read_trial(path)?;
        let points = trial_points_mm(&trial, &model, o.params.wrist).map_err(|e| format!("{path}: {e}"))?;
        let (values, dim) = if stacked {
            (stack(&points, POINT_DIM, o.params.offsets()).map_err(|e| format!("{path}: {e}"))?, POINT_DIM * o.params.offsets().len())
        } else {
            (points, POINT_DIM)
        };
        let rows: Vec<String> = values.chunks_exact(dim).map(|r| r.iter().map(|&v| fixed(v)).collect::<Vec<_>>().join(",")).collect();
        let written = if csv {
            writeln!(out, "{}", names.join(",")).and_then(|()| rows.iter().try_for_each(|r| writeln!(out, "{r}")))
        } else {
            let head = json!({
                "trial": trial.name,
                "frames": trial.n_frames(),
                "rate_hz": trial.rate_hz,
                "dim": dim,
                "unit": "mm",
                "offsets": if stacked { json!(o.params.offsets()) } else { json!(null) },
                "wrist": o.params.wrist,
                "columns": names,
            })
            .to_string();
            // `values`: frame-major rows of `dim` numbers, mm, rounded to 0.1 µm.
            let head = head.trim_end_matches('}');
            writeln!(out, "{head},\"values\":[[{}]]}}", rows.join("],["))
        };
        written.map_err(|e| format!("writing features: {e}"))?;
    }
    out.flush().map_err(|e| format!("writing features: {e}"))
}

/// `handseg predict`: one JSON line per trial (see `handseg::evaluation::scoreboard`). Timings start
/// from the 15-D points (file parsing and forward kinematics excluded, as for the Python
/// peers, which get the exported points); the first call is the first segmentation of the
/// trial in this process, the warm time the median of `--repeat` more (default 3).
pub fn predict(args: &[String], peak: &dyn Fn() -> (usize, usize), reset_peak: &dyn Fn()) -> Result<(), String> {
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
        return Err(format!("predict takes trial files\nusage:\n{HELP}\n{OPTIONS_HELP}"));
    }
    let method = if reference { REFERENCE.to_string() } else { label.unwrap_or_else(|| o.params.method.name().to_string()) };
    let model = HandModel::graspdb14_default();
    let out = std::io::stdout();
    let mut out = out.lock();
    for path in &o.files {
        let trial = read_trial(path)?;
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
            let annot = Path::new(path).with_file_name(annotation_file_name(&trial.name));
            let text = std::fs::read_to_string(&annot).map_err(|e| format!("{}: {e} (annotation of {path})", annot.display()))?;
            let name = annot.file_name().map_or(String::new(), |n| n.to_string_lossy().into_owned());
            let a = parse_annotation(&name, &text, Some(trial.n_frames())).map_err(|e| e.to_string())?;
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

/// `handseg score PREDICTIONS.jsonl… [--json OUT [--per-trial]] [--markdown OUT]`: prints
/// the markdown table and saves the JSON (summaries; with `--per-trial` every trial's
/// measures too) and markdown where asked.
pub fn score(args: &[String]) -> Result<(), String> {
    let (mut json_out, mut md_out, mut files, mut per_trial) = (None::<String>, None::<String>, Vec::new(), false);
    let mut k = 0;
    while k < args.len() {
        match args[k].as_str() {
            "--json" | "--markdown" => {
                let v = args.get(k + 1).cloned().ok_or(format!("{} needs a file name", args[k]))?;
                if args[k] == "--json" {
                    json_out = Some(v);
                } else {
                    md_out = Some(v);
                }
                k += 1;
            }
            "--per-trial" => per_trial = true,
            s if s.starts_with("--") => return Err(format!("unknown option '{s}'\nusage:\n{HELP}")),
            f => files.push(f.to_string()),
        }
        k += 1;
    }
    if files.is_empty() {
        return Err(format!("score takes prediction files\nusage:\n{HELP}"));
    }
    let mut text = String::new();
    for f in &files {
        text.push_str(&std::fs::read_to_string(f).map_err(|e| format!("{f}: {e}"))?);
        text.push('\n');
    }
    let where_ = if files.len() == 1 { files[0].clone() } else { "the concatenated predictions".to_string() };
    let scores = score_jsonl(&text).map_err(|e| format!("{where_}: {e}"))?;
    let md = markdown(&scores);
    print!("{md}");
    if let Some(p) = json_out {
        let scores = if per_trial { scores } else { scores.without_per_trial() };
        let body = serde_json::to_string(&scores).map_err(|e| e.to_string())?;
        std::fs::write(&p, body + "\n").map_err(|e| format!("{p}: {e}"))?;
    }
    if let Some(p) = md_out {
        std::fs::write(&p, md).map_err(|e| format!("{p}: {e}"))?;
    }
    Ok(())
}
