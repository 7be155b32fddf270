//! Recordings other than GraspDB14 text, made into trials (docs/formats.md, "Other
//! recordings"): MATLAB files ([`mat_layout`]: a chosen variable or NinaPro's session
//! layout, [`ninapro`]) and CSV/TSV logs ([`table`]). Each gives frames of the 23 GraspDB14
//! columns with their times, the way [`super::graspdb14::Trial`] holds them, so everything
//! after reading (playback, segmentation, annotation, evaluation) is the same for every
//! source.
//!
//! The shared steps live here:
//! - a [`Mapping`] says which source column is which GraspDB14 sensor, its unit (radians,
//!   degrees, raw counts) and its sign; columns it does not name read 0 rad (a constant
//!   does not change the segmentation);
//! - [`time_axis`] turns a time vector into seconds since the first frame, or a rate into
//!   `i / rate`; the sample rate and dropped samples then follow as for GraspDB14 files.
//!
//! Decisions (also in docs/formats.md):
//! - A non-finite value (NaN, Inf) anywhere in a mapped column or the time column is an
//!   error naming the row (1-based) and the column; nothing of the file is imported.
//! - A time vector that goes back (a clock that restarts with each take, as multi-take
//!   exports do) is joined: the frames after the restart continue one sampling period (the
//!   median positive step) after the frame before it. [`Recording::clock_restarts`] counts
//!   the joins. Timestamps may repeat.
//! - Raw counts stay counts here ([`super::graspdb14::AngleUnits::RawCounts`]); turning
//!   them into angles needs a calibration, which is the glove layer's
//!   (`glove::import`).
use super::graspdb14::{parse_file_name, Annotation, AngleUnits, ParseError, Trial, N_SENSORS, SENSOR_NAMES};
use serde::{Deserialize, Serialize};

pub mod mat_layout;
pub mod ninapro;
pub mod table;
#[cfg(test)]
mod tests;

/// Where a trial came from, as the library and `handseg info` show it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SourceFormat {
    /// GraspDB14 text (`.txt`).
    Graspdb14,
    /// A NinaPro session (MAT v5).
    Ninapro,
    /// Any other MATLAB layout (MAT v5).
    Mat,
    /// Comma (or semicolon) separated text with a header row.
    Csv,
    /// Tab separated text with a header row.
    Tsv,
}

impl SourceFormat {
    /// How the library lists it: `GraspDB14`, `NinaPro MAT`, `MAT`, `CSV`, `TSV`.
    pub fn label(self) -> &'static str {
        match self {
            SourceFormat::Graspdb14 => "GraspDB14",
            SourceFormat::Ninapro => "NinaPro MAT",
            SourceFormat::Mat => "MAT",
            SourceFormat::Csv => "CSV",
            SourceFormat::Tsv => "TSV",
        }
    }
}

/// The unit of a source column.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum Units {
    /// Radians (GraspDB14's unit).
    #[default]
    Radians,
    /// Degrees.
    Degrees,
    /// Raw sensor counts (a calibration turns them into angles).
    Counts,
}

impl Units {
    /// Reads `rad`, `radians`, `deg`, `degrees`, `counts`, `raw`.
    pub fn parse(s: &str) -> Option<Units> {
        match s.to_ascii_lowercase().as_str() {
            "rad" | "radians" => Some(Units::Radians),
            "deg" | "degrees" => Some(Units::Degrees),
            "counts" | "raw" => Some(Units::Counts),
            _ => None,
        }
    }
}

/// One mapped column: the source column, the sensor it feeds, and a sign.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ColumnMap {
    /// The source column: its header name (CSV) or its 0-based number.
    pub source: String,
    /// The GraspDB14 column 0…22 it feeds.
    pub sensor: usize,
    /// −1 flips the sign (GraspDB14 stores flexion negative), 1 keeps it.
    #[serde(default = "one")]
    pub sign: f64,
}

fn one() -> f64 {
    1.0
}

/// Which source column is which sensor, in what unit (module docs).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
pub struct Mapping {
    /// Unit of every mapped column.
    #[serde(default)]
    pub units: Units,
    /// The mapped columns; a sensor may appear once.
    pub columns: Vec<ColumnMap>,
}

impl Mapping {
    /// The identity mapping of the first `n` (≤ 23) columns in radians: column k is sensor k.
    pub fn identity(n: usize) -> Mapping {
        Mapping {
            units: Units::Radians,
            columns: (0..n.min(N_SENSORS)).map(|k| ColumnMap { source: k.to_string(), sensor: k, sign: 1.0 }).collect(),
        }
    }

