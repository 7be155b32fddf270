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
use crate::base::interval::Interval;
use serde::Serialize;
use std::fmt;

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

/// Object names by GraspDB14 object id 1…16 (docs/method.md §1; index = id − 1).
pub const OBJECT_NAMES: [&str; 16] = [
    "ball",
    "pen",
    "bottle",
    "mug",
    "glass",
    "bowl",
    "cube",
    "business card",
    "oval jar",
    "bottle crate",
    "classic notebook",
    "small cylinder",
    "large cylinder",
    "carton lying",
    "carton standing",
    "bottle cap",
];

/// Grasp names of the Feix et al. GRASP taxonomy, ids 1…33 (index = id − 1). The 25 used
/// in controlled transport are listed in paper Table 1 (which prints grasp 4 as
/// "abducted thumb"; the taxonomy's name is "adducted thumb").
pub const FEIX_GRASP_NAMES: [&str; 33] = [
    "large diameter",
    "small diameter",
    "medium wrap",
    "adducted thumb",
    "light tool",
    "prismatic 4 finger",
    "prismatic 3 finger",
    "prismatic 2 finger",
    "palmar pinch",
    "power disk",
    "power sphere",
    "precision disk",
    "precision sphere",
    "tripod",
    "fixed hook",
    "lateral",
    "index finger extension",
    "extension type",
    "distal type",
    "writing tripod",
    "tripod variation",
    "parallel extension",
    "adduction grip",
    "tip pinch",
    "lateral tripod",
    "sphere 4 finger",
    "quadpod",
    "sphere 3 finger",
    "stick",
    "palmar",
    "ring",
    "ventral",
    "inferior pincer",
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

/// Recording set-up of a GraspDB14 trial (paper §3), from the file name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
pub enum Setup {
    /// `ex01`: uncontrolled transport of an object.
    Uncontrolled,
    /// `ex02`: single actions (open, interaction, close, close tightly) with one hand.
    SingleAction,
    /// `ex03`: controlled transport with a prescribed Feix grasp.
    Controlled,
    /// `calib`: the subject's calibration stream.
    Calibration,
    /// The name follows none of the database's patterns.
    #[default]
    Unknown,
}

/// The single action of an `ex02` trial (letter after the object id).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum Ex02Action {
    /// `o`: open.
    Open,
    /// `i`: interaction.
    Interaction,
    /// `s`: close.
    Close,
    /// `f`: close tightly.
    CloseTightly,
}

/// The acting hand of an `ex02` trial.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum Hand {
    /// `l`
    Left,
    /// `r`
    Right,
}

/// Date and time of a trial's first frame, as written in its first row.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RecordingStart {
    /// Year, e.g. 2014.
    pub year: i32,
    /// Month 1…12.
    pub month: u32,
    /// Day of the month 1…31.
    pub day: u32,
    /// Hour 0…23.
    pub hour: u32,
    /// Minute 0…59.
    pub minute: u32,
    /// Seconds within the minute, 0 ≤ s < 61.
    pub second: f64,
}

impl RecordingStart {
    /// Start used by [`write_trial`] when a trial carries none (generated data).
    pub const DEFAULT: RecordingStart = RecordingStart {
        year: 2014,
        month: 1,
        day: 1,
        hour: 0,
        minute: 0,
        second: 0.0,
    };
}

