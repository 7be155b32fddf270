//! Raw glove counts → GraspDB14 joint angles (docs/gloves.md §1.5).
//!
//! A [`Calibration`] maps each of the 23 columns linearly, `angle = gain·raw + offset`
//! (rad, **flexion negative** as in the database), then fills what the device does not
//! measure the way the database did (rules measured on the real files, `synth::postures`):
//! - **Estimated DIPs** (an 18-sensor glove, OpenGloves without DIP joints): the database
//!   writes `DIP = 0.32·PIP·|PIP + 0.53124|` of the same finger's PIP
//!   ([`crate::synth::postures::dip_from_pip`]); we do the same.
//! - **I-AA** (never measured, no CyberGlove has it): `I-AA = −2.03226·MI-AA − RM-AA`
//!   ([`crate::synth::postures::index_abduction`]). Neither drives the hand model (a DIP
//!   angle moves only the fingertip, I-AA is not applied), so both only make recordings look
//!   like the database's files.
//! - Anything else missing (OpenGloves has no wrist or palm arch) takes `missing_rad`
//!   (0 = neutral; a constant does not change the segmentation).
//!
//! Angles are rounded to the files' 5 decimals, so a live recording equals the GraspDB14
//! file written from it and both segment alike.
//!
//! **Defaults** ([`Calibration::default_for`]): for the CyberGlove the gains are the grid
//! steps of the real GraspDB14 files — every measured value there is an integer multiple
//! of a per-sensor step (e.g. T-TMCJ 0.01584 rad), which is the database glove's own gain
//! in rad per 8-bit count (`synth::sensor::GRID_STEP_RAD`; the abduction steps for MI-AA,
//! RM-AA, LR-AA; a DIP takes its finger's PIP step). The offsets put the range seen in the
//! real files in the middle of 1…254 ([`CYBER8_ZERO_COUNT`]). With them, a real trial
//! encoded as bytes and decoded again comes back exactly (tested). 12-bit counts are 16×
//! finer. OpenGloves: flexions 0…max ↔ +1.0…−2.8 rad, splays 0…max ↔ −1…+1 rad (covering
//! every real value).
//!
//! **Two-pose fit** ([`fit_two_pose`]): raw means of a flat hand on the table and of a fist
//! against target angles of both poses. Default targets ([`PoseTargets::graspdb14`]) come
//! from the real trials: *flat* = the mean of the rest frames (1–24, 234–282) of the
//! annotated trial `01_11_ex03-rad-004-grasp-su04`; *fist* = the mean of the most-flexed real
//! frames: the 177 frames whose sum of the eight finger MCP and PIP angles is the smallest
//! of all real frames (−15.71 rad, the sensors saturate in a held fist), frames 809–985 of
//! the calibration stream `00_calib-rad-su01`. We use real frames, not the
//! skeleton's limits, because the database's flexions exceed them (PIP to −2.35 rad against
//! a 100° limit) and the segmentation radius was tuned on the database's values. Gains are
//! fitted only where a fist bends the joint on every hand — thumb MCP and IP, the finger
//! MCPs, PIPs and measured DIPs ([`GAIN_FIT_COLUMNS`]); the other sensors (thumb roll,
//! abductions, palm arch, wrist) vary with how a person makes a fist, so they keep their
//! gain and take the offset from the flat pose.
//!
//! **Two-point table** ([`Calibration::with_table_csv`]): a CSV
//! `sensor,raw_a,angle_a_rad,raw_b,angle_b_rad` (sensor by GraspDB14 name or column
//! number; `#` comments and a header line allowed), one line per sensor to set; the rest
//! keep their values. Saved per glove and person as JSON ([`Calibration::to_json`]).
use super::{GloveError, Protocol};
use crate::io::graspdb14::{ParseError, N_SENSORS, SENSOR_NAMES};
use crate::synth::postures::{col, dip_from_pip, index_abduction};
use crate::synth::sensor::{round5, ABDUCTION_DIFF_STEP_RAD, GRID_STEP_RAD};
use serde::{Deserialize, Serialize};

