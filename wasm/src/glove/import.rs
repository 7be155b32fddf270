//! Opening a recording file of any supported kind as trials (docs/formats.md, "Other
//! recordings"): GraspDB14 text, MATLAB files (NinaPro sessions and other layouts) and
//! CSV/TSV logs. The one entry point both faces use ([`import_recording`]: the command
//! line's loader and the browser's `import_recording`), so they cannot disagree.
//!
//! It sits in the glove layer because raw counts become angles here, through the
//! calibration module ([`super::calibration::Calibration`]); the readers themselves are in
//! `io::mat` and `io::recording`.
//!
//! **NinaPro's calibration** ([`ninapro_calibration`]): `angle = gain · count + offset` with
//! a default CyberGlove II gain table ([`NINAPRO_GAIN_RAD_PER_COUNT`]: 0.0155 rad/count for
//! the thumb and finger MCP/PIP flexions — thumb positive, fingers negative so flexion comes
//! out negative —, 0.008 for DIPs and abductions, 0.0079 for the palm arch, −0.0152 for the
//! wrist) and per-sensor offsets that put the subject's median count over the labelled rest
//! frames (`restimulus == 0`) at a GraspDB14-like rest pose ([`NINAPRO_REST_POSE_RAD`]).
//! These reproduce the converted trials shipped with the NinaPro data (to rounding). I-AA,
//! which no CyberGlove measures, is 0. Both tables are shown (`handseg info`, the browser's
//! import dialog) and can be replaced: a given [`ImportOptions::calibration`] is used as is.
use super::calibration::Calibration;
use super::Protocol;
use crate::io::graspdb14::{parse_trial, Annotation, ParseError, Trial, N_SENSORS};
use crate::io::mat::{looks_like_mat, parse_mat};
use crate::io::recording::mat_layout::{read_mat_layout, MatLayout};
use crate::io::recording::ninapro::{is_ninapro, movement_name, read_ninapro, repetition_windows};
use crate::io::recording::table::read_table;
use crate::io::recording::{Mapping, Recording, SourceFormat, Units};
use serde::{Deserialize, Serialize};

/// NinaPro's default gains, rad per count, in GraspDB14 column order (module docs; 0 for
/// I-AA, column 7, which the glove lacks).
pub const NINAPRO_GAIN_RAD_PER_COUNT: [f64; N_SENSORS] = [
    0.0155, 0.0155, 0.0155, 0.008, -0.0155, -0.0155, -0.008, 0.0, -0.0155, -0.0155, -0.008, -0.008, -0.0155, -0.0155, -0.008, -0.008,
    -0.0155, -0.0155, -0.008, -0.008, 0.0079, -0.0152, -0.0152,
];

/// The rest pose (rad) NinaPro's median rest counts are put at, GraspDB14 column order.
pub const NINAPRO_REST_POSE_RAD: [f64; N_SENSORS] = [
    -0.811, 0.419, -0.118, -0.648, -0.118, -0.406, -0.016, 0.0, -0.04, -0.307, -0.022, -0.04, -0.087, -0.409, -0.016, -0.094, 0.027,
    -0.303, -0.022, -0.153, -0.194, -0.331, 0.13,
];

/// How to open a recording (every field optional; see the readers for what is guessed).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ImportOptions {
    /// MATLAB layout choices (variable, time variable, cell, mapping).
    #[serde(default)]
    pub layout: MatLayout,
    /// CSV/TSV column mapping (`None`: the header's own names).
    #[serde(default)]
    pub mapping: Option<Mapping>,
    /// The rate, Hz, for files without times (it wins over a time column).
    #[serde(default)]
    pub rate_hz: Option<f64>,
    /// NinaPro: one trial per movement repetition instead of one per session.
    #[serde(default)]
    pub split_repetitions: bool,
    /// NinaPro split: seconds of rest kept before and after each repetition.
    #[serde(default = "default_pad")]
    pub rest_pad_s: f64,
    /// The calibration for raw counts (`None`: NinaPro's, or the CyberGlove default).
    #[serde(default)]
    pub calibration: Option<Calibration>,
}

fn default_pad() -> f64 {
    1.0
}

impl Default for ImportOptions {
    fn default() -> ImportOptions {
        ImportOptions { layout: MatLayout::default(), mapping: None, rate_hz: None, split_repetitions: false, rest_pad_s: default_pad(), calibration: None }
    }
}