/// Trial metadata: parsed from the file name ([`parse_file_name`]), plus the recording
/// start from the first row when read by [`parse_trial`].
#[derive(Debug, Clone, PartialEq, Default, Serialize)]
pub struct TrialMeta {
    /// Recording set-up (`ex01`, `ex02`, `ex03`, `calib`).
    pub setup: Setup,
    /// GraspDB14 object id (1…16); `None` when absent or 0 ("no object").
    pub object_id: Option<u32>,
    /// Object name for `object_id` ([`OBJECT_NAMES`]); `None` for unknown ids.
    pub object_name: Option<String>,
    /// Feix taxonomy grasp id (`ex03` only).
    pub grasp_id: Option<u32>,
    /// Feix grasp name ([`FEIX_GRASP_NAMES`]).
    pub grasp_name: Option<String>,
    /// Subject number from `suNN`.
    pub subject: Option<u32>,
    /// Trial number (the number after `rad`/`raw`).
    pub trial: Option<u32>,
    /// `ex02` action.
    pub action: Option<Ex02Action>,
    /// `ex02` acting hand.
    pub hand: Option<Hand>,
    /// Date and time of the first frame; `None` for metadata from a name alone.
    pub recorded_at: Option<RecordingStart>,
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


/// The annotation sidecar's name for a trial file: `<stem>_annot.txt` beside it.
pub fn annotation_file_name(trial_name: &str) -> String {
    let stem = trial_name.strip_suffix(".txt").unwrap_or(trial_name);
    format!("{stem}_annot.txt")
}

// ---------------------------------------------------------------------------------------
// File names

/// Metadata from a GraspDB14 file name (directories and a leading `r_` are ignored):
/// `<obj>_ex01-rad-<trial>-grasp-su<NN>`, `<obj>_<feix>_ex03-rad-<trial>-grasp-su<NN>`,
/// `<obj>_<o|i|s|f>_<l|r>_ex02-rad-<trial>-grasp-su<NN>`, `00_calib-rad-su<NN>`.
/// Names that fit none of these give [`Setup::Unknown`] with the fields left `None`.
pub fn parse_file_name(name: &str) -> TrialMeta {
    let base = name
        .rsplit(['/', '\\'])
        .next()
        .unwrap_or(name)
        .to_ascii_lowercase();
    let base = base.strip_suffix(".txt").unwrap_or(&base);
    let base = base.strip_suffix("_annot").unwrap_or(base);
    let base = base.strip_prefix("r_").unwrap_or(base);
    let mut meta = TrialMeta::default();

    // Prefix fields separated by '_' up to the set-up token (exNN… or calib…).
    let parts: Vec<&str> = base.split('_').collect();
    let Some(setup_at) = parts
        .iter()
        .position(|p| p.starts_with("ex") || p.starts_with("calib"))
    else {
        return meta;
    };
    let prefix = &parts[..setup_at];
    let rest = parts[setup_at..].join("_");
    let pieces: Vec<&str> = rest.split('-').collect();
    let setup_token = pieces.first().copied().unwrap_or("");
    let setup = match setup_token {
        "ex01" => Setup::Uncontrolled,
        "ex02" => Setup::SingleAction,
        "ex03" => Setup::Controlled,
        "calib" => Setup::Calibration,
        _ => return meta,
    };
    let number = |s: &str| -> Option<u32> {
        if !s.is_empty() && s.bytes().all(|b| b.is_ascii_digit()) {
            s.parse().ok()
        } else {
            None
        }
    };
    // Prefix: object id, then the set-up's own fields.
    let expected_prefix = match setup {
        Setup::Uncontrolled => 1,
        Setup::Controlled => 2,
        Setup::SingleAction => 3,
        _ => 1,
    };
    if prefix.len() != expected_prefix || number(prefix[0]).is_none() {
        return meta;
    }
    meta.setup = setup;
    meta.object_id = number(prefix[0]).filter(|&id| id != 0);
    match setup {
        Setup::Controlled => meta.grasp_id = number(prefix[1]),
        Setup::SingleAction => {
            meta.action = match prefix[1] {
                "o" => Some(Ex02Action::Open),
                "i" => Some(Ex02Action::Interaction),
                "s" => Some(Ex02Action::Close),
                "f" => Some(Ex02Action::CloseTightly),
                _ => None,
            };
            meta.hand = match prefix[2] {
                "l" => Some(Hand::Left),
                "r" => Some(Hand::Right),
                _ => None,
            };
        }
        _ => {}
    }
    // The database's tools: Feix grasp 14 (tripod) is always on the bottle cap (object 16).
    if meta.grasp_id == Some(14) {
        meta.object_id = Some(16);
    }
    // Suffix pieces: [variant] rad|raw <trial> grasp|rest su<NN>.
    if let Some(unit_at) = pieces.iter().position(|p| *p == "rad" || *p == "raw") {
        meta.trial = pieces.get(unit_at + 1).and_then(|p| number(p));
    }
    meta.subject = pieces
        .iter()
        .find_map(|p| p.strip_prefix("su").and_then(number));
    meta.object_name = meta
        .object_id
        .and_then(|id| OBJECT_NAMES.get((id as usize).wrapping_sub(1)))
        .map(|s| s.to_string());
    meta.grasp_name = meta
        .grasp_id
        .and_then(|id| FEIX_GRASP_NAMES.get((id as usize).wrapping_sub(1)))
        .map(|s| s.to_string());
    meta
}

// ---------------------------------------------------------------------------------------
// Trials

/// Lines of `text` with their 1-based numbers, a trailing `\r` removed.
fn numbered_lines(text: &str) -> impl Iterator<Item = (usize, &str)> {
    text.split('\n')
        .enumerate()
        .map(|(i, l)| (i + 1, l.strip_suffix('\r').unwrap_or(l)))
}

fn check_size(name: &str, text: &str) -> Result<(), ParseError> {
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

const TIME_COLUMNS: [&str; 6] = ["year", "month", "day", "hour", "minute", "seconds"];

/// Days since 1970-01-01 of a proleptic Gregorian date (H. Hinnant's algorithm).
fn days_from_civil(year: i32, month: u32, day: u32) -> i64 {
    let y = i64::from(year) - i64::from(month <= 2);
    let era = y.div_euclid(400);
    let yoe = y - era * 400;
    let m = i64::from(month);
    let doy = (153 * (if m > 2 { m - 3 } else { m + 9 }) + 2) / 5 + i64::from(day) - 1;
    let doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
    era * 146_097 + doe - 719_468
}

/// Inverse of [`days_from_civil`]: (year, month, day).
fn civil_from_days(days: i64) -> (i64, u32, u32) {
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = (doy - (153 * mp + 2) / 5 + 1) as u32;
    let month = if mp < 10 { mp + 3 } else { mp - 9 } as u32;
    (yoe + era * 400 + i64::from(month <= 2), month, day)
}

fn days_in_month(year: i32, month: u32) -> u32 {
    match month {
        4 | 6 | 9 | 11 => 30,
        2 if (year % 4 == 0 && year % 100 != 0) || year % 400 == 0 => 29,
        2 => 28,
        _ => 31,
    }
}

/// Parses one trial row's date/time; returns the start and whole seconds since 1970.
fn parse_time(
    cols: &[&str],
    err: &dyn Fn(String) -> ParseError,
) -> Result<(RecordingStart, i64), ParseError> {
    let mut ints = [0i64; 5];
    for (k, slot) in ints.iter_mut().enumerate() {
        let tok = cols.get(k).copied().unwrap_or("");
        *slot = tok.parse::<i64>().map_err(|_| {
            err(format!(
                "column {} ({}): '{}' is not an integer",
                k + 1,
                TIME_COLUMNS[k],
                tok
            ))
        })?;
    }
    let [year, month, day, hour, minute] = ints;
    let range = |k: usize, v: i64, lo: i64, hi: i64| -> Result<(), ParseError> {
        if v < lo || v > hi {
            Err(err(format!(
                "column {} ({}): {} is outside {}…{}",
                k + 1,
                TIME_COLUMNS[k],
                v,
                lo,
                hi
            )))
        } else {
            Ok(())
        }
    };
    range(0, year, 1, 9999)?;
    range(1, month, 1, 12)?;
    range(
        2,
        day,
        1,
        i64::from(days_in_month(year as i32, month as u32)),
    )?;
    range(3, hour, 0, 23)?;
    range(4, minute, 0, 59)?;
    let tok = cols.get(5).copied().unwrap_or("");
    let second: f64 = tok
        .parse()
        .map_err(|_| err(format!("column 6 (seconds): '{tok}' is not a number")))?;
    if !(0.0..61.0).contains(&second) {
        return Err(err(format!(
            "column 6 (seconds): '{tok}' is outside 0 ≤ s < 61"
        )));
    }
    let start = RecordingStart {
        year: year as i32,
        month: month as u32,
        day: day as u32,
        hour: hour as u32,
        minute: minute as u32,
        second,
    };
    let whole =
        days_from_civil(start.year, start.month, start.day) * 86_400 + hour * 3600 + minute * 60;
    Ok((start, whole))
}

/// Parses a GraspDB14 trial file (layout in the module docs). `name` is the file name
/// (it gives [`Trial::meta`] and appears in errors).
pub fn parse_trial(name: &str, text: &str) -> Result<Trial, ParseError> {
    check_size(name, text)?;
    let guess = text.len() / 240 + 1;
    let mut angles_rad = Vec::with_capacity(guess * N_SENSORS);
    let mut switch = Vec::with_capacity(guess);
    let mut time_s = Vec::with_capacity(guess);
    let mut first: Option<(RecordingStart, i64)> = None;
    let mut max_abs = 0.0f64;
    for (line_no, line) in numbered_lines(text) {
        if line.trim().is_empty() {
            continue;
        }
        let err = |message: String| ParseError::new(name, Some(line_no), message);
        let mut cols = [""; N_COLUMNS];
        let mut found = 0usize;
        for tok in line.split_ascii_whitespace() {
            if let Some(slot) = cols.get_mut(found) {
                *slot = tok;
            }
            found += 1;
        }
        if found != N_COLUMNS {
            return Err(err(format!(
                "expected {N_COLUMNS} columns (6 date/time, switch, {N_SENSORS} sensors), found {found}"
            )));
        }
        let (start, whole) = parse_time(&cols, &err)?;
        let sw_tok = cols[6];
        let sw: i32 = sw_tok
            .parse()
            .map_err(|_| err(format!("column 7 (switch): '{sw_tok}' is not an integer")))?;
        for (k, tok) in cols[7..].iter().enumerate() {
            let v: f64 = tok.parse().map_err(|_| {
                err(format!(
                    "column {} (sensor {} {}): '{}' is not a number",
                    k + 8,
                    k,
                    SENSOR_NAMES[k],
                    tok
                ))
            })?;
            if !v.is_finite() {
                return Err(err(format!(
                    "column {} (sensor {} {}): '{}' is not finite",
                    k + 8,
                    k,
                    SENSOR_NAMES[k],
                    tok
                )));
            }
            max_abs = max_abs.max(v.abs());
            angles_rad.push(v);
        }
        let (first_start, first_whole) = *first.get_or_insert((start, whole));
        let t = (whole - first_whole) as f64 + (start.second - first_start.second);
        if let Some(&prev) = time_s.last() {
            if t < prev {
                return Err(err(format!(
                    "timestamp goes back {:.3} s before the previous frame's (timestamps must not decrease)",
                    prev - t
                )));
            }
        }
        time_s.push(t);
        switch.push(sw);
    }
    let Some((start, _)) = first else {
        return Err(ParseError::new(name, None, "empty file: no frames"));
    };
    let mut meta = parse_file_name(name);
    meta.recorded_at = Some(start);
    let units = if name.to_ascii_lowercase().contains("-raw-") || max_abs > RAW_COUNT_THRESHOLD {
        AngleUnits::RawCounts
    } else {
        AngleUnits::Radians
    };
    let (rate_hz, dropped_samples) = estimate_timing(&time_s);
    Ok(Trial {
        name: name.to_string(),
        meta,
        units,
        angles_rad,
        switch,
        time_s,
        rate_hz,
        dropped_samples,
    })
}

fn median(values: &mut [f64]) -> Option<f64> {
    if values.is_empty() {
        return None;
    }
    values.sort_by(f64::total_cmp);
    let n = values.len();
    Some(if n % 2 == 1 {
        values[n / 2]
    } else {
        0.5 * (values[n / 2 - 1] + values[n / 2])
    })
}

/// Frames per span used to measure the sampling period (one second at 60 Hz).
const PERIOD_SPAN_FRAMES: usize = 60;

/// (rate_hz, dropped_samples) from monotone timestamps; see [`Trial::rate_hz`] and
/// [`Trial::dropped_samples`].
fn estimate_timing(time_s: &[f64]) -> (f64, usize) {
    let n = time_s.len();
    let duration = time_s.last().copied().unwrap_or(0.0);
    if n < 2 || duration <= 0.0 {
        return (0.0, 0);
    }
    let k = PERIOD_SPAN_FRAMES.min(n - 1);
    let mut spans: Vec<f64> = time_s
        .windows(k + 1)
        .map(|w| (w[k] - w[0]) / k as f64)
        .collect();
    let period = match median(&mut spans) {
        Some(p) if p > 0.0 => p,
        _ => return ((n - 1) as f64 / duration, 0),
    };
    let steps = time_s.windows(2).map(|w| w[1] - w[0]);
    let mut normal: Vec<f64> = steps.clone().filter(|&s| s < 1.5 * period).collect();
    let tick = median(&mut normal).unwrap_or(period);
    // A clock coarser than the sampling shows normal steps visibly shorter than the period
    // (15.6 ms ticks at 16.7 ms sampling); a gap then is uncertain by one tick.
    let coarse = period - tick > 0.025 * period;
    let mut dropped = 0usize;
    for gap in steps.filter(|&s| s >= 1.5 * period) {
        let missing = if coarse {
            ((gap - tick - 0.1 * period) / period).ceil() - 1.0
        } else {
            (gap / period).round() - 1.0
        };
        if missing >= 1.0 {
            dropped = dropped.saturating_add(missing.min(1e9) as usize);
        }
    }
    let rate = ((n - 1) as f64 + dropped as f64) / duration;
    (rate, dropped)
}

/// Writes a trial in the database's layout: `YYYY MM DD hh mm ss.sssss switch` then each
/// value as `%8.5f` separated by one space, a trailing space, `\n` line ends. Dates count
/// from `meta.recorded_at` ([`RecordingStart::DEFAULT`] when absent). Reading the text
/// back with [`parse_trial`] gives the same values (to 5 decimals) and times (to 10 µs);
/// a real file read and written comes back byte for byte.
pub fn write_trial(t: &Trial) -> String {
    use fmt::Write;
    let start = t.meta.recorded_at.unwrap_or(RecordingStart::DEFAULT);
    let start_day = days_from_civil(start.year, start.month, start.day);
    // Time of day of the first frame in units of 10 µs (the files' 5 decimals).
    let start_units = (i64::from(start.hour) * 3600 + i64::from(start.minute) * 60) * 100_000
        + (start.second * 1e5).round() as i64;
    let mut out = String::with_capacity(t.n_frames() * 240);
    for (i, &ts) in t.time_s.iter().enumerate() {
        let units = start_units.saturating_add((ts * 1e5).round() as i64);
        let day_units = 86_400 * 100_000;
        let (y, mo, d) = civil_from_days(start_day + units.div_euclid(day_units));
        let in_day = units.rem_euclid(day_units);
        let (h, mi, su) = (
            in_day / 360_000_000,
            in_day / 6_000_000 % 60,
            in_day % 6_000_000,
        );
        let sw = t.switch.get(i).copied().unwrap_or(0);
        let _ = write!(
            out,
            "{y:04} {mo:02} {d:02} {h:02} {mi:02} {:02}.{:05} {sw}",
            su / 100_000,
            su % 100_000
        );
        for v in t.frame(i) {
            let _ = write!(out, " {v:8.5}");
        }
        out.push_str(" \n");
    }
    out
}

// ---------------------------------------------------------------------------------------
// Annotations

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

/// Writes an annotation in the database's layout: the header `# interval   annotation`,
/// then `%4d %4d    label` per interval, 1-based inclusive.
pub fn write_annotation(a: &Annotation) -> String {
    let mut out = String::from("# interval   annotation\n");
    for iv in &a.intervals {
        out.push_str(&format!(
            "{:>4} {:>4}    {}\n",
            iv.start_frame + 1,
            iv.end_frame,
            iv.label
        ));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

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
}
