//! NinaPro sessions (Atzori et al. 2014; docs/formats.md, "NinaPro"): a MAT v5 file with the
//! variables `glove` (n × 22 raw CyberGlove II counts), `restimulus` (n × 1, the movement
//! performed, 0 = rest), `rerepetition` (its repetition, 0 in rests) and optionally
//! `stimulus`, `repetition`, `exercise`, `subject`, `frequency`.
//!
//! - The 22 glove columns are the CyberGlove's hardware order: GraspDB14's 23 columns without
//!   column 7 (I-AA), so NinaPro 0–6 → GraspDB14 0–6 and 7–21 → 8–22; I-AA is NaN here.
//! - The rate is the file's `frequency` when it has one, else the one given, else
//!   [`NINAPRO_RATE_HZ`] (DB1's glove rate).
//! - The labels become one annotation over every frame: a run of `restimulus == 0` is
//!   `.rest` (a segment), a run of movement k is `move-<name>-rNN` (a transition: the label
//!   covers going there, holding and coming back), with the movement's name for exercise 1
//!   of DB1 ([`E1_MOVEMENTS`], else `movement-k`) and `rNN` the run's `rerepetition`.
//! - Values stay counts: `glove::import` turns them into radians with a calibration.
use super::{fail, time_axis, Recording, SourceFormat, Timing, Units};
use crate::io::graspdb14::{AnnotatedInterval, Annotation, ParseError, N_SENSORS};
use crate::io::mat::{MatFile, MatValue, NumericArray};

/// NinaPro DB1's glove rate, Hz.
pub const NINAPRO_RATE_HZ: f64 = 100.0;

/// The 12 movements of NinaPro DB1 exercise 1, numbered from 1 (the `restimulus` values).
pub const E1_MOVEMENTS: [&str; 12] = [
    "index-flexion",
    "index-extension",
    "middle-flexion",
    "middle-extension",
    "ring-flexion",
    "ring-extension",
    "little-flexion",
    "little-extension",
    "thumb-adduction",
    "thumb-abduction",
    "thumb-flexion",
    "thumb-extension",
];

/// True when the file has NinaPro's `glove` and `restimulus` variables.
pub fn is_ninapro(file: &MatFile) -> bool {
    file.get("glove").is_some() && file.get("restimulus").is_some()
}

/// A NinaPro session read from its MAT file (module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct NinaproSession {
    /// The session as a recording in counts, its labels as the annotation.
    pub recording: Recording,
    /// `restimulus` per frame.
    pub movement: Vec<u32>,
    /// `rerepetition` per frame (zeros when the file has none).
    pub repetition: Vec<u32>,
    /// The `exercise` number, if the file has one.
    pub exercise: Option<u32>,
    /// The `subject` number, if the file has one.
    pub subject: Option<u32>,
}

fn numeric<'a>(name: &str, file: &'a MatFile, var: &str) -> Result<&'a NumericArray, ParseError> {
    match file.get(var) {
        Some(MatValue::Numeric(a)) => Ok(a),
        Some(other) => Err(fail(name, format!("{var}: is {}; NinaPro's {var} is a numeric matrix", other.describe()))),
        None => Err(fail(name, format!("{var}: no such variable"))),
    }
}

fn scalar(file: &MatFile, var: &str) -> Option<f64> {
    match file.get(var) {
        Some(MatValue::Numeric(a)) if a.data.len() == 1 => a.data.first().copied().filter(|v| v.is_finite()),
        _ => None,
    }
}

/// Per-frame whole labels of the vector `var` (n × 1 or 1 × n), checked against `n` frames.
fn labels(name: &str, file: &MatFile, var: &str, n: usize) -> Result<Vec<u32>, ParseError> {
    let a = numeric(name, file, var)?;
    if !a.is_vector() {
        return Err(fail(name, format!("{var}: is {} {}; expected an n × 1 label vector", a.class, a.shape())));
    }
    if a.data.len() != n {
        return Err(fail(name, format!("{var}: {} labels for the {n} frames of glove (the labels must cover every frame)", a.data.len())));
    }
    a.data
        .iter()
        .enumerate()
        .map(|(i, &v)| {
            if v.is_finite() && v >= 0.0 && v.fract() == 0.0 && v <= f64::from(u32::MAX) {
                Ok(v as u32)
            } else {
                Err(fail(name, format!("{var}: row {}: label {v} is not a whole number ≥ 0", i + 1)))
            }
        })
        .collect()
}

/// The label of movement `k` of `exercise` (module docs).
pub fn movement_name(exercise: Option<u32>, k: u32) -> String {
    match (exercise, k) {
        (Some(1) | None, 1..=12) => E1_MOVEMENTS[k as usize - 1].to_string(),
        _ => format!("movement-{k}"),
    }
}

/// Runs of equal values: (start, end exclusive, value).
pub fn runs(values: &[u32]) -> Vec<(usize, usize, u32)> {
    let mut out: Vec<(usize, usize, u32)> = Vec::new();
    for (i, &v) in values.iter().enumerate() {
        match out.last_mut() {
            Some(last) if last.2 == v => last.1 = i + 1,
            _ => out.push((i, i + 1, v)),
        }
    }
    out
}

/// The annotation of a session's labels (module docs) over frames `[from, to)`.
pub fn label_annotation(movement: &[u32], repetition: &[u32], exercise: Option<u32>, from: usize, to: usize) -> Annotation {
    let intervals = runs(&movement[from..to])
        .into_iter()
        .map(|(a, b, v)| {
            let label = if v == 0 {
                ".rest".to_string()
            } else {
                let rep = repetition.get(from + a).copied().unwrap_or(0);
                let name = movement_name(exercise, v);
                if rep > 0 {
                    format!("move-{name}-r{rep:02}")
                } else {
                    format!("move-{name}")
                }
            };
            AnnotatedInterval { start_frame: a, end_frame: b, label }
        })
        .collect();
    Annotation { intervals }
}

