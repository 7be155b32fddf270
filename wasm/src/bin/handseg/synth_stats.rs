//! `handseg synth-stats REAL_DIR GEN_DIR`: generated against real trials side by side, and
//! the paper §6.2 measures of the speed baseline and the paper's method on both.
use super::args::Args;
use super::help::usage;
use super::load;
use handseg::io::graspdb14::{Annotation, Setup, Trial};
use std::process::ExitCode;

/// A transport trial read from a directory, with its annotation text if any.
pub struct LoadedTrial {
    pub trial: Trial,
    pub annotation: Option<(Annotation, String)>,
}

/// Reads the transport trials (ex01, ex03) of `dir` in name order, at most `max` of them
/// spread evenly over the sorted names.
pub fn load_transports(dir: &str, max: usize) -> Result<Vec<LoadedTrial>, String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .map_err(|e| format!("{dir}: cannot list: {e}"))?
        .filter_map(|e| e.ok().and_then(|e| e.file_name().into_string().ok()))
        .filter(|n| n.ends_with(".txt") && !n.ends_with("_annot.txt"))
        .filter(|n| matches!(handseg::io::graspdb14::parse_file_name(n).setup, Setup::Uncontrolled | Setup::Controlled))
        .collect();
    names.sort();
    let stride = names.len().div_ceil(max.max(1)).max(1);
    let mut out = Vec::new();
    for name in names.iter().step_by(stride) {
        let path = std::path::Path::new(dir).join(name);
        let path = path.to_string_lossy().to_string();
        let trial = load::read_trial(&path).map_err(|e| e.to_string())?;
        let annotation = load::read_annotation(&path, &trial).map_err(|e| e.to_string())?.map(|a| (a.annotation, a.text));
        out.push(LoadedTrial { trial, annotation });
    }
    Ok(out)
}

/// Reads the real recordings the realism test uses: every trial of `dir` but the
/// calibration stream (transports and single actions), without those whose name contains
/// one of `exclude`.
fn load_realism_real(dir: &str, exclude: &[String]) -> Result<Vec<(String, Trial)>, String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .map_err(|e| format!("{dir}: cannot list: {e}"))?
        .filter_map(|e| e.ok().and_then(|e| e.file_name().into_string().ok()))
        .filter(|n| n.ends_with(".txt") && !n.ends_with("_annot.txt"))
        .filter(|n| matches!(handseg::io::graspdb14::parse_file_name(n).setup, Setup::Uncontrolled | Setup::Controlled | Setup::SingleAction))
        .filter(|n| !exclude.iter().any(|x| n.contains(x.as_str())))
        .collect();
    names.sort();
    let mut out = Vec::new();
    for name in names {
        let path = std::path::Path::new(dir).join(&name).to_string_lossy().to_string();
        out.push((name, load::read_trial(&path).map_err(|e| e.to_string())?));
    }
    Ok(out)
}

/// The realism test's section of the report (docs/synthetic.md, "The realism test").
fn print_realism(real_dir: &str, generated: &[LoadedTrial], trees: usize, exclude: &[String]) -> Result<(), String> {
    use handseg::synth::realism::{realism_test, recording_windows, FeatureSet, RealismParams, Sample};
    let real = load_realism_real(real_dir, exclude)?;
    let real_samples: Vec<Sample> = real.iter().map(|(_, t)| Sample { windows: recording_windows(&t.angles_rad), stratum: 0 }).collect();
    let gen_samples: Vec<Sample> = generated
        .iter()
        .map(|l| {
            let m = &l.trial.meta;
            let setup = u64::from(matches!(m.setup, Setup::Controlled));
            Sample { windows: recording_windows(&l.trial.angles_rad), stratum: u64::from(m.subject.unwrap_or(0)) * 2 + setup }
        })
        .collect();
    let params = RealismParams { trees, ..RealismParams::default() };
    println!("\nrealism test: can a random forest ({trees} trees) tell generated from real 1-s windows?");
    println!("  leave-one-real-recording-out, pooled AUC (0.5: it cannot; 1: always)");
    let with_windows: Vec<&str> = real.iter().zip(&real_samples).filter(|(_, s)| !s.windows.is_empty()).map(|((n, _), _)| n.as_str()).collect();
    if with_windows.len() < 2 {
        println!("  needs at least 2 real recordings of 1 s or more ({} found)", with_windows.len());
        return Ok(());
    }
    let results = realism_test(&real_samples, &gen_samples, &FeatureSet::ALL, &params);
    if let Some(r) = results.first() {
        println!("  {} real recordings ({} windows), {} generated trials ({} windows)", with_windows.len(), r.windows.0, generated.len(), r.windows.1);
    }
    let short = |n: &str| n.split("-rad-").next().unwrap_or(n).to_string();
    println!("  {:<10} {:>6}   per held-out recording: {}", "features", "AUC", with_windows.iter().map(|n| short(n)).collect::<Vec<_>>().join(" "));
    for r in &results {
        let folds: Vec<String> = r.fold_auc.iter().map(|a| format!("{a:.2}")).collect();
        println!("  {:<10} {:>6.3}   {}", r.features.name(), r.auc, folds.join(" "));
    }
    Ok(())
}

