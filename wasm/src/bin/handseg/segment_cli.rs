//! `handseg segment`, `handseg evaluate` and `handseg bench` (issue 3 point 3 and 6): thin
//! shells over `handseg::pipeline` and `handseg::tools::bench`.
use handseg::tools::bench::{bench_run, long_trial_angles, BenchRow};
use handseg::io::graspdb14::{annotation_file_name, parse_annotation, parse_trial, Trial};
use handseg::kinematics::hand_model::HandModel;
use handseg::base::interval::Interval;
use handseg::base::cuts::segments_to_cuts;
use handseg::evaluation::measures::MeanStd;
use handseg::evaluation::evaluate::{evaluate_trial, summarise, TrialEvaluation};
use handseg::pipeline::{segment_trial, Method, Params, Search, Wrist};
use handseg::segmentation::sssm::Monotone;
use handseg::segmentation::segment::OverlapRule;
use handseg::baselines::voegele::Growth;
use serde_json::json;
use std::path::{Path, PathBuf};

/// Help for the segmentation options, shared by `segment` and `evaluate`.
pub const OPTIONS_HELP: &str = "\
  --method paper|paper-nr|handseg|voegele|speed
                         preset for the open choices (default handseg), or a baseline:
                         voegele = Vögele et al. 2014, speed = fingertip speed threshold
  --radius R             search radius constant R in mm, r = R*sqrt(N) (default 4.25)
  --ignoreband B         ignoreband in frames (default 4)
  --offsets -6,-1,0,1,6  time-stacking offsets in frames (default: paper, paper-nr -6,-1,0,1,6;
                         handseg -8,-1,0,1,8)
  --wrist full|fixed-root  hand-model wrist mode (default full)
  --json                 machine-readable output (1-based inclusive frames)
 further choices (default: the method's preset):
  --search band|kd-tree|brute-force (band: default, same result)   --reprojection on|off
  --reprojection-threshold F   --max-gap G   --monotone running-max|outer|inner
  --overlap-rule each|smaller   --merge-density F (0 = off)   --min-length FRAMES
 voegele (defaults are ours: README, Baselines and peers):
  --voegele-growth square|triangle (2014 | 2017 variant)   --voegele-band FRAMES
  --voegele-stall FRAMES   --voegele-min-mass CELLS   --voegele-primitives on|off
 speed:
  --speed-threshold MM_PER_S (30)   --speed-smooth FRAMES (9)
  --speed-min-still FRAMES (8)   --speed-min-moving FRAMES (4)
";

/// Parsed segmentation options (shared with `predict`).
pub struct Options {
    /// The segmentation parameters.
    pub params: Params,
    /// `--json` given.
    pub json: bool,
    /// Positional arguments.
    pub files: Vec<String>,
}

fn value<'a>(args: &'a [String], k: &mut usize, name: &str) -> Result<&'a str, String> {
    *k += 1;
    args.get(*k).map(String::as_str).ok_or_else(|| format!("{name} needs a value"))
}

fn number<T: std::str::FromStr>(text: &str, name: &str) -> Result<T, String> {
    text.parse().map_err(|_| format!("{name}: '{text}' is not a valid number"))
}

