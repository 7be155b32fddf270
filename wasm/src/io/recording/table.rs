//! CSV and TSV glove logs with a header row (docs/formats.md, "CSV and TSV recordings").
//!
//! The delimiter is the header's: a tab (TSV), else `;` when the header has one and no
//! comma, else `,`. Lines starting with `#` before the header and blank lines anywhere are
//! skipped; fields may be quoted (`"…"`, RFC 4180). Every data row must have the header's
//! number of fields.
//!
//! The columns:
//! - **time**: the first column named `time_s`, `time`, `t`, `timestamp` or `seconds`
//!   (seconds), `time_ms`, `timestamp_ms` or `ms` (milliseconds), `time_us` or
//!   `timestamp_us` (microseconds), any case. A bare `timestamp` or `time` whose median step
//!   is 1 or more is taken as milliseconds (a 1 s step is no glove's rate). Without a time
//!   column a rate must be given.
//! - **sensors read with no questions**: GraspDB14's names (`T-TMCJ` … `W-AA`, any case) or
//!   `a0` … `a22`, radians; a `switch` or `frame` column is ignored. Any other header needs a
//!   [`Mapping`] (the browser's mapping dialog, `--map` on the command line), which is then
//!   remembered per [`Table::signature`].
use super::{fail, map_frames, sensor_index, time_axis, ColumnMap, Mapping, Recording, SourceFormat, Timing, Units};
use crate::io::graspdb14::{ParseError, MAX_TEXT_BYTES, N_SENSORS};

/// A numeric table: its header and its rows.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    /// Column names as in the header (trimmed, unquoted).
    pub header: Vec<String>,
    /// Row-major values, `header.len()` per row (NaN where a field is empty or not a number;
    /// [`Table::bad`] says where).
    pub values: Vec<f64>,
    /// 1-based line number of each row.
    pub lines: Vec<usize>,
    /// Tab separated.
    pub tsv: bool,
    /// Fields that are not numbers, by (row, column), with their text: reported only when
    /// the column is used.
    bad: Vec<(usize, usize, String)>,
}

impl Table {
    /// Number of data rows.
    pub fn rows(&self) -> usize {
        self.lines.len()
    }

    /// The value of `row`, `col`.
    pub fn at(&self, row: usize, col: usize) -> f64 {
        self.values.get(row * self.header.len() + col).copied().unwrap_or(f64::NAN)
    }

    /// The header as one string (`time_ms,thumb_mcp,…`): what a remembered mapping is
    /// keyed by.
    pub fn signature(&self) -> String {
        self.header.join(",")
    }

    /// The column called `name` (any case) or numbered `name` (0-based).
    pub fn column(&self, name: &str) -> Option<usize> {
        self.header.iter().position(|h| h == name).or_else(|| self.header.iter().position(|h| h.eq_ignore_ascii_case(name))).or_else(|| {
            name.parse::<usize>().ok().filter(|&k| k < self.header.len())
        })
    }

    /// The time column and its factor to seconds (module docs), if the header has one.
    pub fn time_column(&self) -> Option<(usize, f64)> {
        const SECONDS: [&str; 5] = ["time_s", "time", "t", "timestamp", "seconds"];
        const MILLIS: [&str; 3] = ["time_ms", "timestamp_ms", "ms"];
        const MICROS: [&str; 2] = ["time_us", "timestamp_us"];
        for (i, h) in self.header.iter().enumerate() {
            let h = h.to_ascii_lowercase();
            if MILLIS.contains(&h.as_str()) {
                return Some((i, 1e-3));
            }
            if MICROS.contains(&h.as_str()) {
                return Some((i, 1e-6));
            }
            if SECONDS.contains(&h.as_str()) {
                let factor = if (h == "timestamp" || h == "time") && self.median_step(i) >= 1.0 { 1e-3 } else { 1.0 };
                return Some((i, factor));
            }
        }
        None
    }

    fn median_step(&self, col: usize) -> f64 {
        let mut steps: Vec<f64> = (1..self.rows()).map(|r| self.at(r, col) - self.at(r - 1, col)).filter(|s| s.is_finite() && *s > 0.0).collect();
        steps.sort_by(f64::total_cmp);
        steps.get(steps.len() / 2).copied().unwrap_or(0.0)
    }

