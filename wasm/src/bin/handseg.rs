//! `handseg`: the command-line face of the core. One function per subcommand, dispatched
//! by a `match` on the first argument; [`Args`] is the shared argument helper.
use handseg::io::graspdb14::{
    annotation_file_name, parse_annotation, parse_trial, AngleUnits, Annotation, Ex02Action, Hand, ParseError, Setup,
    Trial,
    MAX_TEXT_BYTES,
};
use serde_json::{json, Value};
use std::alloc::{GlobalAlloc, Layout, System};
use std::collections::BTreeMap;
use std::process::ExitCode;
use std::sync::atomic::{AtomicUsize, Ordering};

#[path = "handseg/segment_cli.rs"]
mod segment_cli;
#[path = "handseg/synth_cli.rs"]
mod synth_cli;

#[path = "handseg/cluster_cli.rs"]
mod cluster_cli;

#[path = "handseg/glove_cli.rs"]
mod glove_cli;

#[path = "handseg/annotation_cli.rs"]
mod annotation_cli;

#[path = "handseg/peers_cli.rs"]
mod peers_cli;

#[path = "handseg/fuzz_cli.rs"]
mod fuzz_cli;

/// The system allocator, counting live and peak heap bytes for `handseg bench`.
struct CountingAlloc;

static LIVE: AtomicUsize = AtomicUsize::new(0);
static PEAK: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for CountingAlloc {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let p = unsafe { System.alloc(layout) };
        if !p.is_null() {
            let live = LIVE.fetch_add(layout.size(), Ordering::Relaxed) + layout.size();
            PEAK.fetch_max(live, Ordering::Relaxed);
        }
        p
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) };
        LIVE.fetch_sub(layout.size(), Ordering::Relaxed);
    }
}

#[global_allocator]
static GLOBAL: CountingAlloc = CountingAlloc;

fn usage() -> String {
    format!(
        "usage: handseg <command> [args]\n\n\
         commands:\n  \
         info [--json] TRIAL.txt…   frames, duration, sample rate, metadata and annotation\n  \
         segment TRIAL.txt          segments (rests, grasps) and cuts (paper §4)\n  \
         evaluate TRIAL.txt…        measures against the annotations beside the trials (paper §6.2)\n  \
         bench TRIAL.txt…           per-stage timings and peak heap on long trials made from these\n                             \
         [--frames 300,1000,10000,100000] [--search kd-tree,brute-force,band] [--max-full-frames N] [--repeat K]\n  \
         generate --out DIR [--subjects N] [--setup controlled|uncontrolled|both] [--seed S] [--demo]\n                             \
         synthetic GraspDB14 trials with _annot.txt (default: 10 people, both, seed 1;\n                             \
         --demo: the small subset the app loads on first start)\n  \
         synth-stats REAL_DIR GEN_DIR [--max N]\n                             \
         generated vs real trials side by side: ranges, steps, speeds, phases, sampling,\n                             \
         and the paper §6.2 measures of the speed baseline and the paper's method\n\n\
         segmentation options (segment, evaluate, bench, predict):\n{}\n\
         clustering:\n{}\n\
         annotations and the parameter sweep:\n{}\n\
         baselines and peers (bench/):\n{}\n\
         data gloves and online segmentation:\n{}\n\
         robustness:\n{}",
        segment_cli::OPTIONS_HELP,
        cluster_cli::HELP,
        annotation_cli::HELP,
        peers_cli::HELP,
        glove_cli::HELP,
        fuzz_cli::HELP
    )
}

/// Command-line arguments after the subcommand: `--flag`, `--option value` (or
/// `--option=value`) and positional arguments, in order.
struct Args {
    positional: Vec<String>,
    flags: Vec<String>,
    options: BTreeMap<String, String>,
}

impl Args {
    /// Splits `args`; options named in `with_value` take the next argument as their value.
    fn parse(args: &[String], with_value: &[&str]) -> Result<Args, String> {
        let mut out = Args { positional: Vec::new(), flags: Vec::new(), options: BTreeMap::new() };
        let mut it = args.iter();
        while let Some(arg) = it.next() {
            let Some(name) = arg.strip_prefix("--") else {
                out.positional.push(arg.clone());
                continue;
            };
            if let Some((key, value)) = name.split_once('=') {
                out.options.insert(key.to_string(), value.to_string());
            } else if with_value.contains(&name) {
                let value = it.next().ok_or_else(|| format!("--{name} needs a value"))?;
                out.options.insert(name.to_string(), value.clone());
            } else {
                out.flags.push(name.to_string());
            }
        }
        Ok(out)
    }

    /// Fails on flags and options the subcommand does not know.
    fn only(&self, known: &[&str]) -> Result<(), String> {
        match self.flags.iter().chain(self.options.keys()).find(|k| !known.contains(&k.as_str())) {
            Some(k) => Err(format!("unknown option --{k}")),
            None => Ok(()),
        }
    }

