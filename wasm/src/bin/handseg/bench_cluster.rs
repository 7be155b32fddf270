//! `handseg bench-cluster DIR… [options]`: time and peak memory of the clustering of one
//! set and of all sets, area against path criterion (docs/benchmarks.md).
use super::args::Args;
use super::cluster::{clone_loaded, cluster_sets, load, number, options, Loaded, VALUE_OPTIONS};
use super::help::CLUSTER;
use handseg::base::heap;
use handseg::cluster::measures::{summarise, SetScores};
use handseg::cluster::sets::sets_by_subject;
use handseg::cluster::{ClusterParams, Criterion};
use handseg::io::graspdb14::TrialMeta;
use std::time::Instant;

/// Peak resident memory of the process (`VmHWM`, kB → MB), Linux only.
pub fn vm_hwm_mb() -> Option<f64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kb: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb / 1024.0)
}

/// User + system CPU seconds of the process so far (`/proc/self/stat`, 100 ticks per
/// second), 0 where unavailable. Steadier than wall time on a shared machine.
pub fn cpu_s() -> f64 {
    let Ok(stat) = std::fs::read_to_string("/proc/self/stat") else { return 0.0 };
    // Fields after the parenthesised command name: state is field 3, utime 14, stime 15.
    let Some(rest) = stat.rsplit_once(')').map(|(_, r)| r) else { return 0.0 };
    let fields: Vec<&str> = rest.split_whitespace().collect();
    let ticks = |k: usize| fields.get(k).and_then(|v| v.parse::<f64>().ok()).unwrap_or(0.0);
    (ticks(11) + ticks(12)) / 100.0
}

/// Resets `VmHWM` to the current resident size (Linux ≥ 4.0; ignored elsewhere).
pub fn reset_vm_hwm() {
    let _ = std::fs::write("/proc/self/clear_refs", "5");
}

/// `handseg bench-cluster DIR… [options]`: time and peak memory of clustering one set (the
/// first person's) and all sets, for area and for path coverage, on trials segmented once.
pub fn bench_cluster(raw: &[String]) -> Result<(), String> {
    // Live and peak heap bytes (the counting allocator of main.rs).
    let reset_heap = heap::reset_peak;
    let heap = || (heap::live_bytes(), heap::peak_bytes());
    let with_value: Vec<&str> = VALUE_OPTIONS.iter().copied().filter(|&o| o != "criterion").collect();
    let args = Args::parse(raw, &with_value)?;
    let mut known = with_value.clone();
    known.push("excerpt");
    args.only(&known)?;
    if args.positional.is_empty() {
        return Err(format!("bench-cluster needs at least one directory or trial file\n{CLUSTER}"));
    }
    let repeat: usize = number(&args, "repeat")?.unwrap_or(1).max(1);
    let o = options(&args)?;
    let (trials, load_s) = load(&args.positional, &o)?;
    let frames: usize = trials.iter().map(|t| t.prepared.segments.iter().map(|s| s.len()).sum::<usize>()).sum();
    let n_segments: usize = trials.iter().map(|t| t.prepared.segments.len()).sum();
    println!(
        "{} trials, {n_segments} segments, {frames} segment frames; read and segmented in {load_s:.2} s ({:.1} ms per trial)",
        trials.len(),
        1000.0 * load_s / trials.len() as f64
    );
    let metas: Vec<&TrialMeta> = trials.iter().map(|t| &t.meta).collect();
    let sets = sets_by_subject(&metas);
    let first_subject = *sets.keys().next().ok_or("no set")?;
    let one: Vec<usize> = sets[&first_subject].clone();
    let one_set: Vec<Loaded> = one.iter().map(|&t| clone_loaded(&trials[t])).collect();
    println!(
        "{:<10} {:<16} {:>7} {:>9} {:>12} {:>9} {:>9} {:>10} {:>10} {:>7} {:>7}",
        "criterion", "input", "trials", "pairs", "frame pairs", "time s", "cpu s", "heap MB", "VmHWM MB", "F1", "ARI"
    );
    for criterion in [Criterion::Area, Criterion::Path] {
        let params = ClusterParams { criterion, ..o.params };
        for (label, input) in [(format!("set {first_subject:02}"), &one_set[..]), (format!("all {} sets", sets.len()), &trials[..])] {
            let (mut best_s, mut best_cpu_s, mut heap_mb, mut hwm_mb) = (f64::INFINITY, f64::INFINITY, 0.0f64, 0.0f64);
            let mut runs = Vec::new();
            for _ in 0..repeat {
                reset_heap();
                reset_vm_hwm();
                let base = heap().0;
                let started = Instant::now();
                let cpu_started = cpu_s();
                runs = cluster_sets(input, o.segmentation.offsets(), &params)?;
                best_s = best_s.min(started.elapsed().as_secs_f64());
                best_cpu_s = best_cpu_s.min(cpu_s() - cpu_started);
                heap_mb = heap_mb.max(heap().1.saturating_sub(base) as f64 / 1e6);
                hwm_mb = hwm_mb.max(vm_hwm_mb().unwrap_or(0.0));
            }
            let scores: Vec<SetScores> = runs.iter().map(|r| r.scores.clone()).collect();
            let m = summarise(&scores);
            let pairs: usize = runs.iter().map(|r| r.result.pairs_compared).sum();
            let entries: usize = runs.iter().map(|r| r.result.neighbour_entries).sum();
            let name = match criterion {
                Criterion::Area => "area",
                Criterion::Path => "path",
            };
            println!(
                "{name:<10} {label:<16} {:>7} {pairs:>9} {entries:>12} {best_s:>9.3} {best_cpu_s:>9.2} {heap_mb:>10.1} {hwm_mb:>10.1} {:>7.3} {:>7.3}",
                input.len(),
                m.f1,
                m.ari
            );
        }
    }
    Ok(())
}
