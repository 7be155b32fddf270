use super::*;
use crate::io::graspdb14::{parse_annotation, write_annotation};

fn repo_file(rel: &str) -> Option<String> {
    std::fs::read_to_string(std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(rel)).ok()
}

fn iv(a: usize, b: usize, label: &str) -> AnnotatedInterval {
    AnnotatedInterval { start_frame: a, end_frame: b, label: label.to_string() }
}

/// Two trials, hostile labels and names.
fn hostile() -> Vec<TrialAnnotations> {
    let labels = ["a,b", "say \"hi\"", "<script>alert('x')</script>", "line\nbreak\r\nx", "ünïcödé ✋ 手", "#hash", " padded ", "&amp; &lt;", "]]> -->"];
    let intervals: Vec<AnnotatedInterval> = labels.iter().enumerate().map(|(k, l)| iv(k * 10, k * 10 + 7, l)).collect();
    vec![
        TrialAnnotations {
            trial: "t,1 \"x\" <y>".into(),
            rate_hz: 60.0,
            n_frames: Some(100),
            sets: vec![
                AnnotationSet { annotator: "ann, \"q\"\n<&>".into(), annotation: Annotation { intervals } },
                AnnotationSet { annotator: "reference".into(), annotation: Annotation { intervals: vec![iv(0, 24, ".rest"), iv(24, 25, "x")] } },
            ],
        },
        TrialAnnotations { trial: "second".into(), rate_hz: 59.94, n_frames: None, sets: vec![] },
    ]
}

fn via_all_formats(trials: &[TrialAnnotations]) {
    let json = write_json(trials);
    assert_eq!(import("x.json", &json, Format::Json, 1.0).unwrap(), trials, "{json}");
    let csv = write_csv(trials);
    assert_eq!(import("x.csv", &csv, Format::Csv, 1.0).unwrap(), trials, "{csv}");
    for t in trials {
        let eaf = write_eaf(t).unwrap();
        assert_eq!(&import("x.eaf", &eaf, Format::Eaf, 1.0).unwrap()[0], t, "{eaf}");
    }
}

#[test]
fn hostile_labels_survive_json_csv_eaf() {
    via_all_formats(&hostile());
    let eaf = write_eaf(&hostile()[0]).unwrap();
    assert!(!eaf.contains("<script>") && eaf.contains("&lt;script&gt;"));
    // GraspDB14 cannot hold white space: an error, not a silent change.
    // An empty tier (common in ELAN files) is skipped.
    let with_empty = eaf.replace("    <LINGUISTIC_TYPE", "    <TIER TIER_ID=\"notes\" LINGUISTIC_TYPE_REF=\"phase\"/>\n    <LINGUISTIC_TYPE");
    assert!(with_empty.contains("\"notes\""));
    assert_eq!(read_eaf("x.eaf", &with_empty, 1.0).unwrap(), hostile()[0]);
    let e = export(&hostile()[..1], Format::GraspDb14).unwrap_err();
    assert!(e.contains("one annotation set"), "{e}");
}

#[test]
fn real_annotation_round_trips_graspdb14_json_csv_eaf() {
    let name = "01_11_ex03-rad-004-grasp-su04_annot.txt";
    let Some(text) = repo_file(&format!("../../shared/data/graspdb14/{name}")) else {
        println!("skipped: ../shared/data/graspdb14/{name} not found");
        return;
    };
    let t = import(name, &text, Format::GraspDb14, 60.0).unwrap();
    assert_eq!(t[0].trial, "01_11_ex03-rad-004-grasp-su04");
    assert_eq!(t[0].sets[0].annotation, parse_annotation(name, &text, None).unwrap());
    let json = export(&t, Format::Json).unwrap();
    let csv = export(&import("a.json", &json, Format::Json, 1.0).unwrap(), Format::Csv).unwrap();
    let eaf = export(&import("a.csv", &csv, Format::Csv, 1.0).unwrap(), Format::Eaf).unwrap();
    let back = import("a.eaf", &eaf, Format::Eaf, 1.0).unwrap();
    assert_eq!(back, t);
    assert_eq!(export(&back, Format::GraspDb14).unwrap(), write_annotation(&t[0].sets[0].annotation));
    // The spec's ms rule: frame 24 (0-based exclusive end of 1–24) at 60 Hz is 400 ms.
    assert!(eaf.contains("TIME_VALUE=\"400\""), "{eaf}");
}

#[test]
fn generated_annotations_round_trip_as_one_library() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../data/demo");
    let Ok(entries) = std::fs::read_dir(&dir) else {
        println!("skipped: {} not found", dir.display());
        return;
    };
    let mut names: Vec<String> = entries.filter_map(|e| e.ok()?.file_name().into_string().ok()).filter(|n| n.ends_with("_annot.txt")).collect();
    names.sort();
    assert!(names.len() >= 5, "{names:?}");
    let mut library = Vec::new();
    for n in &names {
        let text = std::fs::read_to_string(dir.join(n)).unwrap();
        let t = import(n, &text, Format::GraspDb14, 60.0).unwrap();
        assert_eq!(export(&t, Format::GraspDb14).unwrap(), write_annotation(&t[0].sets[0].annotation));
        library.extend(t);
    }
    via_all_formats(&library);
}

