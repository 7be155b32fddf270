//! `handseg features`, `predict`, `score` and `segment --method voegele|speed` end to end
//! (docs/baselines.md), on a generated trial written to a temp dir and on the real annotated trial
//! (skipped without the real recordings).
mod common;
use common::handseg;
use std::path::PathBuf;

/// Two generated trials with annotations in a fresh temp dir.
fn generated(tag: &str) -> (PathBuf, Vec<String>) {
    let dir = std::env::temp_dir().join(format!("handseg-cli-peers-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let (ok, _, err) = handseg(&["generate", "--out", dir.to_str().unwrap(), "--subjects", "1", "--setup", "controlled", "--seed", "3"]);
    assert!(ok, "{err}");
    let mut trials: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path().to_string_lossy().into_owned())
        .filter(|p| p.ends_with(".txt") && !p.ends_with("_annot.txt"))
        .collect();
    trials.sort();
    trials.truncate(2);
    (dir, trials)
}

#[test]
fn predict_equals_segment_and_scores() {
    let (dir, trials) = generated("predict");
    let t: Vec<&str> = trials.iter().map(String::as_str).collect();
    let mut lines = String::new();
    let (ok, out, err) = handseg(&["predict", "--reference", "--set", "g", t[0], t[1]]);
    assert!(ok, "{err}");
    lines.push_str(&out);
    for m in ["paper", "paper-nr", "handseg", "voegele", "speed"] {
        let (ok, out, err) = handseg(&["predict", "--method", m, "--set", "g", "--repeat", "1", t[0], t[1]]);
        assert!(ok, "{m}: {err}");
        let rows: Vec<serde_json::Value> = out.lines().map(|l| serde_json::from_str(l).unwrap()).collect();
        assert_eq!(rows.len(), 2);
        for (row, path) in rows.iter().zip(&t) {
            assert_eq!(row["method"], m);
            assert!(row["first_call_s"].as_f64().unwrap() > 0.0 && row["warm_s"].as_f64().unwrap() > 0.0, "{row}");
            assert!(row["peak_heap_bytes"].as_u64().unwrap() > 0, "{row}");
            // The same cuts as `segment --json`.
            let (ok, seg, err) = handseg(&["segment", path, "--method", m, "--json"]);
            assert!(ok, "{err}");
            let seg: serde_json::Value = serde_json::from_str(&seg).unwrap();
            assert_eq!(row["cuts"], seg["cuts"], "{m} {path}");
            assert_eq!(row["frames"], seg["frames"]);
        }
        lines.push_str(&out);
    }
    // A variant under its own label.
    let (ok, out, _) = handseg(&["predict", "--method", "voegele", "--voegele-growth", "triangle", "--label", "voegele-2017", "--set", "g", t[0], t[1]]);
    assert!(ok && out.contains("\"method\":\"voegele-2017\""), "{out}");
    lines.push_str(&out);
    let file = dir.join("predictions.jsonl");
    std::fs::write(&file, &lines).unwrap();
    let json = dir.join("scores.json");
    let (ok, md, err) = handseg(&["score", file.to_str().unwrap(), "--json", json.to_str().unwrap(), "--per-trial"]);
    assert!(ok, "{err}");
    assert!(md.contains("**g** (2 trials)") && md.contains("| voegele-2017 |"), "{md}");
    let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(v["format"], "handseg-peer-scores/1");
    let methods = v["sets"][0]["methods"].as_array().unwrap();
    assert_eq!(methods.len(), 6);
    assert!(methods.iter().all(|m| m["trials"] == 2 && m["per_trial"].as_array().unwrap().len() == 2));
    // Without --per-trial the JSON holds the summaries only.
    let (ok, _, _) = handseg(&["score", file.to_str().unwrap(), "--json", json.to_str().unwrap()]);
    let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert!(ok && v["sets"][0]["methods"][0]["per_trial"] == serde_json::json!([]), "{v}");
    // Broken input names the line.
    std::fs::write(&file, "{\"trial\": \"x\", \"method\": \"m\", \"frames\": 3}\n").unwrap();
    let (ok, _, err) = handseg(&["score", file.to_str().unwrap()]);
    assert!(!ok && err.contains("line 1: no reference line for trial x"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn features_json_and_csv() {
    let (dir, trials) = generated("features");
    let (ok, out, err) = handseg(&["features", "--json", &trials[0], &trials[1]]);
    assert!(ok, "{err}");
    let rows: Vec<serde_json::Value> = out.lines().map(|l| serde_json::from_str(l).unwrap()).collect();
    assert_eq!(rows.len(), 2);
    let frames = rows[0]["frames"].as_u64().unwrap() as usize;
    assert_eq!((rows[0]["dim"].as_u64(), rows[0]["unit"].as_str()), (Some(15), Some("mm")));
    let values = rows[0]["values"].as_array().unwrap();
    assert_eq!(values.len(), frames);
    assert!(values.iter().all(|r| r.as_array().unwrap().len() == 15));
    // Thumb tip of a flat hand: tens of mm from the wrist.
    let x = values[0][1].as_f64().unwrap();
    assert!((-200.0..0.0).contains(&x), "{x}");
    let (ok, out, _) = handseg(&["features", "--json", "--stacked", &trials[0]]);
    let v: serde_json::Value = serde_json::from_str(out.trim()).unwrap();
    // The default method's stacking (`handseg`: −8, −1, 0, 1, 8).
    assert!(ok && v["dim"] == 75 && v["offsets"] == serde_json::json!([-8, -1, 0, 1, 8]));
    // Slot 0 of frame 10 is frame 2's point (offset −8).
    assert_eq!(v["values"][10][0], values[2][0]);
    let (ok, out, _) = handseg(&["features", "--json", "--stacked", "--method", "paper", &trials[0]]);
    let v: serde_json::Value = serde_json::from_str(out.trim()).unwrap();
    assert!(ok && v["offsets"] == serde_json::json!([-6, -1, 0, 1, 6]), "{v}");
    // Slot 0 of frame 10 is frame 4's point (offset −6).
    assert_eq!(v["values"][10][0], values[4][0]);
    let (ok, out, _) = handseg(&["features", "--csv", &trials[0]]);
    let mut csv = out.lines();
    assert!(ok && csv.next().unwrap().starts_with("th-tip_x_mm,th-tip_y_mm,th-tip_z_mm,if-dip_x_mm"));
    assert_eq!(csv.count(), frames);
    let (ok, _, err) = handseg(&["features", "--csv", &trials[0], &trials[1]]);
    assert!(!ok && err.contains("usage"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn baselines_on_the_real_trial_from_the_command_line() {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../shared/data/graspdb14");
    if !dir.is_dir() {
        println!("skipped: ../shared/data/graspdb14 not found");
        return;
    }
    let trial = dir.join("01_11_ex03-rad-004-grasp-su04.txt").to_string_lossy().into_owned();
    let (ok, out, err) = handseg(&["segment", &trial, "--method", "voegele", "--json"]);
    assert!(ok, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v, serde_json::json!({"frames": 282, "segments": [[1, 76], [77, 164], [226, 282]], "cuts": [76, 164, 225]}));
    let (ok, out, _) = handseg(&["segment", &trial, "--method", "speed", "--json"]);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert!(ok && v["cuts"] == serde_json::json!([14, 83, 159, 244]), "{v}");
    let (ok, out, _) = handseg(&["evaluate", &trial, "--method", "voegele", "--json"]);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert!(ok && v["method"] == "voegele" && v["summary"]["cut_localisation"]["mean"] == 9.25, "{v}");
    let (ok, _, err) = handseg(&["segment", &trial, "--method", "voegele", "--voegele-growth", "round"]);
    assert!(!ok && err.contains("not square or triangle"), "{err}");
    let (ok, out, _) = handseg(&["predict", "--reference", &trial]);
    assert!(ok && out.contains("\"cuts\":[24,81,164,233]"), "{out}");
}
