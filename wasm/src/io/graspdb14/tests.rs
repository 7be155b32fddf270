//! Tests of the GraspDB14 reader and writer: hand-made rows, broken files, round trips and
//! no panic on mutated input.
use super::*;
use super::trial::{civil_from_days, days_from_civil};

const ROW: &str = "2014 09 15 08 02 09.02400 1 -0.68112  0.39393 -0.12843 -0.65260 -0.12928 -0.39393 -0.01731  0.18704 -0.01725 -0.30668 -0.02204 -0.03746 -0.08785 -0.44700 -0.01205 -0.11090  0.01663 -0.32760 -0.02135 -0.17050 -0.23660 -0.35383  0.11760 \n";

fn row(time: &str, first_value: &str) -> String {
    let rest = &ROW[25..];
    let rest = rest.replacen("-0.68112", first_value, 1);
    format!("{time}{rest}")
}

/// A tiny deterministic PRNG (xorshift64*) for the no-panic property tests.
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
}

#[test]
fn parses_a_row_and_reads_back_byte_for_byte() {
    let text = format!("{ROW}{}", row("2014 09 15 08 02 09.03900", " 0.50000"));
    let t = parse_trial("01_11_ex03-rad-004-grasp-su04.txt", &text).unwrap();
    assert_eq!(t.n_frames(), 2);
    assert_eq!(t.frame(0)[0], -0.68112);
    assert_eq!(t.frame(1)[0], 0.5);
    assert_eq!(t.frame(0)[22], 0.1176);
    assert!(t.frame(2).is_empty() && t.frame(usize::MAX).is_empty());
    let mut odd = t.clone();
    odd.time_s = vec![f64::MAX, f64::NAN];
    let _ = write_trial(&odd);
    assert_eq!(t.switch, vec![1, 1]);
    assert!((t.time_s[1] - 0.015).abs() < 1e-9);
    assert_eq!(t.units, AngleUnits::Radians);
    assert_eq!(write_trial(&t), text);
}

#[test]
fn time_crosses_minute_hour_day_and_year() {
    let text = format!(
        "{}{}",
        row("2014 12 31 23 59 59.99000", "0"),
        row("2015 01 01 00 00 00.00600", "0")
    );
    let t = parse_trial("x.txt", &text).unwrap();
    assert!((t.time_s[1] - 0.016).abs() < 1e-9, "{}", t.time_s[1]);
    let back = parse_trial("x.txt", &write_trial(&t)).unwrap();
    assert_eq!(back.time_s, t.time_s);
    assert_eq!(write_trial(&back), write_trial(&t));
    assert!(write_trial(&t).contains("2015 01 01 00 00 00.00600"));
    // Leap day.
    let leap = format!(
        "{}{}",
        row("2016 02 28 23 59 59.00000", "0"),
        row("2016 02 29 00 00 01.00000", "0")
    );
    assert!((parse_trial("x.txt", &leap).unwrap().time_s[1] - 2.0).abs() < 1e-9);
    let bad = row("2015 02 29 00 00 01.00000", "0");
    assert!(parse_trial("x.txt", &bad)
        .unwrap_err()
        .message
        .contains("day"));
}

#[test]
fn civil_dates_round_trip() {
    for days in (-800_000..800_000).step_by(997) {
        let (y, m, d) = civil_from_days(days);
        assert_eq!(days_from_civil(y as i32, m, d), days);
    }
    assert_eq!(days_from_civil(1970, 1, 1), 0);
    assert_eq!(days_from_civil(2014, 9, 15), 16_328);
}

