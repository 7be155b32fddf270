//! Seeded mutation fuzzing of every parser and importer (docs/formats.md, "Limits"): GraspDB14 trials and
//! `_annot.txt` files, annotation JSON, CSV and ELAN `.eaf`, `.xmlskel` skeletons, the
//! three glove byte framings, calibration JSON and tables, peer-score JSON lines, and
//! recordings (MATLAB files and CSV logs through `glove::import`).
//!
//! Deterministic and dependency-free: a [`Seed`] (a real, demo, generated or corpus file)
//! is mutated by a seeded mutator — bit flips, byte and token inserts (huge numbers, NaN,
//! BOMs, right-to-left marks, NULs, CDATA, entities), deletions, duplications, truncation,
//! splices with other seeds, repeated lines and deep nesting — and handed to its
//! [`Target`]. Each input must end in either acceptance (with the target's properties:
//! lengths agree, write → read round trips, finite output) or an error that names the
//! file and, when given, a line inside the input (`file:line: problem`). A panic or a
//! property violation is a [`Failure`]. Inputs are capped at [`MAX_INPUT_BYTES`] so each
//! one takes bounded time; the caller passes a clock and the slowest input is reported.
//!
//! `cargo test` runs a short campaign and replays `tests/fuzz-corpus/`; the command line
//! runs long ones (`handseg fuzz --iterations N`).

use std::panic::{catch_unwind, AssertUnwindSafe};

use crate::evaluation::scoreboard;
use crate::glove::{self, calibration::Calibration, Protocol};
use crate::io::annotation_io::{self, AnnotationSet, Format, TrialAnnotations};
use crate::io::graspdb14::{self, ParseError, N_SENSORS};
use crate::kinematics::hand_model::{HandModel, WristMode, DEFAULT_REST_MM, JOINT_NAMES, N_JOINTS, PARENTS};
use crate::synth::{self, rng::Rng};

/// Largest mutated input, bytes: keeps every parse well under a second.
pub const MAX_INPUT_BYTES: usize = 256 * 1024;

/// Lines of a generated trial kept as its seed (about 45 kB; long enough for rates,
/// gaps and every column).
const SEED_TRIAL_LINES: usize = 200;

/// One parser or importer under test.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Target {
    /// `graspdb14::parse_trial` (and `write_trial` round trip).
    Trial,
    /// `graspdb14::parse_annotation` (and `write_annotation` round trip).
    Annotation,
    /// `annotation_io::import` of `handseg-annotations/1` JSON.
    AnnotationJson,
    /// `annotation_io::import` of segments CSV.
    AnnotationCsv,
    /// `annotation_io::import` of ELAN `.eaf`.
    AnnotationEaf,
    /// `HandModel::from_xmlskel`.
    Xmlskel,
    /// CyberGlove 8-bit framing, 18 sensors, no status byte.
    Cyber8,
    /// CyberGlove 8-bit framing, 22 sensors and the status byte.
    Cyber8Status,
    /// CyberGlove III 16-bit framing.
    Cyber16,
    /// OpenGloves ASCII lines.
    OpenGloves,
    /// `Calibration::from_json`.
    CalibrationJson,
    /// `Calibration::with_table_csv`.
    CalibrationCsv,
    /// `scoreboard::score_jsonl` (and `markdown`).
    ScoresJsonl,
    /// `glove::import::import_recording` of a MATLAB file (`io::mat`, NinaPro and other layouts).
    Mat,
    /// `glove::import::import_recording` of a CSV recording (`io::recording::table`).
    RecordingCsv,
}

/// Every target, in report order.
pub const TARGETS: [Target; 15] = [
    Target::Trial,
    Target::Annotation,
    Target::AnnotationJson,
    Target::AnnotationCsv,
    Target::AnnotationEaf,
    Target::Xmlskel,
    Target::Cyber8,
    Target::Cyber8Status,
    Target::Cyber16,
    Target::OpenGloves,
    Target::CalibrationJson,
    Target::CalibrationCsv,
    Target::ScoresJsonl,
    Target::Mat,
    Target::RecordingCsv,
];

/// What a target made of one input.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Outcome {
    /// Read, and the target's properties hold.
    Accepted,
    /// Refused with this (well-formed) error message.
    Rejected(String),
}

