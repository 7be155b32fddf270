//! The simulated glove (docs/gloves.md §2.4) and the way back: a trial's angles → raw counts
//! (the inverse of a [`Calibration`]) → the bytes of a protocol; decoded records →
//! calibrated angles → a GraspDB14 trial, plus a raw sidecar CSV.
//!
//! The glove switch column travels in the CyberGlove status byte when it is on: status
//! `0b01 | switch << 1` (bit 1 = wrist switch, docs/gloves.md §1.2; bit 0 set so the byte is never
//! NUL). Decoding sets the switch column from bit 1 of the status byte, or to 1 without one.
use super::calibration::Calibration;
use super::{layout, GloveError, GloveRecord, Protocol};
use crate::io::graspdb14::{parse_trial, write_trial, AngleUnits, ParseError, Trial, TrialMeta, N_SENSORS};

/// The byte stream a glove with `calibration` would send while the hand moves as `trial`
/// (frames in order, one record each).
pub fn trial_bytes(trial: &Trial, protocol: &Protocol, calibration: &Calibration) -> Result<Vec<u8>, GloveError> {
    trial_records(trial, protocol, calibration).map(|(bytes, _)| bytes)
}

/// [`trial_bytes`] with the end offset (exclusive) of every record in the bytes, one per
/// frame, so a simulated port can send them at the trial's rate.
pub fn trial_records(trial: &Trial, protocol: &Protocol, calibration: &Calibration) -> Result<(Vec<u8>, Vec<usize>), GloveError> {
    if trial.units == AngleUnits::RawCounts {
        return Err(GloveError(format!("{}: the trial holds raw counts, not angles", trial.name)));
    }
    calibration.check()?;
    if calibration.protocol != *protocol {
        return Err(GloveError(format!("the calibration is for {:?}, not {protocol:?}", calibration.protocol)));
    }
    let mut out = Vec::with_capacity(trial.n_frames() * 64);
    let mut ends = Vec::with_capacity(trial.n_frames());
    for i in 0..trial.n_frames() {
        let raw = calibration.raw_from_angles(trial.frame(i));
        let switch = trial.switch.get(i).copied().unwrap_or(1);
        let status = 1 | (u8::from(switch != 0) << 1);
        protocol.encode(&raw, Some(status), i as u64, &mut out)?;
        ends.push(out.len());
    }
    Ok((out, ends))
}

/// The switch column value of a record (module docs).
pub fn switch_of(record: &GloveRecord, protocol: &Protocol) -> i32 {
    match (protocol, record.status) {
        (Protocol::Cyber8 { status_byte: true, .. }, Some(s)) => i32::from((s >> 1) & 1),
        _ => 1,
    }
}

/// A GraspDB14 trial named `name` from decoded records: angles by `calibration`, times from
/// the device clock when every record has one (relative to the first), else `k / rate_hz`.
/// Built by writing the database text and reading it back, so the trial equals the file
/// saved from it.
pub fn records_to_trial(name: &str, records: &[GloveRecord], protocol: &Protocol, calibration: &Calibration, rate_hz: f64) -> Result<Trial, ParseError> {
    let fail = |message: String| ParseError { file: name.to_string(), line: None, message };
    calibration.check().map_err(|e| fail(e.to_string()))?;
    let device: Option<Vec<f64>> = records.iter().map(|r| r.device_time_s).collect();
    let mut angles = Vec::with_capacity(records.len() * N_SENSORS);
    for r in records {
        angles.extend_from_slice(&calibration.angles_rad(&r.columns));
    }
    let switch: Vec<i32> = records.iter().map(|r| switch_of(r, protocol)).collect();
    trial_from_angles(name, angles, switch, device.as_deref(), rate_hz)
}

/// A GraspDB14 trial from calibrated angles (frame-major `n × 23`, rad) and switch values:
/// times from `device_time_s` (relative to the first) when given, else `k / rate_hz`; written
/// as database text and read back (see [`records_to_trial`]).
pub fn trial_from_angles(name: &str, angles_rad: Vec<f64>, switch: Vec<i32>, device_time_s: Option<&[f64]>, rate_hz: f64) -> Result<Trial, ParseError> {
    let fail = |message: String| ParseError { file: name.to_string(), line: None, message };
    if !(rate_hz.is_finite() && rate_hz > 0.0) {
        return Err(fail(format!("sample rate {rate_hz} Hz is not a positive number")));
    }
    let n = switch.len();
    if n == 0 || angles_rad.len() != n * N_SENSORS {
        return Err(fail(format!("{n} frames with {} angle values: nothing to write", angles_rad.len())));
    }
    let time_s: Vec<f64> = match device_time_s {
        Some(t) if t.len() == n && n > 0 => t.iter().map(|&s| s - t[0]).collect(),
        _ => (0..n).map(|k| k as f64 / rate_hz).collect(),
    };
    let draft = Trial {
        name: name.to_string(),
        meta: TrialMeta::default(),
        units: AngleUnits::Radians,
        angles_rad,
        switch,
        time_s,
        rate_hz,
        dropped_samples: 0,
    };
    parse_trial(name, &write_trial(&draft))
}

