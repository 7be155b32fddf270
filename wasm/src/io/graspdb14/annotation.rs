//! Reading a GraspDB14 `_annot.txt` (docs/formats.md, "GraspDB14 annotations"): 1-based
//! inclusive rows in the file, half-open 0-based intervals inside; and the reference
//! segments (rests and grasps) the measures of paper §6.2 compare with.
use super::{check_size, numbered_lines, ParseError};
use crate::base::interval::Interval;
use serde::Serialize;

/// One annotated interval, half-open `[start_frame, end_frame)`, 0-based.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct AnnotatedInterval {
    /// First frame (0-based, inclusive).
    pub start_frame: usize,
    /// One past the last frame (0-based, exclusive).
    pub end_frame: usize,
    /// Label as in the file, e.g. `.rest`, `reach-overopen-closing`.
    pub label: String,
}

impl AnnotatedInterval {
    /// True for segments (labels starting with `.`: `.rest`, `.grasp`); transitions
    /// (`reach-…`, `retract-…`) are false (docs/method.md §1).
    pub fn is_segment(&self) -> bool {
        self.label.starts_with('.')
    }
}

/// A trial's reference annotation: intervals in order, non-overlapping.
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize)]
pub struct Annotation {
    /// The intervals, sorted by `start_frame`.
    pub intervals: Vec<AnnotatedInterval>,
}

/// The reference segments (rests and grasps: labels starting with `.`) of an annotation.
pub fn reference_segments(annotation: &Annotation) -> Vec<Interval> {
    annotation
        .intervals
        .iter()
        .filter(|a| a.is_segment())
        .map(|a| Interval::new(a.start_frame, a.end_frame))
        .collect()
}

/// Parses an `_annot.txt` file: `#` comments, blank lines, and `start end label` rows
/// with 1-based inclusive frames, turned into half-open 0-based intervals. Checks:
/// 1 ≤ start ≤ end, end ≤ `n_frames` when given, rows in order, no overlaps, ≥ 1 row.
pub fn parse_annotation(
    name: &str,
    text: &str,
    n_frames: Option<usize>,
) -> Result<Annotation, ParseError> {
    check_size(name, text)?;
    let mut intervals: Vec<AnnotatedInterval> = Vec::new();
    let mut prev_line = 0usize;
    for (line_no, line) in numbered_lines(text) {
        let trimmed = line.trim();
        if trimmed.is_empty() || trimmed.starts_with('#') {
            continue;
        }
        let err = |message: String| ParseError::new(name, Some(line_no), message);
        let fields: Vec<&str> = trimmed.split_ascii_whitespace().collect();
        let [start_tok, end_tok, label] = fields[..] else {
            return Err(err(format!(
                "expected 'start end label', found {} fields",
                fields.len()
            )));
        };
        let frame = |what: &str, tok: &str| -> Result<usize, ParseError> {
            let v: usize = tok
                .parse()
                .map_err(|_| err(format!("{what} frame '{tok}' is not a whole number")))?;
            if v == 0 {
                return Err(err(format!(
                    "{what} frame 0: annotation frames are 1-based"
                )));
            }
            Ok(v)
        };
        let start = frame("start", start_tok)?;
        let end = frame("end", end_tok)?;
        if start > end {
            return Err(err(format!(
                "interval {start}–{end} is reversed (start > end)"
            )));
        }
        if let Some(n) = n_frames {
            if end > n {
                return Err(err(format!(
                    "interval {start}–{end} ends beyond the trial's {n} frames"
                )));
            }
        }
        if let Some(prev) = intervals.last() {
            let (ps, pe) = (prev.start_frame + 1, prev.end_frame);
            if start <= pe && start >= ps {
                return Err(err(format!(
                    "interval {start}–{end} overlaps {ps}–{pe} on line {prev_line}"
                )));
            }
            if start < ps {
                return Err(err(format!(
                    "interval {start}–{end} starts before {ps}–{pe} on line {prev_line} (list intervals in order)"
                )));
            }
        }
        intervals.push(AnnotatedInterval {
            start_frame: start - 1,
            end_frame: end,
            label: label.to_string(),
        });
        prev_line = line_no;
    }
    if intervals.is_empty() {
        return Err(ParseError::new(
            name,
            None,
            "empty annotation: no 'start end label' rows",
        ));
    }
    Ok(Annotation { intervals })
}