impl Target {
    /// The name used on the command line and as the corpus folder.
    pub fn name(self) -> &'static str {
        match self {
            Target::Trial => "trial",
            Target::Annotation => "annotation",
            Target::AnnotationJson => "annotation-json",
            Target::AnnotationCsv => "annotation-csv",
            Target::AnnotationEaf => "annotation-eaf",
            Target::Xmlskel => "xmlskel",
            Target::Cyber8 => "cyber8",
            Target::Cyber8Status => "cyber8-status",
            Target::Cyber16 => "cyber16",
            Target::OpenGloves => "opengloves",
            Target::CalibrationJson => "calibration-json",
            Target::CalibrationCsv => "calibration-csv",
            Target::ScoresJsonl => "scores-jsonl",
            Target::Mat => "mat",
            Target::RecordingCsv => "recording-csv",
        }
    }

    /// The target of a name from [`Target::name`].
    pub fn parse(name: &str) -> Option<Target> {
        TARGETS.into_iter().find(|t| t.name() == name)
    }

    /// The target a data file feeds, by its name: `*_annot.txt`, `*.xmlskel`, other `*.txt`
    /// (trials; not the `00_calib` recordings, which are long), `*.eaf`, `*.json`, `*.csv`.
    pub fn of_file_name(name: &str) -> Option<Target> {
        let lower = name.to_ascii_lowercase();
        if lower.ends_with("_annot.txt") {
            Some(Target::Annotation)
        } else if lower.ends_with(".xmlskel") {
            Some(Target::Xmlskel)
        } else if lower.ends_with(".txt") && !lower.starts_with("00_calib") {
            Some(Target::Trial)
        } else if lower.ends_with(".eaf") {
            Some(Target::AnnotationEaf)
        } else if lower.ends_with(".csv") {
            Some(Target::AnnotationCsv)
        } else if lower.ends_with(".json") {
            Some(Target::AnnotationJson)
        } else if lower.ends_with(".mat") {
            Some(Target::Mat)
        } else {
            None
        }
    }

    /// The file name the parser is given (errors must name it).
    fn file_name(self) -> &'static str {
        match self {
            Target::Trial => "01_11_ex03-rad-121-grasp-su01.txt",
            Target::Annotation => "01_11_ex03-rad-121-grasp-su01_annot.txt",
            Target::AnnotationJson => "fuzz.json",
            Target::AnnotationCsv => "fuzz.csv",
            Target::AnnotationEaf => "fuzz.eaf",
            Target::Xmlskel => "fuzz.xmlskel",
            Target::CalibrationJson => "calibration.json",
            Target::CalibrationCsv => "calibration.csv",
            Target::Mat => "fuzz.mat",
            Target::RecordingCsv => "recording.csv",
            _ => "stream",
        }
    }

    fn protocol(self) -> Option<Protocol> {
        match self {
            Target::Cyber8 => Some(Protocol::Cyber8 { sensors: 18, status_byte: false }),
            Target::Cyber8Status => Some(Protocol::Cyber8 { sensors: 22, status_byte: true }),
            Target::Cyber16 => Some(Protocol::Cyber16 { multiplier: 2 }),
            Target::OpenGloves => Some(Protocol::OpenGloves { analog_max: 1023 }),
            _ => None,
        }
    }

    /// Runs the parser on `input` and checks its properties. `Err` is a property
    /// violation (a bad error message, a failed round trip, non-finite output).
    pub fn check(self, input: &[u8]) -> Result<Outcome, String> {
        if let Some(protocol) = self.protocol() {
            return check_stream(&protocol, input);
        }
        if matches!(self, Target::Mat | Target::RecordingCsv) {
            return check_recording(self.file_name(), input);
        }
        let text = String::from_utf8_lossy(input);
        let file = self.file_name();
        let n_lines = text.lines().count();
        let rejected = |e: ParseError| check_parse_error(&e, file, n_lines).map(|()| Outcome::Rejected(e.to_string()));
        match self {
            Target::Trial => match graspdb14::parse_trial(file, &text) {
                Err(e) => rejected(e),
                Ok(t) => {
                    let n = t.n_frames();
                    if t.angles_rad.len() != n * N_SENSORS || t.switch.len() != n || t.time_s.len() != n {
                        return Err(format!("{n} frames but {} angles, {} switches, {} times", t.angles_rad.len(), t.switch.len(), t.time_s.len()));
                    }
                    if !t.rate_hz.is_finite() || t.time_s.iter().chain(&t.angles_rad).any(|v| !v.is_finite()) {
                        return Err("accepted a trial with non-finite rate, times or angles".into());
                    }
                    let again = graspdb14::parse_trial(file, &graspdb14::write_trial(&t)).map_err(|e| format!("write_trial output does not read back: {e}"))?;
                    if again.n_frames() != n || again.switch != t.switch {
                        return Err(format!("round trip changed {n} frames to {}", again.n_frames()));
                    }
                    Ok(Outcome::Accepted)
                }
            },
            Target::Annotation => match graspdb14::parse_annotation(file, &text, None) {
                Err(e) => rejected(e),
                Ok(a) => {
                    let end = a.intervals.last().map_or(0, |iv| iv.end_frame);
                    if a.intervals.iter().any(|iv| iv.start_frame >= iv.end_frame) || a.intervals.windows(2).any(|w| w[0].end_frame > w[1].start_frame) {
                        return Err("accepted empty, unordered or overlapping intervals".into());
                    }
                    match graspdb14::parse_annotation(file, &text, Some(end)) {
                        Ok(b) if b == a => {}
                        other => return Err(format!("n_frames = last end changed the result: {other:?}")),
                    }
                    let again = graspdb14::parse_annotation(file, &graspdb14::write_annotation(&a), None)
                        .map_err(|e| format!("write_annotation output does not read back: {e}"))?;
                    if again != a {
                        return Err("write_annotation round trip changed the intervals".into());
                    }
                    Ok(Outcome::Accepted)
                }
            },
            Target::AnnotationJson | Target::AnnotationCsv | Target::AnnotationEaf => {
                let format = match self {
                    Target::AnnotationJson => Format::Json,
                    Target::AnnotationCsv => Format::Csv,
                    _ => Format::Eaf,
                };
                match annotation_io::import(file, &text, format, 60.0) {
                    Err(e) => rejected(e),
                    Ok(trials) => {
                        let written = annotation_io::export(&trials, format).map_err(|e| format!("accepted annotations do not export: {e}"))?;
                        let again = annotation_io::import(file, &written, format, 60.0).map_err(|e| format!("exported annotations do not import: {e}"))?;
                        let sets = |ts: &[TrialAnnotations]| ts.iter().map(|t| (t.trial.clone(), t.sets.clone())).collect::<Vec<_>>();
                        if sets(&again) != sets(&trials) {
                            return Err("export → import changed the annotation sets".into());
                        }
                        Ok(Outcome::Accepted)
                    }
                }
            }
            Target::Xmlskel => match HandModel::from_xmlskel(file, &text) {
                Err(e) => rejected(e),
                Ok(m) => {
                    let mut out = [0.0; N_JOINTS * 3];
                    m.joint_positions_mm(&[0.3; N_SENSORS], WristMode::Full, &mut out);
                    if out.iter().any(|v| !v.is_finite()) {
                        return Err("accepted a skeleton whose joint positions are not finite".into());
                    }
                    Ok(Outcome::Accepted)
                }
            },
            Target::CalibrationJson => match Calibration::from_json(file, &text) {
                Err(e) => rejected(e),
                Ok(c) => {
                    let again = Calibration::from_json(file, &c.to_json()).map_err(|e| format!("to_json output does not read back: {e}"))?;
                    if again != c {
                        return Err("calibration JSON round trip changed it".into());
                    }
                    Ok(Outcome::Accepted)
                }
            },
            Target::CalibrationCsv => {
                let base = Calibration::default_for(Protocol::Cyber8 { sensors: 18, status_byte: false });
                match base.with_table_csv(file, &text) {
                    Err(e) => rejected(e),
                    Ok(c) => c.check().map(|()| Outcome::Accepted).map_err(|e| format!("accepted a table that fails its check: {e}")),
                }
            }
            Target::ScoresJsonl => match scoreboard::score_jsonl(&text) {
                Err(e) => {
                    if e.line > n_lines.max(1) || e.message.is_empty() {
                        return Err(format!("error names line {} of {n_lines}: {e}", e.line));
                    }
                    Ok(Outcome::Rejected(e.to_string()))
                }
                Ok(scores) => {
                    // Only reference lines give no sets and an empty table: no property here
                    // beyond not panicking, and every scored trial having a reference.
                    scoreboard::markdown(&scores);
                    if let Some(s) = scores.sets.iter().find(|s| s.methods.iter().any(|m| m.per_trial.iter().any(|t| !s.reference.contains_key(&t.trial)))) {
                        return Err(format!("set '{}' scores a trial without a reference", s.set));
                    }
                    Ok(Outcome::Accepted)
                }
            },
            _ => Err("no check for this target".into()),
        }
    }
}

