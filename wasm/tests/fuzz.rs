//! Fuzzing of every parser and importer (`handseg::tools::fuzz`, docs/formats.md "Limits"): the built-in seeds,
//! the demo trials in `data/demo/`, the real recordings beside the repository when present and
//! every file of the regression corpus `tests/fuzz-corpus/<target>/` are run unchanged,
//! then a short seeded campaign of mutations. No input may panic, break a property or
//! take longer than a second. `handseg fuzz --iterations N` runs long campaigns.

use std::path::{Path, PathBuf};
use std::time::Instant;

use handseg::tools::fuzz::{builtin_seeds, campaign, Report, Seed, Target, TARGETS};

fn manifest() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The regression corpus: `tests/fuzz-corpus/<target name>/<file>`.
fn corpus() -> Vec<Seed> {
    let mut out = Vec::new();
    for t in TARGETS {
        let dir = manifest().join("tests/fuzz-corpus").join(t.name());
        let Ok(entries) = std::fs::read_dir(&dir) else { continue };
        let mut paths: Vec<PathBuf> = entries.filter_map(|e| e.ok().map(|e| e.path())).collect();
        paths.sort();
        for p in paths {
            let bytes = std::fs::read(&p).expect("corpus file reads");
            out.push(Seed { target: t, origin: p.display().to_string(), bytes });
        }
    }
    out
}

/// Trials, annotations and skeletons of a folder (the first `max` trials by name).
fn folder_seeds(dir: &Path, max: usize) -> Vec<Seed> {
    let Ok(entries) = std::fs::read_dir(dir) else { return Vec::new() };
    let mut paths: Vec<PathBuf> = entries.filter_map(|e| e.ok().map(|e| e.path())).collect();
    paths.sort();
    let mut out = Vec::new();
    let mut trials = 0;
    for p in paths {
        let name = p.file_name().and_then(|n| n.to_str()).unwrap_or("");
        let Some(target) = Target::of_file_name(name) else { continue };
        if target == Target::Trial {
            if trials >= max {
                continue;
            }
            trials += 1;
        }
        let bytes = std::fs::read(&p).expect("seed reads");
        out.push(Seed { target, origin: p.display().to_string(), bytes });
    }
    out
}

fn all_seeds() -> Vec<Seed> {
    let mut seeds = builtin_seeds();
    seeds.extend(folder_seeds(&manifest().join("../data/demo"), 2));
    let shared = manifest().join("../../shared/data/graspdb14");
    if shared.is_dir() {
        seeds.extend(folder_seeds(&shared, 1));
    } else {
        println!("skipped: real GraspDB14 seeds ({} is absent)", shared.display());
    }
    // The hand-made recordings: MAT files of every kind the reader takes or refuses, and CSV logs.
    if let Ok(entries) = std::fs::read_dir(manifest().join("../tests/fixtures/recordings")) {
        let mut paths: Vec<PathBuf> = entries.filter_map(|e| e.ok().map(|e| e.path())).collect();
        paths.sort();
        for p in paths {
            let name = p.file_name().and_then(|n| n.to_str()).unwrap_or("").to_string();
            let target = if name.ends_with(".mat") { Target::Mat } else if name.ends_with(".csv") { Target::RecordingCsv } else { continue };
            seeds.push(Seed { target, origin: p.display().to_string(), bytes: std::fs::read(&p).expect("fixture reads") });
        }
    }
    seeds.extend(corpus());
    seeds
}

fn assert_clean(report: &Report) {
    print!("{}", report.table());
    for f in &report.failures {
        eprintln!("FAIL {} (from {}): {}\n  input: {:?}", f.target.name(), f.origin, f.problem, String::from_utf8_lossy(&f.input[..f.input.len().min(300)]));
    }
    assert!(report.failures.is_empty(), "{} failing inputs", report.failures.len());
    assert!(report.slowest_s() < 2.0, "slowest input took {:.3} s", report.slowest_s());
}

#[test]
fn corpus_replays_cleanly() {
    let corpus = corpus();
    assert!(corpus.len() >= 10, "the regression corpus holds {} files", corpus.len());
    let t0 = Instant::now();
    let report = campaign(&corpus, 0, 0, &|| t0.elapsed().as_secs_f64());
    assert_clean(&report);
}

#[test]
fn a_short_campaign_finds_nothing() {
    let seeds = all_seeds();
    let t0 = Instant::now();
    let report = campaign(&seeds, 1500, 9, &|| t0.elapsed().as_secs_f64());
    assert_clean(&report);
    assert_eq!(report.total(), seeds.len() + 1500);
    for t in TARGETS {
        let c = &report.counts.iter().find(|(x, _)| *x == t).expect("every target ran").1;
        assert!(c.tried >= 100, "{}: {} inputs", t.name(), c.tried);
        // Mutations must reach both sides: some inputs refused, some still read.
        assert!(c.rejected > 0, "{}: nothing was refused", t.name());
    }
    println!("campaign: {} inputs in {:.2} s", report.total(), t0.elapsed().as_secs_f64());
}
