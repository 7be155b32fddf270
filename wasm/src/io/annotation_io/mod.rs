//! Import and export of named annotation sets (one per annotator) for one trial or a
//! whole library: the GraspDB14 `_annot.txt` format, a versioned JSON, a VIA-style CSV and
//! ELAN `.eaf` (docs/formats.md; the reference annotations of paper §6.2).
//!
//! Inside, intervals are half-open 0-based ([`AnnotatedInterval`]); every file format
//! writes frames 1-based inclusive like the GraspDB14 file edge, except `.eaf`, which
//! stores milliseconds: export `ms = round(frame · 1000 / rate_hz)`, import
//! `frame = round(ms · rate_hz / 1000)` on frame boundaries (lossless for rate_hz ≤ 1000).
//! Every import is checked by [`validate`]: a malformed file is an error naming file,
//! line (and column where the reader knows it) and problem, never a panic.
use crate::io::graspdb14::{AnnotatedInterval, Annotation, ParseError};

mod csv;
mod eaf;
mod json;
#[cfg(test)]
mod tests;

pub use self::csv::{read_csv, write_csv, CSV_HEADER};
pub use self::eaf::{read_eaf, write_eaf};
pub use self::json::{read_json, write_json, FORMAT};

/// One annotator's annotation of a trial.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct AnnotationSet {
    /// Annotator (set) name, unique within a trial, e.g. `reference`.
    pub annotator: String,
    /// The intervals: sorted, non-overlapping, non-empty, labels non-empty.
    pub annotation: Annotation,
}

/// The annotation sets of one trial.
#[derive(Debug, Clone, PartialEq)]
pub struct TrialAnnotations {
    /// Trial name (the trial file's name without `.txt`), no line breaks.
    pub trial: String,
    /// Sample rate in Hz, used for seconds (CSV) and milliseconds (`.eaf`).
    pub rate_hz: f64,
    /// Number of frames of the trial when known; intervals end at or before it.
    pub n_frames: Option<usize>,
    /// The annotators' sets, in file order.
    pub sets: Vec<AnnotationSet>,
}

/// The annotation file formats.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// GraspDB14 `_annot.txt`: one set of one trial.
    GraspDb14,
    /// `handseg-annotations/1` JSON (see [`write_json`]).
    Json,
    /// Segments CSV (see [`CSV_HEADER`]).
    Csv,
    /// ELAN `.eaf`, one trial per file, one tier per annotator.
    Eaf,
}

impl Format {
    /// Parses `json`, `csv`, `eaf` or `graspdb14`.
    pub fn parse(name: &str) -> Option<Format> {
        match name {
            "graspdb14" | "annot" => Some(Format::GraspDb14),
            "json" => Some(Format::Json),
            "csv" => Some(Format::Csv),
            "eaf" => Some(Format::Eaf),
            _ => None,
        }
    }

    /// Guesses the format from a file name: `_annot.txt`/`.txt`, `.json`, `.csv`, `.eaf`.
    pub fn from_file_name(name: &str) -> Option<Format> {
        let lower = name.to_ascii_lowercase();
        [(".json", Format::Json), (".csv", Format::Csv), (".eaf", Format::Eaf), (".txt", Format::GraspDb14)]
            .into_iter()
            .find(|(ext, _)| lower.ends_with(ext))
            .map(|(_, f)| f)
    }
}

/// The annotator name given to a GraspDB14 `_annot.txt` set.
pub const GRASPDB14_ANNOTATOR: &str = "reference";

pub(crate) fn error(file: &str, line: Option<usize>, message: impl Into<String>) -> ParseError {
    ParseError { file: file.to_string(), line, message: message.into() }
}

/// Reads annotations in `format` from the text of file `name`; `default_rate_hz` applies
/// where the file does not carry a rate (GraspDB14, CSV without a `trial_meta` line, `.eaf`
/// without a `rate_hz` property).
pub fn import(name: &str, text: &str, format: Format, default_rate_hz: f64) -> Result<Vec<TrialAnnotations>, ParseError> {
    let trials = match format {
        Format::GraspDb14 => {
            let annotation = crate::io::graspdb14::parse_annotation(name, text, None)?;
            let base = name.rsplit(['/', '\\']).next().unwrap_or(name);
            let trial = base.strip_suffix("_annot.txt").or_else(|| base.strip_suffix(".txt")).unwrap_or(base);
            vec![TrialAnnotations {
                trial: trial.to_string(),
                rate_hz: default_rate_hz,
                n_frames: None,
                sets: vec![AnnotationSet { annotator: GRASPDB14_ANNOTATOR.to_string(), annotation }],
            }]
        }
        Format::Json => read_json(name, text)?,
        Format::Csv => read_csv(name, text, default_rate_hz)?,
        Format::Eaf => vec![read_eaf(name, text, default_rate_hz)?],
    };
    validate(name, &trials, &|_, _, _| None)?;
    Ok(trials)
}

