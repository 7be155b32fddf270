//! `handseg fuzz [options] [SEED_DIR…]`: long seeded mutation campaigns over every parser,
//! a thin shell over `handseg::tools::fuzz`.
use super::args::Args;
use handseg::tools::fuzz::{builtin_seeds, campaign, Seed, Target, TARGETS};
use std::path::Path;
use std::process::ExitCode;
use std::time::Instant;

/// Files of `dir` as seeds: `<target>/<file>` below a corpus, or by file name.
pub fn read_seeds(dir: &Path, corpus: bool, max_trials: usize) -> Result<Vec<Seed>, String> {
    let mut out = Vec::new();
    let mut walk: Vec<(std::path::PathBuf, Option<Target>)> = Vec::new();
    if corpus {
        for t in TARGETS {
            let sub = dir.join(t.name());
            if let Ok(entries) = std::fs::read_dir(&sub) {
                walk.extend(entries.filter_map(|e| e.ok()).map(|e| (e.path(), Some(t))));
            }
        }
    } else {
        let entries = std::fs::read_dir(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
        walk.extend(entries.filter_map(|e| e.ok()).map(|e| (e.path(), None)));
    }
    walk.sort();
    let mut trials = 0;
    for (path, target) in walk {
        let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("");
        let Some(target) = target.or_else(|| Target::of_file_name(name)) else { continue };
        if target == Target::Trial && !corpus {
            if trials >= max_trials {
                continue;
            }
            trials += 1;
        }
        let bytes = std::fs::read(&path).map_err(|e| format!("{}: {e}", path.display()))?;
        out.push(Seed { target, origin: path.display().to_string(), bytes });
    }
    Ok(out)
}

/// `handseg fuzz …`: exit 0 when no input failed, 1 otherwise.
pub fn fuzz(raw: &[String]) -> Result<ExitCode, String> {
    let args = Args::parse(raw, &["iterations", "seed", "target", "corpus", "save"])?;
    args.only(&["iterations", "seed", "target", "corpus", "save"])?;
    let number = |name: &str, default: u64| -> Result<u64, String> {
        args.options.get(name).map_or(Ok(default), |v| v.parse().map_err(|_| format!("--{name}: '{v}' is not a whole number")))
    };
    let iterations = number("iterations", 20_000)? as usize;
    let seed = number("seed", 1)?;
    let mut seeds = builtin_seeds();
    let corpus = args.options.get("corpus").cloned().unwrap_or_else(|| "wasm/tests/fuzz-corpus".to_string());
    if Path::new(&corpus).is_dir() {
        seeds.extend(read_seeds(Path::new(&corpus), true, 0)?);
    } else if args.options.contains_key("corpus") {
        return Err(format!("--corpus {corpus}: not a folder"));
    }
    for dir in &args.positional {
        seeds.extend(read_seeds(Path::new(dir), false, 4)?);
    }
    if let Some(name) = args.options.get("target") {
        let t = Target::parse(name).ok_or_else(|| {
            format!("--target: unknown '{name}' (one of {})", TARGETS.map(Target::name).join(", "))
        })?;
        seeds.retain(|s| s.target == t);
    }
    println!("{} seeds, {iterations} mutated inputs, seed {seed}", seeds.len());
    let t0 = Instant::now();
    let report = campaign(&seeds, iterations, seed, &|| t0.elapsed().as_secs_f64());
    print!("{}", report.table());
    println!("{:.1} s, slowest input {:.1} ms", t0.elapsed().as_secs_f64(), report.slowest_s() * 1e3);
    for (k, f) in report.failures.iter().enumerate() {
        eprintln!("FAIL {} (from {}): {}", f.target.name(), f.origin, f.problem);
        if let Some(dir) = args.options.get("save") {
            let sub = Path::new(dir).join(f.target.name());
            std::fs::create_dir_all(&sub).map_err(|e| format!("{}: {e}", sub.display()))?;
            let path = sub.join(format!("seed{seed}-{k}.bin"));
            std::fs::write(&path, &f.input).map_err(|e| format!("{}: {e}", path.display()))?;
            eprintln!("  saved {}", path.display());
        }
    }
    Ok(if report.failures.is_empty() { ExitCode::SUCCESS } else { ExitCode::FAILURE })
}