/// A recording (MAT or CSV): refused with a well-formed error, or read into trials whose
/// lengths agree and whose rates, times and angles are finite, with annotations inside.
fn check_recording(file: &str, input: &[u8]) -> Result<Outcome, String> {
    let n_lines = input.split(|&b| b == b'\n').count();
    match glove::import::import_recording(file, input, &glove::import::ImportOptions::default()) {
        Err(e) => check_parse_error(&e, file, n_lines).map(|()| Outcome::Rejected(e.to_string())),
        Ok(import) => {
            if import.trials.is_empty() {
                return Err("accepted a file with no trial".into());
            }
            for t in &import.trials {
                let (tr, n) = (&t.trial, t.trial.n_frames());
                if n == 0 || tr.angles_rad.len() != n * N_SENSORS || tr.switch.len() != n {
                    return Err(format!("{n} frames but {} angles, {} switches", tr.angles_rad.len(), tr.switch.len()));
                }
                if !tr.rate_hz.is_finite() || tr.time_s.iter().chain(&tr.angles_rad).any(|v| !v.is_finite()) {
                    return Err("accepted a recording with non-finite rate, times or angles".into());
                }
                if tr.time_s.windows(2).any(|w| w[1] < w[0]) {
                    return Err("accepted a recording whose times go back".into());
                }
                if let Some(a) = &t.annotation {
                    if a.intervals.iter().any(|iv| iv.start_frame >= iv.end_frame || iv.end_frame > n) {
                        return Err("the file's labels give an interval outside the trial".into());
                    }
                }
            }
            Ok(Outcome::Accepted)
        }
    }
}