/// The 8-bit count that reads 0 rad per column with the default CyberGlove calibration:
/// it centres the range of the real files in 1…254 (0 for I-AA, never measured).
pub const CYBER8_ZERO_COUNT: [f64; N_SENSORS] = [
    207.0, 126.0, 142.0, 179.0, 157.0, 206.0, 174.0, 0.0, 151.0, 181.0, 164.0, 142.0, 157.0, 183.0, 164.0, 110.0, 173.0,
    197.0, 181.0, 116.0, 186.0, 126.0, 118.0,
];

/// Columns whose gain the two-pose fit sets (module docs): thumb MCP and IP, the finger
/// MCPs, PIPs and DIPs.
pub const GAIN_FIT_COLUMNS: [usize; 14] = [1, 2, 4, 5, 6, 8, 9, 10, 12, 13, 14, 16, 17, 18];

/// A per-glove, per-person calibration (module docs).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Calibration {
    /// The glove it belongs to (model, serial number; free text).
    pub glove: String,
    /// The person it belongs to (free text).
    pub person: String,
    /// The protocol whose raw counts the gains refer to.
    pub protocol: Protocol,
    /// Gain per GraspDB14 column, rad per raw count (unused for columns the device lacks).
    pub gain_rad_per_count: [f64; N_SENSORS],
    /// Offset per column, rad: `angle = gain·raw + offset`.
    pub offset_rad: [f64; N_SENSORS],
    /// Fill missing DIPs from the PIP (the database rule).
    pub estimate_dip: bool,
    /// Fill I-AA from MI-AA and RM-AA (the database rule).
    pub derive_index_abduction: bool,
    /// Angle (rad) of a column that is neither measured nor derived.
    pub missing_rad: [f64; N_SENSORS],
}

impl Calibration {
    /// The default calibration for `protocol` (module docs).
    pub fn default_for(protocol: Protocol) -> Calibration {
        let mut gain8 = [0.0; N_SENSORS];
        for c in 0..N_SENSORS {
            gain8[c] = GRID_STEP_RAD[c];
        }
        for (dip, pip) in col::DIP.iter().zip(col::PIP) {
            gain8[*dip] = GRID_STEP_RAD[pip];
        }
        for (c, step) in [col::MI_AA, col::RM_AA, col::LR_AA].into_iter().zip(ABDUCTION_DIFF_STEP_RAD) {
            gain8[c] = step;
        }
        let mut gain = [0.0; N_SENSORS];
        let mut offset = [0.0; N_SENSORS];
        match protocol {
            Protocol::Cyber8 { .. } | Protocol::Cyber16 { .. } => {
                let scale = if matches!(protocol, Protocol::Cyber16 { .. }) { 16.0 } else { 1.0 };
                for c in 0..N_SENSORS {
                    gain[c] = gain8[c] / scale;
                    offset[c] = -gain8[c] * CYBER8_ZERO_COUNT[c];
                }
            }
            Protocol::OpenGloves { analog_max } => {
                let max = f64::from(analog_max.max(1));
                for c in protocol.measured_columns() {
                    if [col::TI_AA, col::MI_AA, col::RM_AA, col::LR_AA].contains(&c) {
                        gain[c] = 2.0 / max;
                        offset[c] = -1.0;
                    } else {
                        gain[c] = -3.8 / max;
                        offset[c] = 1.0;
                    }
                }
            }
        }
        Calibration {
            glove: String::new(),
            person: String::new(),
            protocol,
            gain_rad_per_count: gain,
            offset_rad: offset,
            estimate_dip: true,
            derive_index_abduction: true,
            missing_rad: [0.0; N_SENSORS],
        }
    }

    /// Checks that every column the protocol measures has a finite non-zero gain and a
    /// finite offset, and that fill values are finite.
    pub fn check(&self) -> Result<(), GloveError> {
        self.protocol.check()?;
        for c in self.protocol.measured_columns() {
            let (g, o) = (self.gain_rad_per_count[c], self.offset_rad[c]);
            if !(g.is_finite() && g != 0.0 && o.is_finite()) {
                return Err(GloveError(format!("{}: gain {g} rad/count, offset {o} rad is not a usable calibration", SENSOR_NAMES[c])));
            }
        }
        if let Some(c) = self.missing_rad.iter().position(|v| !v.is_finite()) {
            return Err(GloveError(format!("{}: missing-value angle {} is not finite", SENSOR_NAMES[c], self.missing_rad[c])));
        }
        Ok(())
    }