#[test]
fn errors_name_line_column_and_problem() {
    let cases: [(&str, String, usize, &str); 7] = [
        (
            "wrong columns",
            format!("{ROW}2014 09 15 08 02 09.03900 1 0.1\n"),
            2,
            "expected 30 columns (6 date/time, switch, 23 sensors), found 8",
        ),
        (
            "non-number",
            row("2014 09 15 08 02 09.03900", "abc"),
            1,
            "column 8 (sensor 0 T-TMCJ): 'abc' is not a number",
        ),
        (
            "nan",
            row("2014 09 15 08 02 09.03900", "NaN"),
            1,
            "column 8 (sensor 0 T-TMCJ): 'NaN' is not finite",
        ),
        (
            "inf",
            format!("{ROW}{}", row("2014 09 15 08 02 09.03900", "-inf")),
            2,
            "'-inf' is not finite",
        ),
        (
            "month",
            row("2014 13 15 08 02 09.03900", "0"),
            1,
            "column 2 (month): 13 is outside 1…12",
        ),
        (
            "switch",
            ROW.replacen(" 1 ", " x ", 1),
            1,
            "column 7 (switch): 'x' is not an integer",
        ),
        (
            "backwards",
            format!("{ROW}{}", row("2014 09 15 08 02 09.01000", "0")),
            2,
            "timestamp goes back 0.014 s",
        ),
    ];
    for (what, text, line, needle) in cases {
        let e = parse_trial("f.txt", &text).unwrap_err();
        assert_eq!(e.line, Some(line), "{what}: {e}");
        assert!(e.message.contains(needle), "{what}: {e}");
        assert!(
            e.to_string().starts_with(&format!("f.txt:{line}: ")),
            "{what}: {e}"
        );
    }
    let e = parse_trial("f.txt", "\n  \n").unwrap_err();
    assert_eq!(e.to_string(), "f.txt: empty file: no frames");
    let big = " ".repeat(MAX_TEXT_BYTES + 1);
    assert!(parse_trial("f.txt", &big)
        .unwrap_err()
        .message
        .contains("limit"));
}

#[test]
fn raw_counts_are_detected_not_refused() {
    assert_eq!(
        parse_trial("a.txt", &row("2014 09 15 08 02 09.03900", "127.0"))
            .unwrap()
            .units,
        AngleUnits::RawCounts
    );
    assert_eq!(
        parse_trial("01_ex01-raw-002-grasp-su01.txt", ROW)
            .unwrap()
            .units,
        AngleUnits::RawCounts
    );
    assert_eq!(
        parse_trial("a.txt", &row("2014 09 15 08 02 09.03900", "6.9"))
            .unwrap()
            .units,
        AngleUnits::Radians
    );
}

/// Builds a trial text from timestamps (seconds of the day).
fn trial_at(times: &[f64]) -> String {
    times
        .iter()
        .map(|&t| {
            let (h, m, s) = ((t / 3600.0) as u32, (t / 60.0) as u32 % 60, t % 60.0);
            row(&format!("2014 09 15 {h:02} {m:02} {s:08.5}"), "0")
        })
        .collect()
}

#[test]
fn precise_clock_counts_each_missing_sample() {
    // 60 Hz, exact stamps, samples 100, 200, 201, 300-302 removed: 6 dropped.
    let times: Vec<f64> = (0..600)
        .filter(|i| ![100, 200, 201, 300, 301, 302].contains(i))
        .map(|i| 30_000.0 + i as f64 / 60.0)
        .collect();
    let t = parse_trial("a.txt", &trial_at(&times)).unwrap();
    assert_eq!(t.dropped_samples, 6);
    assert!((t.rate_hz - 60.0).abs() < 0.01, "{}", t.rate_hz);
}

#[test]
fn coarse_clock_quantisation_is_not_a_drop() {
    // 60 Hz stamped by a 15.625 ms clock (as the real files): steps of 15/16 and 31/32 ms.
    let tick = 0.015625;
    let stamp = |i: usize| 30_000.0 + ((i as f64 / 60.0) / tick).floor() * tick;
    let all: Vec<f64> = (0..900).map(stamp).collect();
    let t = parse_trial("a.txt", &trial_at(&all)).unwrap();
    assert_eq!(t.dropped_samples, 0);
    assert!((t.rate_hz - 60.0).abs() < 0.1, "{}", t.rate_hz);
    // Three consecutive samples lost: the gap is ≥ 4 periods minus a tick, so at least
    // two are counted and never more than were lost.
    let gappy: Vec<f64> = (0..900)
        .filter(|i| !(400..403).contains(i))
        .map(stamp)
        .collect();
    let t = parse_trial("a.txt", &trial_at(&gappy)).unwrap();
    assert!(
        (2..=3).contains(&t.dropped_samples),
        "{}",
        t.dropped_samples
    );
}