/// One trial of an imported file.
#[derive(Debug, Clone, PartialEq)]
pub struct ImportedTrial {
    /// The trial (angles in radians).
    pub trial: Trial,
    /// The labels the file carries, as an annotation (NinaPro).
    pub annotation: Option<Annotation>,
    /// Where it came from.
    pub format: SourceFormat,
    /// What in the file it is (variable, cell, columns).
    pub detail: String,
    /// Clock restarts joined (a time vector that went back).
    pub clock_restarts: usize,
}

/// What a file gave.
#[derive(Debug, Clone, PartialEq)]
pub struct Import {
    /// The trials, in file order.
    pub trials: Vec<ImportedTrial>,
    /// The calibration raw counts went through, if any.
    pub calibration: Option<Calibration>,
}

/// The recording's kind from its name and first bytes: MAT, CSV/TSV text or GraspDB14 text.
pub fn source_format(name: &str, bytes: &[u8]) -> SourceFormat {
    let lower = name.to_ascii_lowercase();
    if looks_like_mat(bytes) || lower.ends_with(".mat") {
        SourceFormat::Mat
    } else if lower.ends_with(".tsv") {
        SourceFormat::Tsv
    } else if lower.ends_with(".csv") {
        SourceFormat::Csv
    } else {
        SourceFormat::Graspdb14
    }
}

/// The CyberGlove II calibration for NinaPro (module docs) from a session's counts
/// (frame-major `n × 23`) and labels: offsets from the median count of the rest frames (of
/// every frame when none is labelled rest).
pub fn ninapro_calibration(counts: &[f64], movement: &[u32]) -> Calibration {
    let mut cal = Calibration::default_for(Protocol::Cyber8 { sensors: 22, status_byte: false });
    cal.glove = "CyberGlove II (NinaPro default gains)".into();
    cal.gain_rad_per_count = NINAPRO_GAIN_RAD_PER_COUNT;
    cal.estimate_dip = false;
    cal.derive_index_abduction = false;
    cal.missing_rad = [0.0; N_SENSORS];
    let n = movement.len();
    let any_rest = movement.contains(&0);
    let mut column = Vec::with_capacity(n);
    for c in 0..N_SENSORS {
        column.clear();
        column.extend((0..n).filter(|&i| !any_rest || movement[i] == 0).map(|i| counts[i * N_SENSORS + c]).filter(|v| v.is_finite()));
        let median = median(&mut column).unwrap_or(0.0);
        cal.offset_rad[c] = NINAPRO_REST_POSE_RAD[c] - cal.gain_rad_per_count[c] * median;
    }
    cal
}

fn median(v: &mut [f64]) -> Option<f64> {
    if v.is_empty() {
        return None;
    }
    v.sort_by(f64::total_cmp);
    let n = v.len();
    Some(if n % 2 == 1 { v[n / 2] } else { 0.5 * (v[n / 2 - 1] + v[n / 2]) })
}

/// `recording`'s counts turned into radians through `cal` (rounded to GraspDB14's 5
/// decimals, the fill rules of [`Calibration::angles_rad`]).
pub fn calibrate(recording: &mut Recording, cal: &Calibration) {
    let mut raw = [0.0; N_SENSORS];
    for frame in recording.values.chunks_exact_mut(N_SENSORS) {
        raw.copy_from_slice(frame);
        frame.copy_from_slice(&cal.angles_rad(&raw));
    }
    recording.units = Units::Radians;
}

fn imported(r: Recording) -> ImportedTrial {
    let (annotation, format, detail, clock_restarts) = (r.annotation.clone(), r.format, r.detail.clone(), r.clock_restarts);
    ImportedTrial { trial: r.into_trial(), annotation, format, detail, clock_restarts }
}

fn check_calibration(name: &str, cal: &Calibration) -> Result<(), ParseError> {
    cal.check().map_err(|e| ParseError { file: name.to_string(), line: None, message: format!("calibration: {e}") })
}

/// Opens the file `name` (its bytes) as trials (module docs). Errors are the readers':
/// `file: variable: problem` or `file:line: problem`; nothing is returned half-read.
pub fn import_recording(name: &str, bytes: &[u8], options: &ImportOptions) -> Result<Import, ParseError> {
    import_recording_with(name, bytes, &[], options)
}