    /// Angles (rad, GraspDB14 order, rounded to 5 decimals) from raw counts in GraspDB14
    /// order (NaN = not measured), with the fill rules of the module docs.
    pub fn angles_rad(&self, raw_columns: &[f64; N_SENSORS]) -> [f64; N_SENSORS] {
        let mut a = [f64::NAN; N_SENSORS];
        for c in 0..N_SENSORS {
            if raw_columns[c].is_finite() {
                a[c] = round5(self.gain_rad_per_count[c] * raw_columns[c] + self.offset_rad[c]);
            }
        }
        if self.estimate_dip {
            for (dip, pip) in col::DIP.iter().zip(col::PIP) {
                if a[*dip].is_nan() && a[pip].is_finite() {
                    a[*dip] = round5(dip_from_pip(a[pip]));
                }
            }
        }
        if self.derive_index_abduction && a[col::I_AA].is_nan() && a[col::MI_AA].is_finite() && a[col::RM_AA].is_finite() {
            a[col::I_AA] = round5(index_abduction(a[col::MI_AA], a[col::RM_AA]));
        }
        for (v, m) in a.iter_mut().zip(self.missing_rad) {
            if v.is_nan() {
                *v = m;
            }
        }
        a
    }

    /// The inverse for the simulated glove: counts (rounded, clamped to the protocol's
    /// range) of the columns the protocol measures, NaN elsewhere.
    pub fn raw_from_angles(&self, angles_rad: &[f64]) -> [f64; N_SENSORS] {
        let (lo, hi) = self.protocol.count_range();
        let mut raw = [f64::NAN; N_SENSORS];
        for c in self.protocol.measured_columns() {
            if let Some(&a) = angles_rad.get(c) {
                raw[c] = ((a - self.offset_rad[c]) / self.gain_rad_per_count[c]).round().clamp(lo, hi);
            }
        }
        raw
    }

    /// The calibration as pretty JSON (to save per glove and person).
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).unwrap_or_default()
    }

    /// Reads a calibration saved by [`Calibration::to_json`] and checks it.
    pub fn from_json(name: &str, text: &str) -> Result<Calibration, ParseError> {
        let c: Calibration = serde_json::from_str(text)
            .map_err(|e| ParseError { file: name.to_string(), line: Some(e.line()), message: format!("calibration JSON: {e}") })?;
        c.check().map_err(|e| ParseError { file: name.to_string(), line: None, message: e.to_string() })?;
        Ok(c)
    }

    /// This calibration with the sensors of a two-point table set (module docs): per line
    /// `sensor,raw_a,angle_a_rad,raw_b,angle_b_rad`; gain = Δangle / Δraw.
    pub fn with_table_csv(&self, name: &str, text: &str) -> Result<Calibration, ParseError> {
        let mut out = self.clone();
        let fail = |line: usize, message: String| ParseError { file: name.to_string(), line: Some(line), message };
        let mut seen = [false; N_SENSORS];
        let mut header_allowed = true;
        for (k, line) in text.lines().enumerate() {
            let lineno = k + 1;
            let t = line.trim();
            if t.is_empty() || t.starts_with('#') {
                continue;
            }
            let fields: Vec<&str> = t.split(',').map(str::trim).collect();
            if std::mem::replace(&mut header_allowed, false) && fields.first().is_some_and(|f| f.eq_ignore_ascii_case("sensor")) {
                continue;
            }
            if fields.len() != 5 {
                return Err(fail(lineno, format!("expected 5 fields sensor,raw_a,angle_a_rad,raw_b,angle_b_rad, found {}", fields.len())));
            }
            let c = sensor_column(fields[0]).ok_or_else(|| fail(lineno, format!("unknown sensor '{}' (a GraspDB14 name such as I-MCPJ, or 0…22)", fields[0])))?;
            if std::mem::replace(&mut seen[c], true) {
                return Err(fail(lineno, format!("sensor {} is listed twice", SENSOR_NAMES[c])));
            }
            let mut v = [0.0; 4];
            for (slot, f) in v.iter_mut().zip(&fields[1..]) {
                *slot = f.parse::<f64>().ok().filter(|x| x.is_finite()).ok_or_else(|| fail(lineno, format!("'{f}' is not a number")))?;
            }
            let [raw_a, angle_a, raw_b, angle_b] = v;
            if raw_a == raw_b {
                return Err(fail(lineno, format!("{}: the two raw values are equal ({raw_a}); no gain follows", SENSOR_NAMES[c])));
            }
            let gain = (angle_b - angle_a) / (raw_b - raw_a);
            out.gain_rad_per_count[c] = gain;
            out.offset_rad[c] = angle_a - gain * raw_a;
        }
        out.check().map_err(|e| ParseError { file: name.to_string(), line: None, message: e.to_string() })?;
        Ok(out)
    }
}

