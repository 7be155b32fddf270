//! `handseg bench-online TRIAL.txt… [options]`: the online segmentation on a long stream,
//! timed frame by frame (`handseg::tools::online_bench`, docs/benchmarks.md).
use super::args::Args;
use super::help::GLOVES;
use super::load;
use handseg::base::heap;
use handseg::io::graspdb14::N_SENSORS;
use handseg::kinematics::hand_model::HandModel;
use handseg::pipeline::{Method, Params};
use handseg::tools::bench::long_trial_angles;
use handseg::tools::online_bench::bench_online;
use serde_json::json;
use std::time::Instant;

/// A `/proc/self/status` field in MB (Linux only).
pub fn proc_status_mb(key: &str) -> Option<f64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with(key))?;
    let kb: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb / 1024.0)
}

/// `handseg bench-online TRIAL.txt… [--minutes 30] [--rate-hz 60] [--method M] [--json]`.
pub fn bench_online_cmd(raw: &[String]) -> Result<(), String> {
    // Live and peak heap bytes (the counting allocator of main.rs).
    let heap = || (heap::live_bytes(), heap::peak_bytes());
    let args = Args::parse(raw, &["minutes", "rate-hz", "method", "hold-minutes"])?;
    args.only(&["minutes", "rate-hz", "method", "hold-minutes", "json"])?;
    if args.positional.is_empty() {
        return Err(format!("bench-online needs at least one trial file\n{GLOVES}"));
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
        sources.push(load::read_trial_as(path, path).map_err(|e| e.to_string())?);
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
