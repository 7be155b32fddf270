//! Reading a GraspDB14 trial (paper §3; docs/formats.md, "GraspDB14 trials"): the date and
//! time columns into seconds since the first frame, the sample rate and dropped samples
//! from the timestamps, the angles and their units.
use super::names::parse_file_name;
use super::{check_size, numbered_lines, AngleUnits, ParseError, Trial, N_COLUMNS, N_SENSORS, RAW_COUNT_THRESHOLD, SENSOR_NAMES};
use serde::Serialize;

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
    /// Start used by [`super::write_trial`] when a trial carries none (generated data).
    pub const DEFAULT: RecordingStart = RecordingStart {
        year: 2014,
        month: 1,
        day: 1,
        hour: 0,
        minute: 0,
        second: 0.0,
    };
}

const TIME_COLUMNS: [&str; 6] = ["year", "month", "day", "hour", "minute", "seconds"];

/// Days since 1970-01-01 of a proleptic Gregorian date (H. Hinnant's algorithm).
pub(super) fn days_from_civil(year: i32, month: u32, day: u32) -> i64 {
    let y = i64::from(year) - i64::from(month <= 2);
    let era = y.div_euclid(400);
    let yoe = y - era * 400;
    let m = i64::from(month);
    let doy = (153 * (if m > 2 { m - 3 } else { m + 9 }) + 2) / 5 + i64::from(day) - 1;
    let doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
    era * 146_097 + doe - 719_468
}

/// Inverse of [`days_from_civil`]: (year, month, day).
pub(super) fn civil_from_days(days: i64) -> (i64, u32, u32) {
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
pub(crate) fn estimate_timing(time_s: &[f64]) -> (f64, usize) {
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