/// A refusal must name the file, say something, and point at a line that exists.
fn check_parse_error(e: &ParseError, file: &str, n_lines: usize) -> Result<(), String> {
    if e.file != file {
        return Err(format!("error names file '{}', not '{file}': {e}", e.file));
    }
    if e.message.trim().is_empty() {
        return Err(format!("error without a message: {e:?}"));
    }
    if let Some(line) = e.line {
        if line == 0 || line > n_lines + 1 {
            return Err(format!("error names line {line} of an input with {n_lines} lines: {e}"));
        }
    }
    Ok(())
}

/// Glove framing: any byte soup decodes without panicking, no value is infinite, and
/// feeding the stream in pieces gives the same records and counters as all at once.
fn check_stream(protocol: &Protocol, input: &[u8]) -> Result<Outcome, String> {
    let (whole, counters) = glove::decode_all(protocol, input).map_err(|e| e.to_string())?;
    let mut d = protocol.decoder().map_err(|e| e.to_string())?;
    let mut pieces = Vec::new();
    let mut at = 0;
    let mut step = 1;
    while at < input.len() {
        let end = (at + step).min(input.len());
        d.feed(input.get(at..end).unwrap_or(&[]), &mut pieces);
        at = end;
        step = step % 13 + 1;
    }
    d.finish();
    let same = |a: &f64, b: &f64| a == b || (a.is_nan() && b.is_nan());
    let equal = whole.len() == pieces.len()
        && whole.iter().zip(&pieces).all(|(r, s)| {
            r.status == s.status && r.raw.len() == s.raw.len() && r.raw.iter().zip(&s.raw).all(|(x, y)| same(x, y)) && r.columns.iter().zip(&s.columns).all(|(x, y)| same(x, y))
        });
    if !equal || d.counters() != counters {
        return Err(format!("{} records in one piece, {} in pieces", whole.len(), pieces.len()));
    }
    // NaN marks an absent channel (GloveRecord docs); an infinity never is a count.
    if whole.iter().any(|r| r.raw.iter().chain(&r.columns).any(|v| v.is_infinite())) {
        return Err("a decoded record holds an infinite value".into());
    }
    if counters.good != whole.len() as u64 {
        return Err(format!("{} records returned, {} counted good", whole.len(), counters.good));
    }
    // Damage must be counted: an input the decoder had to skip bytes of is a refusal.
    Ok(if counters.bad > 0 || counters.discarded_bytes > 0 || whole.is_empty() {
        Outcome::Rejected(format!("{counters:?}"))
    } else {
        Outcome::Accepted
    })
}

/// A starting input for a target.
#[derive(Clone, Debug)]
pub struct Seed {
    /// The target it feeds.
    pub target: Target,
    /// Where it came from (a file path or `generated:…`).
    pub origin: String,
    /// The bytes.
    pub bytes: Vec<u8>,
}

