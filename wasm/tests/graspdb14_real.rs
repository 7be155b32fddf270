//! The GraspDB14 reader on the database's real recordings (kept beside the repository,
//! never copied into it) and on the hand-made broken fixtures in `tests/fixtures/broken/`.
use handseg::io::graspdb14::{
    annotation_file_name, parse_annotation, parse_trial, write_annotation, write_trial, AngleUnits,
    Setup,
};
use std::path::PathBuf;

/// The folder of the real recordings beside the repository, if present (absent in a
/// user's clone).
fn real_dir() -> Option<PathBuf> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../shared/data/graspdb14");
    dir.is_dir().then_some(dir)
}

fn fixtures() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../tests/fixtures/broken")
}

/// The real trials and their frame counts (the data set's own table).
const REAL: [(&str, usize); 6] = [
    ("01_11_ex03-rad-004-grasp-su04.txt", 282),
    ("01_ex01-rad-002-grasp-su01.txt", 231),
    ("04_ex01-rad-045-grasp-su03.txt", 276),
    ("10_ex01-rad-003-grasp-su04.txt", 1145),
    ("02_i_r_ex02-rad-021-grasp-su01.txt", 2131),
    ("00_calib-rad-su01.txt", 6674),
];

#[test]
fn every_real_trial_parses_at_60_hz_and_writes_back_byte_for_byte() {
    let Some(dir) = real_dir() else {
        println!("skipped: ../shared/data/graspdb14 not found");
        return;
    };
    // Every trial file in the folder is in the table.
    let mut listed: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".txt") && !n.ends_with("_annot.txt"))
        .collect();
    listed.sort();
    let mut expected: Vec<String> = REAL.iter().map(|(n, _)| n.to_string()).collect();
    expected.sort();
    assert_eq!(listed, expected);

    for (name, frames) in REAL {
        let text = std::fs::read_to_string(dir.join(name)).unwrap();
        let t = parse_trial(name, &text).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(t.n_frames(), frames, "{name}");
        assert_eq!(t.units, AngleUnits::Radians, "{name}");
        assert!((t.rate_hz - 60.0).abs() < 0.5, "{name}: {} Hz", t.rate_hz);
        // Duration agrees with the frame count at 60 Hz: these files lost no samples, their
        // 31-32 ms steps are the 15.6 ms clock's quantisation.
        assert!(
            (t.duration_s() - (frames - 1) as f64 / 60.0).abs() < 0.1,
            "{name}: {} s",
            t.duration_s()
        );
        assert!(
            t.dropped_samples <= frames / 200,
            "{name}: {} dropped",
            t.dropped_samples
        );
        assert_eq!(write_trial(&t), text, "{name}: written text differs");
    }
    let t = parse_trial(
        "x/00_calib-rad-su01.txt",
        &std::fs::read_to_string(dir.join("00_calib-rad-su01.txt")).unwrap(),
    )
    .unwrap();
    assert_eq!(
        (t.meta.setup, t.meta.subject),
        (Setup::Calibration, Some(1))
    );
    assert!(t.switch.contains(&0) && t.switch.contains(&1));
}

#[test]
fn the_real_annotation_pairs_with_its_trial() {
    let Some(dir) = real_dir() else {
        println!("skipped: ../shared/data/graspdb14 not found");
        return;
    };
    let name = "01_11_ex03-rad-004-grasp-su04.txt";
    let t = parse_trial(name, &std::fs::read_to_string(dir.join(name)).unwrap()).unwrap();
    assert_eq!(t.dropped_samples, 0);
    assert_eq!(
        (
            t.meta.setup,
            t.meta.object_name.as_deref(),
            t.meta.grasp_name.as_deref()
        ),
        (Setup::Controlled, Some("ball"), Some("power sphere"))
    );
    let annot_name = annotation_file_name(name);
    let text = std::fs::read_to_string(dir.join(&annot_name)).unwrap();
    let a =
        parse_annotation(&annot_name, &text, Some(t.n_frames())).unwrap_or_else(|e| panic!("{e}"));
    let got: Vec<(usize, usize, &str)> = a
        .intervals
        .iter()
        .map(|i| (i.start_frame + 1, i.end_frame, i.label.as_str()))
        .collect();
    assert_eq!(
        got,
        vec![
            (1, 24, ".rest"),
            (25, 81, "reach-overopen-closing"),
            (82, 164, ".grasp"),
            (165, 233, "retract-opening"),
            (234, 282, ".rest"),
        ]
    );
    assert_eq!(a.intervals.iter().filter(|i| i.is_segment()).count(), 3);
    assert_eq!(a.intervals.last().map(|i| i.end_frame), Some(t.n_frames()));
    assert_eq!(write_annotation(&a), text);
    // One frame fewer and the annotation no longer fits.
    let e = parse_annotation(&annot_name, &text, Some(281)).unwrap_err();
    assert_eq!(e.line, Some(6));
}

#[test]
fn broken_fixtures_give_the_expected_error_and_line() {
    let dir = fixtures();
    let read =
        |n: &str| std::fs::read_to_string(dir.join(n)).unwrap_or_else(|e| panic!("{n}: {e}"));
    let short = parse_trial("short.txt", &read("short.txt")).unwrap();
    assert_eq!(short.n_frames(), 3);
    let trials = [
        (
            "wrong_columns.txt",
            Some(2),
            "expected 30 columns (6 date/time, switch, 23 sensors), found 29",
        ),
        (
            "non_number.txt",
            Some(3),
            "column 13 (sensor 5 I-PIPJ): '0.1.2' is not a number",
        ),
        (
            "nan.txt",
            Some(2),
            "column 29 (sensor 21 W-FE): 'nan' is not finite",
        ),
        (
            "inf.txt",
            Some(1),
            "column 8 (sensor 0 T-TMCJ): 'inf' is not finite",
        ),
        ("empty.txt", None, "empty file: no frames"),
        ("backwards.txt", Some(3), "timestamp goes back 0.016 s"),
    ];
    for (name, line, needle) in trials {
        let e = parse_trial(name, &read(name)).unwrap_err();
        assert_eq!(e.line, line, "{name}: {e}");
        assert!(e.to_string().contains(needle), "{name}: {e}");
        let prefix = match line {
            Some(l) => format!("{name}:{l}: "),
            None => format!("{name}: "),
        };
        assert!(e.to_string().starts_with(&prefix), "{name}: {e}");
    }
    let annotations = [
        (
            "overlap_annot.txt",
            3,
            "interval 2–3 overlaps 1–2 on line 2",
        ),
        (
            "out_of_range_annot.txt",
            3,
            "interval 3–4 ends beyond the trial's 3 frames",
        ),
        (
            "reversed_annot.txt",
            2,
            "interval 3–1 is reversed (start > end)",
        ),
        (
            "malformed_annot.txt",
            2,
            "expected 'start end label', found 2 fields",
        ),
    ];
    for (name, line, needle) in annotations {
        let e = parse_annotation(name, &read(name), Some(short.n_frames())).unwrap_err();
        assert_eq!(e.line, Some(line), "{name}: {e}");
        assert!(
            e.to_string().starts_with(&format!("{name}:{line}: ")) && e.message.contains(needle),
            "{name}: {e}"
        );
    }
}
