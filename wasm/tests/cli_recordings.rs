//! `handseg info / segment / evaluate` on MATLAB and CSV/TSV recordings: the hand-made
//! fixtures of `tests/fixtures/recordings/`, and GraspDB14 trials written as CSV.
mod common;

use handseg::io::graspdb14::parse_trial;
use handseg::io::recording::table::write_table;
use std::path::PathBuf;

fn fixture(name: &str) -> String {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../tests/fixtures/recordings").join(name).to_string_lossy().into_owned()
}

fn segments(path: &str) -> serde_json::Value {
    let (ok, out, err) = common::handseg(&["segment", "--json", path]);
    assert!(ok, "{path}: {err}");
    serde_json::from_str(&out).unwrap()
}

#[test]
fn a_graspdb14_trial_written_as_csv_segments_exactly_like_the_txt() {
    let demo = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../tests/fixtures/recordings/demo-trial.txt");
    let mut trials = vec![demo.to_string_lossy().into_owned()];
    match common::real("10_ex01-rad-003-grasp-su04.txt") {
        Some(p) => trials.push(p),
        None => println!("skipped: the real GraspDB14 trial (../shared/data/graspdb14 not found)"),
    }
    let dir = std::env::temp_dir().join(format!("handseg-csv-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for txt in trials {
        let t = parse_trial("t.txt", &std::fs::read_to_string(&txt).unwrap()).unwrap();
        let csv = dir.join("t.csv");
        std::fs::write(&csv, write_table(&t)).unwrap();
        assert_eq!(segments(csv.to_str().unwrap()), segments(&txt), "{txt}");
    }
    // The fixtures written by Python (CSV with names, TSV with a0…a22) too.
    let txt = demo.to_string_lossy().into_owned();
    assert_eq!(segments(&fixture("demo-trial.csv")), segments(&txt));
    assert_eq!(segments(&fixture("demo-trial.tsv")), segments(&txt));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn info_json_gives_frames_rate_and_the_label_annotation() {
    let (ok, out, err) = common::handseg(&["info", "--json", &fixture("ninapro-small.mat"), &fixture("demo-trial.csv"), &fixture("cells.mat")]);
    assert!(ok, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let all = v.as_array().unwrap();
    assert_eq!(all.len(), 1 + 1 + 4);
    assert_eq!(all[0]["frames"], 900);
    assert_eq!(all[0]["rate_hz"], 100.0);
    assert_eq!(all[0]["format"], "NinaPro MAT");
    assert_eq!(all[0]["annotation"]["intervals"][1], serde_json::json!({"start": 161, "end": 290, "label": "move-index-flexion-r01", "segment": false}));
    assert_eq!(all[1]["format"], "CSV");
    assert_eq!(all[1]["frames"], 307);
    assert!(all[2]["file"].as_str().unwrap().ends_with("cells.mat{1,1}"));
    assert!((all[4]["rate_hz"].as_f64().unwrap() - 170.0).abs() < 3.0);
    // Text output shows the calibration.
    let (ok, out, _) = common::handseg(&["info", &fixture("ninapro-small.mat")]);
    assert!(ok && out.contains("I-MCPJ  gain  -0.0155 rad/count"), "{out}");
}

#[test]
fn import_options_pick_cells_map_columns_and_split_repetitions() {
    let (ok, out, err) = common::handseg(&["info", "--json", "--cell", "2,2", &fixture("cells.mat")]);
    assert!(ok, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v[0]["frames"], 282);
    let (ok, out, err) = common::handseg(&["info", "--json", "--split-repetitions", "--rest-pad", "0.5", &fixture("ninapro-small.mat")]);
    assert!(ok, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v.as_array().unwrap().len(), 3);
    assert_eq!(v[0]["frames"], 230);
    let map = "thumb_mcp=-T-MCPJ,index_mcp=-I-MCPJ,index_pip=-I-PIPJ,middle_mcp=-M-MCPJ,middle_pip=-M-PIPJ";
    let (ok, out, err) = common::handseg(&["segment", "--json", "--map", map, "--units", "deg", &fixture("glove-log.csv")]);
    assert!(ok, "{err}");
    assert!(out.contains("\"frames\":307"), "{out}");
    let (ok, _, err) = common::handseg(&["evaluate", &fixture("ninapro-small.mat")]);
    assert!(ok, "{err}");
}

#[test]
fn evaluate_reads_cut_localisation_in_time_at_the_trials_rate() {
    let (ok, out, err) = common::handseg(&["evaluate", "--json", &fixture("ninapro-small.mat")]);
    assert!(ok, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let t = &v["trials"][0];
    assert!((t["rate_hz"].as_f64().unwrap() - 100.0).abs() < 0.5, "{t}");
    // 100 Hz: a frame is 10 ms.
    let frames = t["cut_localisation"].as_f64().unwrap();
    let ms = t["cut_localisation_ms"].as_f64().unwrap();
    assert!((ms - frames * 1000.0 / t["rate_hz"].as_f64().unwrap()).abs() < 1e-9, "{t}");
    assert!(v["summary"]["cut_localisation_ms"]["mean"].is_number(), "{v}");
}

#[test]
fn bad_recordings_are_refused_with_file_variable_or_line_and_problem() {
    let cases = [
        ("seven-columns.mat", "seven-columns.mat: no variable is an n × 23"),
        ("nan-row.mat", "nan-row.mat: angles: row 18: column 1: NaN is not a number"),
        ("ninapro-short-labels.mat", "ninapro-short-labels.mat: restimulus: 899 labels for the 900 frames of glove"),
        ("v73.mat", "v73.mat: a MAT v7.3 file (HDF5)"),
        ("truncated.mat", "truncated.mat: truncated:"),
        ("glove-log.csv", "glove-log.csv:1: the header (time_ms, thumb_mcp"),
    ];
    for (name, want) in cases {
        let (ok, out, err) = common::handseg(&["info", &fixture(name)]);
        assert!(!ok, "{name}: {out}");
        assert!(err.contains(want), "{name}: {err}");
        assert!(!out.contains("frames:"), "{name}: something was imported: {out}");
    }
    let (ok, _, err) = common::handseg(&["segment", "--variable", "angles", "--rate", "60", &fixture("seven-columns.mat")]);
    assert!(!ok && err.contains("angles: is double 40×7: a recording has 23 columns"), "{err}");
}