/// The column of a sensor named by its GraspDB14 name (any case) or its number 0…22.
pub fn sensor_column(name: &str) -> Option<usize> {
    if let Ok(c) = name.parse::<usize>() {
        return (c < N_SENSORS).then_some(c);
    }
    SENSOR_NAMES.iter().position(|s| s.eq_ignore_ascii_case(name))
}

/// Target angles of the two calibration poses (rad, GraspDB14 order, flexion negative).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PoseTargets {
    /// Flat hand on the table.
    pub flat_rad: [f64; N_SENSORS],
    /// Fist.
    pub fist_rad: [f64; N_SENSORS],
}

impl PoseTargets {
    /// The targets taken from the real trials (module docs; re-measured by a test).
    pub fn graspdb14() -> PoseTargets {
        PoseTargets {
            flat_rad: [
                -0.81066, 0.41931, -0.11827, -0.64786, -0.11843, -0.40592, -0.01610, 0.17574, -0.04041, -0.30668, -0.02204,
                -0.04021, -0.08689, -0.40879, -0.01561, -0.09403, 0.02688, -0.30317, -0.02203, -0.15330, -0.19384, -0.33066,
                0.12990,
            ],
            fist_rad: [
                -1.89901, -0.19989, -0.62788, 0.15627, -1.38976, -2.34899, -1.36635, 0.09869, -1.53525, -2.36324, -1.38542,
                -0.02044, -1.24747, -2.39592, -1.42963, -0.05716, -1.66300, -2.76640, -1.97866, -0.11080, -0.11444, -0.09805,
                -0.03063,
            ],
        }
    }
}

/// How the two-pose fit set one column.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum FitKind {
    /// Gain and offset from both poses.
    GainAndOffset,
    /// The prior gain kept, the offset from the flat pose.
    OffsetOnly,
    /// The device does not measure this column.
    NotMeasured,
}

/// What [`fit_two_pose`] did, per column, and what looked wrong.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FitReport {
    /// Per GraspDB14 column.
    pub kinds: Vec<FitKind>,
    /// Human-readable warnings (a sensor that did not move, a reversed sign).
    pub warnings: Vec<String>,
}