    /// The 22 columns of a CyberGlove in its hardware order (GraspDB14's order without
    /// I-AA, column 7) as counts.
    pub fn cyberglove22() -> Mapping {
        let columns = (0..22).map(|k| ColumnMap { source: k.to_string(), sensor: if k < 7 { k } else { k + 1 }, sign: 1.0 }).collect();
        Mapping { units: Units::Counts, columns }
    }

    /// Reads the command line's `COL=SENSOR,COL=-SENSOR,…` (sensor by GraspDB14 name or
    /// 0…22; a `-` flips the sign; `COL` a header name or a 0-based column number).
    pub fn parse_pairs(text: &str, units: Units) -> Result<Mapping, String> {
        let mut columns = Vec::new();
        for pair in text.split(',').map(str::trim).filter(|p| !p.is_empty()) {
            let (source, sensor) = pair.rsplit_once('=').ok_or_else(|| format!("mapping '{pair}': expected COLUMN=SENSOR"))?;
            let (sign, sensor) = match sensor.trim().strip_prefix('-') {
                Some(s) => (-1.0, s),
                None => (1.0, sensor.trim()),
            };
            let c = sensor_index(sensor).ok_or_else(|| format!("mapping '{pair}': unknown sensor '{sensor}' (a GraspDB14 name such as I-MCPJ, a0…a22 or 0…22)"))?;
            columns.push(ColumnMap { source: source.trim().to_string(), sensor: c, sign });
        }
        let m = Mapping { units, columns };
        m.check()?;
        Ok(m)
    }

    /// Every sensor at most once, signs ±1, at least one column.
    pub fn check(&self) -> Result<(), String> {
        if self.columns.is_empty() {
            return Err("the column mapping maps no column".into());
        }
        let mut seen = [false; N_SENSORS];
        for c in &self.columns {
            if c.sensor >= N_SENSORS {
                return Err(format!("column mapping: sensor {} is not 0…22", c.sensor));
            }
            if std::mem::replace(&mut seen[c.sensor], true) {
                return Err(format!("column mapping: sensor {} is mapped twice", SENSOR_NAMES[c.sensor]));
            }
            if c.sign != 1.0 && c.sign != -1.0 {
                return Err(format!("column mapping: sign {} of {} is not 1 or -1", c.sign, c.source));
            }
        }
        Ok(())
    }

    /// Factor from source values to the unit the trial stores (radians, or counts).
    fn scale(&self) -> f64 {
        match self.units {
            Units::Degrees => std::f64::consts::PI / 180.0,
            Units::Radians | Units::Counts => 1.0,
        }
    }
}

/// The GraspDB14 column of a sensor named by its GraspDB14 name (any case), `aN` or `N`.
pub fn sensor_index(name: &str) -> Option<usize> {
    let n = name.trim();
    let digits = n.strip_prefix('a').or_else(|| n.strip_prefix('A')).unwrap_or(n);
    if let Ok(k) = digits.parse::<usize>() {
        return (k < N_SENSORS).then_some(k);
    }
    SENSOR_NAMES.iter().position(|s| s.eq_ignore_ascii_case(n))
}

/// How the frames are timed.
#[derive(Debug, Clone, PartialEq)]
pub enum Timing {
    /// One time per frame, in seconds (any origin).
    Times(Vec<f64>),
    /// A fixed rate, Hz.
    Rate(f64),
}

/// A recording read from a file, before it becomes a [`Trial`].
#[derive(Debug, Clone, PartialEq)]
pub struct Recording {
    /// The trial's name (the file name, with a cell or repetition suffix where one file
    /// gives several trials).
    pub name: String,
    /// Where it came from.
    pub format: SourceFormat,
    /// What in the file it is (`variable glove`, `cell X{2,3}`, `columns time_s, a0…a22`).
    pub detail: String,
    /// Frame-major `n × 23` values: radians, or counts when `units == Counts` (NaN for
    /// sensors a device lacks).
    pub values: Vec<f64>,
    /// Unit of `values`.
    pub units: Units,
    /// Seconds since the first frame.
    pub time_s: Vec<f64>,
    /// Times the clock went back and the frames were joined (module docs).
    pub clock_restarts: usize,
    /// Labels the file carries (NinaPro's `restimulus`), as an annotation.
    pub annotation: Option<Annotation>,
}

impl Recording {
    /// Number of frames.
    pub fn n_frames(&self) -> usize {
        self.time_s.len()
    }

