//! `handseg simulate-glove`, `handseg decode-glove` and `handseg bench-online` (issue 8
//! points 4–6): thin shells over `handseg::glove`, `handseg::pipeline::online` and
//! `handseg::tools::online_bench`.
use super::{read_text, Args};
use handseg::tools::bench::long_trial_angles;
use handseg::glove::calibration::Calibration;
use handseg::glove::simulate::{raw_sidecar_csv, records_to_trial, trial_bytes};
use handseg::glove::Protocol;
use handseg::io::graspdb14::{parse_trial, write_trial, N_SENSORS};
use handseg::kinematics::hand_model::HandModel;
use handseg::tools::online_bench::bench_online;
use handseg::pipeline::{Method, Params};
use serde_json::json;
use std::io::Write;
use std::time::Instant;

/// Help for the glove commands.
pub const HELP: &str = "  simulate-glove TRIAL.txt --protocol P [--out FILE]   the bytes a glove would send for the trial
  decode-glove FILE --protocol P [--out TRIAL.txt] [--raw-out RAW.csv] [--rate-hz 60] [--chunk N] [--json]
                         decode a glove byte stream: counts of good, bad and dropped records,
                         discarded bytes; the GraspDB14 trial and the raw values
  bench-online TRIAL.txt… [--minutes 30] [--rate-hz 60] [--method M] [--hold-minutes H] [--json]
                         cost per incoming frame of the online segmentation over a long stream
                         made from the trials, with time per frame and memory per minute;
                         --hold-minutes: the stream starts with the hand still for H minutes
 glove options: --protocol cyber8|cyber8-22|cyber16|opengloves   --status (CyberGlove status byte)
   --multiplier M (CyberGlove III, 30*M Hz; default 2)   --analog-max N (OpenGloves; default 1023)
   --calibration CAL.json (default: the database-grid calibration of the protocol)
";

const GLOVE_OPTIONS: [&str; 4] = ["protocol", "multiplier", "analog-max", "calibration"];

fn protocol(args: &Args) -> Result<Protocol, String> {
    let name = args.options.get("protocol").ok_or_else(|| format!("--protocol is required\n{HELP}"))?;
    let mut p = Protocol::parse(name).ok_or_else(|| format!("--protocol: '{name}' is not cyber8, cyber8-22, cyber16 or opengloves"))?;
    let number = |key: &str| -> Result<Option<u16>, String> {
        args.options.get(key).map(|v| v.parse::<u16>().map_err(|_| format!("--{key}: '{v}' is not a whole number"))).transpose()
    };
    match &mut p {
        Protocol::Cyber8 { status_byte, .. } => *status_byte = args.flag("status"),
        _ if args.flag("status") => return Err("--status applies to the CyberGlove 8-bit stream only".into()),
        _ => {}
    }
    if let Some(m) = number("multiplier")? {
        match &mut p {
            Protocol::Cyber16 { multiplier } => *multiplier = u8::try_from(m).unwrap_or(0),
            _ => return Err("--multiplier applies to cyber16 only".into()),
        }
    }
    if let Some(m) = number("analog-max")? {
        match &mut p {
            Protocol::OpenGloves { analog_max } => *analog_max = m,
            _ => return Err("--analog-max applies to opengloves only".into()),
        }
    }
    p.check().map_err(|e| e.to_string())?;
    Ok(p)
}

fn calibration(args: &Args, protocol: Protocol) -> Result<Calibration, String> {
    match args.options.get("calibration") {
        None => Ok(Calibration::default_for(protocol)),
        Some(path) => {
            let cal = read_text(path).and_then(|t| Calibration::from_json(path, &t)).map_err(|e| e.to_string())?;
            if cal.protocol != protocol {
                return Err(format!("{path}: the calibration is for {:?}, not {protocol:?}", cal.protocol));
            }
            Ok(cal)
        }
    }
}

