//! `handseg cluster` and `bench-cluster` end to end (docs/cli.md): the table, the JSON
//! shape and errors. The input is a temporary directory (outside the repository) holding
//! copies of real trials under controlled-transport names of two persons, so the truth is
//! known: a copy must join its original. Skipped without the real recordings.
mod common;
use common::handseg;
use std::path::{Path, PathBuf};

/// A fresh temporary directory with the real ball trial (object 1) and crate trial
/// (object 10) twice each for subjects 1 and 2, plus the ball trial's annotation for each.
fn make_dir(tag: &str) -> Option<PathBuf> {
    let real = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../shared/data/graspdb14");
    if !real.is_dir() {
        return None;
    }
    let dir = std::env::temp_dir().join(format!("handseg-cli-cluster-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let ball = "01_11_ex03-rad-004-grasp-su04";
    let crate_ = "10_ex01-rad-003-grasp-su04";
    for su in [1, 2] {
        for t in [1, 2] {
            let b = format!("01_11_ex03-rad-00{t}-grasp-su0{su}");
            std::fs::copy(real.join(format!("{ball}.txt")), dir.join(format!("{b}.txt"))).unwrap();
            std::fs::copy(real.join(format!("{ball}_annot.txt")), dir.join(format!("{b}_annot.txt"))).unwrap();
            std::fs::copy(real.join(format!("{crate_}.txt")), dir.join(format!("10_03_ex03-rad-00{t}-grasp-su0{su}.txt"))).unwrap();
        }
    }
    std::fs::write(dir.join("notes.md"), "not a trial").unwrap();
    Some(dir)
}

fn path_str(p: &Path) -> String {
    p.to_string_lossy().into_owned()
}

#[test]
fn cluster_json_and_table() {
    let Some(dir) = make_dir("json") else {
        println!("skipped: ../shared/data/graspdb14 not found");
        return;
    };
    let d = path_str(&dir);
    for criterion in ["area", "path"] {
        let (ok, stdout, stderr) = handseg(&["cluster", "--criterion", criterion, &d, "--json"]);
        assert!(ok, "{stderr}");
        let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
        let sets = v["sets"].as_array().unwrap();
        assert_eq!(sets.len(), 2);
        for set in sets {
            assert_eq!(set["trials"], 4);
            assert_eq!(set["classes"], 2);
            // Each copy joins its original: two pure clusters of two trials.
            assert_eq!((set["found"].clone(), set["correct"].clone(), set["clusters"].clone()), (4.into(), 4.into(), 2.into()), "{criterion}: {set}");
            let a = set["assignments"].as_array().unwrap();
            assert_eq!(a.len(), 4);
            assert_eq!(a[0]["cluster"], a[1]["cluster"]);
            assert_eq!(a[2]["cluster"], a[3]["cluster"]);
            assert_ne!(a[0]["cluster"], a[2]["cluster"]);
            assert_eq!(a[0]["class"], 1);
            assert!(a[0]["segments"][0][0] == 1, "1-based frames: {}", a[0]["segments"]);
            assert_eq!(set["matrix"]["classes"], serde_json::json!([1, 10]));
        }
        let s = &v["summary"];
        for key in ["clusters", "classes", "purity", "precision", "recall", "f1", "ari", "nmi", "unidentified"] {
            assert!(s.get(key).is_some(), "summary lacks {key}: {s}");
        }
        assert_eq!((s["f1"].as_f64(), s["ari"].as_f64(), s["unidentified"].as_u64()), (Some(1.0), Some(1.0), Some(0)));
    }
    // Grasp classes, reference segments (the crate copies have none: left out), table form.
    let (ok, stdout, stderr) = handseg(&["cluster", "--class", "grasp", "--segments", "reference", &d]);
    assert!(ok, "{stderr}");
    assert!(stderr.contains("no reference annotation"), "{stderr}");
    assert!(stdout.starts_with("path coverage") && stdout.contains("set 01") && stdout.contains("mean/total"), "{stdout}");
    let trials_line = stdout.lines().find(|l| l.starts_with("# trials")).unwrap();
    assert_eq!(trials_line.split_whitespace().collect::<Vec<_>>(), ["#", "trials", "2", "2", "4"]);
    // Every option of the help text is accepted.
    let (ok, stdout, stderr) = handseg(&[
        "cluster", &d, "--criterion", "area", "--class", "object", "--segments", "computed", "--method", "paper", "--radius", "4.25",
        "--cluster-radius", "4.25", "--setup", "controlled", "--excerpt", "--coverage", "0.66", "--min-path-nodes", "5",
        "--outside-cost", "1", "--search", "kd-tree", "--lcs-threshold", "0.75", "--min-common", "2", "--json",
    ]);
    assert!(ok, "{stderr}");
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    assert_eq!(v["summary"]["f1"], 1.0);
    assert_eq!(v["params"]["search"], "kd-tree");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bench_cluster_and_errors() {
    let Some(dir) = make_dir("bench") else {
        println!("skipped: ../shared/data/graspdb14 not found");
        return;
    };
    let d = path_str(&dir);
    let (ok, stdout, stderr) = handseg(&["bench-cluster", &d, "--segments", "computed", "--repeat", "2", "--lcs-threshold", "0.75"]);
    assert!(ok, "{stderr}");
    assert_eq!(stdout.lines().filter(|l| l.starts_with("area ") || l.starts_with("path ")).count(), 4, "{stdout}");
    assert!(stdout.contains("VmHWM"), "{stdout}");
    for bad in [
        vec!["cluster"],
        vec!["cluster", &d, "--criterion", "volume"],
        vec!["cluster", &d, "--class", "colour"],
        vec!["cluster", &d, "--coverage", "lots"],
        vec!["cluster", &d, "--coverage", "66"],
        vec!["cluster", &d, "--frobnicate"],
        vec!["cluster", "/nonexistent-dir-for-handseg"],
    ] {
        let (ok, _, stderr) = handseg(&bad);
        assert!(!ok && stderr.starts_with("handseg: "), "{bad:?}: {stderr}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}