/// Reads a NinaPro session (module docs); `rate_hz` overrides the default rate when the
/// file has no `frequency`.
pub fn read_ninapro(name: &str, file: &MatFile, rate_hz: Option<f64>) -> Result<NinaproSession, ParseError> {
    let glove = numeric(name, file, "glove")?;
    let (n, cols) = (glove.rows(), glove.cols());
    if glove.dims.len() != 2 || cols != 22 {
        return Err(fail(name, format!("glove: is {} {}; NinaPro's glove is n × 22 (CyberGlove II counts)", glove.class, glove.shape())));
    }
    if n == 0 {
        return Err(fail(name, "glove: has no frames"));
    }
    if n > super::MAX_FRAMES {
        return Err(fail(name, format!("glove: {n} frames; the limit is {}", super::MAX_FRAMES)));
    }
    let movement = labels(name, file, "restimulus", n)?;
    let repetition = match file.get("rerepetition") {
        Some(_) => labels(name, file, "rerepetition", n)?,
        None => vec![0; n],
    };
    for var in ["stimulus", "repetition"] {
        if file.get(var).is_some() {
            labels(name, file, var, n)?;
        }
    }
    let exercise = scalar(file, "exercise").map(|v| v as u32);
    let subject = scalar(file, "subject").map(|v| v as u32);
    let rate = scalar(file, "frequency").or(rate_hz).unwrap_or(NINAPRO_RATE_HZ);
    let mut values = vec![f64::NAN; n * N_SENSORS];
    for c in 0..22 {
        let sensor = if c < 7 { c } else { c + 1 };
        for r in 0..n {
            let v = glove.data[c * n + r];
            if !v.is_finite() {
                return Err(fail(name, format!("glove: row {}, column {}: {v} is not a number (NaN or infinite values are not imported)", r + 1, c + 1)));
            }
            values[r * N_SENSORS + sensor] = v;
        }
    }
    let (time_s, _) = time_axis(&Timing::Rate(rate), n, "the rate").map_err(|m| fail(name, m))?;
    let annotation = label_annotation(&movement, &repetition, exercise, 0, n);
    let recording = Recording {
        name: name.to_string(),
        format: SourceFormat::Ninapro,
        detail: format!(
            "NinaPro session{}{}: glove {n}×22 counts at {rate} Hz, restimulus labels",
            subject.map_or(String::new(), |s| format!(" subject {s}")),
            exercise.map_or(String::new(), |e| format!(" exercise {e}"))
        ),
        values,
        units: Units::Counts,
        time_s,
        clock_restarts: 0,
        annotation: Some(annotation),
    };
    Ok(NinaproSession { recording, movement, repetition, exercise, subject })
}

/// One repetition window of a session: frames `[start, end)`, its movement and repetition.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RepetitionWindow {
    /// First frame (0-based).
    pub start: usize,
    /// One past the last frame.
    pub end: usize,
    /// The movement (`restimulus`).
    pub movement: u32,
    /// The repetition (`rerepetition`, 0 when the file has none).
    pub repetition: u32,
}

/// One window per movement run, with up to `pad` frames of rest before and after it: never
/// more than the rest that is there, and never past the middle of the rest it shares with
/// the next or previous run, so windows do not overlap.
pub fn repetition_windows(movement: &[u32], repetition: &[u32], pad: usize) -> Vec<RepetitionWindow> {
    let all = runs(movement);
    let mut out = Vec::new();
    for (k, &(a, b, v)) in all.iter().enumerate() {
        if v == 0 {
            continue;
        }
        let before = match k.checked_sub(1).map(|j| all[j]) {
            Some((ra, rb, 0)) => {
                let shared = k >= 2;
                let room = if shared { (rb - ra) / 2 } else { rb - ra };
                pad.min(room)
            }
            _ => 0,
        };
        let after = match all.get(k + 1) {
            Some(&(ra, rb, 0)) => {
                let shared = k + 2 < all.len();
                let room = if shared { (rb - ra) - (rb - ra) / 2 } else { rb - ra };
                pad.min(room)
            }
            _ => 0,
        };
        out.push(RepetitionWindow { start: a - before, end: b + after, movement: v, repetition: repetition.get(a).copied().unwrap_or(0) });
    }
    out
}

impl Recording {
    /// Frames `[start, end)` of this recording as a recording named `name`: values, times
    /// (from 0 again) and the annotation cut to the window.
    pub fn window(&self, name: &str, start: usize, end: usize) -> Recording {
        let end = end.min(self.n_frames());
        let start = start.min(end);
        let t0 = self.time_s.get(start).copied().unwrap_or(0.0);
        let annotation = self.annotation.as_ref().map(|a| Annotation {
            intervals: a
                .intervals
                .iter()
                .filter(|iv| iv.end_frame > start && iv.start_frame < end)
                .map(|iv| AnnotatedInterval {
                    start_frame: iv.start_frame.max(start) - start,
                    end_frame: iv.end_frame.min(end) - start,
                    label: iv.label.clone(),
                })
                .collect(),
        });
        Recording {
            name: name.to_string(),
            format: self.format,
            detail: format!("{}, frames {}–{}", self.detail, start + 1, end),
            values: self.values[start * N_SENSORS..end * N_SENSORS].to_vec(),
            units: self.units,
            time_s: self.time_s[start..end].iter().map(|t| t - t0).collect(),
            clock_restarts: 0,
            annotation,
        }
    }
}