fn with(extra: &[&'static str]) -> Vec<&'static str> {
    GLOVE_OPTIONS.iter().chain(extra).copied().collect()
}

/// `handseg simulate-glove TRIAL.txt --protocol P [--out FILE]`.
pub fn simulate_glove(raw: &[String]) -> Result<(), String> {
    let opts = with(&["out"]);
    let args = Args::parse(raw, &opts)?;
    args.only(&with(&["out", "status"]))?;
    let [path] = args.positional.as_slice() else {
        return Err(format!("simulate-glove takes one trial file\n{HELP}"));
    };
    let p = protocol(&args)?;
    let cal = calibration(&args, p)?;
    let trial = read_text(path).and_then(|t| parse_trial(path, &t)).map_err(|e| e.to_string())?;
    let bytes = trial_bytes(&trial, &p, &cal).map_err(|e| format!("{path}: {e}"))?;
    match args.options.get("out") {
        Some(out) => std::fs::write(out, &bytes).map_err(|e| format!("{out}: cannot write: {e}"))?,
        None => std::io::stdout().write_all(&bytes).map_err(|e| format!("stdout: {e}"))?,
    }
    eprintln!("{path}: {} frames → {} bytes of {p:?}", trial.n_frames(), bytes.len());
    Ok(())
}

/// `handseg decode-glove FILE --protocol P [--out TRIAL.txt] [--raw-out RAW.csv] …`.
pub fn decode_glove(raw: &[String]) -> Result<(), String> {
    let opts = with(&["out", "raw-out", "rate-hz", "chunk"]);
    let args = Args::parse(raw, &opts)?;
    args.only(&with(&["out", "raw-out", "rate-hz", "chunk", "status", "json"]))?;
    let [path] = args.positional.as_slice() else {
        return Err(format!("decode-glove takes one byte-stream file\n{HELP}"));
    };
    let p = protocol(&args)?;
    let cal = calibration(&args, p)?;
    let rate_hz: f64 = args.options.get("rate-hz").map_or(Ok(60.0), |v| v.parse().map_err(|_| format!("--rate-hz: '{v}' is not a number")))?;
    let chunk: usize = args.options.get("chunk").map_or(Ok(64), |v| v.parse().map_err(|_| format!("--chunk: '{v}' is not a whole number")))?;
    let bytes = std::fs::read(path).map_err(|e| format!("{path}: cannot read: {e}"))?;
    // Fed in chunks as a serial port delivers them.
    let mut decoder = p.decoder().map_err(|e| e.to_string())?;
    let mut records = Vec::new();
    for c in bytes.chunks(chunk.max(1)) {
        decoder.feed(c, &mut records);
    }
    decoder.finish();
    let counters = decoder.counters();
    let mut written = None;
    if let Some(out) = args.options.get("out") {
        let name = std::path::Path::new(out).file_name().map_or(out.clone(), |n| n.to_string_lossy().into_owned());
        let trial = records_to_trial(&name, &records, &p, &cal, rate_hz).map_err(|e| e.to_string())?;
        std::fs::write(out, write_trial(&trial)).map_err(|e| format!("{out}: cannot write: {e}"))?;
        written = Some((out.clone(), trial.n_frames(), trial.rate_hz));
    }
    if let Some(out) = args.options.get("raw-out") {
        std::fs::write(out, raw_sidecar_csv(&records, &p)).map_err(|e| format!("{out}: cannot write: {e}"))?;
    }
    if args.flag("json") {
        let v = json!({
            "file": path,
            "protocol": p,
            "bytes": bytes.len(),
            "counters": counters,
            "trial": written.as_ref().map(|(f, n, r)| json!({"file": f, "frames": n, "rate_hz": r})),
        });
        println!("{}", serde_json::to_string_pretty(&v).unwrap_or_default());
    } else {
        println!("{path}: {} bytes of {p:?}", bytes.len());
        println!("  good records:    {}", counters.good);
        println!("  bad records:     {}", counters.bad);
        println!("  dropped records: {}", counters.dropped);
        println!("  discarded bytes: {}", counters.discarded_bytes);
        if let Some((f, n, r)) = written {
            println!("  trial:           {f} ({n} frames, {r:.2} Hz)");
        }
    }
    Ok(())
}

/// A `/proc/self/status` field in MB (Linux only).
fn proc_status_mb(key: &str) -> Option<f64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with(key))?;
    let kb: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb / 1024.0)
}