/// A `.xmlskel` text of the default skeleton (nested `<joint>` elements).
fn default_xmlskel() -> String {
    fn joint(j: usize, out: &mut String) {
        let p = DEFAULT_REST_MM[j];
        out.push_str(&format!("<joint><name>{}</name><position>{} {} {}</position>\n", JOINT_NAMES[j], p[0], p[1], p[2]));
        for c in (0..N_JOINTS).filter(|&c| PARENTS[c] == Some(j)) {
            joint(c, out);
        }
        out.push_str("</joint>\n");
    }
    let mut s = String::from("<skeleton><units><length>mm</length></units>\n");
    joint(0, &mut s);
    s.push_str("</skeleton>\n");
    s
}

/// Seeds built in memory: a generated trial (first `SEED_TRIAL_LINES` lines) and its
/// annotation in all four formats, the default skeleton, the trial as each glove's byte
/// stream, calibrations and a peer-score file.
pub fn builtin_seeds() -> Vec<Seed> {
    let mut seeds = Vec::new();
    let mut add = |target: Target, origin: &str, bytes: Vec<u8>| seeds.push(Seed { target, origin: format!("generated:{origin}"), bytes });
    let plan = synth::demo_plan(7);
    if let Some(s) = synth::generate_trial(&plan, 0) {
        let short: String = s.trial_text.lines().take(SEED_TRIAL_LINES).flat_map(|l| [l, "\n"]).collect();
        add(Target::Trial, "trial", short.clone().into_bytes());
        add(Target::Annotation, "annotation", s.annotation_text().into_bytes());
        let ta = TrialAnnotations {
            trial: s.trial.name.trim_end_matches(".txt").to_string(),
            rate_hz: s.trial.rate_hz,
            n_frames: Some(s.trial.n_frames()),
            sets: vec![
                AnnotationSet { annotator: "reference".into(), annotation: s.annotation.clone() },
                AnnotationSet { annotator: "Zoë <b>&amp;</b>".into(), annotation: s.annotation.clone() },
            ],
        };
        for (target, format) in [(Target::AnnotationJson, Format::Json), (Target::AnnotationCsv, Format::Csv), (Target::AnnotationEaf, Format::Eaf)] {
            if let Ok(text) = annotation_io::export(std::slice::from_ref(&ta), format) {
                add(target, target.name(), text.into_bytes());
            }
        }
        let first: String = s.trial_text.lines().take(40).flat_map(|l| [l, "\n"]).collect();
        if let Ok(t) = graspdb14::parse_trial(&s.trial.name, &first) {
            for target in TARGETS {
                if let Some(p) = target.protocol() {
                    if let Ok(bytes) = glove::simulate::trial_bytes(&t, &p, &Calibration::default_for(p)) {
                        add(target, target.name(), bytes);
                    }
                }
            }
        }
        let reference: Vec<usize> = s.truth_frames.to_vec();
        let frames = s.trial.n_frames();
        let jsonl = [
            serde_json::json!({ "meta": { "generator": "fuzz" } }),
            serde_json::json!({ "set": "synthetic", "trial": s.trial.name, "method": "reference", "frames": frames, "cuts": reference }),
            serde_json::json!({ "set": "synthetic", "trial": s.trial.name, "method": "sssm", "frames": frames, "cuts": [reference[0] + 3, reference[2]], "warm_s": 0.01 }),
            serde_json::json!({ "set": "synthetic", "trial": s.trial.name, "method": "speed", "frames": frames, "error": "too short" }),
        ]
        .iter()
        .map(|v| v.to_string() + "\n")
        .collect::<String>();
        add(Target::ScoresJsonl, "scores", jsonl.into_bytes());
    }
    add(Target::Xmlskel, "default.xmlskel", default_xmlskel().into_bytes());
    for (origin, bytes) in recording_seeds() {
        let target = if origin.ends_with(".csv") { Target::RecordingCsv } else { Target::Mat };
        add(target, origin, bytes);
    }
    let mut cal = Calibration::default_for(Protocol::Cyber8 { sensors: 18, status_byte: false });
    cal.glove = "CyberGlove \"II\" #1".into();
    cal.person = "Zoë".into();
    add(Target::CalibrationJson, "calibration", cal.to_json().into_bytes());
    add(Target::CalibrationCsv, "table", b"sensor,raw_a,angle_a_rad,raw_b,angle_b_rad\n# thumb\nT-MCPJ,40,0,200,1.2\nI-PIPJ,30,0.1,220,1.6\n7,10,0,250,1.5\n".to_vec());
    seeds
}

