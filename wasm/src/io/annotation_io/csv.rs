//! The segments CSV (VIA-style `#` comment header): one row per interval,
//! `trial_id,annotator,source,label,start_frame,end_frame,start_s,end_s`, frames 1-based
//! inclusive, `start_s = (start_frame − 1) / rate_hz`, `end_s = end_frame / rate_hz`
//! (frame boundaries). Each trial's rate and length are a comment line
//! `# trial_meta,<trial_id>,<rate_hz>,<n_frames or empty>` before the rows. Fields are
//! quoted RFC 4180 style when they hold `,` `"` a line break or start with `#`. On
//! import the frames are the truth: `source`, `start_s` and `end_s` are checked to be
//! present (the times to be numbers) and otherwise ignored; `source` is written `manual`.
use super::{error, AnnotationSet, TrialAnnotations};
use crate::io::graspdb14::{AnnotatedInterval, Annotation, ParseError};

/// The column header row.
pub const CSV_HEADER: &str = "trial_id,annotator,source,label,start_frame,end_frame,start_s,end_s";

fn field(out: &mut String, s: &str) {
    if s.contains([',', '"', '\n', '\r']) || s.starts_with('#') || s.starts_with(' ') || s.ends_with(' ') {
        out.push('"');
        out.push_str(&s.replace('"', "\"\""));
        out.push('"');
    } else {
        out.push_str(s);
    }
}

fn row(out: &mut String, fields: &[&str]) {
    for (i, f) in fields.iter().enumerate() {
        if i > 0 {
            out.push(',');
        }
        field(out, f);
    }
    out.push('\n');
}

/// Writes the CSV of one trial or a library.
pub fn write_csv(trials: &[TrialAnnotations]) -> String {
    let mut out = String::from("# handseg-annotations/1 segments CSV; frames 1-based inclusive; times in seconds at frame boundaries\n");
    out.push_str(&format!("# CSV_HEADER = {CSV_HEADER}\n"));
    for t in trials {
        out.push_str("# trial_meta,");
        row(&mut out, &[&t.trial, &t.rate_hz.to_string(), &t.n_frames.map(|n| n.to_string()).unwrap_or_default()]);
    }
    out.push_str(CSV_HEADER);
    out.push('\n');
    for t in trials {
        for s in &t.sets {
            for iv in &s.annotation.intervals {
                let (a, b) = ((iv.start_frame + 1).to_string(), iv.end_frame.to_string());
                let (sa, sb) = ((iv.start_frame as f64 / t.rate_hz).to_string(), (iv.end_frame as f64 / t.rate_hz).to_string());
                row(&mut out, &[&t.trial, &s.annotator, "manual", &iv.label, &a, &b, &sa, &sb]);
            }
        }
    }
    out
}

/// One CSV record: fields and the line it starts on.
struct Record {
    line: usize,
    fields: Vec<String>,
}

/// Splits CSV text into records (quoted fields may span lines); `#` at a record start
/// makes a comment line, returned with `comment` set (text after `#`).
fn records(file: &str, text: &str) -> Result<Vec<(bool, Record)>, ParseError> {
    let mut out = Vec::new();
    let mut chars = text.chars().peekable();
    let (mut line, mut col) = (1usize, 0usize);
    loop {
        let start_line = line;
        let comment = chars.peek() == Some(&'#');
        if comment {
            chars.next();
            col += 1;
        }
        let (mut fields, mut cur, mut quoted_field) = (Vec::new(), String::new(), false);
        let mut at_field_start = true;
        let mut ended = false;
        loop {
            let Some(c) = chars.next() else {
                ended = true;
                break;
            };
            col += 1;
            match c {
                '"' if at_field_start => {
                    quoted_field = true;
                    at_field_start = false;
                    loop {
                        let Some(q) = chars.next() else {
                            return Err(error(file, Some(start_line), "unterminated quoted field"));
                        };
                        col += 1;
                        if q == '\n' {
                            line += 1;
                            col = 0;
                        }
                        if q == '"' {
                            if chars.peek() == Some(&'"') {
                                chars.next();
                                cur.push('"');
                            } else {
                                break;
                            }
                        } else {
                            cur.push(q);
                        }
                    }
                }
                ',' => {
                    fields.push(std::mem::take(&mut cur));
                    at_field_start = true;
                    quoted_field = false;
                }
                '\n' => {
                    line += 1;
                    col = 0;
                    break;
                }
                '\r' if chars.peek() == Some(&'\n') => {}
                _ if quoted_field => {
                    return Err(error(file, Some(line), format!("column {col}: text after a closing quote")));
                }
                _ => {
                    cur.push(c);
                    at_field_start = false;
                }
            }
        }
        fields.push(cur);
        let blank = fields.len() == 1 && fields[0].is_empty() && !comment;
        if !blank {
            out.push((comment, Record { line: start_line, fields }));
        }
        if ended {
            return Ok(out);
        }
    }
}

