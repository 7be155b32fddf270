//! Helpers shared by the integration tests (`mod common;` in each).
#![allow(dead_code)] // each test crate uses its own subset
use handseg::io::graspdb14::{parse_annotation, parse_trial, Annotation, Trial};
use std::path::PathBuf;
use std::process::Command;

/// Runs the `handseg` binary: (success, stdout, stderr).
pub fn handseg(args: &[&str]) -> (bool, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_handseg")).args(args).output().unwrap();
    (out.status.success(), String::from_utf8_lossy(&out.stdout).into_owned(), String::from_utf8_lossy(&out.stderr).into_owned())
}

/// Path of a file of the real GraspDB14 recordings beside the repository, or None when
/// it is absent.
pub fn real(name: &str) -> Option<String> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../shared/data/graspdb14");
    dir.is_dir().then(|| dir.join(name).to_string_lossy().into_owned())
}

/// The real annotated trial `01_11_ex03-rad-004-grasp-su04` (rest 1–24, reach, grasp
/// 82–164, retract, rest 234–282) and its annotation, or None (printing `skipped:`) when the
/// real recordings are absent.
pub fn annotated_trial() -> Option<(Trial, Annotation)> {
    const NAME: &str = "01_11_ex03-rad-004-grasp-su04";
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../shared/data/graspdb14");
    if !dir.is_dir() {
        println!("skipped: ../shared/data/graspdb14 not found");
        return None;
    }
    let trial_name = format!("{NAME}.txt");
    let trial = parse_trial(&trial_name, &std::fs::read_to_string(dir.join(&trial_name)).unwrap()).unwrap();
    let annot_name = format!("{NAME}_annot.txt");
    let annotation = parse_annotation(&annot_name, &std::fs::read_to_string(dir.join(&annot_name)).unwrap(), Some(trial.n_frames())).unwrap();
    Some((trial, annotation))
}
