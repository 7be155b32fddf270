//! The recording readers on the hand-made fixtures of `tests/fixtures/recordings/`
//! (written by its `make_fixtures.py`).
use super::mat_layout::{read_mat_layout, variables, CellPick, MatLayout};
use super::table::{parse_table, read_table};
use super::{time_axis, Mapping, SourceFormat, Timing, Units};
use crate::io::graspdb14::{parse_trial, N_SENSORS};
use crate::io::mat::{parse_mat, MatValue};

fn fixture(name: &str) -> Vec<u8> {
    let p = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../tests/fixtures/recordings").join(name);
    std::fs::read(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

fn text(name: &str) -> String {
    String::from_utf8(fixture(name)).unwrap()
}

fn demo() -> crate::io::graspdb14::Trial {
    let p = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../tests/fixtures/recordings/demo-trial.txt");
    parse_trial("demo.txt", &std::fs::read_to_string(p).unwrap()).unwrap()
}

#[test]
fn every_numeric_class_reads_as_its_values() {
    let f = parse_mat("int-types.mat", &fixture("int-types.mat")).unwrap();
    let get = |n: &str| match f.get(n) {
        Some(MatValue::Numeric(a)) => a.clone(),
        other => panic!("{n}: {other:?}"),
    };
    assert_eq!(get("i8").at(0, 0), Some(-5.0));
    assert_eq!(get("i8").at(2, 3), Some(6.0));
    assert_eq!(get("u16").at(1, 0), Some(4.0 * 5000.0));
    assert_eq!(get("i32").at(0, 1), Some(-100_000.0));
    assert_eq!(get("u32").at(2, 3), Some(11.0 * 300_000_000.0));
    assert_eq!(get("i64").at(1, 1), Some(-5.0 * 2f64.powi(40)));
    assert_eq!(get("u64").at(2, 3), Some(11.0 * 2f64.powi(40)));
    assert_eq!(get("f32").at(2, 3), Some(11.0 / 4.0));
    assert_eq!(get("logical").class, "logical");
    assert!(matches!(f.get("name"), Some(MatValue::Unsupported { class: "char", .. })));
    for v in ["i8", "u8", "i16", "u16", "i32", "u32", "i64", "u64", "f32"] {
        assert_eq!(get(v).shape(), "3×4", "{v}");
    }
}

#[test]
fn an_uncompressed_matrix_with_its_time_vector_is_the_trial() {
    let f = parse_mat("a.mat", &fixture("angles-uncompressed.mat")).unwrap();
    // Three n × 23 variables: the reader asks which one.
    let e = read_mat_layout("a.mat", &f, &MatLayout::default()).unwrap_err().to_string();
    assert!(e.starts_with("a.mat: several variables could be the recording: angles (double 307×23)"), "{e}");
    let layout = MatLayout { variable: Some("angles".into()), ..MatLayout::default() };
    let r = read_mat_layout("a.mat", &f, &layout).unwrap();
    assert_eq!(r.len(), 1);
    let d = demo();
    let t = r[0].clone().into_trial();
    assert_eq!(t.angles_rad, d.angles_rad);
    assert!((t.rate_hz - d.rate_hz).abs() < 1e-9);
    assert!(r[0].detail.contains("times time"), "{}", r[0].detail);
    // Single precision and int16 read too (as their values).
    let s = read_mat_layout("a.mat", &f, &MatLayout { variable: Some("angles_f32".into()), ..MatLayout::default() }).unwrap();
    assert!((s[0].values[0] - d.angles_rad[0]).abs() < 1e-6);
    let infos = variables(&f);
    assert!(infos.iter().any(|v| v.name == "time" && v.time && !v.data));
}

#[test]
fn a_cell_array_opens_as_one_trial_per_cell_at_its_own_rate() {
    let f = parse_mat("c.mat", &fixture("cells.mat")).unwrap();
    let r = read_mat_layout("c.mat", &f, &MatLayout::default()).unwrap();
    let names: Vec<&str> = r.iter().map(|r| r.name.as_str()).collect();
    assert_eq!(names, ["c.mat{1,1}", "c.mat{2,1}", "c.mat{1,2}", "c.mat{2,2}"]);
    let rates: Vec<f64> = r.iter().map(|r| r.clone().into_trial().rate_hz).collect();
    for (got, want) in rates.iter().zip([33.0, 100.0, 170.0, 60.0]) {
        assert!((got - want).abs() / want < 0.02, "{rates:?}");
    }
    // The second cell's clock restarts halfway: joined, one period after.
    assert_eq!(r[1].clock_restarts, 1);
    assert!((r[1].time_s[150] - r[1].time_s[149] - 0.01).abs() < 1e-9);
    assert!(r[1].format == SourceFormat::Mat);
    let one = read_mat_layout("c.mat", &f, &MatLayout { cell: CellPick::Index(2), ..MatLayout::default() }).unwrap();
    assert_eq!(one.len(), 1);
    assert_eq!(one[0].name, "c.mat{1,2}");
    assert_eq!(one[0].n_frames(), 500);
    let rate = read_mat_layout("c.mat", &f, &MatLayout { rate_hz: Some(50.0), ..MatLayout::default() }).unwrap();
    assert!((rate[3].time_s[1] - 0.02).abs() < 1e-12);
}

#[test]
fn wrong_shapes_and_nan_rows_name_the_variable_and_the_row() {
    let f = parse_mat("s.mat", &fixture("seven-columns.mat")).unwrap();
    let e = read_mat_layout("s.mat", &f, &MatLayout { variable: Some("angles".into()), rate_hz: Some(60.0), ..MatLayout::default() }).unwrap_err();
    assert_eq!(e.to_string(), "s.mat: angles: is double 40×7: a recording has 23 columns in GraspDB14's order; give a column mapping for its 7 columns");
    // With a mapping the 7 columns read.
    let m = Mapping::parse_pairs("0=T-MCPJ,1=-I-MCPJ,2=I-PIPJ", Units::Degrees).unwrap();
    let ok = read_mat_layout("s.mat", &f, &MatLayout { variable: Some("angles".into()), rate_hz: Some(60.0), mapping: Some(m), ..MatLayout::default() }).unwrap();
    assert_eq!(ok[0].n_frames(), 40);
    let f = parse_mat("n.mat", &fixture("nan-row.mat")).unwrap();
    let e = read_mat_layout("n.mat", &f, &MatLayout::default()).unwrap_err().to_string();
    assert!(e.starts_with("n.mat: angles: row 18: column 1: NaN is not a number"), "{e}");
}

#[test]
fn a_graspdb14_trial_as_csv_or_tsv_reads_the_same_values() {
    let d = demo();
    for name in ["demo-trial.csv", "demo-trial.tsv"] {
        let r = read_table(name, &text(name), None, None).unwrap();
        let t = r.into_trial();
        assert_eq!(t.angles_rad, d.angles_rad, "{name}");
        assert_eq!(t.n_frames(), d.n_frames());
        assert!((t.rate_hz - d.rate_hz).abs() < 1e-9, "{name}: {} vs {}", t.rate_hz, d.rate_hz);
        assert_eq!(t.dropped_samples, d.dropped_samples);
    }
    assert!(parse_table("x.tsv", &text("demo-trial.tsv")).unwrap().tsv);
}

#[test]
fn another_header_needs_a_mapping_and_reads_with_one() {
    let log = text("glove-log.csv");
    let e = read_table("glove-log.csv", &log, None, None).unwrap_err().to_string();
    assert!(e.contains("the header (time_ms, thumb_mcp, thumb_ip, index_mcp"), "{e}");
    let m = Mapping::parse_pairs("thumb_mcp=-T-MCPJ,thumb_ip=-T-IPJ,index_mcp=-I-MCPJ,index_pip=-I-PIPJ,middle_mcp=-M-MCPJ,middle_pip=-M-PIPJ,ring_mcp=-R-MCPJ,ring_pip=-R-PIPJ,pinky_mcp=-L-MCPJ,pinky_pip=-L-PIPJ", Units::Degrees).unwrap();
    let r = read_table("glove-log.csv", &log, Some(&m), None).unwrap();
    let d = demo();
    // Degrees with two decimals, sign flipped in the file and back: within 0.0001 rad.
    for (i, f) in r.values.chunks_exact(N_SENSORS).enumerate().take(50) {
        for c in [1, 2, 4, 5, 8, 9, 12, 13, 16, 17] {
            assert!((f[c] - d.frame(i)[c]).abs() < 1e-4, "frame {i} sensor {c}: {} vs {}", f[c], d.frame(i)[c]);
        }
        assert_eq!(f[0], 0.0);
    }
    // Milliseconds.
    assert!((r.time_s[1] - d.time_s[1]).abs() < 1e-3);
}

#[test]
fn bad_tables_say_line_and_column() {
    let e = read_table("t.csv", "time_s,a0\n0,1\n0.1,x\n", None, None).unwrap_err().to_string();
    assert_eq!(e, "t.csv:3: column 2 (a0): 'x' is not a number");
    let e = read_table("t.csv", "time_s,a0\n0,1\n0.1,NaN\n", None, None).unwrap_err().to_string();
    assert!(e.starts_with("t.csv:3: column a0: NaN is not a number"), "{e}");
    let e = read_table("t.csv", "time_s,a0\n0,1\n0.1\n", None, None).unwrap_err().to_string();
    assert_eq!(e, "t.csv:3: 1 fields; the header has 2");
    let e = read_table("t.csv", "a0,a1\n0,1\n", None, None).unwrap_err().to_string();
    assert!(e.contains("no time column"), "{e}");
    assert!(read_table("t.csv", "a0,a1\n0,1\n", None, Some(60.0)).is_ok());
    let e = read_table("t.csv", "0,1\n0,1\n", None, None).unwrap_err().to_string();
    assert!(e.contains("not a header"), "{e}");
}

#[test]
fn time_axes_join_restarts_and_keep_repeats() {
    let (t, restarts) = time_axis(&Timing::Times(vec![5.0, 5.1, 5.1, 5.2, 3.0, 3.1]), 6, "t").unwrap();
    assert_eq!(restarts, 1);
    let want = [0.0, 0.1, 0.1, 0.2, 0.3, 0.4];
    assert!(t.iter().zip(want).all(|(a, b)| (a - b).abs() < 1e-9), "{t:?}");
    assert!(time_axis(&Timing::Times(vec![0.0, f64::NAN]), 2, "t").unwrap_err().contains("row 2"));
    assert!(time_axis(&Timing::Rate(0.0), 2, "r").is_err());
}