/// Parses the segmentation options of [`OPTIONS_HELP`]; other arguments are files.
pub fn parse_options(args: &[String]) -> Result<Options, String> {
    let mut p = Params::default();
    let mut json = false;
    let mut files = Vec::new();
    let mut k = 0;
    while k < args.len() {
        let arg = args[k].as_str();
        let (name, inline) = match arg.split_once('=') {
            Some((n, v)) if n.starts_with("--") => (n, Some(v)),
            _ => (arg, None),
        };
        let val = |k: &mut usize| -> Result<String, String> {
            match inline {
                Some(v) => Ok(v.to_string()),
                None => value(args, k, name).map(str::to_string),
            }
        };
        match name {
            "--json" => json = true,
            "--method" => {
                let v = val(&mut k)?;
                p.method = Method::parse(&v).ok_or(format!("--method: unknown method '{v}' (paper, paper-nr, handseg, voegele, speed)"))?;
            }
            "--radius" => p.radius_const_mm = number(&val(&mut k)?, name)?,
            "--ignoreband" => p.ignoreband_frames = number(&val(&mut k)?, name)?,
            "--offsets" => p.offsets = Some(handseg::kinematics::features::parse_offsets(&val(&mut k)?).map_err(|e| format!("--offsets: {e}"))?),
            "--wrist" => {
                let v = val(&mut k)?;
                p.wrist = Wrist::parse(&v).ok_or(format!("--wrist: '{v}' is not full or fixed-root"))?;
            }
            "--search" => {
                let v = val(&mut k)?;
                p.search = match v.as_str() {
                    "kd-tree" => Search::KdTree,
                    "brute-force" => Search::BruteForce,
                    "band" => Search::Band,
                    _ => return Err(format!("--search: '{v}' is not band, kd-tree or brute-force")),
                };
            }
            "--reprojection" => {
                let v = val(&mut k)?;
                p.reprojection = Some(match v.as_str() {
                    "on" => true,
                    "off" => false,
                    _ => return Err(format!("--reprojection: '{v}' is not on or off")),
                });
            }
            "--reprojection-threshold" => p.reprojection_threshold = number(&val(&mut k)?, name)?,
            "--max-gap" => p.max_gap = Some(number(&val(&mut k)?, name)?),
            "--monotone" => {
                let v = val(&mut k)?;
                p.monotone = Some(match v.as_str() {
                    "running-max" => Monotone::RunningMax,
                    "outer" => Monotone::Outer,
                    "inner" => Monotone::Inner,
                    _ => return Err(format!("--monotone: '{v}' is not running-max, outer or inner")),
                });
            }
            "--overlap-rule" => {
                let v = val(&mut k)?;
                p.overlap_rule = Some(match v.as_str() {
                    "each" => OverlapRule::Each,
                    "smaller" => OverlapRule::Smaller,
                    _ => return Err(format!("--overlap-rule: '{v}' is not each or smaller")),
                });
            }
            "--merge-density" => p.merge_neighbours_density = Some(number(&val(&mut k)?, name)?),
            "--min-length" => p.min_segment_frames = Some(number(&val(&mut k)?, name)?),
            "--voegele-growth" => {
                let v = val(&mut k)?;
                p.voegele.growth = match v.as_str() {
                    "square" => Growth::Square,
                    "triangle" => Growth::Triangle,
                    _ => return Err(format!("--voegele-growth: '{v}' is not square or triangle")),
                };
            }
            "--voegele-band" => p.voegele.band_frames = Some(number(&val(&mut k)?, name)?),
            "--voegele-stall" => p.voegele.stall_frames = Some(number(&val(&mut k)?, name)?),
            "--voegele-min-mass" => p.voegele.min_mass = Some(number(&val(&mut k)?, name)?),
            "--voegele-primitives" => {
                let v = val(&mut k)?;
                p.voegele.primitives = match v.as_str() {
                    "on" => true,
                    "off" => false,
                    _ => return Err(format!("--voegele-primitives: '{v}' is not on or off")),
                };
            }
            "--speed-threshold" => p.speed.threshold_mm_s = number(&val(&mut k)?, name)?,
            "--speed-smooth" => p.speed.smooth_frames = number(&val(&mut k)?, name)?,
            "--speed-min-still" => p.speed.min_still_frames = number(&val(&mut k)?, name)?,
            "--speed-min-moving" => p.speed.min_moving_frames = number(&val(&mut k)?, name)?,
            s if s.starts_with("--") => return Err(format!("unknown option '{s}'")),
            file => files.push(file.to_string()),
        }
        k += 1;
    }
    Ok(Options { params: p, json, files })
}

/// Reads and parses a trial file (the name is the file name without its folder).
pub fn read_trial(path: &str) -> Result<Trial, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{path}: {e}"))?;
    let name = Path::new(path).file_name().map_or(path.to_string(), |n| n.to_string_lossy().into_owned());
    parse_trial(&name, &text).map_err(|e| e.to_string())
}

fn one_based(segments: &[Interval]) -> Vec<[usize; 2]> {
    segments.iter().map(|s| {
        let (a, b) = s.to_one_based_inclusive();
        [a, b]
    }).collect()
}

/// Cut positions as 1-based frame numbers: the last frame before each cut (the `end`
/// column of an annotation file).
fn one_based_cuts(cuts: &[usize]) -> Vec<usize> {
    cuts.to_vec()
}

