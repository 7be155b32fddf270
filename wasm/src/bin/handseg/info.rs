//! `handseg info [--json] FILE…`: frames, duration, sample rate, metadata and the
//! annotation beside each trial (docs/formats.md), for GraspDB14 text, MATLAB and CSV/TSV
//! recordings.
use super::args::Args;
use super::help::usage;
use super::load;
use handseg::io::graspdb14::{AngleUnits, Annotation, Ex02Action, Hand, Setup, Trial};
use serde_json::{json, Value};
use std::process::ExitCode;

pub fn setup_text(setup: Setup) -> &'static str {
    match setup {
        Setup::Uncontrolled => "uncontrolled transport (ex01)",
        Setup::SingleAction => "single action (ex02)",
        Setup::Controlled => "controlled transport (ex03)",
        Setup::Calibration => "calibration",
        Setup::Unknown => "unknown",
    }
}

pub fn units_text(units: AngleUnits) -> &'static str {
    match units {
        AngleUnits::Radians => "radians",
        AngleUnits::RawCounts => "raw counts",
    }
}

pub fn recorded_text(t: &Trial) -> Option<String> {
    t.meta.recorded_at.map(|r| {
        format!("{:04}-{:02}-{:02} {:02}:{:02}:{:06.3}", r.year, r.month, r.day, r.hour, r.minute, r.second)
    })
}

/// `handseg info [--json] FILE…`: frames, duration, rate, dropped samples, units,
/// file-name metadata and the `<stem>_annot.txt` beside each trial (1-based inclusive
/// frames); for MATLAB and CSV/TSV recordings every trial of the file, its source, its own
/// labels and the calibration raw counts went through.
pub fn cmd_info(raw: &[String]) -> Result<ExitCode, String> {
    let (import, raw) = load::import_options(raw)?;
    let args = Args::parse(&raw, &[])?;
    args.only(&["json"])?;
    if args.positional.is_empty() {
        return Err(format!("info needs at least one trial file\n{}", usage()));
    }
    let json = args.flag("json");
    let mut failed = false;
    let mut reports = Vec::new();
    for path in &args.positional {
        // Named by the path as given: the output names each file as the user did.
        let file = match load::read_trials_as(path, path, &import) {
            Ok(f) => f,
            Err(e) => {
                eprintln!("{e}");
                failed = true;
                reports.push(json!({ "file": path, "error": e.to_string() }));
                continue;
            }
        };
        for t in &file.trials {
            let annotation = t.annotation.as_ref().map(|a| (a.path.as_str(), &a.annotation));
            if json {
                let mut v = info_json(&t.trial, annotation);
                v["format"] = json!(t.format.label());
                v["source"] = json!(t.detail);
                v["clock_restarts"] = json!(t.clock_restarts);
                if let Some(c) = &file.calibration {
                    v["calibration"] = serde_json::to_value(c).unwrap_or_default();
                }
                reports.push(v);
            } else {
                print_info(&t.trial, annotation);
                println!("  format:          {} ({})", t.format.label(), t.detail);
                if t.clock_restarts > 0 {
                    println!("  clock restarts:  {} (joined, one sampling period apart)", t.clock_restarts);
                }
            }
        }
        if !json {
            if let Some(c) = &file.calibration {
                print_calibration(c);
            }
        }
    }
    if json {
        println!("{}", serde_json::to_string_pretty(&Value::Array(reports)).unwrap_or_default());
    }
    Ok(if failed { ExitCode::FAILURE } else { ExitCode::SUCCESS })
}

/// The gains and offsets raw counts went through (edit them in the `calibration` object of
/// `info --json`, saved as a file, and pass it back with `--calibration FILE.json`).
fn print_calibration(c: &handseg::glove::calibration::Calibration) {
    println!("  calibration:     {} (angle = gain·count + offset; --calibration FILE.json replaces it)", if c.glove.is_empty() { "CyberGlove default" } else { &c.glove });
    for (k, name) in handseg::io::graspdb14::SENSOR_NAMES.iter().enumerate() {
        if c.gain_rad_per_count[k] != 0.0 {
            println!("    {name:<7} gain {:>8.4} rad/count  offset {:>8.4} rad", c.gain_rad_per_count[k], c.offset_rad[k]);
        }
    }
}

pub fn print_info(t: &Trial, annotation: Option<(&str, &Annotation)>) {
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

pub fn info_json(t: &Trial, annotation: Option<(&str, &Annotation)>) -> Value {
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