/// Writes annotations in `format`. GraspDB14 takes exactly one trial with one set and
/// labels without white space; `.eaf` takes exactly one trial and rate_hz ≤ 1000.
pub fn export(trials: &[TrialAnnotations], format: Format) -> Result<String, String> {
    validate("export", trials, &|_, _, _| None).map_err(|e| e.to_string())?;
    match format {
        Format::GraspDb14 => {
            let [t] = trials else { return Err(format!("a GraspDB14 _annot.txt holds one trial, not {}", trials.len())) };
            let [s] = &t.sets[..] else {
                return Err(format!("a GraspDB14 _annot.txt holds one annotation set; trial '{}' has {}", t.trial, t.sets.len()));
            };
            if let Some(iv) = s.annotation.intervals.iter().find(|iv| iv.label.chars().any(char::is_whitespace)) {
                return Err(format!("label {:?} contains white space, which the GraspDB14 format cannot hold", iv.label));
            }
            Ok(crate::io::graspdb14::write_annotation(&s.annotation))
        }
        Format::Json => Ok(write_json(trials)),
        Format::Csv => Ok(write_csv(trials)),
        Format::Eaf => {
            let [t] = trials else { return Err(format!("an .eaf file holds one trial, not {}", trials.len())) };
            write_eaf(t)
        }
    }
}

/// Checks the rules every format shares: unique trial names without line breaks, a finite
/// positive rate, per trial unique non-empty annotator names, per set ≥ 1 interval, each
/// non-empty, in order, non-overlapping, inside `n_frames`, with a non-empty label.
/// `line_of(trial, set, interval)` gives the source line of an interval when known.
pub fn validate(file: &str, trials: &[TrialAnnotations], line_of: &dyn Fn(usize, usize, usize) -> Option<usize>) -> Result<(), ParseError> {
    for (ti, t) in trials.iter().enumerate() {
        let fail = |line: Option<usize>, m: String| Err(error(file, line, format!("trial '{}': {m}", t.trial)));
        if t.trial.is_empty() || t.trial.contains(['\n', '\r']) {
            return fail(None, "trial name is empty or has a line break".into());
        }
        if trials[..ti].iter().any(|o| o.trial == t.trial) {
            return fail(None, "trial listed twice".into());
        }
        if !(t.rate_hz.is_finite() && t.rate_hz > 0.0) {
            return fail(None, format!("rate_hz {} is not a positive number", t.rate_hz));
        }
        for (si, s) in t.sets.iter().enumerate() {
            if s.annotator.is_empty() {
                return fail(None, "an annotator name is empty".into());
            }
            if t.sets[..si].iter().any(|o| o.annotator == s.annotator) {
                return fail(None, format!("annotator '{}' listed twice", s.annotator));
            }
            if s.annotation.intervals.is_empty() {
                return fail(None, format!("annotator '{}' has no intervals", s.annotator));
            }
            let mut prev: Option<&AnnotatedInterval> = None;
            for (k, iv) in s.annotation.intervals.iter().enumerate() {
                let line = line_of(ti, si, k);
                let at = format!("annotator '{}', interval {} ({}–{})", s.annotator, k + 1, iv.start_frame + 1, iv.end_frame);
                if iv.start_frame >= iv.end_frame {
                    return fail(line, format!("{at}: empty or reversed"));
                }
                if iv.label.is_empty() {
                    return fail(line, format!("{at}: empty label"));
                }
                if let Some(n) = t.n_frames.filter(|&n| iv.end_frame > n) {
                    return fail(line, format!("{at}: ends beyond the trial's {n} frames"));
                }
                if let Some(p) = prev.filter(|p| iv.start_frame < p.end_frame) {
                    return fail(line, format!("{at}: overlaps or precedes {}–{} (list intervals in order)", p.start_frame + 1, p.end_frame));
                }
                prev = Some(iv);
            }
        }
    }
    Ok(())
}
