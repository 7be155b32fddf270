//! `handseg features TRIAL.txt…`: the very features our methods use, exported for the
//! peer methods of `bench/` (docs/benchmarks.md).
use super::help::PEERS;
use super::load;
use super::options::parse_options;
use handseg::kinematics::features::{stack, POINT_DIM};
use handseg::kinematics::hand_model::{HandModel, FEATURE_JOINTS, JOINT_NAMES};
use handseg::pipeline::trial_points_mm;
use serde_json::json;
use std::io::Write;

/// Rounds to 0.1 µm for export (the file is text; the features are mm).
pub fn fixed(v: f64) -> String {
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
        return Err(format!("usage:\n{PEERS}"));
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
        let trial = load::read_trial(path).map_err(|e| e.to_string())?;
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
