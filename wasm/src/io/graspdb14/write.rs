//! Writing trials and annotations in the database's own text layout (what the readers
//! read back unchanged: the generated database and recorded glove streams).
use super::trial::{civil_from_days, days_from_civil};
use super::{Annotation, RecordingStart, Trial};
use std::fmt;

/// Writes a trial in the database's layout: `YYYY MM DD hh mm ss.sssss switch` then each
/// value as `%8.5f` separated by one space, a trailing space, `\n` line ends. Dates count
/// from `meta.recorded_at` ([`RecordingStart::DEFAULT`] when absent). Reading the text
/// back with [`super::parse_trial`] gives the same values (to 5 decimals) and times (to 10 µs);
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
