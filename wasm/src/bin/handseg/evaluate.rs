//! `handseg evaluate TRIAL.txt… [options]`: the paper §6.2 measures against the
//! annotation beside each trial and their mean ± std (paper Table 2), a thin shell over
//! `handseg::evaluation::evaluate`.
use super::help::SEGMENTATION_OPTIONS;
use super::load;
use super::options::parse_options;
use super::segment::{one_based, one_based_cuts};
use handseg::base::cuts::segments_to_cuts;
use handseg::evaluation::evaluate::{cut_localisation_ms, evaluate_trial, summarise, TrialEvaluation};
use handseg::evaluation::measures::MeanStd;
use handseg::kinematics::hand_model::HandModel;
use handseg::io::recording::SourceFormat;
use handseg::pipeline::Params;
use serde_json::json;

/// Every trial of the file `path` (GraspDB14 text or a recording) scored against its
/// annotation: the `_annot.txt` beside it or the file's own labels.
pub fn evaluate_file(path: &str, import: &load::ImportArgs, model: &HandModel, params: &Params) -> Result<Vec<TrialEvaluation>, String> {
    let file = load::read_trials(path, import).map_err(|e| e.to_string())?;
    file.trials
        .iter()
        .map(|t| {
            let annotation = match &t.annotation {
                Some(a) => &a.annotation,
                None if t.format == SourceFormat::Graspdb14 => return Err(load::require_annotation(path, &t.trial).err().map(|e| e.to_string()).unwrap_or_default()),
                None => return Err(format!("{}: no annotation: the file has no labels and no {} beside it", t.trial.name, "<stem>_annot.txt")),
            };
            evaluate_trial(&t.trial, annotation, model, params).map_err(|e| format!("{}: {e}", t.trial.name))
        })
        .collect()
}

pub fn mean_std(m: &MeanStd) -> serde_json::Value {
    json!({"mean": m.mean, "std": m.std})
}

/// `handseg evaluate TRIAL.txt… [options]` (annotations beside each trial). A file that
/// cannot be read or scored does not stop the others: their results are printed (in the
/// JSON with an `errors` list of `{file, error}` added), each failure is reported, and the
/// command fails.
pub fn evaluate(args: &[String]) -> Result<(), String> {
    let (import, args) = load::import_options(args)?;
    let o = parse_options(&args)?;
    if o.files.is_empty() {
        return Err(format!("evaluate takes trial files\nusage: handseg evaluate FILE… [options]\n{SEGMENTATION_OPTIONS}\n{}", load::IMPORT_HELP));
    }
    let model = HandModel::graspdb14_default();
    let mut evals = Vec::new();
    let mut errors: Vec<(&str, String)> = Vec::new();
    for f in &o.files {
        match evaluate_file(f, &import, &model, &o.params) {
            Ok(e) => evals.extend(e),
            Err(e) => errors.push((f, e)),
        }
    }
    let listed = errors.iter().map(|(_, e)| e.as_str()).collect::<Vec<_>>().join("\n");
    if evals.is_empty() && !errors.is_empty() {
        return Err(listed);
    }
    let outcome =
        if errors.is_empty() { Ok(()) } else { Err(format!("{} of {} files could not be evaluated (the others are above):\n{listed}", errors.len(), o.files.len())) };
    let summary = summarise(&evals);
    let loc_ms = cut_localisation_ms(&evals);
    if o.json {
        let trials: Vec<serde_json::Value> = evals
            .iter()
            .map(|e| {
                json!({
                    "name": e.name,
                    "frames": e.frames,
                    "rate_hz": e.rate_hz,
                    "segments": one_based(&e.segments),
                    "cuts": one_based_cuts(&segments_to_cuts(&e.segments, e.frames)),
                    "overlap_union": e.scores.mean_overlap_union(),
                    "cut_localisation": e.scores.mean_cut_localisation_frames(),
                    "cut_localisation_ms": MeanStd::of(&e.cut_localisation_ms()).mean,
                    "number_of_cuts": e.scores.number_of_cuts,
                })
            })
            .collect();
        let mut v = json!({
            "method": o.params.method.name(),
            "trials": trials,
            "summary": {
                "overlap_union": mean_std(&summary.overlap_union),
                "cut_localisation": mean_std(&summary.cut_localisation),
                "cut_localisation_ms": mean_std(&loc_ms),
                "number_of_cuts": mean_std(&summary.number_of_cuts),
            }
        });
        if !errors.is_empty() {
            v["errors"] = errors.iter().map(|(f, e)| json!({"file": f, "error": e})).collect();
        }
        println!("{v}");
        return outcome;
    }
    println!("method {}", o.params.method.name());
    println!("{:<44} {:>6} {:>7} {:>8} {:>9} {:>8} {:>5}", "trial", "frames", "Hz", "overlap", "cut loc", "cut ms", "cuts");
    for e in &evals {
        println!(
            "{:<44} {:>6} {:>7.2} {:>8.3} {:>9.2} {:>8.1} {:>5}",
            e.name,
            e.frames,
            e.rate_hz,
            e.scores.mean_overlap_union(),
            e.scores.mean_cut_localisation_frames(),
            MeanStd::of(&e.cut_localisation_ms()).mean,
            e.scores.number_of_cuts
        );
    }
    let s = &summary;
    println!(
        "mean ± std: overlap union {:.3} ± {:.3}, cut localisation {:.2} ± {:.2} frames ({:.1} ± {:.1} ms), cuts {:.2} ± {:.2}",
        s.overlap_union.mean, s.overlap_union.std, s.cut_localisation.mean, s.cut_localisation.std, loc_ms.mean, loc_ms.std, s.number_of_cuts.mean, s.number_of_cuts.std
    );
    outcome
}
