//! GraspDB14 files: trial recordings and their `_annot.txt` sidecars (paper §3), read and
//! written in the database's own text layout.
//!
//! A trial file has one row per frame, whitespace separated, no header:
//! `YYYY MM DD hh mm ss.sss switch a0 … a22` — six date/time columns, the glove switch,
//! then [`N_SENSORS`] CyberGlove sensor values in radians in the glove's byte order
//! ([`SENSOR_NAMES`]). Flexion is stored negative. A `-raw-` file holds raw counts.
//!
//! An annotation file has `#` comment lines and `start end label` rows with **1-based,
//! inclusive** frame numbers; inside the crate intervals are half-open and 0-based.
//!
//! Decisions on points the format leaves open (also in docs/formats.md):
//! - Text over [`MAX_TEXT_BYTES`] is refused (≈ 280 000 frames, 78 min at 60 Hz).
//! - Blank lines are skipped; every other trial line must have exactly 30 columns.
//! - Timestamps may repeat (a coarse clock) but never go back: a later frame stamped
//!   earlier than its predecessor is an error, because `time_s` must be monotone.
//! - Annotation intervals must be listed in order and may not overlap; gaps between them
//!   are allowed (partial annotations); at least one interval is required.
//! - Sample rate and dropped samples: see [`Trial::rate_hz`] and [`Trial::dropped_samples`].
//!
//! The files: `names.rs` (file names and their metadata), `trial.rs` (reading trials),
//! `annotation.rs` (reading annotations), `write.rs` (writing both); this one holds the
//! shared types and limits.
use serde::Serialize;
use std::fmt;

mod annotation;
mod names;
#[cfg(test)]
mod tests;
mod trial;
mod write;

pub use annotation::{parse_annotation, reference_segments, AnnotatedInterval, Annotation};
pub use names::{annotation_file_name, parse_file_name, Ex02Action, Hand, Setup, TrialMeta, FEIX_GRASP_NAMES, OBJECT_NAMES};
pub use trial::{parse_trial, RecordingStart};
pub(crate) use trial::estimate_timing;
pub use write::{write_annotation, write_trial};

/// GraspDB14 sensor columns after the switch column (CyberGlove byte order, docs/method.md §1).
pub const N_SENSORS: usize = 23;

/// Columns of a trial row: 6 date/time columns, the switch, [`N_SENSORS`] sensors.
pub const N_COLUMNS: usize = 7 + N_SENSORS;

/// Largest trial or annotation text accepted, in bytes (64 MiB). A real trial row is
/// 236 bytes, so this admits about 280 000 frames (78 minutes at 60 Hz); the limit keeps
/// a wrong file from exhausting the browser's memory.
pub const MAX_TEXT_BYTES: usize = 64 * 1024 * 1024;

/// A value whose magnitude exceeds this (rad) marks the file as raw counts (docs/method.md §1).
pub const RAW_COUNT_THRESHOLD: f64 = 7.0;

/// Sensor names in column order (CyberGlove reference manual; docs/method.md §1 table).
pub const SENSOR_NAMES: [&str; N_SENSORS] = [
    "T-TMCJ", "T-MCPJ", "T-IPJ", "TI-AA", "I-MCPJ", "I-PIPJ", "I-DIPJ", "I-AA", "M-MCPJ", "M-PIPJ",
    "M-DIPJ", "MI-AA", "R-MCPJ", "R-PIPJ", "R-DIPJ", "RM-AA", "L-MCPJ", "L-PIPJ", "L-DIPJ",
    "LR-AA", "P-Arch", "W-FE", "W-AA",
];

/// A problem in a GraspDB14 file. Displays as `file:line: message` (`file: message` when
/// the problem is not on one line).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ParseError {
    /// The file name as given to the parser.
    pub file: String,
    /// 1-based line number of the offending line, if the problem is on one line.
    pub line: Option<usize>,
    /// What is wrong, in words a user can act on.
    pub message: String,
}

impl ParseError {
    fn new(file: &str, line: Option<usize>, message: impl Into<String>) -> ParseError {
        ParseError {
            file: file.to_string(),
            line,
            message: message.into(),
        }
    }
}

impl fmt::Display for ParseError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.line {
            Some(line) => write!(f, "{}:{}: {}", self.file, line, self.message),
            None => write!(f, "{}: {}", self.file, self.message),
        }
    }
}

impl std::error::Error for ParseError {}

/// Unit of the sensor values of a trial.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum AngleUnits {
    /// Joint angles in radians (`-rad-` files).
    Radians,
    /// Raw sensor counts (`-raw-` in the name, or a value with |v| > 7); reported, not an error.
    RawCounts,
}

/// One GraspDB14 trial: per-frame sensor values, switch states and timestamps.
#[derive(Debug, Clone, PartialEq)]
pub struct Trial {
    /// File name as given.
    pub name: String,
    /// Metadata parsed from the file name (and the first row's date).
    pub meta: TrialMeta,
    /// Unit of `angles_rad`.
    pub units: AngleUnits,
    /// Frame-major `n_frames * N_SENSORS` sensor values, radians (raw counts if
    /// `units == RawCounts`), in [`SENSOR_NAMES`] order.
    pub angles_rad: Vec<f64>,
    /// Glove switch column per frame.
    pub switch: Vec<i32>,
    /// Seconds since the first frame, per frame; non-decreasing.
    pub time_s: Vec<f64>,
    /// Estimated sample rate (Hz): the sampling period is the median step measured over
    /// spans of up to 60 frames (which averages out the recorder's 15.6 ms clock
    /// quantisation), then the rate is (frames − 1 + dropped) / duration. 0 when the
    /// trial has fewer than two distinct timestamps.
    pub rate_hz: f64,
    /// Samples missing in timestamp gaps ≥ 1.5 sampling periods, counted as
    /// round(gap / period) − 1. When the clock is coarser than the sampling (the real
    /// files: 60 Hz stamped by a 15.6 ms clock, so every ~15th step reads 31–32 ms with
    /// nothing lost) a gap counts only the samples it must have lost beyond one clock
    /// tick of quantisation, so this is then a lower bound.
    pub dropped_samples: usize,
}

impl Trial {
    /// Number of frames.
    pub fn n_frames(&self) -> usize {
        self.time_s.len()
    }

    /// The [`N_SENSORS`] values of frame `i` (empty if `i` is out of range).
    pub fn frame(&self, i: usize) -> &[f64] {
        let Some(start) = i.checked_mul(N_SENSORS) else { return &[] };
        self.angles_rad.get(start..start.saturating_add(N_SENSORS)).unwrap_or(&[])
    }

    /// Duration from the first to the last frame, seconds.
    pub fn duration_s(&self) -> f64 {
        self.time_s.last().copied().unwrap_or(0.0)
    }
}

/// Lines of `text` with their 1-based numbers, a trailing `\r` removed.
pub(crate) fn numbered_lines(text: &str) -> impl Iterator<Item = (usize, &str)> {
    text.split('\n')
        .enumerate()
        .map(|(i, l)| (i + 1, l.strip_suffix('\r').unwrap_or(l)))
}

pub(crate) fn check_size(name: &str, text: &str) -> Result<(), ParseError> {
    if text.len() > MAX_TEXT_BYTES {
        return Err(ParseError::new(
            name,
            None,
            format!(
                "file is {} bytes; the limit is {} bytes (64 MiB, MAX_TEXT_BYTES)",
                text.len(),
                MAX_TEXT_BYTES
            ),
        ));
    }
    Ok(())
}