/// The two-pose fit (module docs). `flat_raw`, `fist_raw`: mean raw counts of both poses in
/// GraspDB14 order (NaN where not measured); `prior`: the calibration whose gains the
/// offset-only columns keep (e.g. [`Calibration::default_for`]). A gain column whose raw
/// means differ by less than `min_raw_change` counts falls back to offset-only, with a
/// warning.
pub fn fit_two_pose(
    flat_raw: &[f64; N_SENSORS],
    fist_raw: &[f64; N_SENSORS],
    targets: &PoseTargets,
    prior: &Calibration,
    min_raw_change: f64,
) -> Result<(Calibration, FitReport), GloveError> {
    let mut cal = prior.clone();
    let mut kinds = vec![FitKind::NotMeasured; N_SENSORS];
    let mut warnings = Vec::new();
    for c in prior.protocol.measured_columns() {
        let (ra, rb) = (flat_raw[c], fist_raw[c]);
        if !ra.is_finite() {
            return Err(GloveError(format!("{}: no raw mean for the flat pose", SENSOR_NAMES[c])));
        }
        let (ta, tb) = (targets.flat_rad[c], targets.fist_rad[c]);
        let mut kind = FitKind::OffsetOnly;
        if GAIN_FIT_COLUMNS.contains(&c) {
            if rb.is_finite() && (rb - ra).abs() >= min_raw_change {
                let gain = (tb - ta) / (rb - ra);
                if gain.signum() != prior.gain_rad_per_count[c].signum() {
                    warnings.push(format!("{}: the fitted gain {gain:.5} rad/count has the opposite sign of the prior's", SENSOR_NAMES[c]));
                }
                cal.gain_rad_per_count[c] = gain;
                kind = FitKind::GainAndOffset;
            } else {
                warnings.push(format!(
                    "{}: raw {ra:.1} (flat) and {rb:.1} (fist) differ by less than {min_raw_change} counts; gain kept",
                    SENSOR_NAMES[c]
                ));
            }
        }
        cal.offset_rad[c] = ta - cal.gain_rad_per_count[c] * ra;
        kinds[c] = kind;
    }
    cal.check()?;
    Ok((cal, FitReport { kinds, warnings }))
}

#[cfg(test)]
mod tests {
    use super::*;

    const P18: Protocol = Protocol::Cyber8 { sensors: 18, status_byte: false };

    #[test]
    fn defaults_map_counts_to_the_database_grid() {
        let cal = Calibration::default_for(P18);
        cal.check().unwrap();
        // T-TMCJ: -43 steps of 0.01584 rad is -0.68112 rad (the first real frame).
        let mut raw = [f64::NAN; N_SENSORS];
        raw[0] = 207.0 - 43.0;
        raw[5] = 206.0 - 10.0;
        raw[11] = 142.0;
        raw[15] = 110.0 + 10.0;
        let a = cal.angles_rad(&raw);
        assert_eq!(a[0], -0.68112);
        assert_eq!(a[5], round5(-10.0 * 0.01459));
        // Estimated DIP, derived I-AA, missing columns.
        assert_eq!(a[6], round5(dip_from_pip(a[5])));
        assert_eq!(a[7], round5(index_abduction(a[11], a[15])));
        assert_eq!(a[4], 0.0);
        // Inverse.
        let back = cal.raw_from_angles(&a);
        assert_eq!((back[0], back[5], back[15]), (164.0, 196.0, 120.0));
        assert!(back[6].is_nan() && back[7].is_nan());
        // 16-bit: 16 times finer, same angles at 16 × the count.
        let c16 = Calibration::default_for(Protocol::Cyber16 { multiplier: 2 });
        let mut r16 = [f64::NAN; N_SENSORS];
        r16[0] = 16.0 * 164.0;
        assert_eq!(c16.angles_rad(&r16)[0], -0.68112);
        let og = Calibration::default_for(Protocol::OpenGloves { analog_max: 1023 });
        og.check().unwrap();
        let mut ro = [f64::NAN; N_SENSORS];
        ro[4] = 0.0;
        ro[3] = 1023.0;
        let a = og.angles_rad(&ro);
        assert_eq!((a[4], a[3], a[21]), (1.0, 1.0, 0.0));
    }