/// Small recordings: a NinaPro-like session (compressed), an n × 23 matrix with its times
/// (uncompressed), and a generated trial as CSV.
fn recording_seeds() -> Vec<(&'static str, Vec<u8>)> {
    use crate::io::mat::{write_mat, NumericArray};
    let n = 120;
    let mut glove = vec![0.0; n * 22];
    for c in 0..22 {
        for r in 0..n {
            glove[c * n + r] = 100.0 + ((r as f64 / 9.0).sin() * 40.0).round() * if c % 3 == 0 { 1.0 } else { 0.0 };
        }
    }
    let labels: Vec<f64> = (0..n).map(|r| if (30..70).contains(&r) { 1.0 } else { 0.0 }).collect();
    let reps: Vec<f64> = labels.iter().map(|&v| v * 2.0).collect();
    let col = |data: Vec<f64>, class: &'static str| NumericArray { class, dims: vec![n, 1], data };
    let ninapro = write_mat(
        &[
            ("glove", &NumericArray { class: "double", dims: vec![n, 22], data: glove }),
            ("restimulus", &col(labels, "uint8")),
            ("rerepetition", &col(reps, "uint8")),
        ],
        true,
    );
    let mut out = vec![("ninapro.mat", ninapro)];
    let plan = synth::demo_plan(7);
    if let Some(s) = synth::generate_trial(&plan, 1) {
        let k = s.trial.n_frames().min(80);
        let mut angles = vec![0.0; k * N_SENSORS];
        for r in 0..k {
            for c in 0..N_SENSORS {
                angles[c * k + r] = s.trial.frame(r)[c];
            }
        }
        let t = NumericArray { class: "double", dims: vec![k, 1], data: s.trial.time_s[..k].to_vec() };
        let m = write_mat(&[("angles", &NumericArray { class: "double", dims: vec![k, N_SENSORS], data: angles }), ("t", &t)], false);
        out.push(("angles.mat", m));
        let csv: String = crate::io::recording::table::write_table(&s.trial).lines().take(60).flat_map(|l| [l, "\n"]).collect();
        out.push(("trial.csv", csv.into_bytes()));
    }
    out
}

/// Tokens the mutator inserts: number edge cases, separators, markup and odd text.
const TOKENS: [&str; 34] = [
    "NaN", "inf", "-inf", "1e309", "-1", "0", "-0", "1e-320", "4294967296", "18446744073709551616",
    "99999999999999999999999999", "0x1F", "1.5.5", "\u{feff}", "é", "\u{202e}", "𝄞", "\0", "\r\n", "\n\n",
    "\t", ",,,", "  ", "<![CDATA[", "<!--", "&#0;", "&#x110000;", "&amp", "</", "{\"", "\"\\u0000\"", "\\", "#", "<img src=x onerror=alert(1)>",
];

/// Interesting single bytes.
const BYTES: [u8; 20] = [0, 0xff, 0x80, b'\n', b'\r', b'\t', b',', b' ', b'-', b'.', b'e', b'<', b'>', b'"', b'{', b'}', b'[', b'&', b';', b'S'];

