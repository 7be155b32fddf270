//! `handseg simulate-glove`, `decode-glove` and `bench-online` end to end on the real
//! annotated trial (skipped without the real recordings), and their errors.
mod common;
use common::{handseg, real};

fn tmp(name: &str) -> String {
    let dir = std::env::temp_dir().join(format!("handseg-cli-glove-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name).to_string_lossy().into_owned()
}

#[test]
fn simulate_decode_and_segment_alike() {
    let Some(trial) = real("01_11_ex03-rad-004-grasp-su04.txt") else {
        println!("skipped: ../shared/data/graspdb14 not found");
        return;
    };
    let (_, source, _) = handseg(&["segment", &trial, "--json"]);
    for (protocol, extra) in [("cyber8", vec!["--status"]), ("cyber8-22", vec![]), ("cyber16", vec![]), ("opengloves", vec!["--analog-max", "4095"])] {
        let bytes = tmp(&format!("{protocol}.bin"));
        let decoded = tmp(&format!("{protocol}.txt"));
        let raw_csv = tmp(&format!("{protocol}.csv"));
        let mut args = vec!["simulate-glove", trial.as_str(), "--protocol", protocol, "--out", bytes.as_str()];
        args.extend(&extra);
        let (ok, _, stderr) = handseg(&args);
        assert!(ok && stderr.contains("282 frames"), "{stderr}");
        let mut args = vec!["decode-glove", bytes.as_str(), "--protocol", protocol, "--out", decoded.as_str(), "--raw-out", raw_csv.as_str(), "--chunk", "5", "--json"];
        args.extend(&extra);
        let (ok, stdout, stderr) = handseg(&args);
        assert!(ok, "{stderr}");
        let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
        assert_eq!(v["counters"], serde_json::json!({"good": 282, "bad": 0, "dropped": 0, "discarded_bytes": 0}), "{protocol}");
        assert_eq!(v["trial"]["frames"], 282);
        assert_eq!(std::fs::read_to_string(&raw_csv).unwrap().lines().count(), 283);
        let (ok, segments, _) = handseg(&["segment", &decoded, "--json"]);
        assert!(ok);
        if protocol != "opengloves" {
            // The CyberGlove protocols carry the database's own grid: the same segments.
            assert_eq!(segments, source, "{protocol}");
        }
    }
    // A damaged stream: counts in the text report.
    let bytes = tmp("cyber8.bin");
    let mut b = std::fs::read(&bytes).unwrap();
    b.drain(100..110);
    b[500] = 0;
    let damaged = tmp("damaged.bin");
    std::fs::write(&damaged, &b).unwrap();
    let (ok, stdout, _) = handseg(&["decode-glove", &damaged, "--protocol", "cyber8", "--status"]);
    assert!(ok && stdout.contains("good records:    279") && stdout.contains("bad records:     3"), "{stdout}");
}

#[test]
fn bench_online_reports_minutes() {
    let Some(trial) = real("01_11_ex03-rad-004-grasp-su04.txt") else {
        println!("skipped: ../shared/data/graspdb14 not found");
        return;
    };
    let (ok, stdout, stderr) = handseg(&["bench-online", &trial, "--minutes", "2", "--rate-hz", "60", "--method", "paper", "--json"]);
    assert!(ok, "{stderr}");
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    assert_eq!(v["report"]["frames"], 7200);
    assert_eq!(v["report"]["minutes"].as_array().unwrap().len(), 2);
    assert_eq!(v["memory"].as_array().unwrap().len(), 2);
    assert!(v["report"]["cost"]["mean_us"].as_f64().unwrap() > 0.0);
    // 7200 frames of perturbed copies of a 3-segment trial.
    assert!(v["report"]["segments"].as_u64().unwrap() >= 2 * 25, "{}", v["report"]["segments"]);
    let (ok, stdout, _) = handseg(&["bench-online", &trial, "--minutes", "0.1"]);
    assert!(ok && stdout.contains("whole stream: mean"), "{stdout}");
}

#[test]
fn errors_name_the_problem() {
    let (ok, _, e) = handseg(&["decode-glove", "x.bin"]);
    assert!(!ok && e.contains("--protocol is required"), "{e}");
    let (ok, _, e) = handseg(&["decode-glove", "x.bin", "--protocol", "serial"]);
    assert!(!ok && e.contains("'serial'"), "{e}");
    let (ok, _, e) = handseg(&["decode-glove", "x.bin", "--protocol", "cyber16", "--status"]);
    assert!(!ok && e.contains("--status applies"), "{e}");
    let (ok, _, e) = handseg(&["decode-glove", "/nonexistent.bin", "--protocol", "cyber16"]);
    assert!(!ok && e.contains("/nonexistent.bin"), "{e}");
    let (ok, _, e) = handseg(&["simulate-glove", "a.txt", "b.txt", "--protocol", "cyber8"]);
    assert!(!ok && e.contains("one trial file"), "{e}");
    let (ok, _, e) = handseg(&["bench-online"]);
    assert!(!ok && e.contains("at least one trial"), "{e}");
    let (ok, _, e) = handseg(&["decode-glove", "x.bin", "--protocol", "cyber16", "--multiplier", "12"]);
    assert!(!ok && e.contains("multiplier"), "{e}");
}
