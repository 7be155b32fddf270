//! `handseg simulate-glove TRIAL.txt --protocol P`: the bytes a data glove would send
//! while the hand moves as the trial (`handseg::glove::simulate`, docs/gloves.md).
use super::args::Args;
use super::glove_options::{calibration, protocol, with};
use super::help::GLOVES;
use super::load;
use handseg::glove::simulate::trial_bytes;
use std::io::Write;

/// `handseg simulate-glove TRIAL.txt --protocol P [--out FILE]`.
pub fn simulate_glove(raw: &[String]) -> Result<(), String> {
    let opts = with(&["out"]);
    let args = Args::parse(raw, &opts)?;
    args.only(&with(&["out", "status"]))?;
    let [path] = args.positional.as_slice() else {
        return Err(format!("simulate-glove takes one trial file\n{GLOVES}"));
    };
    let p = protocol(&args)?;
    let cal = calibration(&args, p)?;
    let trial = load::read_trial_as(path, path).map_err(|e| e.to_string())?;
    let bytes = trial_bytes(&trial, &p, &cal).map_err(|e| format!("{path}: {e}"))?;
    match args.options.get("out") {
        Some(out) => std::fs::write(out, &bytes).map_err(|e| format!("{out}: cannot write: {e}"))?,
        None => std::io::stdout().write_all(&bytes).map_err(|e| format!("stdout: {e}"))?,
    }
    eprintln!("{path}: {} frames → {} bytes of {p:?}", trial.n_frames(), bytes.len());
    Ok(())
}
