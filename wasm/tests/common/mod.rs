//! Helpers shared by the command-line integration tests (`mod common;` in each).
#![allow(dead_code)] // each test crate uses its own subset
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
