//! Sensor orders on the wire and their GraspDB14 columns (docs/method.md §1, docs/gloves.md §1.4).
//!
//! - **CyberGlove, 22 sensors** (8-bit and the CyberGlove III 16-bit stream): the bytes are
//!   the GraspDB14 columns 0…22 in order without column 7 (I-AA, "not yet implemented" in
//!   the CyberGlove manual).
//! - **CyberGlove, 18 sensors**: "An 18-sensor glove sends its 18 bytes in this order with
//!   6, 7, 10, 14, 18 left out" — no DIP sensors and no I-AA: [`CYBER18_COLUMNS`].
//! - **OpenGloves**: 30 channels in the order of [`OPENGLOVES_CHANNELS`]: the five curls
//!   `A`…`E`, the five splays `(AB)`…`(EB)`, then four joints per finger `(AAA)`…`(EAD)`.
//!   Our reading of the joints (the firmware does not name them; unverified): thumb joint
//!   0/1/2 = T-TMCJ/T-MCPJ/T-IPJ, finger joint 0/1/2 = MCP/PIP/DIP, joint 3 (the tip)
//!   unused. Splays: thumb → TI-AA, index → MI-AA (it drives the index MCP abduction in the
//!   hand model), ring → RM-AA, little → LR-AA; the middle splay has no column (the model's
//!   middle finger never abducts). A joint absent from a line takes the value of the joint
//!   before it, joint 0 the finger's curl — Monado's rule (`alpha_encoding.cpp`), without
//!   its memory of earlier lines. No OpenGloves column for I-AA, P-Arch, W-FE, W-AA.
use crate::io::graspdb14::N_SENSORS;

/// GraspDB14 column of each byte of an 18-sensor CyberGlove record.
pub const CYBER18_COLUMNS: [usize; 18] = [0, 1, 2, 3, 4, 5, 8, 9, 11, 12, 13, 15, 16, 17, 19, 20, 21, 22];

/// GraspDB14 column of each value of a 22-sensor CyberGlove record (8- or 16-bit).
pub const CYBER22_COLUMNS: [usize; 22] = [0, 1, 2, 3, 4, 5, 6, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20, 21, 22];

/// Number of OpenGloves channels we keep (curls, splays, joints).
pub const N_OPENGLOVES_CHANNELS: usize = 30;

/// The OpenGloves keys in our channel order (module docs).
pub const OPENGLOVES_CHANNELS: [&str; N_OPENGLOVES_CHANNELS] = [
    "A", "B", "C", "D", "E", "(AB)", "(BB)", "(CB)", "(DB)", "(EB)", //
    "(AAA)", "(AAB)", "(AAC)", "(AAD)", "(BAA)", "(BAB)", "(BAC)", "(BAD)", "(CAA)", "(CAB)", "(CAC)", "(CAD)", //
    "(DAA)", "(DAB)", "(DAC)", "(DAD)", "(EAA)", "(EAB)", "(EAC)", "(EAD)",
];

/// Index of the first joint channel (`(AAA)`) in [`OPENGLOVES_CHANNELS`].
pub const OPENGLOVES_JOINT0: usize = 10;

/// GraspDB14 column of each OpenGloves channel (`None`: no column; curls fill joints only).
pub const OPENGLOVES_COLUMNS: [Option<usize>; N_OPENGLOVES_CHANNELS] = [
    None, None, None, None, None, Some(3), Some(11), None, Some(15), Some(19), //
    Some(0), Some(1), Some(2), None, Some(4), Some(5), Some(6), None, Some(8), Some(9), Some(10), None, //
    Some(12), Some(13), Some(14), None, Some(16), Some(17), Some(18), None,
];

/// Channel names of a device's raw values, in its order.
pub fn channel_names(protocol: &super::Protocol) -> Vec<String> {
    use crate::io::graspdb14::SENSOR_NAMES;
    match protocol {
        super::Protocol::Cyber8 { sensors: 18, .. } => CYBER18_COLUMNS.iter().map(|&c| SENSOR_NAMES[c].to_string()).collect(),
        super::Protocol::Cyber8 { .. } | super::Protocol::Cyber16 { .. } => {
            CYBER22_COLUMNS.iter().map(|&c| SENSOR_NAMES[c].to_string()).collect()
        }
        super::Protocol::OpenGloves { .. } => OPENGLOVES_CHANNELS.iter().map(|s| s.to_string()).collect(),
    }
}