#[test]
fn single_frame_and_repeated_stamps_have_no_rate() {
    let t = parse_trial("a.txt", ROW).unwrap();
    assert_eq!(
        (t.rate_hz, t.dropped_samples, t.duration_s()),
        (0.0, 0, 0.0)
    );
    let t = parse_trial("a.txt", &format!("{ROW}{ROW}")).unwrap();
    assert_eq!(t.rate_hz, 0.0);
}

#[test]
fn file_names_give_metadata() {
    let m = parse_file_name("some/dir/r_01_11_ex03-rad-004-grasp-su04.txt");
    assert_eq!(m.setup, Setup::Controlled);
    assert_eq!(
        (m.object_id, m.object_name.as_deref()),
        (Some(1), Some("ball"))
    );
    assert_eq!(
        (m.grasp_id, m.grasp_name.as_deref()),
        (Some(11), Some("power sphere"))
    );
    assert_eq!((m.subject, m.trial), (Some(4), Some(4)));
    let m = parse_file_name("02_i_r_ex02-rad-021-grasp-su01.txt");
    assert_eq!(m.setup, Setup::SingleAction);
    assert_eq!(
        (m.action, m.hand),
        (Some(Ex02Action::Interaction), Some(Hand::Right))
    );
    assert_eq!(
        (m.object_name.as_deref(), m.trial, m.subject),
        (Some("pen"), Some(21), Some(1))
    );
    let m = parse_file_name("C:\\db\\03_f_l_ex02-raw-010-grasp-su01.txt");
    assert_eq!(
        (m.action, m.hand),
        (Some(Ex02Action::CloseTightly), Some(Hand::Left))
    );
    let m = parse_file_name("10_ex01-rad-003-grasp-su04.txt");
    assert_eq!(
        (m.setup, m.object_name.as_deref(), m.grasp_id),
        (Setup::Uncontrolled, Some("bottle crate"), None)
    );
    let m = parse_file_name("00_calib-rad-su01.txt");
    assert_eq!(
        (m.setup, m.object_id, m.subject, m.trial),
        (Setup::Calibration, None, Some(1), None)
    );
    let m = parse_file_name("12_14_ex03-2-rad-047-grasp-su04.txt");
    assert_eq!(
        (m.object_id, m.grasp_name.as_deref(), m.trial),
        (Some(16), Some("tripod"), Some(47))
    );
    for name in [
        "",
        "trial.txt",
        "ex04-rad-1",
        "01_ex03-rad-004-grasp-su04.txt",
        "xx_ex01-rad-1-su1.txt",
        "_",
        "__ex",
    ] {
        assert_eq!(parse_file_name(name), TrialMeta::default(), "{name}");
    }
    assert_eq!(FEIX_GRASP_NAMES[32], "inferior pincer");
    assert_eq!(
        parse_file_name("99_40_ex03-rad-1-grasp-su1").grasp_name,
        None
    );
}

const ANNOT: &str = "# interval   annotation\n   1   24    .rest\n  25   81    reach-overopen-closing\n  82  164    .grasp\n 165  233    retract-opening\n 234  282    .rest\n";

#[test]
fn annotation_reads_half_open_and_writes_back_exactly() {
    let a = parse_annotation("a_annot.txt", ANNOT, Some(282)).unwrap();
    let spans: Vec<(usize, usize, bool)> = a
        .intervals
        .iter()
        .map(|i| (i.start_frame, i.end_frame, i.is_segment()))
        .collect();
    assert_eq!(
        spans,
        vec![
            (0, 24, true),
            (24, 81, false),
            (81, 164, true),
            (164, 233, false),
            (233, 282, true)
        ]
    );
    assert_eq!(write_annotation(&a), ANNOT);
    // Gaps are allowed; CRLF and blank lines are fine.
    let gappy = parse_annotation("a", "1 10 .rest\r\n\r\n20 30 .grasp\r\n", None).unwrap();
    assert_eq!(gappy.intervals[1].start_frame, 19);
    assert_eq!(annotation_file_name("dir/x.txt"), "dir/x_annot.txt");
}

