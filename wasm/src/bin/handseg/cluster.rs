//! `handseg cluster DIR… [options]`: trials read from directories (or named files),
//! segmented by the pipeline (or taken from their annotations), grouped into the sets of
//! paper §6.3 and clustered (paper §5); a thin shell over `handseg::cluster`.
use super::args::Args;
use super::help::CLUSTER;
use super::load;
use handseg::cluster::input::{prepare_trial, PreparedTrial, SegmentSource};
use handseg::cluster::measures::{class_cluster_matrix, score_set, summarise, SetScores, Summary};
use handseg::cluster::sets::{excerpt, sets_by_subject, ClassKey};
use handseg::cluster::{ClusterJob, ClusterParams, ClusterResult, Criterion, CrossSearch, SegmentedTrial};
use handseg::io::graspdb14::{Setup, TrialMeta};
use handseg::kinematics::hand_model::HandModel;
use handseg::pipeline::{Method, Params};
use serde_json::{json, Value};
use std::path::Path;
use std::time::Instant;

pub const VALUE_OPTIONS: [&str; 14] = [
    "criterion",
    "search",
    "class",
    "segments",
    "method",
    "radius",
    "cluster-radius",
    "setup",
    "coverage",
    "min-path-nodes",
    "outside-cost",
    "lcs-threshold",
    "min-common",
    "repeat",
];

pub struct Options {
    pub params: ClusterParams,
    pub segmentation: Params,
    pub class: ClassKey,
    pub source: SegmentSource,
    pub setup: Option<Setup>,
    pub excerpt: bool,
}

pub fn number<T: std::str::FromStr>(args: &Args, name: &str) -> Result<Option<T>, String> {
    args.options
        .get(name)
        .map(|v| v.parse().map_err(|_| format!("--{name}: '{v}' is not a valid number")))
        .transpose()
}

pub fn options(args: &Args) -> Result<Options, String> {
    let mut params = ClusterParams::default();
    let mut segmentation = Params::default();
    if let Some(v) = args.options.get("criterion") {
        params.criterion = Criterion::parse(v).ok_or(format!("--criterion: '{v}' is not area or path"))?;
    }
    params.search = match args.options.get("search").map(String::as_str) {
        None | Some("blocks") => CrossSearch::Blocks,
        Some("kd-tree") => CrossSearch::KdTree,
        Some("brute-force") => CrossSearch::BruteForce,
        Some(v) => return Err(format!("--search: '{v}' is not blocks, kd-tree or brute-force")),
    };
    let class = match args.options.get("class").map(String::as_str) {
        None | Some("object") => ClassKey::Object,
        Some("grasp") => ClassKey::Grasp,
        Some(v) => return Err(format!("--class: '{v}' is not object or grasp")),
    };
    let source = match args.options.get("segments").map(String::as_str) {
        None | Some("computed") => SegmentSource::Computed,
        Some("reference") => SegmentSource::Reference,
        Some(v) => return Err(format!("--segments: '{v}' is not computed or reference")),
    };
    let setup = match args.options.get("setup").map(String::as_str) {
        None | Some("all") => None,
        Some("controlled") => Some(Setup::Controlled),
        Some("uncontrolled") => Some(Setup::Uncontrolled),
        Some(v) => return Err(format!("--setup: '{v}' is not all, controlled or uncontrolled")),
    };
    if let Some(v) = args.options.get("method") {
        segmentation.method = Method::parse(v).ok_or(format!("--method: unknown method '{v}' (paper, paper-nr, handseg)"))?;
    }
    if let Some(r) = number(args, "radius")? {
        segmentation.radius_const_mm = r;
    }
    if let Some(r) = number(args, "cluster-radius")? {
        params.radius_const_mm = r;
    }
    if let Some(v) = number(args, "coverage")? {
        params.coverage_threshold = v;
    }
    if let Some(v) = number(args, "min-path-nodes")? {
        params.min_path_nodes = v;
    }
    if let Some(v) = number(args, "outside-cost")? {
        params.outside_cost_r = v;
    }
    if let Some(v) = number(args, "lcs-threshold")? {
        params.lcs_threshold = v;
    }
    if let Some(v) = number(args, "min-common")? {
        params.min_common_ids = v;
    }
    Ok(Options { params, segmentation, class, source, setup, excerpt: args.flag("excerpt") })
}

/// One trial read and prepared.
pub struct Loaded {
    pub name: String,
    pub meta: TrialMeta,
    pub class: u32,
    pub prepared: PreparedTrial,
}