/// Reads the CSV of one trial or a library; rows of trials without a `trial_meta` line
/// take `default_rate_hz` and no frame count.
pub fn read_csv(file: &str, text: &str, default_rate_hz: f64) -> Result<Vec<TrialAnnotations>, ParseError> {
    let mut trials: Vec<TrialAnnotations> = Vec::new();
    let mut lines: Vec<Vec<Vec<usize>>> = Vec::new();
    let mut header_seen = false;
    let expected: Vec<&str> = CSV_HEADER.split(',').collect();
    for (comment, r) in records(file, text)? {
        let err = |m: String| error(file, Some(r.line), m);
        if comment {
            let Some(first) = r.fields.first() else { continue };
            if first.trim() != "trial_meta" {
                continue;
            }
            let [_, trial, rate, n] = &r.fields[..] else {
                return Err(err(format!("trial_meta needs 3 values (trial_id,rate_hz,n_frames), found {}", r.fields.len() - 1)));
            };
            let rate_hz: f64 = rate.parse().map_err(|_| err(format!("trial_meta rate_hz '{rate}' is not a number")))?;
            let n_frames = match n.as_str() {
                "" => None,
                s => Some(s.parse().map_err(|_| err(format!("trial_meta n_frames '{s}' is not a whole number")))?),
            };
            if trials.iter().any(|t| &t.trial == trial) {
                return Err(err(format!("trial_meta for '{trial}' given twice")));
            }
            trials.push(TrialAnnotations { trial: trial.clone(), rate_hz, n_frames, sets: Vec::new() });
            lines.push(Vec::new());
            continue;
        }
        if !header_seen {
            if r.fields.iter().map(String::as_str).ne(expected.iter().copied()) {
                return Err(err(format!("expected the header row '{CSV_HEADER}'")));
            }
            header_seen = true;
            continue;
        }
        let [trial, annotator, _source, label, a, b, sa, sb] = &r.fields[..] else {
            return Err(err(format!("expected 8 fields ({CSV_HEADER}), found {}", r.fields.len())));
        };
        let frame = |what: &str, tok: &str| -> Result<usize, ParseError> {
            tok.parse().map_err(|_| err(format!("{what} '{tok}' is not a whole number")))
        };
        let (a, b) = (frame("start_frame", a)?, frame("end_frame", b)?);
        if a == 0 {
            return Err(err("start_frame 0: frames are 1-based".into()));
        }
        for (what, tok) in [("start_s", sa), ("end_s", sb)] {
            if tok.parse::<f64>().is_err() {
                return Err(err(format!("{what} '{tok}' is not a number")));
            }
        }
        let ti = match trials.iter().position(|t| &t.trial == trial) {
            Some(i) => i,
            None => {
                trials.push(TrialAnnotations { trial: trial.clone(), rate_hz: default_rate_hz, n_frames: None, sets: Vec::new() });
                lines.push(Vec::new());
                trials.len() - 1
            }
        };
        let (t, l) = (&mut trials[ti], &mut lines[ti]);
        let si = match t.sets.iter().position(|s| &s.annotator == annotator) {
            Some(i) => i,
            None => {
                t.sets.push(AnnotationSet { annotator: annotator.clone(), annotation: Annotation::default() });
                l.push(Vec::new());
                t.sets.len() - 1
            }
        };
        t.sets[si].annotation.intervals.push(AnnotatedInterval { start_frame: a - 1, end_frame: b, label: label.clone() });
        l[si].push(r.line);
    }
    if !header_seen {
        return Err(error(file, None, format!("no header row '{CSV_HEADER}'")));
    }
    super::validate(file, &trials, &|t, s, k| lines.get(t)?.get(s)?.get(k).copied())?;
    Ok(trials)
}