/// True when MAT file `other` may hold the times of `name`: the same file name but for its
/// first `_`-separated word (`X_R2G_raw.mat` and `t_R2G_raw.mat`, how exports that keep
/// data and times in two files name them).
pub fn is_companion(name: &str, other: &str) -> bool {
    let base = |n: &str| n.rsplit(['/', '\\']).next().unwrap_or(n).to_string();
    let (a, b) = (base(name), base(other));
    let rest = |n: &str| n.split_once('_').map(|(_, r)| r.to_ascii_lowercase());
    a != b && b.to_ascii_lowercase().ends_with(".mat") && rest(&a).is_some() && rest(&a) == rest(&b)
}

/// [`import_recording`] with companion MAT files (name, bytes) whose variables may hold the
/// times of a MATLAB layout (see [`is_companion`]): their variables join the file's where
/// the names are new.
pub fn import_recording_with(name: &str, bytes: &[u8], companions: &[(&str, &[u8])], options: &ImportOptions) -> Result<Import, ParseError> {
    let fail = |message: String| ParseError { file: name.to_string(), line: None, message };
    let format = source_format(name, bytes);
    if format == SourceFormat::Mat {
        let mut file = parse_mat(name, bytes)?;
        if !is_ninapro(&file) {
            for (other, other_bytes) in companions {
                for v in parse_mat(other, other_bytes)?.variables {
                    if file.get(&v.name).is_none() {
                        file.variables.push(v);
                    }
                }
            }
        }
        if is_ninapro(&file) && options.layout.variable.is_none() {
            let session = read_ninapro(name, &file, options.rate_hz)?;
            let cal = match &options.calibration {
                Some(c) => c.clone(),
                None => ninapro_calibration(&session.recording.values, &session.movement),
            };
            check_calibration(name, &cal)?;
            let mut rec = session.recording;
            calibrate(&mut rec, &cal);
            let trials = if options.split_repetitions {
                if !(options.rest_pad_s.is_finite() && options.rest_pad_s >= 0.0) {
                    return Err(fail(format!("rest padding {} s is not a number ≥ 0", options.rest_pad_s)));
                }
                let rate = rec.time_s.get(1).map_or(100.0, |t| 1.0 / t.max(1e-9));
                let pad = (options.rest_pad_s * rate).round() as usize;
                let stem = name.strip_suffix(".mat").unwrap_or(name);
                let windows = repetition_windows(&session.movement, &session.repetition, pad);
                if windows.is_empty() {
                    return Err(fail("restimulus: no movement is labelled, so there is no repetition to split at".into()));
                }
                windows
                    .iter()
                    .map(|w| {
                        let trial_name = format!("{stem}_m{:02}_r{:02}.mat", w.movement, w.repetition);
                        let mut part = rec.window(&trial_name, w.start, w.end);
                        part.detail = format!("{}, {} repetition {}", part.detail, movement_name(session.exercise, w.movement), w.repetition);
                        imported(part)
                    })
                    .collect()
            } else {
                vec![imported(rec)]
            };
            return Ok(Import { trials, calibration: Some(cal) });
        }
        let mut layout = options.layout.clone();
        if layout.rate_hz.is_none() {
            layout.rate_hz = options.rate_hz;
        }
        if layout.mapping.is_none() {
            layout.mapping = options.mapping.clone();
        }
        let recordings = read_mat_layout(name, &file, &layout)?;
        return finish(name, recordings, options);
    }
    let text = std::str::from_utf8(bytes).map_err(|e| fail(format!("not text (byte {} is not UTF-8) and not a MAT file", e.valid_up_to())))?;
    if format == SourceFormat::Graspdb14 {
        let trial = parse_trial(name, text)?;
        return Ok(Import {
            trials: vec![ImportedTrial { trial, annotation: None, format, detail: "GraspDB14 text".into(), clock_restarts: 0 }],
            calibration: None,
        });
    }
    let recording = read_table(name, text, options.mapping.as_ref(), options.rate_hz)?;
    finish(name, vec![recording], options)
}