    /// The mapping read with no questions (module docs), or `None` when some column is
    /// neither time, an ignored column nor a GraspDB14 sensor name.
    pub fn automatic_mapping(&self) -> Option<Mapping> {
        let time = self.time_column().map(|(c, _)| c);
        let mut columns = Vec::new();
        for (i, h) in self.header.iter().enumerate() {
            if Some(i) == time || h.eq_ignore_ascii_case("switch") || h.eq_ignore_ascii_case("frame") {
                continue;
            }
            let named = crate::io::graspdb14::SENSOR_NAMES.iter().position(|s| s.eq_ignore_ascii_case(h));
            let numbered = h.strip_prefix('a').or_else(|| h.strip_prefix('A')).filter(|d| d.chars().all(|c| c.is_ascii_digit())).and_then(|_| sensor_index(h));
            let sensor = named.or(numbered)?;
            columns.push(ColumnMap { source: h.clone(), sensor, sign: 1.0 });
        }
        let m = Mapping { units: Units::Radians, columns };
        m.check().ok().map(|()| m)
    }

    /// The reader error for a used field that is not a number, if any in `cols`.
    fn check_used(&self, file: &str, cols: &[usize]) -> Result<(), ParseError> {
        if let Some((r, c, text)) = self.bad.iter().find(|(_, c, _)| cols.contains(c)) {
            return Err(ParseError {
                file: file.to_string(),
                line: Some(self.lines[*r]),
                message: format!("column {} ({}): '{}' is not a number", c + 1, self.header[*c], text),
            });
        }
        Ok(())
    }
}

/// Splits one line at `delim`, with RFC 4180 quotes.
fn split_fields(line: &str, delim: char) -> Vec<String> {
    let mut out = Vec::new();
    let mut cur = String::new();
    let mut quoted = false;
    let mut chars = line.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '"' if quoted && chars.peek() == Some(&'"') => {
                cur.push('"');
                chars.next();
            }
            '"' => quoted = !quoted,
            c if c == delim && !quoted => out.push(std::mem::take(&mut cur).trim().to_string()),
            c => cur.push(c),
        }
    }
    out.push(cur.trim().to_string());
    out
}

/// Reads the header and rows of a CSV/TSV text (module docs). `name` is the file name.
pub fn parse_table(name: &str, text: &str) -> Result<Table, ParseError> {
    if text.len() > MAX_TEXT_BYTES {
        return Err(fail(name, format!("file is {} bytes; the limit is {MAX_TEXT_BYTES} bytes (64 MiB)", text.len())));
    }
    let mut lines = text.split('\n').enumerate().map(|(i, l)| (i + 1, l.strip_suffix('\r').unwrap_or(l)));
    let (header_line, header_text) = loop {
        match lines.next() {
            None => return Err(fail(name, "no header row: the file is empty or only comments")),
            Some((_, l)) if l.trim().is_empty() || l.trim_start().starts_with('#') => continue,
            Some(found) => break found,
        }
    };
    let header_text = header_text.strip_prefix('\u{feff}').unwrap_or(header_text);
    let delim = if header_text.contains('\t') {
        '\t'
    } else if header_text.contains(';') && !header_text.contains(',') {
        ';'
    } else {
        ','
    };
    let header = split_fields(header_text, delim);
    let err = |line: usize, message: String| ParseError { file: name.to_string(), line: Some(line), message };
    if header.len() < 2 {
        return Err(err(header_line, format!("the header row has {} column; a recording needs a time column and sensor columns", header.len())));
    }
    if header.iter().all(|h| h.parse::<f64>().is_ok()) {
        return Err(err(header_line, "the first row is numbers, not a header: add a header row naming the columns (time_s, then GraspDB14 sensor names or a0…a22)".into()));
    }
    if let Some(k) = header.iter().position(String::is_empty) {
        return Err(err(header_line, format!("header column {} has no name", k + 1)));
    }
    let width = header.len();
    let mut table = Table { header, values: Vec::with_capacity(text.len() / 8), lines: Vec::new(), tsv: delim == '\t', bad: Vec::new() };
    for (line_no, line) in lines {
        if line.trim().is_empty() || line.trim_start().starts_with('#') {
            continue;
        }
        let fields = split_fields(line, delim);
        if fields.len() != width {
            return Err(err(line_no, format!("{} fields; the header has {width}", fields.len())));
        }
        let row = table.lines.len();
        for (c, f) in fields.iter().enumerate() {
            let v = f.parse::<f64>().unwrap_or_else(|_| {
                if !table.bad.iter().any(|(_, bc, _)| *bc == c) {
                    table.bad.push((row, c, f.clone()));
                }
                f64::NAN
            });
            table.values.push(v);
        }
        table.lines.push(line_no);
    }
    if table.lines.is_empty() {
        return Err(err(header_line, "a header row and no data rows".into()));
    }
    Ok(table)
}