/// One random edit of `data` (splicing from `other`).
fn mutate_once(rng: &mut Rng, data: &mut Vec<u8>, other: &[u8]) {
    let pos = |rng: &mut Rng, len: usize| rng.below(len + 1);
    match rng.below(12) {
        0 if !data.is_empty() => {
            let i = rng.below(data.len());
            data[i] ^= 1 << rng.below(8);
        }
        1 if !data.is_empty() => {
            let i = rng.below(data.len());
            data[i] = BYTES[rng.below(BYTES.len())];
        }
        2 => {
            let i = pos(rng, data.len());
            let t = TOKENS[rng.below(TOKENS.len())].as_bytes();
            data.splice(i..i, t.iter().copied());
        }
        3 if !data.is_empty() => {
            let i = rng.below(data.len());
            let n = rng.below((data.len() - i).min(64)) + 1;
            data.drain(i..i + n);
        }
        4 if !data.is_empty() => {
            let i = rng.below(data.len());
            let n = rng.below((data.len() - i).min(256)) + 1;
            let copy: Vec<u8> = data[i..i + n].to_vec();
            let j = pos(rng, data.len());
            data.splice(j..j, copy);
        }
        5 => {
            let i = pos(rng, data.len());
            data.truncate(i);
        }
        6 if !other.is_empty() => {
            let i = pos(rng, data.len());
            let j = rng.below(other.len());
            data.truncate(i);
            data.extend_from_slice(&other[j..]);
        }
        7 => {
            // Repeat one line many times (long files, many rows).
            let lines: Vec<usize> = std::iter::once(0).chain(data.iter().enumerate().filter(|(_, b)| **b == b'\n').map(|(i, _)| i + 1)).collect();
            let k = rng.below(lines.len());
            let start = lines[k];
            let end = lines.get(k + 1).copied().unwrap_or(data.len());
            let line: Vec<u8> = data[start..end].to_vec();
            let room = MAX_INPUT_BYTES.saturating_sub(data.len()) / line.len().max(1);
            let times = (1 + rng.below(2000)).min(room);
            let mut rep = Vec::with_capacity(line.len() * times);
            for _ in 0..times {
                rep.extend_from_slice(&line);
            }
            data.splice(end..end, rep);
        }
        8 => {
            let open: &[u8] = match rng.below(4) {
                0 => b"[",
                1 => b"{\"a\":",
                2 => b"<joint>",
                _ => b"<ANNOTATION_DOCUMENT>",
            };
            let i = pos(rng, data.len());
            let n = 1 + rng.below(3000);
            data.splice(i..i, open.iter().copied().cycle().take(open.len() * n));
        }
        9 => {
            // Replace a run of digits with a huge or negative number.
            if let Some(i) = (0..8).map(|_| rng.below(data.len().max(1))).find(|&i| data.get(i).is_some_and(u8::is_ascii_digit)) {
                let end = data[i..].iter().position(|b| !b.is_ascii_digit()).map_or(data.len(), |n| i + n);
                let t: &[u8] = [&b"18446744073709551615"[..], b"-3", b"1e308", b"340282366920938463463374607431768211456", b"4294967295"][rng.below(5)];
                data.splice(i..end, t.iter().copied());
            }
        }
        10 if data.len() > 1 => {
            // Swap two lines' worth of bytes (out-of-order rows).
            let a = rng.below(data.len());
            let b = rng.below(data.len());
            let (a, b) = (a.min(b), a.max(b));
            data[a..b].reverse();
        }
        _ => {
            let i = pos(rng, data.len());
            let n = 1 + rng.below(8);
            let junk: Vec<u8> = (0..n).map(|_| rng.next_u64() as u8).collect();
            data.splice(i..i, junk);
        }
    }
}

/// A mutation of `seed`: 1–4 edits, capped at [`MAX_INPUT_BYTES`].
pub fn mutate(rng: &mut Rng, seed: &[u8], other: &[u8]) -> Vec<u8> {
    let mut data = seed.to_vec();
    for _ in 0..1 + rng.below(4) {
        mutate_once(rng, &mut data, other);
        data.truncate(MAX_INPUT_BYTES);
    }
    data
}

/// Inputs tried and what became of them, for one target.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TargetCount {
    /// Inputs run.
    pub tried: usize,
    /// Inputs accepted with their properties holding.
    pub accepted: usize,
    /// Inputs refused with a well-formed error.
    pub rejected: usize,
    /// Longest time of one input, seconds (by the caller's clock).
    pub slowest_s: f64,
    /// Time of all inputs, seconds.
    pub total_s: f64,
}

/// An input that panicked or broke a property.
#[derive(Clone, Debug)]
pub struct Failure {
    /// The target.
    pub target: Target,
    /// The seed it was mutated from.
    pub origin: String,
    /// The input (save it into the corpus).
    pub input: Vec<u8>,
    /// The panic message or the broken property.
    pub problem: String,
}

/// Result of a campaign.
#[derive(Clone, Debug, Default)]
pub struct Report {
    /// Per target, in [`TARGETS`] order: (target, counts).
    pub counts: Vec<(Target, TargetCount)>,
    /// Panics and property violations.
    pub failures: Vec<Failure>,
}

impl Report {
    /// Inputs run over all targets.
    pub fn total(&self) -> usize {
        self.counts.iter().map(|(_, c)| c.tried).sum()
    }

    /// The slowest input over all targets, seconds.
    pub fn slowest_s(&self) -> f64 {
        self.counts.iter().map(|(_, c)| c.slowest_s).fold(0.0, f64::max)
    }

    /// One line per target: tried, accepted, rejected, slowest.
    pub fn table(&self) -> String {
        let mut s = format!("{:<18} {:>9} {:>9} {:>9} {:>11} {:>9}\n", "target", "inputs", "accepted", "rejected", "slowest ms", "mean ms");
        for (t, c) in &self.counts {
            let mean = c.total_s / c.tried.max(1) as f64;
            s.push_str(&format!("{:<18} {:>9} {:>9} {:>9} {:>11.2} {:>9.3}\n", t.name(), c.tried, c.accepted, c.rejected, c.slowest_s * 1e3, mean * 1e3));
        }
        s.push_str(&format!("{:<18} {:>9}   failures: {}\n", "total", self.total(), self.failures.len()));
        s
    }