/// Calibrates recordings in counts (the given calibration, else the CyberGlove default).
fn finish(name: &str, mut recordings: Vec<Recording>, options: &ImportOptions) -> Result<Import, ParseError> {
    let mut used = None;
    if recordings.iter().any(|r| r.units == Units::Counts) {
        let cal = options.calibration.clone().unwrap_or_else(|| Calibration::default_for(Protocol::Cyber8 { sensors: 22, status_byte: false }));
        check_calibration(name, &cal)?;
        for r in recordings.iter_mut().filter(|r| r.units == Units::Counts) {
            calibrate(r, &cal);
        }
        used = Some(cal);
    }
    Ok(Import { trials: recordings.into_iter().map(imported).collect(), calibration: used })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fixture(name: &str) -> Vec<u8> {
        let p = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../tests/fixtures/recordings").join(name);
        std::fs::read(p).unwrap()
    }

    #[test]
    fn a_ninapro_session_opens_as_one_labelled_trial_in_radians() {
        let r = import_recording("ninapro-small.mat", &fixture("ninapro-small.mat"), &ImportOptions::default()).unwrap();
        assert_eq!(r.trials.len(), 1);
        let t = &r.trials[0];
        assert_eq!(t.format, SourceFormat::Ninapro);
        assert_eq!(t.trial.n_frames(), 900);
        assert!((t.trial.rate_hz - 100.0).abs() < 1e-9, "{}", t.trial.rate_hz);
        let a = t.annotation.as_ref().unwrap();
        let labels: Vec<&str> = a.intervals.iter().map(|i| i.label.as_str()).collect();
        assert_eq!(labels, [".rest", "move-index-flexion-r01", ".rest", "move-index-flexion-r02", ".rest", "move-middle-flexion-r01", ".rest"]);
        assert_eq!(a.intervals[1].start_frame, 160);
        // At rest the calibrated angles sit at the rest pose; I-AA is 0.
        let f0 = t.trial.frame(0);
        assert!(f0.iter().zip(NINAPRO_REST_POSE_RAD).all(|(v, p)| (v - p).abs() < 0.02), "{f0:?}");
        assert_eq!(f0[7], 0.0);
        // Index flexion bends the index MCP negative (flexion negative).
        let peak = t.trial.frame(225)[4];
        assert!(peak < NINAPRO_REST_POSE_RAD[4] - 1.0, "{peak}");
        let cal = r.calibration.unwrap();
        assert_eq!(cal.gain_rad_per_count[4], -0.0155);
    }

    #[test]
    fn a_ninapro_session_splits_into_repetitions_with_rest_around() {
        let o = ImportOptions { split_repetitions: true, rest_pad_s: 0.5, ..ImportOptions::default() };
        let r = import_recording("ninapro-small.mat", &fixture("ninapro-small.mat"), &o).unwrap();
        let names: Vec<&str> = r.trials.iter().map(|t| t.trial.name.as_str()).collect();
        assert_eq!(names, ["ninapro-small_m01_r01.mat", "ninapro-small_m01_r02.mat", "ninapro-small_m03_r01.mat"]);
        let first = &r.trials[0];
        assert_eq!(first.trial.n_frames(), 130 + 2 * 50);
        let labels: Vec<(usize, usize, &str)> = first.annotation.as_ref().unwrap().intervals.iter().map(|i| (i.start_frame, i.end_frame, i.label.as_str())).collect();
        assert_eq!(labels, [(0, 50, ".rest"), (50, 180, "move-index-flexion-r01"), (180, 230, ".rest")]);
        assert_eq!(first.trial.time_s[0], 0.0);
    }

    #[test]
    fn bad_ninapro_files_are_refused_whole() {
        let e = import_recording("x.mat", &fixture("ninapro-short-labels.mat"), &ImportOptions::default()).unwrap_err().to_string();
        assert_eq!(e, "x.mat: restimulus: 899 labels for the 900 frames of glove (the labels must cover every frame)");
        let e = import_recording("t.mat", &fixture("truncated.mat"), &ImportOptions::default()).unwrap_err().to_string();
        assert!(e.starts_with("t.mat: ") && e.contains("truncated"), "{e}");
        let e = import_recording("v.mat", &fixture("v73.mat"), &ImportOptions::default()).unwrap_err().to_string();
        assert!(e.contains("MAT v7.3") && e.contains("save(f, '-v7')"), "{e}");
    }
}