/// `handseg bench-online TRIAL.txt… [--minutes 30] [--rate-hz 60] [--method M] [--json]`.
pub fn bench_online_cmd(raw: &[String], heap: &dyn Fn() -> (usize, usize)) -> Result<(), String> {
    let args = Args::parse(raw, &["minutes", "rate-hz", "method", "hold-minutes"])?;
    args.only(&["minutes", "rate-hz", "method", "hold-minutes", "json"])?;
    if args.positional.is_empty() {
        return Err(format!("bench-online needs at least one trial file\n{HELP}"));
    }
    let minutes: f64 = args.options.get("minutes").map_or(Ok(30.0), |v| v.parse().map_err(|_| format!("--minutes: '{v}' is not a number")))?;
    let rate_hz: f64 = args.options.get("rate-hz").map_or(Ok(60.0), |v| v.parse().map_err(|_| format!("--rate-hz: '{v}' is not a number")))?;
    if !(minutes > 0.0 && rate_hz > 0.0 && minutes.is_finite() && rate_hz.is_finite()) {
        return Err("--minutes and --rate-hz must be positive".into());
    }
    let method = match args.options.get("method") {
        Some(m) => Method::parse(m).ok_or_else(|| format!("--method: unknown method '{m}' (paper, paper-nr, handseg)"))?,
        None => Method::Handseg,
    };
    let mut sources = Vec::new();
    for path in &args.positional {
        sources.push(read_text(path).and_then(|t| parse_trial(path, &t)).map_err(|e| e.to_string())?);
    }
    let refs: Vec<&[f64]> = sources.iter().map(|t| t.angles_rad.as_slice()).collect();
    let per_minute = (rate_hz * 60.0).round() as usize;
    let frames = (minutes * per_minute as f64).round() as usize;
    let hold_minutes: f64 = args.options.get("hold-minutes").map_or(Ok(0.0), |v| v.parse().map_err(|_| format!("--hold-minutes: '{v}' is not a number")))?;
    let hold = ((hold_minutes.max(0.0) * per_minute as f64).round() as usize).min(frames);
    // A resting hand on the glove reads exactly constant (the sensors' dead band).
    let angles = if hold == 0 {
        long_trial_angles(&refs, frames)
    } else {
        let mut a = Vec::with_capacity(frames * N_SENSORS);
        a.extend(refs.first().map(|r| r[..N_SENSORS.min(r.len())].repeat(hold)).unwrap_or_default());
        a.extend(long_trial_angles(&refs, frames - hold));
        a
    };
    drop(sources);
    let start = Instant::now();
    let mut clock = || start.elapsed().as_secs_f64() * 1000.0;
    let mut memory = Vec::new();
    let mut sample = |minute: usize| {
        let (live, peak) = heap();
        memory.push((minute, proc_status_mb("VmRSS:"), proc_status_mb("VmHWM:"), live as f64 / 1048576.0, peak as f64 / 1048576.0));
    };
    let report = bench_online(&angles, &HandModel::graspdb14_default(), &Params::for_method(method), per_minute, &mut clock, &mut sample)
        .map_err(|e| e.to_string())?;
    if args.flag("json") {
        let mem: Vec<_> = memory
            .iter()
            .map(|&(m, rss, hwm, live, peak)| json!({"minute": m, "vm_rss_mb": rss, "vm_hwm_mb": hwm, "heap_live_mb": live, "heap_peak_mb": peak}))
            .collect();
        println!("{}", serde_json::to_string_pretty(&json!({"method": method, "rate_hz": rate_hz, "report": report, "memory": mem})).unwrap_or_default());
        return Ok(());
    }
    println!(
        "online segmentation ({}), {} frames = {minutes} min at {rate_hz} Hz from {} trial(s), the first {hold} frames still",
        method.name(),
        report.frames,
        args.positional.len()
    );
    println!("{:>6} {:>8} {:>9} {:>9} {:>9} {:>7} {:>7} {:>9} {:>8} {:>8} {:>8}", "minute", "frames", "mean µs", "p99 µs", "max µs", "final", "pending", "committed", "RSS MB", "HWM MB", "heap MB");
    let mb = |v: Option<f64>| v.map_or("-".to_string(), |v| format!("{v:.1}"));
    for (row, &(_, rss, hwm, live, _)) in report.minutes.iter().zip(&memory) {
        println!(
            "{:>6} {:>8} {:>9.1} {:>9.1} {:>9.1} {:>7} {:>7} {:>9} {:>8} {:>8} {:>8.1}",
            row.minute, row.frames, row.cost.mean_us, row.cost.p99_us, row.cost.max_us, row.final_segments, row.pending_segments, row.committed_frames, mb(rss), mb(hwm), live
        );
    }
    println!(
        "whole stream: mean {:.1} µs, p99 {:.1} µs, max {:.1} µs per frame; {} frames over the {:.0} µs sample period; finish {:.1} ms; {} segments; final-segment delay median {}, p90 {}, max {} frames",
        report.cost.mean_us,
        report.cost.p99_us,
        report.cost.max_us,
        report.over_period_frames,
        1e6 / rate_hz,
        report.finish_ms,
        report.segments,
        report.final_delay_frames[0],
        report.final_delay_frames[1],
        report.final_delay_frames[2]
    );
    Ok(())
}
