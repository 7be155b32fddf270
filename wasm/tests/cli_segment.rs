//! `handseg segment`, `evaluate` and `bench` end to end: the JSON shapes of
//! docs/cli.md on the real annotated trial (skipped without the real recordings), and
//! errors.
mod common;
use common::{handseg, real};

#[test]
fn segment_json_on_the_annotated_trial() {
    let Some(trial) = real("01_11_ex03-rad-004-grasp-su04.txt") else {
        println!("skipped: ../shared/data/graspdb14 not found");
        return;
    };
    let (ok, stdout, stderr) = handseg(&["segment", &trial, "--method", "paper", "--json"]);
    assert!(ok, "{stderr}");
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    assert_eq!(v, serde_json::json!({"frames": 282, "segments": [[1, 17], [77, 163], [232, 282]], "cuts": [17, 76, 163, 231]}));
    // Every segmentation option is accepted, offsets starting with '-'.
    let (ok, stdout, stderr) = handseg(&[
        "segment", &trial, "--method", "paper-nr", "--radius", "4.25", "--ignoreband", "4", "--offsets", "-6,-1,0,1,6", "--wrist", "fixed-root", "--json",
    ]);
    assert!(ok, "{stderr}");
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    assert_eq!(v["segments"].as_array().unwrap().len(), 3);
    let (ok, stdout, _) = handseg(&["segment", &trial, "--search", "kd-tree", "--method", "paper"]);
    assert!(ok && stdout.contains("SSSM populated: 17.1 %"), "{stdout}");
    let (ok, stdout, _) = handseg(&["segment", &trial, "--search", "brute-force", "--method", "paper", "--json"]);
    assert!(ok && stdout.contains("[232,282]"), "{stdout}");
}

#[test]
fn evaluate_json_shape() {
    let Some(trial) = real("01_11_ex03-rad-004-grasp-su04.txt") else {
        println!("skipped: ../shared/data/graspdb14 not found");
        return;
    };
    let (ok, stdout, stderr) = handseg(&["evaluate", &trial, &trial, "--method", "paper", "--json"]);
    assert!(ok, "{stderr}");
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    assert_eq!(v["trials"].as_array().unwrap().len(), 2);
    assert_eq!(v["trials"][0]["number_of_cuts"], 4);
    let s = &v["summary"];
    assert!((s["overlap_union"]["mean"].as_f64().unwrap() - 0.874).abs() < 0.001, "{s}");
    assert_eq!(s["cut_localisation"]["mean"], 3.75);
    assert_eq!(s["number_of_cuts"], serde_json::json!({"mean": 4.0, "std": 0.0}));
    let (ok, stdout, _) = handseg(&["evaluate", &trial]);
    assert!(ok && stdout.contains("mean ± std"), "{stdout}");
    // A trial without an annotation beside it is an error naming the missing file.
    let other = real("01_ex01-rad-002-grasp-su01.txt").unwrap();
    let (ok, _, stderr) = handseg(&["evaluate", &other]);
    assert!(!ok && stderr.contains("01_ex01-rad-002-grasp-su01_annot.txt"), "{stderr}");
    // One bad file among good ones: the good ones are still scored, the bad one is named,
    // and the command fails.
    let (ok, stdout, stderr) = handseg(&["evaluate", &trial, &other, &trial, "--json"]);
    assert!(!ok && stderr.contains("1 of 3 files could not be evaluated") && stderr.contains("01_ex01-rad-002-grasp-su01_annot.txt"), "{stderr}");
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    assert_eq!(v["trials"].as_array().unwrap().len(), 2);
    assert_eq!(v["errors"][0]["file"], other.as_str());
    let (ok, stdout, _) = handseg(&["evaluate", &other, &trial]);
    assert!(!ok && stdout.contains("mean ± std"), "{stdout}");
}

#[test]
fn errors_and_bench() {
    let (ok, _, stderr) = handseg(&["segment"]);
    assert!(!ok && stderr.contains("segment takes one trial file"), "{stderr}");
    let (ok, _, stderr) = handseg(&["segment", "x.txt", "--method", "fast"]);
    assert!(!ok && stderr.contains("unknown method 'fast'"), "{stderr}");
    let (ok, _, stderr) = handseg(&["segment", "x.txt", "--frobnicate"]);
    assert!(!ok && stderr.contains("unknown option '--frobnicate'"), "{stderr}");
    let (ok, _, stderr) = handseg(&["segment", "/nonexistent/x.txt"]);
    assert!(!ok && stderr.contains("/nonexistent/x.txt"), "{stderr}");
    let Some(trial) = real("01_11_ex03-rad-004-grasp-su04.txt") else {
        println!("skipped: ../shared/data/graspdb14 not found");
        return;
    };
    let (ok, stdout, stderr) = handseg(&["bench", "--frames", "300,600", "--search", "kd-tree,band", "--json", &trial]);
    assert!(ok, "{stderr}");
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    let rows = v.as_array().unwrap();
    assert_eq!(rows.len(), 4);
    assert_eq!(rows[1]["frames"], 300);
    assert_eq!(rows[1]["search"], "band");
    // Both searches segment the same long trial the same way.
    assert_eq!(rows[2]["segments"], rows[3]["segments"]);
    assert!(rows[0]["peak_bytes"].as_u64().unwrap() > 0);
}