#[test]
fn annotation_errors() {
    let cases = [
        (
            "# c\n1 24 .rest\n20 30 .grasp\n",
            Some(3),
            "interval 20–30 overlaps 1–24 on line 2",
        ),
        (
            "1 24 .rest\n25 300 .grasp\n",
            Some(2),
            "interval 25–300 ends beyond the trial's 282 frames",
        ),
        (
            "30 20 .rest\n",
            Some(1),
            "interval 30–20 is reversed (start > end)",
        ),
        (
            "0 20 .rest\n",
            Some(1),
            "start frame 0: annotation frames are 1-based",
        ),
        (
            "1 x .rest\n",
            Some(1),
            "end frame 'x' is not a whole number",
        ),
        (
            "1 -3 .rest\n",
            Some(1),
            "end frame '-3' is not a whole number",
        ),
        (
            "1 20\n",
            Some(1),
            "expected 'start end label', found 2 fields",
        ),
        (
            "30 40 .rest\n1 20 .grasp\n",
            Some(2),
            "starts before 30–40 on line 1 (list intervals in order)",
        ),
        ("# only comments\n", None, "empty annotation"),
    ];
    for (text, line, needle) in cases {
        let e = parse_annotation("a_annot.txt", text, Some(282)).unwrap_err();
        assert_eq!(e.line, line, "{text:?}: {e}");
        assert!(e.message.contains(needle), "{text:?}: {e}");
    }
}

#[test]
fn trial_write_parse_round_trip_on_generated_values() {
    let mut rng = Rng(7);
    let mut text = String::new();
    for i in 0..50 {
        let t = 9.0 + i as f64 * 0.016;
        text.push_str(&format!("2014 09 15 08 02 {t:08.5} {}", i % 2));
        for _ in 0..N_SENSORS {
            let v = (rng.below(400_001) as f64 - 200_000.0) / 100_000.0;
            text.push_str(&format!(" {v:8.5}"));
        }
        text.push_str(" \n");
    }
    let t = parse_trial("gen.txt", &text).unwrap();
    let again = parse_trial("gen.txt", &write_trial(&t)).unwrap();
    assert_eq!(again, t);
    assert_eq!(write_trial(&again), text);
    // A generated trial without a recording start gets the default date.
    let mut bare = t.clone();
    bare.meta.recorded_at = None;
    assert!(write_trial(&bare).starts_with("2014 01 01 00 00 00.00000 0 "));
    assert_eq!(
        parse_trial("gen.txt", &write_trial(&bare))
            .unwrap()
            .angles_rad,
        t.angles_rad
    );
}

#[test]
fn no_panic_on_random_and_mutated_input() {
    let base = format!(
        "{ROW}{}{}",
        row("2014 09 15 08 02 09.03900", "1e3"),
        row("2014 09 15 08 02 09.07100", "-0.5")
    );
    let alphabet = b" \t\n\r-+.0123456789eE#naifx_";
    let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
    for _ in 0..3000 {
        let mut bytes = if rng.below(4) == 0 {
            Vec::new()
        } else {
            base.clone().into_bytes()
        };
        for _ in 0..rng.below(12) {
            let at = rng.below(bytes.len() + 1);
            match rng.below(3) {
                0 if at < bytes.len() => {
                    bytes.remove(at);
                }
                1 => bytes.insert(at, alphabet[rng.below(alphabet.len())]),
                _ if at < bytes.len() => bytes[at] = alphabet[rng.below(alphabet.len())],
                _ => bytes.push(b'\n'),
            }
        }
        let text = String::from_utf8_lossy(&bytes);
        if let Ok(t) = parse_trial("m.txt", &text) {
            assert_eq!(t.angles_rad.len(), t.n_frames() * N_SENSORS);
            let _ = write_trial(&t);
        }
        let n = rng.below(400);
        if let Ok(a) = parse_annotation("m_annot.txt", &text, Some(n)) {
            assert!(a
                .intervals
                .iter()
                .all(|i| i.start_frame < i.end_frame && i.end_frame <= n));
        }
        let _ = parse_annotation("m_annot.txt", &ANNOT[..rng.below(ANNOT.len())], None);
        let _ = parse_file_name(&text);
    }
}