/// The raw values as CSV for the sidecar beside a recorded trial: a header
/// `frame,device_time_s,status,<channel names>` and one line per record (frame 1-based as
/// in GraspDB14 files; empty fields for absent values).
pub fn raw_sidecar_csv(records: &[GloveRecord], protocol: &Protocol) -> String {
    use std::fmt::Write;
    let mut out = String::from("frame,device_time_s,status");
    for name in layout::channel_names(protocol) {
        out.push(',');
        out.push_str(&name);
    }
    out.push('\n');
    for (k, r) in records.iter().enumerate() {
        let _ = write!(out, "{}", k + 1);
        out.push(',');
        if let Some(t) = r.device_time_s {
            let _ = write!(out, "{t:.6}");
        }
        out.push(',');
        if let Some(s) = r.status {
            let _ = write!(out, "{s}");
        }
        for v in &r.raw {
            out.push(',');
            if v.is_finite() {
                let _ = write!(out, "{v}");
            }
        }
        out.push('\n');
    }
    out
}

#[cfg(test)]
mod tests {
    use super::super::decode_all;
    use super::*;

    fn tiny_trial() -> Trial {
        let cal = Calibration::default_for(Protocol::Cyber8 { sensors: 22, status_byte: false });
        // Four frames on the default grid (integer counts), switch 1, 0, 1, 1.
        let mut angles = Vec::new();
        for k in 0..4 {
            let mut raw = [0.0; N_SENSORS];
            for (c, r) in raw.iter_mut().enumerate() {
                *r = 100.0 + (k * 7 + c) as f64;
            }
            raw[7] = f64::NAN;
            angles.extend_from_slice(&cal.angles_rad(&raw));
        }
        let draft = Trial {
            name: "t.txt".into(),
            meta: TrialMeta::default(),
            units: AngleUnits::Radians,
            angles_rad: angles,
            switch: vec![1, 0, 1, 1],
            time_s: vec![0.0, 1.0 / 60.0, 2.0 / 60.0, 3.0 / 60.0],
            rate_hz: 60.0,
            dropped_samples: 0,
        };
        parse_trial("t.txt", &write_trial(&draft)).unwrap()
    }

    #[test]
    fn simulated_bytes_decode_to_the_same_trial() {
        let trial = tiny_trial();
        for p in [Protocol::Cyber8 { sensors: 22, status_byte: true }, Protocol::Cyber16 { multiplier: 2 }] {
            let cal = Calibration::default_for(p);
            let bytes = trial_bytes(&trial, &p, &cal).unwrap();
            let (same, ends) = trial_records(&trial, &p, &cal).unwrap();
            assert_eq!(same, bytes);
            assert_eq!(ends.len(), 4);
            assert_eq!(ends.last(), Some(&bytes.len()));
            // Every record alone decodes to one record.
            let mut from = 0;
            for &e in &ends {
                assert_eq!(decode_all(&p, &bytes[from..e]).unwrap().1.good, 1, "{p:?} record ending at {e}");
                from = e;
            }
            let (records, counters) = decode_all(&p, &bytes).unwrap();
            assert_eq!(counters.good, 4);
            let back = records_to_trial("t.txt", &records, &p, &cal, 60.0).unwrap();
            assert_eq!(back.angles_rad, trial.angles_rad, "{p:?}");
            let expect_switch = if matches!(p, Protocol::Cyber8 { .. }) { vec![1, 0, 1, 1] } else { vec![1; 4] };
            assert_eq!(back.switch, expect_switch);
            assert_eq!(back.time_s, trial.time_s);
        }
        let p = Protocol::Cyber8 { sensors: 18, status_byte: false };
        let e = trial_bytes(&trial, &p, &Calibration::default_for(Protocol::Cyber16 { multiplier: 2 })).unwrap_err();
        assert!(e.to_string().contains("calibration is for"), "{e}");
        let (records, _) = decode_all(&p, &trial_bytes(&trial, &p, &Calibration::default_for(p)).unwrap()).unwrap();
        let csv = raw_sidecar_csv(&records, &p);
        let mut lines = csv.lines();
        assert!(lines.next().unwrap().starts_with("frame,device_time_s,status,T-TMCJ,T-MCPJ"));
        assert_eq!(lines.next().unwrap().split(',').count(), 3 + 18);
        assert!(records_to_trial("t.txt", &[], &p, &Calibration::default_for(p), 60.0).is_err());
    }
}
