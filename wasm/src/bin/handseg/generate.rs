//! `handseg generate --out DIR [options]`: a synthetic GraspDB14 database on disk
//! (`handseg::synth`, docs/formats.md).
use super::args::Args;
use super::help::usage;
use std::process::ExitCode;

/// `handseg generate --out DIR [--subjects N] [--setup …] [--seed S] [--demo]`: writes a
/// synthetic database (docs/synthetic.md) — trial files with the database's names and an
/// `_annot.txt` beside each — and prints trials, frames, bytes and seconds.
pub fn generate(raw: &[String]) -> Result<ExitCode, String> {
    use handseg::synth::{self, SetupChoice, SynthConfig};
    let args = Args::parse(raw, &["out", "subjects", "setup", "seed"])?;
    args.only(&["out", "subjects", "setup", "seed", "demo"])?;
    let out = args.options.get("out").ok_or_else(|| format!("generate needs --out DIR\n{}", usage()))?;
    let number = |key: &str, default: u64| -> Result<u64, String> {
        args.options.get(key).map_or(Ok(default), |v| v.parse().map_err(|_| format!("--{key} '{v}' is not a whole number")))
    };
    let seed = number("seed", 1)?;
    let subjects = number("subjects", 10)?;
    if !(1..=99).contains(&subjects) {
        return Err(format!("--subjects {subjects}: the file names hold 1…99 subjects"));
    }
    let setup = match args.options.get("setup").map(String::as_str) {
        None | Some("both") => SetupChoice::Both,
        Some("controlled") => SetupChoice::Controlled,
        Some("uncontrolled") => SetupChoice::Uncontrolled,
        Some(other) => return Err(format!("--setup '{other}': use controlled, uncontrolled or both")),
    };
    let demo = args.flag("demo");
    if demo && (args.options.contains_key("subjects") || args.options.contains_key("setup")) {
        return Err("--demo fixes the subjects and set-ups; give only --out and --seed".to_string());
    }
    let plan = if demo {
        synth::demo_plan(seed)
    } else {
        synth::plan_database(&SynthConfig { subjects: subjects as u32, setup, seed })
    };
    std::fs::create_dir_all(out).map_err(|e| format!("{out}: cannot create: {e}"))?;
    let started = std::time::Instant::now();
    let (mut frames, mut bytes) = (0usize, 0usize);
    for k in 0..plan.len() {
        let Some(t) = synth::generate_trial(&plan, k) else {
            return Err(format!("trial {k} could not be generated"));
        };
        let annot = t.annotation_text();
        for (name, text) in [(t.trial.name.as_str(), t.trial_text.as_str()), (t.annotation_name().as_str(), annot.as_str())] {
            let path = std::path::Path::new(out).join(name);
            std::fs::write(&path, text).map_err(|e| format!("{}: cannot write: {e}", path.display()))?;
            bytes += text.len();
        }
        frames += t.trial.n_frames();
    }
    println!(
        "generated {} trials ({} frames, {:.1} min at 60 Hz) with annotations in {out}: {} bytes, {:.1} s (seed {seed})",
        plan.len(),
        frames,
        frames as f64 / 3600.0,
        bytes,
        started.elapsed().as_secs_f64()
    );
    Ok(ExitCode::SUCCESS)
}