    #[test]
    fn two_pose_fit_recovers_known_gains_and_offsets() {
        let prior = Calibration::default_for(P18);
        let targets = PoseTargets::graspdb14();
        // A "true" glove: gain and offset differing from the prior per column.
        let mut truth = prior.clone();
        for c in 0..N_SENSORS {
            truth.gain_rad_per_count[c] *= 1.0 + 0.1 * ((c % 5) as f64 - 2.0);
            truth.offset_rad[c] += 0.05 * ((c % 3) as f64 - 1.0);
        }
        // Raw means the true glove would read in both poses (fractional: means of frames).
        let raw_of = |t: &[f64; N_SENSORS]| {
            let mut r = [f64::NAN; N_SENSORS];
            for c in P18.measured_columns() {
                r[c] = (t[c] - truth.offset_rad[c]) / truth.gain_rad_per_count[c];
            }
            r
        };
        let (flat, fist) = (raw_of(&targets.flat_rad), raw_of(&targets.fist_rad));
        let (cal, report) = fit_two_pose(&flat, &fist, &targets, &prior, 2.0).unwrap();
        assert!(report.warnings.is_empty(), "{:?}", report.warnings);
        for c in P18.measured_columns() {
            if GAIN_FIT_COLUMNS.contains(&c) {
                assert_eq!(report.kinds[c], FitKind::GainAndOffset);
                assert!((cal.gain_rad_per_count[c] / truth.gain_rad_per_count[c] - 1.0).abs() < 1e-9, "column {c}");
                assert!((cal.offset_rad[c] - truth.offset_rad[c]).abs() < 1e-9, "column {c}");
            } else {
                assert_eq!(report.kinds[c], FitKind::OffsetOnly);
                assert_eq!(cal.gain_rad_per_count[c], prior.gain_rad_per_count[c]);
                // The flat pose reads its target exactly.
                assert!((cal.gain_rad_per_count[c] * flat[c] + cal.offset_rad[c] - targets.flat_rad[c]).abs() < 1e-9);
            }
        }
        assert_eq!(report.kinds[6], FitKind::NotMeasured);
        // A sensor that does not move keeps its gain, with a warning.
        let mut stuck = fist;
        stuck[5] = flat[5] + 0.5;
        let (cal, report) = fit_two_pose(&flat, &stuck, &targets, &prior, 2.0).unwrap();
        assert_eq!(report.kinds[5], FitKind::OffsetOnly);
        assert_eq!(cal.gain_rad_per_count[5], prior.gain_rad_per_count[5]);
        assert!(report.warnings[0].contains("I-PIPJ"), "{:?}", report.warnings);
        assert!(fit_two_pose(&[f64::NAN; N_SENSORS], &fist, &targets, &prior, 2.0).is_err());
    }

    #[test]
    fn two_point_tables_and_json() {
        let base = Calibration::default_for(P18);
        let csv = "# right glove, person 4\nsensor,raw_a,angle_a_rad,raw_b,angle_b_rad\nI-MCPJ, 111, 0.0, 182, -0.9\n5,100,0,200,-1.5\n";
        let cal = base.with_table_csv("t.csv", csv).unwrap();
        assert!((cal.gain_rad_per_count[4] - (-0.9 / 71.0)).abs() < 1e-15);
        assert!((cal.gain_rad_per_count[4] * 111.0 + cal.offset_rad[4]).abs() < 1e-12);
        assert_eq!(cal.gain_rad_per_count[5], -0.015);
        assert_eq!(cal.gain_rad_per_count[0], base.gain_rad_per_count[0]);
        for (bad, what) in [
            ("X-MCPJ,1,0,2,1\n", "unknown sensor"),
            ("I-MCPJ,1,0,1,1\n", "equal"),
            ("I-MCPJ,1,0,2\n", "5 fields"),
            ("I-MCPJ,1,a,2,1\n", "not a number"),
            ("I-MCPJ,1,0,2,1\ni-mcpj,1,0,2,1\n", "twice"),
        ] {
            let e = base.with_table_csv("t.csv", bad).unwrap_err();
            assert!(e.to_string().contains(what) && e.to_string().starts_with("t.csv:"), "{e}");
        }
        let mut named = cal.clone();
        named.glove = "CyberGlove II #1234".into();
        named.person = "su04".into();
        let back = Calibration::from_json("c.json", &named.to_json()).unwrap();
        assert_eq!(back, named);
        let mut broken = named.clone();
        broken.gain_rad_per_count[0] = 0.0;
        assert!(Calibration::from_json("c.json", &broken.to_json()).unwrap_err().to_string().contains("T-TMCJ"));
        assert!(Calibration::from_json("c.json", "{").is_err());
    }
}