/// `handseg segment TRIAL.txt [options]`.
pub fn segment(args: &[String]) -> Result<(), String> {
    let o = parse_options(args)?;
    let [path] = o.files.as_slice() else {
        return Err(format!("segment takes one trial file\nusage: handseg segment TRIAL.txt [options]\n{OPTIONS_HELP}"));
    };
    let trial = read_trial(path)?;
    let model = HandModel::graspdb14_default();
    let seg = segment_trial(&trial, &model, &o.params).map_err(|e| format!("{path}: {e}"))?;
    let cuts = seg.cuts();
    if o.json {
        let v = json!({"frames": seg.n_frames(), "segments": one_based(seg.segments()), "cuts": one_based_cuts(&cuts)});
        println!("{v}");
        return Ok(());
    }
    println!("{}: {} frames, method {}, N = {}, r = {:.2} mm", trial.name, seg.n_frames(), o.params.method.name(), seg.dim, seg.radius_mm);
    match seg.populated_fraction() {
        Some(f) => println!("SSSM populated: {:.1} %", 100.0 * f),
        None => println!("SSSM banded (populated fraction: use --search kd-tree)"),
    }
    println!("segments (1-based inclusive frames):");
    for [a, b] in one_based(seg.segments()) {
        println!("  {a:>6} {b:>6}  ({} frames)", b + 1 - a);
    }
    println!("cuts (last frame before each cut, 1-based): {:?}", one_based_cuts(&cuts));
    Ok(())
}

fn evaluate_one(path: &str, model: &HandModel, params: &Params) -> Result<TrialEvaluation, String> {
    let trial = read_trial(path)?;
    let annot_path: PathBuf = Path::new(path).with_file_name(annotation_file_name(&trial.name));
    let text = std::fs::read_to_string(&annot_path).map_err(|e| format!("{}: {e} (annotation of {path})", annot_path.display()))?;
    let name = annot_path.file_name().map_or(String::new(), |n| n.to_string_lossy().into_owned());
    let annotation = parse_annotation(&name, &text, Some(trial.n_frames())).map_err(|e| e.to_string())?;
    evaluate_trial(&trial, &annotation, model, params).map_err(|e| format!("{path}: {e}"))
}

fn mean_std(m: &MeanStd) -> serde_json::Value {
    json!({"mean": m.mean, "std": m.std})
}

/// `handseg evaluate TRIAL.txt… [options]` (annotations beside each trial).
pub fn evaluate(args: &[String]) -> Result<(), String> {
    let o = parse_options(args)?;
    if o.files.is_empty() {
        return Err(format!("evaluate takes trial files\nusage: handseg evaluate TRIAL.txt… [options]\n{OPTIONS_HELP}"));
    }
    let model = HandModel::graspdb14_default();
    let evals = o.files.iter().map(|f| evaluate_one(f, &model, &o.params)).collect::<Result<Vec<_>, _>>()?;
    let summary = summarise(&evals);
    if o.json {
        let trials: Vec<serde_json::Value> = evals
            .iter()
            .map(|e| {
                json!({
                    "name": e.name,
                    "frames": e.frames,
                    "segments": one_based(&e.segments),
                    "cuts": one_based_cuts(&segments_to_cuts(&e.segments, e.frames)),
                    "overlap_union": e.scores.mean_overlap_union(),
                    "cut_localisation": e.scores.mean_cut_localisation_frames(),
                    "number_of_cuts": e.scores.number_of_cuts,
                })
            })
            .collect();
        let v = json!({
            "method": o.params.method.name(),
            "trials": trials,
            "summary": {
                "overlap_union": mean_std(&summary.overlap_union),
                "cut_localisation": mean_std(&summary.cut_localisation),
                "number_of_cuts": mean_std(&summary.number_of_cuts),
            }
        });
        println!("{v}");
        return Ok(());
    }
    println!("method {}", o.params.method.name());
    println!("{:<44} {:>6} {:>8} {:>9} {:>5}", "trial", "frames", "overlap", "cut loc", "cuts");
    for e in &evals {
        println!(
            "{:<44} {:>6} {:>8.3} {:>9.2} {:>5}",
            e.name,
            e.frames,
            e.scores.mean_overlap_union(),
            e.scores.mean_cut_localisation_frames(),
            e.scores.number_of_cuts
        );
    }
    let s = &summary;
    println!(
        "mean ± std: overlap union {:.3} ± {:.3}, cut localisation {:.2} ± {:.2} frames, cuts {:.2} ± {:.2}",
        s.overlap_union.mean, s.overlap_union.std, s.cut_localisation.mean, s.cut_localisation.std, s.number_of_cuts.mean, s.number_of_cuts.std
    );
    Ok(())
}

