//! Helpers shared by the integration tests (`mod common;` in each).
#![allow(dead_code)] // each test crate uses its own subset
use handseg::io::graspdb14::{parse_annotation, parse_trial, Annotation, Trial};
use std::path::{Path, PathBuf};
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

/// The folder `../shared/data/<dir>` beside the repository, or None (printing `skipped:`)
/// when it is absent.
pub fn shared(dir: &str) -> Option<PathBuf> {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../shared/data").join(dir);
    if p.is_dir() {
        Some(p)
    } else {
        println!("skipped: {} not found", p.display());
        None
    }
}

/// The GraspDB14 trial `<name>.txt` in `dir` and its `<name>_annot.txt`.
pub fn read_annotated(dir: &Path, name: &str) -> (Trial, Annotation) {
    let trial_name = format!("{name}.txt");
    let trial = parse_trial(&trial_name, &std::fs::read_to_string(dir.join(&trial_name)).unwrap()).unwrap();
    let annot_name = format!("{name}_annot.txt");
    let annotation = parse_annotation(&annot_name, &std::fs::read_to_string(dir.join(&annot_name)).unwrap(), Some(trial.n_frames())).unwrap();
    (trial, annotation)
}

/// The real annotated trial `01_11_ex03-rad-004-grasp-su04` (rest 1–24, reach, grasp
/// 82–164, retract, rest 234–282) and its annotation, or None (printing `skipped:`) when the
/// real recordings are absent.
pub fn annotated_trial() -> Option<(Trial, Annotation)> {
    Some(read_annotated(&shared("graspdb14")?, "01_11_ex03-rad-004-grasp-su04"))
}
