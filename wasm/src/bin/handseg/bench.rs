//! `handseg bench TRIAL.txt… [options]`: per-stage timings and peak heap of the pipeline
//! on long trials made from the given ones (`handseg::tools::bench`, docs/benchmarks.md).
use super::load;
use super::options::{number, parse_options, value};
use handseg::base::heap;
use handseg::kinematics::hand_model::HandModel;
use handseg::pipeline::Search;
use handseg::tools::bench::{bench_run, long_trial_angles, BenchRow};
use serde_json::json;

/// `handseg bench [--frames 300,1000,…] [--search auto,kd-tree,…] [--repeat K] [--json] TRIAL.txt…`:
/// per-stage timings and peak heap of the pipeline on long trials made from the given
/// real trials (`handseg::tools::bench::long_trial_angles`).
pub fn bench(args: &[String]) -> Result<(), String> {
    // Live and peak heap bytes (the counting allocator of main.rs).
    let peak = || (heap::live_bytes(), heap::peak_bytes());
    let reset_peak = heap::reset_peak;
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
    let trials = o.files.iter().map(|f| load::read_trial(f).map_err(|e| e.to_string())).collect::<Result<Vec<_>, _>>()?;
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