    fn flag(&self, name: &str) -> bool {
        self.flags.iter().any(|f| f == name)
    }
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let rest = args.get(1..).unwrap_or(&[]);
    let result = match args.first().map(String::as_str) {
        Some("-h") | Some("--help") | None => {
            print!("{}", usage());
            return ExitCode::SUCCESS;
        }
        Some("info") => cmd_info(rest),
        Some("segment") => segment_cli::segment(rest).map(|()| ExitCode::SUCCESS),
        Some("evaluate") => segment_cli::evaluate(rest).map(|()| ExitCode::SUCCESS),
        Some("bench") => segment_cli::bench(
            rest,
            &|| (LIVE.load(Ordering::Relaxed), PEAK.load(Ordering::Relaxed)),
            &|| PEAK.store(LIVE.load(Ordering::Relaxed), Ordering::Relaxed),
        )
        .map(|()| ExitCode::SUCCESS),
        Some("cluster") => cluster_cli::cluster(rest).map(|()| ExitCode::SUCCESS),
        Some("bench-cluster") => cluster_cli::bench_cluster(
            rest,
            &|| (LIVE.load(Ordering::Relaxed), PEAK.load(Ordering::Relaxed)),
            &|| PEAK.store(LIVE.load(Ordering::Relaxed), Ordering::Relaxed),
        )
        .map(|()| ExitCode::SUCCESS),
        Some("features") => peers_cli::features(rest).map(|()| ExitCode::SUCCESS),
        Some("predict") => peers_cli::predict(
            rest,
            &|| (LIVE.load(Ordering::Relaxed), PEAK.load(Ordering::Relaxed)),
            &|| PEAK.store(LIVE.load(Ordering::Relaxed), Ordering::Relaxed),
        )
        .map(|()| ExitCode::SUCCESS),
        Some("score") => peers_cli::score(rest).map(|()| ExitCode::SUCCESS),
        Some("generate") => synth_cli::generate(rest),
        Some("synth-stats") => synth_cli::synth_stats(rest),
        Some("simulate-glove") => glove_cli::simulate_glove(rest).map(|()| ExitCode::SUCCESS),
        Some("decode-glove") => glove_cli::decode_glove(rest).map(|()| ExitCode::SUCCESS),
        Some("bench-online") => {
            glove_cli::bench_online_cmd(rest, &|| (LIVE.load(Ordering::Relaxed), PEAK.load(Ordering::Relaxed))).map(|()| ExitCode::SUCCESS)
        }
        Some("sweep") => annotation_cli::sweep(rest).map(|()| ExitCode::SUCCESS),
        Some("fuzz") => fuzz_cli::fuzz(rest),
        Some("convert-annotation") => annotation_cli::convert_annotation(rest).map(|()| ExitCode::SUCCESS),
        Some(other) => Err(format!("unknown command '{other}'\n{}", usage())),
    };
    match result {
        Ok(code) => code,
        Err(message) => {
            eprintln!("handseg: {message}");
            ExitCode::from(2)
        }
    }
}

/// Reads a file as text within the size limit, as a [`ParseError`] on failure.
fn read_text(path: &str) -> Result<String, ParseError> {
    let fail = |message: String| ParseError { file: path.to_string(), line: None, message };
    let len = std::fs::metadata(path).map_err(|e| fail(format!("cannot read: {e}")))?.len();
    if len > MAX_TEXT_BYTES as u64 {
        return Err(fail(format!("file is {len} bytes; the limit is {MAX_TEXT_BYTES} bytes (64 MiB)")));
    }
    std::fs::read_to_string(path).map_err(|e| fail(format!("cannot read: {e}")))
}

fn setup_text(setup: Setup) -> &'static str {
    match setup {
        Setup::Uncontrolled => "uncontrolled transport (ex01)",
        Setup::SingleAction => "single action (ex02)",
        Setup::Controlled => "controlled transport (ex03)",
        Setup::Calibration => "calibration",
        Setup::Unknown => "unknown",
    }
}

fn units_text(units: AngleUnits) -> &'static str {
    match units {
        AngleUnits::Radians => "radians",
        AngleUnits::RawCounts => "raw counts",
    }
}

fn recorded_text(t: &Trial) -> Option<String> {
    t.meta.recorded_at.map(|r| {
        format!("{:04}-{:02}-{:02} {:02}:{:02}:{:06.3}", r.year, r.month, r.day, r.hour, r.minute, r.second)
    })
}