/// Places a CyberGlove record's values (device order, `columns.len()` of them) into the
/// 23 GraspDB14 columns, NaN elsewhere.
pub fn cyber_columns(values: &[f64], columns: &[usize]) -> [f64; N_SENSORS] {
    let mut out = [f64::NAN; N_SENSORS];
    for (&v, &c) in values.iter().zip(columns) {
        out[c] = v;
    }
    out
}

/// The 23 GraspDB14 columns of a record's raw values in `protocol`'s order (what the
/// decoders put in [`super::GloveRecord::columns`]).
pub fn columns_of(protocol: &super::Protocol, raw: &[f64]) -> [f64; N_SENSORS] {
    match protocol {
        super::Protocol::Cyber8 { sensors: 18, .. } => cyber_columns(raw, &CYBER18_COLUMNS),
        super::Protocol::Cyber8 { .. } | super::Protocol::Cyber16 { .. } => cyber_columns(raw, &CYBER22_COLUMNS),
        super::Protocol::OpenGloves { .. } => {
            let mut channels = [f64::NAN; N_OPENGLOVES_CHANNELS];
            for (c, &v) in channels.iter_mut().zip(raw) {
                *c = v;
            }
            opengloves_columns(&channels)
        }
    }
}

/// Maps OpenGloves channels (our order, NaN = absent) into the GraspDB14 columns with the
/// joint fill rule of the module docs.
pub fn opengloves_columns(raw: &[f64; N_OPENGLOVES_CHANNELS]) -> [f64; N_SENSORS] {
    let mut filled = *raw;
    for finger in 0..5 {
        let base = OPENGLOVES_JOINT0 + 4 * finger;
        for j in 0..4 {
            if filled[base + j].is_nan() {
                filled[base + j] = if j == 0 { raw[finger] } else { filled[base + j - 1] };
            }
        }
    }
    let mut out = [f64::NAN; N_SENSORS];
    for (v, c) in filled.iter().zip(OPENGLOVES_COLUMNS) {
        if let Some(c) = c {
            out[c] = *v;
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eighteen_sensors_leave_out_the_dips_and_i_aa() {
        let left_out: Vec<usize> = (0..N_SENSORS).filter(|c| !CYBER18_COLUMNS.contains(c)).collect();
        assert_eq!(left_out, vec![6, 7, 10, 14, 18]);
        let left_out: Vec<usize> = (0..N_SENSORS).filter(|c| !CYBER22_COLUMNS.contains(c)).collect();
        assert_eq!(left_out, vec![7]);
        let names = channel_names(&super::super::Protocol::Cyber8 { sensors: 18, status_byte: false });
        assert_eq!(names[6], "M-MCPJ");
        assert_eq!(names[17], "W-AA");
        let v: Vec<f64> = (0..18).map(|k| k as f64 + 1.0).collect();
        let c = cyber_columns(&v, &CYBER18_COLUMNS);
        assert_eq!(c[8], 7.0);
        assert!(c[6].is_nan() && c[7].is_nan());
    }

    #[test]
    fn opengloves_joints_fill_from_curl_and_previous_joint() {
        let mut raw = [f64::NAN; N_OPENGLOVES_CHANNELS];
        raw[1] = 500.0; // index curl only
        raw[OPENGLOVES_JOINT0 + 8] = 100.0; // middle joint 0
        raw[6] = 600.0; // index splay
        let c = opengloves_columns(&raw);
        assert_eq!((c[4], c[5], c[6]), (500.0, 500.0, 500.0));
        assert_eq!((c[8], c[9], c[10]), (100.0, 100.0, 100.0));
        assert_eq!(c[11], 600.0);
        assert!(c[0].is_nan() && c[7].is_nan() && c[21].is_nan() && c[15].is_nan());
    }
}