/// The trial files named by `paths`: the `.txt` files of each directory (not annotations),
/// sorted, and files as given.
pub fn trial_files(paths: &[String]) -> Result<Vec<String>, String> {
    let mut files = Vec::new();
    for p in paths {
        let path = Path::new(p);
        if path.is_dir() {
            let mut in_dir: Vec<String> = std::fs::read_dir(path)
                .map_err(|e| format!("{p}: {e}"))?
                .flatten()
                .map(|e| e.path())
                .filter(|f| f.is_file())
                .filter_map(|f| f.to_str().map(str::to_string))
                .filter(|f| f.ends_with(".txt") && !f.ends_with("_annot.txt"))
                .collect();
            in_dir.sort();
            files.extend(in_dir);
        } else {
            files.push(p.clone());
        }
    }
    Ok(files)
}

/// Reads, filters and prepares the trials; problems with single files are reported on
/// stderr and the file is left out. Returns the trials and the seconds spent.
pub fn load(paths: &[String], o: &Options) -> Result<(Vec<Loaded>, f64), String> {
    let model = HandModel::graspdb14_default();
    let started = Instant::now();
    let mut out = Vec::new();
    let (mut no_class, mut failed) = (0, 0);
    let files = trial_files(paths)?;
    for path in &files {
        let name = load::file_name(path);
        let trial = match load::read_trial(path) {
            Ok(t) => t,
            Err(e) => {
                eprintln!("handseg: skipped {e}");
                failed += 1;
                continue;
            }
        };
        if o.setup.is_some_and(|s| s != trial.meta.setup) {
            continue;
        }
        let (Some(class), Some(_)) = (o.class.class_of(&trial.meta), trial.meta.subject) else {
            no_class += 1;
            continue;
        };
        let annotation = match load::read_annotation(path, &trial) {
            Ok(a) => a.map(|a| a.annotation),
            Err(e) => {
                eprintln!("handseg: {e}");
                None
            }
        };
        match prepare_trial(&trial, annotation.as_ref(), &model, &o.segmentation, o.source) {
            Ok(prepared) => out.push(Loaded { name, meta: trial.meta, class, prepared }),
            Err(e) => {
                eprintln!("handseg: skipped {path}: {e}");
                failed += 1;
            }
        }
    }
    if no_class > 0 {
        eprintln!("handseg: left out {no_class} trials without a subject or a class");
    }
    if out.is_empty() {
        return Err(format!("no trial to cluster in {} files ({failed} could not be used)", files.len()));
    }
    if o.excerpt {
        // Paper §6.3's excerpt (the one `cluster::sets::choose_sets` applies).
        let metas: Vec<&TrialMeta> = out.iter().map(|t| &t.meta).collect();
        let keep = excerpt(&metas);
        out = out.into_iter().enumerate().filter(|(k, _)| keep.binary_search(k).is_ok()).map(|(_, t)| t).collect();
    }
    Ok((out, started.elapsed().as_secs_f64()))
}

/// One clustered set.
pub struct SetRun {
    pub subject: u32,
    pub members: Vec<usize>,
    pub result: ClusterResult,
    pub scores: SetScores,
}

pub fn cluster_sets(trials: &[Loaded], offsets: &[i32], params: &ClusterParams) -> Result<Vec<SetRun>, String> {
    let metas: Vec<&TrialMeta> = trials.iter().map(|t| &t.meta).collect();
    let mut runs = Vec::new();
    for (subject, members) in sets_by_subject(&metas) {
        let views: Vec<SegmentedTrial> = members.iter().map(|&t| trials[t].prepared.view()).collect();
        let result = ClusterJob::new(&views, offsets, params)
            .and_then(|job| job.finish())
            .map_err(|e| format!("set {subject:02}: {e}"))?;
        let classes: Vec<u32> = members.iter().map(|&t| trials[t].class).collect();
        let scores = score_set(&result.trial_cluster, &classes).map_err(|e| e.to_string())?;
        runs.push(SetRun { subject, members, result, scores });
    }
    Ok(runs)
}