#[test]
fn frames_ms_rule_is_exact_up_to_1000_hz() {
    for rate_hz in [1.0, 24.0, 59.94, 60.0, 100.0, 120.0, 999.0, 1000.0] {
        for f in 0..5000usize {
            let ms = (f as f64 * 1000.0 / rate_hz).round();
            assert_eq!((ms * rate_hz / 1000.0).round() as usize, f, "{rate_hz} Hz frame {f}");
        }
    }
    let mut t = hostile().remove(0);
    t.rate_hz = 1001.0;
    assert!(write_eaf(&t).unwrap_err().contains("1000 Hz"));
}

#[test]
fn malformed_imports_name_file_line_and_problem() {
    let ok_csv = write_csv(&hostile());
    let cases: Vec<(Format, String, &str)> = vec![
        (Format::Json, "{\"format\":\"handseg-annotations/1\",\n\"trial\": 3}".into(), "x:2: "),
        (Format::Json, "{\"format\":\"other/2\",\"trials\":[]}".into(), "not 'handseg-annotations/1'"),
        (Format::Json, r#"{"format":"handseg-annotations/1","trial":"t","rate_hz":60,"sets":[{"annotator":"a","intervals":[{"start_frame":0,"end_frame":3,"label":"x"}]}]}"#.into(), "1-based"),
        (Format::Json, r#"{"format":"handseg-annotations/1","trial":"t","rate_hz":60,"n_frames":5,"sets":[{"annotator":"a","intervals":[{"start_frame":1,"end_frame":9,"label":"x"}]}]}"#.into(), "beyond the trial's 5 frames"),
        (Format::Csv, format!("{CSV_HEADER}\nt,a,manual,x,5,9,0,1\nt,a,manual,y,8,12,0,1\n"), "x:3: trial 't': annotator 'a', interval 2 (8–12): overlaps"),
        (Format::Csv, format!("{CSV_HEADER}\nt,a,manual,x,five,9,0,1\n"), "x:2: start_frame 'five'"),
        (Format::Csv, format!("{CSV_HEADER}\nt,a,manual,\"x\n"), "x:2: unterminated quoted field"),
        (Format::Csv, format!("{CSV_HEADER}\nt,a,manual,\"x\"y,1,2,0,1\n"), "x:2: column 15: text after a closing quote"),
        (Format::Csv, "a,b\n".into(), "x:1: expected the header row"),
        (Format::Csv, ok_csv.replace(",manual,", ",manual,extra,"), "expected 8 fields"),
        (Format::Eaf, "<ANNOTATION_DOCUMENT>\n  <TIER TIER_ID=\"a\">\n</ANNOTATION_DOCUMENT>".into(), "x:3: column 22: expected '</TIER>' closing line 2"),
        (Format::Eaf, "<ANNOTATION_DOCUMENT>\n<TIME_ORDER><TIME_SLOT TIME_SLOT_ID=\"ts1\" TIME_VALUE=\"0\"/></TIME_ORDER>\n<TIER TIER_ID=\"a\"><ANNOTATION><ALIGNABLE_ANNOTATION TIME_SLOT_REF1=\"ts1\" TIME_SLOT_REF2=\"ts9\"/></ANNOTATION></TIER></ANNOTATION_DOCUMENT>".into(), "x:3: TIME_SLOT_REF2 'ts9' names no TIME_SLOT"),
        (Format::Eaf, "<ANNOTATION_DOCUMENT A=\"&bogus;\"/>".into(), "x:1: column 33: unknown entity '&bogus;'"),
        (Format::Eaf, "<!DOCTYPE x><ANNOTATION_DOCUMENT/>".into(), "DTDs are not supported"),
        (Format::GraspDb14, "1 5 .rest\n3 9 x\n".into(), "x:2: "),
    ];
    for (format, text, want) in cases {
        let e = import("x", &text, format, 60.0).unwrap_err().to_string();
        assert!(e.contains(want), "{format:?}: {e:?} lacks {want:?}\n{text}");
    }
}

/// xorshift64* for the no-panic property test.
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
}

#[test]
fn mutated_inputs_never_panic() {
    let trials = hostile();
    let seeds = [
        (Format::Json, write_json(&trials)),
        (Format::Csv, write_csv(&trials)),
        (Format::Eaf, write_eaf(&trials[0]).unwrap()),
        (Format::GraspDb14, "# interval\n   1   24    .rest\n  25   81    reach\n".to_string()),
    ];
    let alphabet: Vec<char> = "<>&;\"',\n\r#/=!?[]-0123456789 aZ\u{e9}\u{1f91a}".chars().collect();
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
    let mut errors = 0;
    for (format, seed) in &seeds {
        for _ in 0..400 {
            let mut chars: Vec<char> = seed.chars().collect();
            for _ in 0..1 + rng.below(6) {
                let at = rng.below(chars.len() + 1);
                match rng.below(3) {
                    0 if at < chars.len() => {
                        chars.remove(at);
                    }
                    1 => chars.insert(at, alphabet[rng.below(alphabet.len())]),
                    _ => chars.truncate(at),
                }
            }
            let text: String = chars.into_iter().collect();
            match import("m", &text, *format, 60.0) {
                Ok(t) => {
                    // Whatever was accepted is valid and exports.
                    assert!(validate("m", &t, &|_, _, _| None).is_ok());
                    let _ = export(&t, Format::Json).unwrap();
                }
                Err(e) => {
                    errors += 1;
                    assert!(e.to_string().starts_with("m"), "{e}");
                }
            }
        }
    }
    assert!(errors > 400, "only {errors} of 1600 mutations rejected");
}