/// `handseg info [--json] TRIAL.txt…`: frames, duration, rate, dropped samples, units,
/// file-name metadata and the `<stem>_annot.txt` beside each trial (1-based inclusive frames).
fn cmd_info(raw: &[String]) -> Result<ExitCode, String> {
    let args = Args::parse(raw, &[])?;
    args.only(&["json"])?;
    if args.positional.is_empty() {
        return Err(format!("info needs at least one trial file\n{}", usage()));
    }
    let json = args.flag("json");
    let mut failed = false;
    let mut reports = Vec::new();
    for path in &args.positional {
        let trial = match read_text(path).and_then(|text| parse_trial(path, &text)) {
            Ok(t) => t,
            Err(e) => {
                eprintln!("{e}");
                failed = true;
                reports.push(json!({ "file": path, "error": e.to_string() }));
                continue;
            }
        };
        let annot_path = annotation_file_name(path);
        let annotation = if std::path::Path::new(&annot_path).is_file() {
            match read_text(&annot_path).and_then(|text| parse_annotation(&annot_path, &text, Some(trial.n_frames()))) {
                Ok(a) => Some(a),
                Err(e) => {
                    eprintln!("{e}");
                    failed = true;
                    None
                }
            }
        } else {
            None
        };
        if json {
            reports.push(info_json(&trial, annotation.as_ref().map(|a| (annot_path.as_str(), a))));
        } else {
            print_info(&trial, annotation.as_ref().map(|a| (annot_path.as_str(), a)));
        }
    }
    if json {
        println!("{}", serde_json::to_string_pretty(&Value::Array(reports)).unwrap_or_default());
    }
    Ok(if failed { ExitCode::FAILURE } else { ExitCode::SUCCESS })
}

fn print_info(t: &Trial, annotation: Option<(&str, &Annotation)>) {
    let m = &t.meta;
    let id_name = |id: Option<u32>, name: &Option<String>| match (id, name) {
        (Some(id), Some(name)) => format!("{id} {name}"),
        (Some(id), None) => format!("{id} (unknown)"),
        _ => "-".to_string(),
    };
    let opt = |v: Option<u32>| v.map_or("-".to_string(), |v| v.to_string());
    println!("{}", t.name);
    println!("  frames:          {}", t.n_frames());
    println!("  duration:        {:.3} s", t.duration_s());
    println!("  sample rate:     {:.2} Hz", t.rate_hz);
    println!("  dropped samples: {}", t.dropped_samples);
    println!("  units:           {}", units_text(t.units));
    println!("  recorded:        {}", recorded_text(t).unwrap_or_else(|| "-".to_string()));
    println!("  setup:           {}", setup_text(m.setup));
    println!("  object:          {}", id_name(m.object_id, &m.object_name));
    println!("  grasp (Feix):    {}", id_name(m.grasp_id, &m.grasp_name));
    if m.setup == Setup::SingleAction {
        let action = match m.action {
            Some(Ex02Action::Open) => "open",
            Some(Ex02Action::Interaction) => "interaction",
            Some(Ex02Action::Close) => "close",
            Some(Ex02Action::CloseTightly) => "close tightly",
            None => "-",
        };
        let hand = match m.hand {
            Some(Hand::Left) => "left",
            Some(Hand::Right) => "right",
            None => "-",
        };
        println!("  action, hand:    {action}, {hand}");
    }
    println!("  subject:         {}", opt(m.subject));
    println!("  trial:           {}", opt(m.trial));
    match annotation {
        None => println!("  annotation:      none"),
        Some((path, a)) => {
            println!("  annotation:      {path} ({} intervals, frames 1-based inclusive)", a.intervals.len());
            for iv in &a.intervals {
                let kind = if iv.is_segment() { "segment" } else { "transition" };
                println!("    {:>6} {:>6}  {} ({kind})", iv.start_frame + 1, iv.end_frame, iv.label);
            }
        }
    }
}

fn info_json(t: &Trial, annotation: Option<(&str, &Annotation)>) -> Value {
    let annotation = annotation.map(|(path, a)| {
        let intervals: Vec<Value> = a
            .intervals
            .iter()
            .map(|iv| json!({ "start": iv.start_frame + 1, "end": iv.end_frame, "label": iv.label, "segment": iv.is_segment() }))
            .collect();
        json!({ "file": path, "frames": "1-based inclusive", "intervals": intervals })
    });
    let m = &t.meta;
    json!({
        "file": t.name,
        "frames": t.n_frames(),
        "duration_s": t.duration_s(),
        "rate_hz": t.rate_hz,
        "dropped_samples": t.dropped_samples,
        "units": units_text(t.units),
        "recorded": recorded_text(t),
        "setup": m.setup,
        "object_id": m.object_id,
        "object_name": m.object_name,
        "grasp_id": m.grasp_id,
        "grasp_name": m.grasp_name,
        "action": m.action,
        "hand": m.hand,
        "subject": m.subject,
        "trial": m.trial,
        "annotation": annotation,
    })
}