    /// The trial: values in radians (counts stay counts, [`AngleUnits::RawCounts`]; NaN
    /// becomes 0), metadata from the name, rate and dropped samples from the times.
    pub fn into_trial(self) -> Trial {
        let (rate_hz, dropped_samples) = super::graspdb14::estimate_timing(&self.time_s);
        let n = self.time_s.len();
        let units = if self.units == Units::Counts { AngleUnits::RawCounts } else { AngleUnits::Radians };
        let angles_rad = self.values.into_iter().map(|v| if v.is_finite() { v } else { 0.0 }).collect();
        Trial {
            meta: parse_file_name(&self.name),
            name: self.name,
            units,
            angles_rad,
            switch: vec![0; n],
            time_s: self.time_s,
            rate_hz,
            dropped_samples,
        }
    }
}

/// Largest frame count of one recording (about 46 minutes at 100 Hz, 13 at 170 Hz): the
/// browser holds every frame's joint positions.
pub const MAX_FRAMES: usize = 280_000;

/// Seconds since the first frame from `timing` for `n` frames, and the number of clock
/// restarts joined (module docs). `what` names the time source in errors.
pub fn time_axis(timing: &Timing, n: usize, what: &str) -> Result<(Vec<f64>, usize), String> {
    match timing {
        Timing::Rate(rate) => {
            if !(rate.is_finite() && *rate > 0.0) {
                return Err(format!("rate {rate} Hz is not a positive number"));
            }
            Ok(((0..n).map(|i| i as f64 / rate).collect(), 0))
        }
        Timing::Times(t) => {
            if t.len() != n {
                return Err(format!("{what} has {} values for {n} frames", t.len()));
            }
            if let Some(i) = t.iter().position(|v| !v.is_finite()) {
                return Err(format!("{what}: row {}: time {} is not a number", i + 1, t[i]));
            }
            let mut steps: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).filter(|s| *s > 0.0).collect();
            steps.sort_by(f64::total_cmp);
            let period = steps.get(steps.len() / 2).copied().unwrap_or(0.0);
            let mut out = Vec::with_capacity(n);
            let mut shift = -t.first().copied().unwrap_or(0.0);
            let mut restarts = 0usize;
            for (i, &v) in t.iter().enumerate() {
                if i > 0 && v < t[i - 1] {
                    restarts += 1;
                    shift = out[i - 1] + period - v;
                }
                out.push(v + shift);
            }
            Ok((out, restarts))
        }
    }
}

/// Resolves a [`ColumnMap::source`] to (column, label for errors).
pub(crate) type ColumnOf<'a> = &'a dyn Fn(&str) -> Result<(usize, String), String>;

/// The frames of a matrix of `rows` rows (`value(row, column)`) through `mapping`, into a
/// [`Recording`]. `column_of` resolves a [`ColumnMap::source`] to a column; `row_name`
/// names a row in errors (`row 17`, `line 18`).
pub(crate) fn map_frames(
    rows: usize,
    value: &dyn Fn(usize, usize) -> f64,
    column_of: ColumnOf<'_>,
    column_label: &str,
    row_name: &dyn Fn(usize) -> String,
    mapping: &Mapping,
) -> Result<(Vec<f64>, Units), String> {
    mapping.check()?;
    if rows == 0 {
        return Err("no frames".into());
    }
    if rows > MAX_FRAMES {
        return Err(format!("{rows} frames; the limit is {MAX_FRAMES}"));
    }
    let scale = mapping.scale();
    let resolved: Vec<(usize, String, usize, f64)> = mapping
        .columns
        .iter()
        .map(|c| column_of(&c.source).map(|(col, label)| (col, label, c.sensor, c.sign * scale)))
        .collect::<Result<_, _>>()?;
    let fill = if mapping.units == Units::Counts { f64::NAN } else { 0.0 };
    let mut out = vec![fill; rows * N_SENSORS];
    for r in 0..rows {
        for (col, label, sensor, factor) in &resolved {
            let v = value(r, *col);
            if !v.is_finite() {
                return Err(format!("{}: {column_label} {label}: {v} is not a number (NaN or infinite values are not imported)", row_name(r)));
            }
            out[r * N_SENSORS + sensor] = v * factor;
        }
    }
    Ok((out, mapping.units))
}

/// An error of `file`, not tied to a line.
pub(crate) fn fail(file: &str, message: impl Into<String>) -> ParseError {
    ParseError { file: file.to_string(), line: None, message: message.into() }
}