/// The mapping a table is read with: `given`, or the automatic one (module docs). The error
/// says the header needs a mapping and lists its columns.
pub fn table_mapping(name: &str, table: &Table, given: Option<&Mapping>) -> Result<Mapping, ParseError> {
    match given.cloned().or_else(|| table.automatic_mapping()) {
        Some(m) => Ok(m),
        None => Err(ParseError {
            file: name.to_string(),
            line: table.lines.first().map(|l| l - 1).filter(|&l| l > 0),
            message: format!(
                "the header ({}) is not GraspDB14's sensor names or a0…a22: say which column is which sensor \
                 (the mapping dialog, or --map COLUMN=SENSOR,… with --units degrees|radians)",
                table.header.join(", ")
            ),
        }),
    }
}

/// A CSV/TSV recording (module docs) as a [`Recording`]: `mapping` (or the automatic one),
/// times from the time column, else `rate_hz`.
pub fn read_table(name: &str, text: &str, mapping: Option<&Mapping>, rate_hz: Option<f64>) -> Result<Recording, ParseError> {
    let table = parse_table(name, text)?;
    let mapping = table_mapping(name, &table, mapping)?;
    let time = table.time_column();
    let line_err = |message: String| -> ParseError {
        // `line N: …` messages carry the line; put it where the reader errors keep it.
        if let Some(rest) = message.strip_prefix("line ") {
            if let Some((n, m)) = rest.split_once(": ") {
                if let Ok(line) = n.parse() {
                    return ParseError { file: name.to_string(), line: Some(line), message: m.to_string() };
                }
            }
        }
        fail(name, message)
    };
    let mut used: Vec<usize> = Vec::new();
    for c in &mapping.columns {
        used.push(table.column(&c.source).ok_or_else(|| fail(name, format!("column mapping names '{}', which is not in the header ({})", c.source, table.header.join(", "))))?);
    }
    if let Some((t, _)) = time {
        used.push(t);
    }
    table.check_used(name, &used)?;
    let (values, units) = map_frames(
        table.rows(),
        &|r, c| table.at(r, c),
        &|s| table.column(s).map(|c| (c, table.header[c].clone())).ok_or_else(|| format!("column '{s}' is not in the header")),
        "column",
        &|r| format!("line {}", table.lines[r]),
        &mapping,
    )
    .map_err(line_err)?;
    let timing = match (time, rate_hz) {
        (_, Some(rate)) => Timing::Rate(rate),
        (Some((c, factor)), None) => Timing::Times((0..table.rows()).map(|r| table.at(r, c) * factor).collect()),
        (None, None) => return Err(fail(name, format!("no time column (time_s, time_ms, timestamp…) among {}: give the rate (--rate HZ)", table.header.join(", ")))),
    };
    let what = time.map_or("the rate".to_string(), |(c, _)| format!("column {}", table.header[c]));
    let (time_s, clock_restarts) = time_axis(&timing, table.rows(), &what).map_err(|m| {
        // Time errors name a row; give the file line instead.
        match m.split_once(": row ").and_then(|(w, rest)| rest.split_once(": ").map(|(r, m)| (w.to_string(), r.parse::<usize>().ok(), m.to_string()))) {
            Some((w, Some(r), m)) if r >= 1 && r <= table.rows() => ParseError { file: name.to_string(), line: Some(table.lines[r - 1]), message: format!("{w}: {m}") },
            _ => fail(name, m),
        }
    })?;
    let shown: Vec<&str> = mapping.columns.iter().map(|c| c.source.as_str()).collect();
    let detail = format!(
        "{} of {} columns mapped ({}){}",
        shown.len(),
        table.header.len(),
        match mapping.units {
            Units::Radians => "radians",
            Units::Degrees => "degrees",
            Units::Counts => "counts",
        },
        time.map_or(String::new(), |(c, _)| format!(", time from {}", table.header[c]))
    );
    debug_assert!(values.len() == table.rows() * N_SENSORS);
    Ok(Recording {
        name: name.to_string(),
        format: if table.tsv { SourceFormat::Tsv } else { SourceFormat::Csv },
        detail,
        values,
        units,
        time_s,
        clock_restarts,
        annotation: None,
    })
}

/// Writes `trial` as CSV in the layout read with no questions: `time_s` then the 23
/// GraspDB14 sensor names, values with 5 decimals (the database's), times with 6.
pub fn write_table(trial: &crate::io::graspdb14::Trial) -> String {
    use std::fmt::Write;
    let mut out = String::with_capacity(trial.n_frames() * 200);
    out.push_str("time_s");
    for n in crate::io::graspdb14::SENSOR_NAMES {
        out.push(',');
        out.push_str(n);
    }
    out.push('\n');
    for (i, t) in trial.time_s.iter().enumerate() {
        let _ = write!(out, "{t:.6}");
        for v in trial.frame(i) {
            let _ = write!(out, ",{v:.5}");
        }
        out.push('\n');
    }
    out
}