    fn count(&mut self, target: Target) -> &mut TargetCount {
        let i = match self.counts.iter().position(|(t, _)| *t == target) {
            Some(i) => i,
            None => {
                self.counts.push((target, TargetCount::default()));
                self.counts.sort_by_key(|(t, _)| *t);
                self.counts.iter().position(|(t, _)| *t == target).unwrap_or(0)
            }
        };
        &mut self.counts[i].1
    }

    /// Runs one input, catching a panic, and records it.
    pub fn run_one(&mut self, target: Target, origin: &str, input: &[u8], clock: &dyn Fn() -> f64) {
        let t0 = clock();
        let result = catch_unwind(AssertUnwindSafe(|| target.check(input)));
        let dt = clock() - t0;
        let c = self.count(target);
        c.tried += 1;
        c.slowest_s = c.slowest_s.max(dt);
        c.total_s += dt;
        let problem = match result {
            Ok(Ok(Outcome::Accepted)) => {
                c.accepted += 1;
                return;
            }
            Ok(Ok(Outcome::Rejected(_))) => {
                c.rejected += 1;
                return;
            }
            Ok(Err(p)) => p,
            Err(panic) => format!(
                "panic: {}",
                panic.downcast_ref::<String>().cloned().or_else(|| panic.downcast_ref::<&str>().map(|s| s.to_string())).unwrap_or_default()
            ),
        };
        self.failures.push(Failure { target, origin: origin.to_string(), input: input.to_vec(), problem });
    }
}

/// Runs every seed unchanged and then `iterations` mutated inputs, targets in turn, each
/// mutated from a random seed of its target (splicing with a random other seed). Same
/// `seed`, same inputs. `clock` gives seconds (for the slowest-input figure).
pub fn campaign(seeds: &[Seed], iterations: usize, seed: u64, clock: &dyn Fn() -> f64) -> Report {
    let mut report = Report::default();
    for s in seeds {
        report.run_one(s.target, &s.origin, &s.bytes, clock);
    }
    let targets: Vec<Target> = TARGETS.into_iter().filter(|t| seeds.iter().any(|s| s.target == *t)).collect();
    if targets.is_empty() {
        return report;
    }
    let mut rng = Rng::new(seed);
    for i in 0..iterations {
        let target = targets[i % targets.len()];
        let own: Vec<&Seed> = seeds.iter().filter(|s| s.target == target).collect();
        let base = own[rng.below(own.len())];
        let other = &seeds[rng.below(seeds.len())].bytes;
        let input = mutate(&mut rng, &base.bytes, other);
        report.run_one(target, &base.origin, &input, clock);
    }
    report
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_target_has_a_seed_it_accepts() {
        let seeds = builtin_seeds();
        for t in TARGETS {
            let s = seeds.iter().find(|s| s.target == t).unwrap_or_else(|| panic!("no seed for {}", t.name()));
            assert_eq!(t.check(&s.bytes), Ok(Outcome::Accepted), "{}", t.name());
            assert_eq!(Target::parse(t.name()), Some(t));
        }
    }

    #[test]
    fn mutations_are_deterministic_and_bounded() {
        let seed = b"1 2 3\n4 5 6\n".repeat(1000);
        let a: Vec<Vec<u8>> = {
            let mut rng = Rng::new(3);
            (0..200).map(|_| mutate(&mut rng, &seed, b"xyz")).collect()
        };
        let mut rng = Rng::new(3);
        let b: Vec<Vec<u8>> = (0..200).map(|_| mutate(&mut rng, &seed, b"xyz")).collect();
        assert_eq!(a, b);
        assert!(a.iter().all(|m| m.len() <= MAX_INPUT_BYTES));
        assert!(a.iter().filter(|m| **m != seed).count() > 150, "most mutations change the input");
    }

    #[test]
    fn a_bad_error_message_is_a_failure() {
        let e = ParseError { file: "other.txt".into(), line: Some(3), message: "x".into() };
        assert!(check_parse_error(&e, "mine.txt", 5).is_err());
        let e = ParseError { file: "mine.txt".into(), line: Some(30), message: "x".into() };
        assert!(check_parse_error(&e, "mine.txt", 5).is_err());
        let e = ParseError { file: "mine.txt".into(), line: Some(5), message: "bad number".into() };
        assert!(check_parse_error(&e, "mine.txt", 5).is_ok());
    }
}