/// `handseg cluster DIR… [options]`.
pub fn cluster(raw: &[String]) -> Result<(), String> {
    let with_value: Vec<&str> = VALUE_OPTIONS.iter().copied().filter(|&o| o != "repeat").collect();
    let args = Args::parse(raw, &with_value)?;
    let mut known = with_value.clone();
    known.extend(["json", "excerpt"]);
    args.only(&known)?;
    if args.positional.is_empty() {
        return Err(format!("cluster needs at least one directory or trial file\n{CLUSTER}"));
    }
    let o = options(&args)?;
    let (trials, load_s) = load(&args.positional, &o)?;
    let started = Instant::now();
    let runs = cluster_sets(&trials, o.segmentation.offsets(), &o.params)?;
    let cluster_s = started.elapsed().as_secs_f64();
    let scores: Vec<SetScores> = runs.iter().map(|r| r.scores.clone()).collect();
    let summary = summarise(&scores);
    if args.flag("json") {
        let sets: Vec<Value> = runs.iter().map(|r| set_json(r, &trials)).collect::<Result<_, _>>()?;
        let out = json!({ "criterion": o.params.criterion, "class": o.class, "segments": o.source, "params": o.params, "sets": sets, "summary": summary });
        println!("{}", serde_json::to_string_pretty(&out).map_err(|e| e.to_string())?);
    } else {
        let criterion = match o.params.criterion {
            Criterion::Area => "segment area coverage",
            Criterion::Path => "path coverage",
        };
        print_table(criterion, &runs, &summary);
    }
    eprintln!("handseg: {} trials read and segmented in {load_s:.2} s, {} sets clustered in {cluster_s:.2} s", trials.len(), runs.len());
    Ok(())
}

pub fn set_json(r: &SetRun, trials: &[Loaded]) -> Result<Value, String> {
    let classes: Vec<u32> = r.members.iter().map(|&t| trials[t].class).collect();
    let matrix = class_cluster_matrix(&r.result.trial_cluster, &classes).map_err(|e| e.to_string())?;
    let assignments: Vec<Value> = r
        .members
        .iter()
        .enumerate()
        .map(|(k, &t)| {
            let segs = &trials[t].prepared.segments;
            let (s0, s1) = (r.result.trial_segment_start[k], r.result.trial_segment_start[k + 1]);
            json!({
                "file": trials[t].name,
                "class": trials[t].class,
                "cluster": r.result.trial_cluster[k],
                "segments": segs.iter().map(|s| { let (a, b) = s.to_one_based_inclusive(); [a, b] }).collect::<Vec<_>>(),
                "segment_clusters": &r.result.segment_cluster[s0..s1],
                "sequence": &r.result.sequences[k],
            })
        })
        .collect();
    let mut v = serde_json::to_value(&r.scores).map_err(|e| e.to_string())?;
    if let Value::Object(m) = &mut v {
        m.insert("set".into(), json!(r.subject));
        m.insert("segment_clusters".into(), json!(r.result.n_segment_clusters));
        m.insert("segment_edges".into(), json!(r.result.edges.len()));
        m.insert("assignments".into(), Value::Array(assignments));
        m.insert("matrix".into(), serde_json::to_value(&matrix).map_err(|e| e.to_string())?);
    }
    Ok(v)
}

/// Table 3's layout: one column per set, the last the mean or total.
pub fn print_table(criterion: &str, runs: &[SetRun], m: &Summary) {
    let mut header = format!("{criterion:<14}");
    for r in runs {
        header += &format!(" {:>7}", format!("set {:02}", r.subject));
    }
    println!("{header} {:>10}", "mean/total");
    let count = |name: &str, f: &dyn Fn(&SetScores) -> usize, total: String| {
        let mut line = format!("{name:<14}");
        for r in runs {
            line += &format!(" {:>7}", f(&r.scores));
        }
        println!("{line} {total:>10}");
    };
    let ratio = |name: &str, f: &dyn Fn(&SetScores) -> f64, mean: f64| {
        let mut line = format!("{name:<14}");
        for r in runs {
            line += &format!(" {:>7.3}", f(&r.scores));
        }
        println!("{line} {mean:>10.3}");
    };
    count("# clusters", &|s| s.clusters, format!("{:.1}", m.clusters));
    count("# classes", &|s| s.classes, format!("{:.1}", m.classes));
    ratio("purity", &|s| s.purity, m.purity);
    count("# trials", &|s| s.trials, m.trials.to_string());
    count("found", &|s| s.found, m.found.to_string());
    count("correct", &|s| s.correct, m.correct.to_string());
    count("incorrect", &|s| s.incorrect, m.incorrect.to_string());
    count("unidentified", &|s| s.unidentified, m.unidentified.to_string());
    ratio("precision", &|s| s.precision, m.precision);
    ratio("recall", &|s| s.recall, m.recall);
    ratio("F1-score", &|s| s.f1, m.f1);
    ratio("ARI", &|s| s.ari, m.ari);
    ratio("NMI", &|s| s.nmi, m.nmi);
}

pub fn clone_loaded(t: &Loaded) -> Loaded {
    Loaded { name: t.name.clone(), meta: t.meta.clone(), class: t.class, prepared: t.prepared.clone() }
}
