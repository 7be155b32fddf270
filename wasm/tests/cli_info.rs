//! `handseg info` end to end: text and JSON output, errors reported per file with a
//! non-zero exit while the other files are still processed.
mod common;
use common::handseg;
use std::path::PathBuf;

fn fixture(name: &str) -> String {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../tests/fixtures/broken").join(name).to_string_lossy().into_owned()
}

#[test]
fn info_reports_good_files_and_names_the_bad_ones() {
    let (short, nan) = (fixture("short.txt"), fixture("nan.txt"));
    let (ok, stdout, stderr) = handseg(&["info", &nan, &short]);
    assert!(!ok);
    assert!(stderr.contains(&format!("{nan}:2: column 29 (sensor 21 W-FE): 'nan' is not finite")), "{stderr}");
    assert!(stdout.contains("frames:          3") && stdout.contains("annotation:      none"), "{stdout}");
    assert!(handseg(&["info", &short]).0);

    let (ok, stdout, _) = handseg(&["info", "--json", &short, &nan]);
    assert!(!ok);
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    assert_eq!(v[0]["frames"], 3);
    assert_eq!(v[0]["setup"], "Unknown");
    assert!(v[1]["error"].as_str().unwrap().contains(":2: "));

    let (ok, _, stderr) = handseg(&["info", "--jsn", &short]);
    assert!(!ok && stderr.contains("unknown option --jsn"));
    assert!(!handseg(&["frobnicate"]).0);
    assert!(handseg(&["--help"]).0);
}

#[test]
fn info_on_the_real_annotated_trial() {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../shared/data/graspdb14");
    if !dir.is_dir() {
        println!("skipped: ../shared/data/graspdb14 not found");
        return;
    }
    let trial = dir.join("01_11_ex03-rad-004-grasp-su04.txt").to_string_lossy().into_owned();
    let (ok, stdout, stderr) = handseg(&["info", "--json", &trial]);
    assert!(ok, "{stderr}");
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    let t = &v[0];
    assert_eq!((t["frames"].as_u64(), t["dropped_samples"].as_u64()), (Some(282), Some(0)));
    assert!((t["rate_hz"].as_f64().unwrap() - 60.0).abs() < 0.5);
    assert_eq!((t["setup"].as_str(), t["object_name"].as_str(), t["grasp_id"].as_u64()), (Some("Controlled"), Some("ball"), Some(11)));
    assert_eq!((t["subject"].as_u64(), t["trial"].as_u64()), (Some(4), Some(4)));
    let spans: Vec<(u64, u64)> = t["annotation"]["intervals"]
        .as_array()
        .unwrap()
        .iter()
        .map(|i| (i["start"].as_u64().unwrap(), i["end"].as_u64().unwrap()))
        .collect();
    assert_eq!(spans, vec![(1, 24), (25, 81), (82, 164), (165, 233), (234, 282)]);
    let (_, text, _) = handseg(&["info", &trial]);
    assert!(text.contains("    82    164  .grasp (segment)"), "{text}");
}