/// `handseg synth-stats REAL_DIR GEN_DIR [--max N] [--trees N] [--realism-exclude A,B]`:
/// statistics of real and generated transport trials side by side, the realism test's
/// AUCs, then the speed-threshold baseline's paper §6.2 measures on the annotated trials
/// of each (docs/synthetic.md).
pub fn synth_stats(raw: &[String]) -> Result<ExitCode, String> {
    use handseg::io::graspdb14::reference_segments;
    use handseg::kinematics::hand_model::HandModel;
    use handseg::base::interval::Interval;
    use handseg::base::cuts::OverlapReading;
    use handseg::evaluation::measures::{score_trial, summarise, MeanStd, TrialScores};
    use handseg::pipeline::{segment_trial, Method, Params};
    use handseg::baselines::speed::{segment_by_speed, SpeedParams};
    use handseg::synth::stats::{median, set_stats, CHANGE_CLASSES, SPEED_PERCENTILES};
    let args = Args::parse(raw, &["max", "trees", "realism-exclude"])?;
    args.only(&["max", "trees", "realism-exclude"])?;
    let [real_dir, gen_dir] = &args.positional[..] else {
        return Err(format!("synth-stats needs REAL_DIR and GEN_DIR\n{}", usage()));
    };
    let max: usize = match args.options.get("max") {
        Some(v) => v.parse().map_err(|_| format!("--max '{v}' is not a whole number"))?,
        None => 400,
    };
    let trees: usize = match args.options.get("trees") {
        Some(v) => v.parse().map_err(|_| format!("--trees '{v}' is not a whole number"))?,
        None => 60,
    };
    let exclude: Vec<String> =
        args.options.get("realism-exclude").map(|v| v.split(',').filter(|x| !x.is_empty()).map(str::to_string).collect()).unwrap_or_default();
    let real = load_transports(real_dir, usize::MAX)?;
    let generated = load_transports(gen_dir, max)?;
    if real.is_empty() || generated.is_empty() {
        return Err("synth-stats needs transport trials (ex01/ex03) in both directories".to_string());
    }
    let model = HandModel::graspdb14_default();
    let rp: Vec<(&Trial, Option<&Annotation>)> = real.iter().map(|l| (&l.trial, l.annotation.as_ref().map(|a| &a.0))).collect();
    let gp: Vec<(&Trial, Option<&Annotation>)> = generated.iter().map(|l| (&l.trial, l.annotation.as_ref().map(|a| &a.0))).collect();
    let r = set_stats(&rp, &model);
    let g = set_stats(&gp, &model);

    println!("{:<34} {:>24} {:>24}", "", format!("real ({real_dir})"), format!("generated ({gen_dir})"));
    println!("{:<34} {:>24} {:>24}", "trials / frames", format!("{} / {}", r.trials, r.frames), format!("{} / {}", g.trials, g.frames));
    println!("{:<34} {:>24.1} {:>24.1}", "frames per trial (mean)", r.frames as f64 / r.trials as f64, g.frames as f64 / g.trials as f64);
    println!("\nper-sensor range (rad) and steps: grid step / modal change between frames (rad)");
    println!("  {:<7} {:>17} {:>17}   {:>17} {:>17}", "sensor", "real range", "gen range", "real grid/modal", "gen grid/modal");
    for c in 0..handseg::io::graspdb14::N_SENSORS {
        println!(
            "  {:<7} {:>8.3}..{:<7.3} {:>8.3}..{:<7.3}   {:>8.5}/{:<8.5} {:>8.5}/{:<8.5}",
            handseg::io::graspdb14::SENSOR_NAMES[c],
            r.range_rad[c].0, r.range_rad[c].1, g.range_rad[c].0, g.range_rad[c].1,
            r.grid_rad[c], r.modal_change_rad[c], g.grid_rad[c], g.modal_change_rad[c]
        );
    }
    let pct = |v: &[f64]| v.iter().map(|x| format!("{:.2}", x)).collect::<Vec<_>>().join(" ");
    println!("\nvalue changes of the gridded sensors");
    println!("{:<34} {:>24.4} {:>24.4}", "on their grid (share)", r.on_grid_share, g.on_grid_share);
    println!("{:<34} {:>24} {:>24}", format!("change in steps {}", CHANGE_CLASSES.join("/")), pct(&r.change_classes), pct(&g.change_classes));
    println!("{:<34} {:>24.1} {:>24.1}", "changes per 1000 sensor-frames", r.changes_per_1000, g.changes_per_1000);
    println!("{:<34} {:>24.2} {:>24.2}", "flicker per 1000 sensor-frames", r.flicker_per_1000, g.flicker_per_1000);
    println!("{:<34} {:>24.1e} {:>24.1e}", "max DIP-rule error (rad)", r.dip_rule_max_rad, g.dip_rule_max_rad);
    println!("{:<34} {:>24.1e} {:>24.1e}", "max abduction-rule error (rad)", r.abduction_rule_max_rad, g.abduction_rule_max_rad);
    let p = SPEED_PERCENTILES.iter().map(|p| format!("{p}")).collect::<Vec<_>>().join("/");
    let sp = |v: &[f64]| v.iter().map(|x| format!("{:.0}", x)).collect::<Vec<_>>().join(" ");
    println!("\nfingertip speed (mean of the 5 feature points, 5-frame smoothing), mm/s");
    println!("{:<34} {:>24} {:>24}", format!("percentiles {p}"), sp(&r.speed_mm_s), sp(&g.speed_mm_s));
    println!("\nsampling");
    println!("{:<34} {:>24} {:>24}", "steps 15/16/31/32/other ms", pct(&r.step_ms_shares), pct(&g.step_ms_shares));
    println!("{:<34} {:>24.2} {:>24.2}", "estimated rate (Hz)", r.rate_hz, g.rate_hz);
    println!("{:<34} {:>24.2} {:>24.2}", "dropped samples per 1000 frames", r.dropped_per_1000, g.dropped_per_1000);
    println!("\nannotated phases (frames: median [min, max])");
    println!("{:<34} {:>24} {:>24}", "annotated trials", r.annotated, g.annotated);
    for (k, name) in ["rest", "reach", "grasp", "retract", "rest"].iter().enumerate() {
        let cell = |v: &[usize]| match (v.iter().min(), v.iter().max()) {
            (Some(a), Some(b)) => format!("{:.0} [{a}, {b}]", median(v)),
            _ => "-".to_string(),
        };
        println!("{:<34} {:>24} {:>24}", format!("  {name}"), cell(&r.phase_frames[k]), cell(&g.phase_frames[k]));
    }

    if trees > 0 {
        print_realism(real_dir, &generated, trees, &exclude)?;
    }

    // Speed-threshold baseline against the references (paper §6.2 measures).
    let params = SpeedParams::default();
    let segments_of = reference_segments;
    let truth_segments = |b: [usize; 4], n: usize| vec![Interval::new(0, b[0]), Interval::new(b[1], b[2]), Interval::new(b[3], n)];
    // Segments of one trial by a method: the speed baseline or the paper's pipeline.
    let speed = |t: &Trial| segment_by_speed(&model, &t.angles_rad, t.rate_hz.max(1.0), &params);
    let pipeline = |method: Method| {
        let p = Params::for_method(method);
        let model = &model;
        move |t: &Trial| segment_trial(t, model, &p).map(|s| s.segments().to_vec()).unwrap_or_default()
    };
    let score = |set: &[LoadedTrial], against_truth: bool, method: &dyn Fn(&Trial) -> Vec<Interval>| -> Vec<TrialScores> {
        set.iter()
            .filter_map(|l| {
                let (a, text) = l.annotation.as_ref()?;
                let n = l.trial.n_frames();
                let reference = if against_truth { truth_segments(handseg::synth::truth_from_annotation_text(text)?, n) } else { segments_of(a) };
                Some(score_trial(&reference, &method(&l.trial), n, OverlapReading::BestIou))
            })
            .collect()
    };
    let (paper, handseg_method) = (pipeline(Method::Paper), pipeline(Method::Handseg));
    let annotator_vs_truth: Vec<TrialScores> = generated
        .iter()
        .filter_map(|l| {
            let (a, text) = l.annotation.as_ref()?;
            let truth = truth_segments(handseg::synth::truth_from_annotation_text(text)?, l.trial.n_frames());
            Some(score_trial(&truth, &segments_of(a), l.trial.n_frames(), OverlapReading::BestIou))
        })
        .collect();
    let ms = |m: MeanStd| format!("{:.3} ± {:.3}", m.mean, m.std);
    // Where the simulated annotator puts each boundary relative to the generator's switch.
    let mut offsets: [Vec<f64>; 4] = Default::default();
    for l in &generated {
        let Some((a, text)) = l.annotation.as_ref() else { continue };
        let (Some(truth), 5) = (handseg::synth::truth_from_annotation_text(text), a.intervals.len()) else { continue };
        for k in 0..4 {
            offsets[k].push(a.intervals[k + 1].start_frame as f64 - truth[k] as f64);
        }
    }
    if !offsets[0].is_empty() {
        println!("\ngenerated annotation minus generator switch (frames, mean ± std)");
        for (k, name) in ["reach start", "grasp start", "retract start", "rest start"].iter().enumerate() {
            println!("  {:<32} {:>24}", name, ms(MeanStd::of(&offsets[k])));
        }
    }
    println!(
        "\npaper §6.2 measures (mean ± std; overlap union over reference intervals, cut localisation in frames)\n\
         speed-threshold baseline: {:.0}-frame smoothing, {:.0} mm/s, still ≥ {} frames, moving ≥ {} frames;\n\
         paper method: R = 4.25, B = 4, reprojection (handseg pipeline preset `paper`); handseg: preset `handseg`",
        params.smooth_frames as f64, params.threshold_mm_s, params.min_still_frames, params.min_moving_frames
    );
    println!("  {:<42} {:>7} {:>16} {:>16} {:>16}", "", "trials", "overlap union", "cut localis.", "number of cuts");
    for (label, scores) in [
        ("speed baseline vs real annotation", score(&real, false, &speed)),
        ("speed baseline vs generated annotation", score(&generated, false, &speed)),
        ("speed baseline vs generator truth", score(&generated, true, &speed)),
        ("paper method vs real annotation", score(&real, false, &paper)),
        ("paper method vs generated annotation", score(&generated, false, &paper)),
        ("paper method vs generator truth", score(&generated, true, &paper)),
        ("handseg method vs real annotation", score(&real, false, &handseg_method)),
        ("handseg method vs generated annotation", score(&generated, false, &handseg_method)),
        ("generated annotation vs generator truth", annotator_vs_truth),
    ] {
        if scores.is_empty() {
            println!("  {label:<42} {:>7}", 0);
            continue;
        }
        let s = summarise(&scores);
        println!("  {label:<42} {:>7} {:>16} {:>16} {:>16}", scores.len(), ms(s.overlap_union), ms(s.cut_localisation), ms(s.number_of_cuts));
    }
    Ok(ExitCode::SUCCESS)
}
