//! `handseg sweep` and `handseg convert-annotation` end to end on the demo database and
//! the real annotated trial (skipped when absent).
mod common;
use common::handseg;
use std::path::PathBuf;

fn demo() -> Option<PathBuf> {
    let d = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../data/demo");
    d.is_dir().then_some(d)
}

#[test]
fn sweep_json_shape_and_a_cell_equals_evaluate() {
    let Some(dir) = demo() else {
        println!("skipped: data/demo not found");
        return;
    };
    let d = dir.to_string_lossy().into_owned();
    let (ok, stdout, stderr) = handseg(&["sweep", &d, "--radii", "4.25,5", "--ignorebands=4", "--json"]);
    assert!(ok, "{stderr}");
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    let cells = v["cells"].as_array().unwrap();
    assert_eq!(cells.len(), 4);
    let mut keys: Vec<&str> = cells[0].as_object().unwrap().keys().map(String::as_str).collect();
    keys.sort();
    assert_eq!(keys, ["cut_localisation", "ignoreband", "number_of_cuts", "overlap_union", "radius", "reproject"]);
    let cell = &cells[2]; // reprojection on, R 4.25, B 4
    assert_eq!((cell["radius"].as_f64(), cell["ignoreband"].as_u64(), cell["reproject"].as_bool()), (Some(4.25), Some(4), Some(true)));
    let mut files: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| Some(e.ok()?.path().to_string_lossy().into_owned()))
        .filter(|p| p.ends_with(".txt") && !p.ends_with("_annot.txt"))
        .collect();
    files.sort();
    assert_eq!(v["trials"].as_u64(), Some(files.len() as u64));
    let mut args = vec!["evaluate", "--radius", "4.25", "--ignoreband", "4", "--reprojection", "on", "--json"];
    args.extend(files.iter().map(String::as_str));
    let (ok, stdout, stderr) = handseg(&args);
    assert!(ok, "{stderr}");
    let e: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    for m in ["overlap_union", "cut_localisation", "number_of_cuts"] {
        assert_eq!(cell[m].as_f64(), e["summary"][m]["mean"].as_f64(), "{m}");
    }
    let (ok, stdout, _) = handseg(&["sweep", &d, "--radii", "4.25", "--ignorebands", "4"]);
    assert!(ok && stdout.contains("reproject") && stdout.lines().count() == 4, "{stdout}");
    let (ok, _, stderr) = handseg(&["sweep", &d, "--radii", "x"]);
    assert!(!ok && stderr.contains("--radii: 'x'"), "{stderr}");
}

#[test]
fn convert_annotation_round_trip_through_files() {
    let real = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../shared/data/graspdb14/01_11_ex03-rad-004-grasp-su04_annot.txt");
    let Ok(original) = std::fs::read_to_string(&real) else {
        println!("skipped: ../shared/data/graspdb14 not found");
        return;
    };
    let tmp = std::env::temp_dir().join(format!("handseg-convert-{}", std::process::id()));
    std::fs::create_dir_all(&tmp).unwrap();
    let mut input = real.to_string_lossy().into_owned();
    for to in ["eaf", "csv", "json"] {
        let out = tmp.join(format!("a.{to}")).to_string_lossy().into_owned();
        let (ok, _, stderr) = handseg(&["convert-annotation", &input, "--to", to, "--rate-hz", "60", "--out", &out]);
        assert!(ok, "{to}: {stderr}");
        input = out;
    }
    let (ok, stdout, stderr) = handseg(&["convert-annotation", &input, "--to", "graspdb14"]);
    assert!(ok, "{stderr}");
    let parse = |t: &str| handseg::io::graspdb14::parse_annotation("x", t, None).unwrap();
    assert_eq!(parse(&stdout), parse(&original));
    let bad = tmp.join("bad.eaf");
    std::fs::write(&bad, "<ANNOTATION_DOCUMENT>\n<TIER>").unwrap();
    let (ok, _, stderr) = handseg(&["convert-annotation", &bad.to_string_lossy(), "--to", "json"]);
    assert!(!ok && stderr.contains("bad.eaf:2:"), "{stderr}");
    let _ = std::fs::remove_dir_all(&tmp);
}