/// `handseg bench [--frames 300,1000,…] [--search auto,kd-tree,…] [--repeat K] [--json] TRIAL.txt…`:
/// per-stage timings and peak heap of the pipeline on long trials made from the given
/// real trials (`handseg::tools::bench::long_trial_angles`).
pub fn bench(args: &[String], peak: &dyn Fn() -> (usize, usize), reset_peak: &dyn Fn()) -> Result<(), String> {
    let mut frames: Vec<usize> = vec![300, 1_000, 10_000, 100_000];
    let mut searches: Vec<Search> = vec![Search::KdTree, Search::BruteForce, Search::Band];
    let mut max_full = 10_000usize;
    let mut repeat = 1usize;
    let mut rest = Vec::new();
    let mut k = 0;
    while k < args.len() {
        match args[k].as_str() {
            "--frames" => {
                frames = value(args, &mut k, "--frames")?.split(',').map(|s| number(s, "--frames")).collect::<Result<_, _>>()?;
            }
            "--search" => {
                searches = value(args, &mut k, "--search")?
                    .split(',')
                    .map(|s| match s {
                        "kd-tree" => Ok(Search::KdTree),
                        "brute-force" => Ok(Search::BruteForce),
                        "band" => Ok(Search::Band),
                        _ => Err(format!("--search: '{s}' unknown")),
                    })
                    .collect::<Result<_, _>>()?;
            }
            "--repeat" => repeat = number(value(args, &mut k, "--repeat")?, "--repeat")?,
            "--max-full-frames" => max_full = number(value(args, &mut k, "--max-full-frames")?, "--max-full-frames")?,
            _ => rest.push(args[k].clone()),
        }
        k += 1;
    }
    let o = parse_options(&rest)?;
    if o.files.is_empty() {
        return Err("bench takes the real trials to build long trials from".into());
    }
    let trials = o.files.iter().map(|f| read_trial(f)).collect::<Result<Vec<_>, _>>()?;
    let sources: Vec<&[f64]> = trials.iter().map(|t| t.angles_rad.as_slice()).collect();
    let model = HandModel::graspdb14_default();
    let start = std::time::Instant::now();
    let mut now = || start.elapsed().as_secs_f64() * 1e3;
    let mut rows: Vec<(BenchRow, usize)> = Vec::new();
    if !o.json {
        println!(
            "{:>7} {:<11} {:>10} {:>11} {:>9} {:>10} {:>10} {:>11} {:>8} {:>5}",
            "frames", "search", "features", "neighbours", "runs", "segments", "total", "entries", "peak MB", "segs"
        );
    }
    for &n in &frames {
        let angles = long_trial_angles(&sources, n);
        for &search in &searches {
            let full = matches!(search, Search::KdTree | Search::BruteForce);
            if full && n > max_full {
                continue;
            }
            // The fastest of `repeat` runs (the machine may be shared); the largest peak.
            let mut best: Option<BenchRow> = None;
            let mut peak_bytes = 0;
            for _ in 0..repeat.max(1) {
                reset_peak();
                let base = peak().0;
                let row = bench_run(&angles, &model, &o.params, search, &mut now).map_err(|e| e.to_string())?;
                peak_bytes = peak_bytes.max(peak().1.saturating_sub(base));
                if best.as_ref().is_none_or(|b| row.total_ms < b.total_ms) {
                    best = Some(row);
                }
            }
            let Some(row) = best else { continue };
            if !o.json {
                println!(
                    "{:>7} {:<11} {:>8.1}ms {:>9.1}ms {:>7.1}ms {:>8.1}ms {:>8.1}ms {:>11} {:>8.1} {:>5}",
                    row.frames,
                    format!("{:?}", row.search),
                    row.features_ms,
                    row.neighbours_ms,
                    row.runs_ms,
                    row.segments_ms,
                    row.total_ms,
                    row.list_entries.map_or("-".to_string(), |e| e.to_string()),
                    peak_bytes as f64 / 1e6,
                    row.segments
                );
            }
            rows.push((row, peak_bytes));
        }
    }
    if o.json {
        let v: Vec<serde_json::Value> = rows
            .iter()
            .map(|(r, p)| {
                let mut v = serde_json::to_value(r).unwrap_or_default();
                v["peak_bytes"] = json!(p);
                v
            })
            .collect();
        println!("{}", serde_json::Value::Array(v));
    }
    Ok(())
}
