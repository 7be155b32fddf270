//! Hand postures in the database's own angle convention (docs/method.md §1): 23 sensor values
//! in radians, CyberGlove byte order, **flexion negative**.
//!
//! *Rest* — the flat hand on the table — is learned from the real trials: the median of
//! the first and of the last 10 frames of the four real transport trials of
//! the real recordings (`01_11_ex03…su04`, `01_ex01…su01`, `04_ex01…su03`,
//! `10_ex01…su04`) gives eight rest postures; [`REST_MEAN_RAD`] is their mean,
//! [`REST_PERSON_SD_RAD`] the spread between them (subjects 1, 3, 4: glove fit and
//! anatomy) and [`REST_TRIAL_SD_RAD`] the difference between the rest before and after the
//! same trial (/√2). The integration test `synth_realism` recomputes them from the files.
//!
//! *Grasp postures* — one per Feix grasp type — are deltas from rest, in degrees, designed
//! from Feix et al.'s grasp pictures and checked on the database's skeleton (forward
//! kinematics of `default.xmlskel`): the power sphere is anchored on the real
//! `01_11_ex03` grasp phase (thumb rolled ≈ 65° further, fingers spread, MCP ≈ 30°,
//! PIP ≈ 55°), pinches bring the thumb tip to the index tip, wraps close the fingers,
//! extension grasps keep PIPs straight; thumb adduction stops at 42° beyond rest, where
//! every real recording's TI-AA saturates (≤ 0.17 rad, even in the calibration stream).
//! The canonical postures (mean rest + delta) lie
//! inside the skeleton's joint limits ([`JOINT_LIMITS_RAD`], docs/gloves.md §3.3); real
//! recordings exceed them (su04's T-MCPJ reads +0.39 rad at rest, MCPs hyperextend to
//! +0.5 rad while the hand opens), and so may the person- and trial-varied synthetic
//! ones and the pre-shaping "over-open" posture, deliberately.
//!
//! *Derived columns*: the glove has no DIP sensors and no absolute index abduction; the
//! database fills them in. Measured on all real files: `DIP = 0.32·PIP·|PIP + 0.53124|`
//! (max error 1e-5 rad, [`dip_from_pip`]) and the four abduction columns satisfy
//! `I-AA + 2.03226·MI-AA + RM-AA = 0` ([`index_abduction`]); see `sensor.rs` for how they
//! are quantised.
use crate::io::graspdb14::N_SENSORS;

/// A full posture: the 23 sensor values in radians, GraspDB14 column order.
pub type Posture = [f64; N_SENSORS];

/// Column indices (docs/method.md §1).
pub mod col {
    #![allow(missing_docs)]
    pub const T_TMCJ: usize = 0;
    pub const T_MCPJ: usize = 1;
    pub const T_IPJ: usize = 2;
    pub const TI_AA: usize = 3;
    pub const I_MCPJ: usize = 4;
    pub const I_PIPJ: usize = 5;
    pub const I_DIPJ: usize = 6;
    pub const I_AA: usize = 7;
    pub const M_MCPJ: usize = 8;
    pub const M_PIPJ: usize = 9;
    pub const M_DIPJ: usize = 10;
    pub const MI_AA: usize = 11;
    pub const R_MCPJ: usize = 12;
    pub const R_PIPJ: usize = 13;
    pub const R_DIPJ: usize = 14;
    pub const RM_AA: usize = 15;
    pub const L_MCPJ: usize = 16;
    pub const L_PIPJ: usize = 17;
    pub const L_DIPJ: usize = 18;
    pub const LR_AA: usize = 19;
    pub const P_ARCH: usize = 20;
    pub const W_FE: usize = 21;
    pub const W_AA: usize = 22;
    /// Finger MCP columns, index to little.
    pub const MCP: [usize; 4] = [I_MCPJ, M_MCPJ, R_MCPJ, L_MCPJ];
    /// Finger PIP columns, index to little.
    pub const PIP: [usize; 4] = [I_PIPJ, M_PIPJ, R_PIPJ, L_PIPJ];
    /// Finger DIP columns (estimated by the database), index to little.
    pub const DIP: [usize; 4] = [I_DIPJ, M_DIPJ, R_DIPJ, L_DIPJ];
}

/// Columns that the database derives from others (never drawn independently):
/// the four DIPs and the absolute index abduction I-AA.
pub const DERIVED: [usize; 5] = [col::I_DIPJ, col::I_AA, col::M_DIPJ, col::R_DIPJ, col::L_DIPJ];

/// True for the 18 columns a posture sets freely (all but [`DERIVED`]).
pub fn is_free(c: usize) -> bool {
    !DERIVED.contains(&c)
}

/// Mean rest posture (rad), learned from the real trials (module docs). Derived columns
/// are filled by [`complete`].
pub const REST_MEAN_RAD: Posture = [
    -0.768, 0.140, -0.084, -0.580, -0.121, -0.212, 0.0, 0.0, -0.045, -0.203, 0.0, -0.041, -0.114,
    -0.337, 0.0, -0.151, -0.067, -0.175, 0.0, -0.246, -0.240, -0.299, 0.097,
];

/// Spread of the rest posture between persons (rad, sd): the eight real rest postures'
/// sd with the within-trial part removed (√(sd² − trial sd²)), floored at 0.01.
pub const REST_PERSON_SD_RAD: Posture = [
    0.090, 0.240, 0.020, 0.082, 0.010, 0.147, 0.0, 0.0, 0.010, 0.093, 0.0, 0.016, 0.035, 0.128,
    0.0, 0.029, 0.055, 0.126, 0.0, 0.047, 0.028, 0.030, 0.031,
];

/// Difference between the rest before and after one trial (rad, sd): the real trials'
/// (end − start)/√2.
pub const REST_TRIAL_SD_RAD: Posture = [
    0.067, 0.011, 0.027, 0.015, 0.038, 0.016, 0.0, 0.0, 0.055, 0.014, 0.0, 0.004, 0.050, 0.035,
    0.0, 0.018, 0.038, 0.041, 0.0, 0.032, 0.045, 0.009, 0.009,
];

/// DIP estimate of the database from the PIP value (both rad, flexion negative),
/// measured on every real file: `0.32·p·|p + 0.53124|` (max error 1e-5 rad).
pub fn dip_from_pip(pip_rad: f64) -> f64 {
    0.32 * pip_rad * (pip_rad + 0.531_24).abs()
}

/// Coupling of the database's abduction columns: `I-AA + c·MI-AA + RM-AA = 0`,
/// c fitted by least squares on every real frame (residual 2e-5 rad, the 5-decimal
/// rounding).
pub const ABDUCTION_COUPLING: f64 = 2.032_26;

/// The absolute index abduction (column 7, never measured) the database computes from
/// MI-AA and RM-AA.
pub fn index_abduction(mi_aa: f64, rm_aa: f64) -> f64 {
    -ABDUCTION_COUPLING * mi_aa - rm_aa
}

/// Fills the derived columns of `p` from the free ones (DIPs from PIPs, I-AA).
pub fn complete(p: &mut Posture) {
    for (dip, pip) in col::DIP.iter().zip(col::PIP) {
        p[*dip] = dip_from_pip(p[pip]);
    }
    p[col::I_AA] = index_abduction(p[col::MI_AA], p[col::RM_AA]);
}

/// Deltas of a grasp posture from rest, degrees, in anatomical terms (positive = the named
/// motion). Fields: thumb opposition (roll, T-TMCJ more negative), thumb MCP (sensor
/// value up), thumb IP flexion, thumb adduction towards the index (TI-AA up), MCP and PIP
/// flexion of index, middle, ring, little, spread of index / ring / little away from the
/// middle finger, palm arch, wrist flexion, wrist abduction.
pub type GraspDelta = [f64; 18];

/// Delta of Feix grasp `feix_id` from rest (see [`GraspDelta`]); `None` for grasp types
/// outside Table 1.
pub fn grasp_posture_delta(feix_id: u32) -> Option<GraspDelta> {
    // opp tmcp tip tadd | Imcp Ipip Mmcp Mpip Rmcp Rpip Lmcp Lpip | spI spR spL | arch wfe waa
    let d: GraspDelta = match feix_id {
        1 => [55., 1., 15., 35., 25., 35., 25., 40., 22., 40., 25., 45., -1., -2., -4., 25., 0., 0.], // large diameter
        2 => [45., -5., 30., 42., 55., 85., 60., 85., 60., 78., 60., 88., -2., -4., -4., 25., 0., 0.], // small diameter
        3 => [25., -10., 20., 42., 45., 70., 50., 75., 50., 75., 50., 80., -2., -4., -4., 15., 0., 0.], // medium wrap
        4 => [35., 1., 5., 5., 55., 85., 60., 85., 60., 78., 60., 88., -2., -4., -4., 20., 0., 0.], // abducted thumb
        6 => [66., -7., 3., 21., 44., 46., 40., 25., 40., 30., 40., 35., 0., -2., -4., 25., 0., 0.], // prismatic 4 finger
        7 => [64., -5., 2., 23., 44., 44., 40., 25., 40., 30., 50., 85., 0., -2., -4., 22., 0., 0.], // prismatic 3 finger
        8 => [64., -2., 2., 26., 43., 42., 40., 25., 50., 78., 50., 85., 0., -2., -4., 20., 0., 0.], // prismatic 2 finger
        9 => [60., 1., 14., 38., 28., 52., 30., 45., 30., 50., 30., 55., 0., 0., 0., 20., 0., 0.], // palmar pinch
        10 => [55., 1., 15., 30., 25., 40., 25., 45., 25., 45., 25., 50., 4., 20., 28., 35., 0., 0.], // power disk
        11 => [65., 1., 25., 40., 35., 50., 30., 60., 22., 58., 27., 62., 1., 20., 28., 34., 0., 0.], // power sphere
        13 => [60., 1., 20., 40., 30., 40., 30., 40., 30., 45., 30., 50., 4., 18., 26., 30., 0., 0.], // precision sphere
        14 => [64., 1., 24., 38., 35., 44., 35., 50., 45., 78., 45., 85., 1., 0., 0., 25., 0., 0.], // tripod
        15 => [5., -5., 10., 20., 15., 85., 15., 85., 15., 78., 20., 88., -2., -4., -4., 5., 0., 0.], // fixed hook
        16 => [25., -10., 35., 42., 40., 70., 60., 85., 60., 78., 60., 88., -2., -4., -4., 10., 0., 0.], // lateral
        17 => [35., -5., 25., 42., 20., 10., 60., 85., 60., 78., 60., 88., -1., -4., -4., 20., 0., 0.], // index finger extension
        18 => [50., 1., 5., 20., 45., 10., 45., 10., 40., 10., 40., 10., 3., 12., 18., 20., 0., 0.], // extension type
        20 => [57., -4., 21., 38., 32., 58., 35., 60., 50., 78., 50., 88., 0., -4., -4., 20., 10., 0.], // writing tripod
        22 => [45., 1., 5., 35., 45., 10., 45., 10., 45., 10., 45., 10., -1., -4., -4., 15., 0., 0.], // parallel extension
        26 => [65., 1., 25., 40., 35., 50., 30., 55., 25., 55., 55., 88., 2., 18., 10., 32., 0., 0.], // sphere 4 finger
        27 => [60., 1., 20., 40., 30., 45., 30., 45., 30., 50., 45., 80., 2., 12., 4., 28., 0., 0.], // quadpod
        28 => [65., 1., 25., 40., 35., 50., 30., 55., 55., 78., 55., 88., 2., 0., 0., 30., 0., 0.], // sphere 3 finger
        30 => [10., -5., 5., 35., 40., 10., 40., 10., 40., 10., 40., 10., -2., -4., -4., 5., 0., 0.], // palmar
        31 => [60., 0., 25., 42., 35., 60., 45., 70., 50., 75., 50., 80., 0., -2., -4., 25., 0., 0.], // ring
        32 => [20., -10., 15., 42., 35., 40., 40., 50., 40., 55., 40., 60., -1., -4., -4., 15., 0., 0.], // ventral
        33 => [70., -10., 26., 42., 42., 42., 50., 70., 55., 78., 55., 85., 2., 0., 0., 25., 0., 0.], // inferior pincer
        _ => return None,
    };
    Some(d)
}

/// How far the hand opens beyond rest while reaching for the object (0…1): wide for
/// large round objects, little for hooks and flat pinches; our judgement.
pub fn aperture_need(feix_id: u32) -> f64 {
    match feix_id {
        1 | 10 | 11 | 13 | 26 | 27 | 28 | 31 | 33 => 1.0, // large objects, spheres
        2 | 3 | 4 | 17 | 32 | 18 | 22 => 0.7,             // cylinders, wide flat objects
        6 | 7 | 8 | 14 | 20 => 0.5,                        // small objects, precision
        9 | 16 | 30 => 0.3,                                // card, flat hand
        15 => 0.15,                                        // hook
        _ => 0.5,
    }
}

/// Sensor-space change (rad) that a [`GraspDelta`] (degrees) makes, scaled by
/// `amplitude` (1 = canonical). Derived columns are left 0.
pub fn delta_rad(d: &GraspDelta, amplitude: f64) -> Posture {
    let r = |deg: f64| deg * amplitude * (std::f64::consts::PI / 180.0);
    let mut p = [0.0; N_SENSORS];
    p[col::T_TMCJ] = -r(d[0]);
    p[col::T_MCPJ] = r(d[1]);
    p[col::T_IPJ] = -r(d[2]);
    p[col::TI_AA] = r(d[3]);
    for f in 0..4 {
        p[col::MCP[f]] = -r(d[4 + 2 * f]);
        p[col::PIP[f]] = -r(d[5 + 2 * f]);
    }
    // Index spread = −MI-AA; ring and little spread = +RM-AA, +LR-AA (docs/method.md §2 FK:
    // each value is negated and turns about the dorsal axis).
    p[col::MI_AA] = -r(d[12]);
    p[col::RM_AA] = r(d[13]);
    p[col::LR_AA] = r(d[14]);
    p[col::P_ARCH] = -r(d[15]);
    p[col::W_FE] = -r(d[16]);
    p[col::W_AA] = r(d[17]);
    p
}

/// Adds `delta` to `base` on the free columns and completes the derived ones.
pub fn add(base: &Posture, delta: &Posture) -> Posture {
    let mut p = *base;
    for c in 0..N_SENSORS {
        if is_free(c) {
            p[c] += delta[c];
        }
    }
    complete(&mut p);
    p
}

/// The canonical posture of a grasp type: mean rest + its delta; `None` outside Table 1.
pub fn canonical_grasp(feix_id: u32) -> Option<Posture> {
    let d = grasp_posture_delta(feix_id)?;
    let mut rest = REST_MEAN_RAD;
    complete(&mut rest);
    Some(add(&rest, &delta_rad(&d, 1.0)))
}

/// Joint limits of the database skeleton (`default.xmlskel`, docs/gloves.md §3.3) in sensor
/// space: `(column, lowest, highest)` in rad. A sensor value is the negated rotation of
/// its joint (docs/method.md §2), so a flexion limit 0…90° reads −90°…0°. Columns without a
/// usable limit are absent: T-TMCJ (the skeleton's th-tmc roll limit is 0…0 though every
/// real frame reads −0.3…−2.2 rad), I-AA and P-Arch (not applied by the tools), and the
/// wrist (±180°).
pub const JOINT_LIMITS_DEG: [(usize, f64, f64); 19] = [
    (col::T_MCPJ, -80.0, 10.0),
    (col::T_IPJ, -80.0, 15.0),
    (col::TI_AA, -60.0, 30.0),
    (col::I_MCPJ, -90.0, 0.0),
    (col::I_PIPJ, -100.0, 0.0),
    (col::I_DIPJ, -90.0, 10.0),
    (col::M_MCPJ, -90.0, 0.0),
    (col::M_PIPJ, -100.0, 0.0),
    (col::M_DIPJ, -90.0, 10.0),
    (col::MI_AA, -42.0, 15.0),
    (col::R_MCPJ, -90.0, 0.0),
    (col::R_PIPJ, -100.0, 0.0),
    (col::R_DIPJ, -90.0, 20.0),
    (col::RM_AA, -14.0, 20.0),
    (col::L_MCPJ, -90.0, 0.0),
    (col::L_PIPJ, -100.0, 0.0),
    (col::L_DIPJ, -90.0, 30.0),
    (col::LR_AA, -19.0, 40.0),
    (col::W_FE, -180.0, 180.0),
];

/// [`JOINT_LIMITS_DEG`] in radians.
pub const JOINT_LIMITS_RAD: [(usize, f64, f64); 19] = {
    let mut out = [(0usize, 0.0f64, 0.0f64); 19];
    let k = std::f64::consts::PI / 180.0;
    let mut i = 0;
    while i < 19 {
        let (c, lo, hi) = JOINT_LIMITS_DEG[i];
        out[i] = (c, lo * k, hi * k);
        i += 1;
    }
    out
};

/// The limits `p` exceeds by more than `tolerance_rad`, as readable messages.
pub fn limit_violations(p: &Posture, tolerance_rad: f64) -> Vec<String> {
    JOINT_LIMITS_RAD
        .iter()
        .filter(|&&(c, lo, hi)| p[c] < lo - tolerance_rad || p[c] > hi + tolerance_rad)
        .map(|&(c, lo, hi)| {
            format!(
                "{} = {:.3} rad outside [{:.3}, {:.3}]",
                crate::io::graspdb14::SENSOR_NAMES[c],
                p[c],
                lo,
                hi
            )
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::synth::protocol::CONTROLLED_GRASPS;

    #[test]
    fn canonical_postures_and_rest_lie_inside_the_joint_limits() {
        let mut rest = REST_MEAN_RAD;
        complete(&mut rest);
        assert!(limit_violations(&rest, 0.0).is_empty(), "{:?}", limit_violations(&rest, 0.0));
        for g in CONTROLLED_GRASPS {
            let p = canonical_grasp(g.feix_id).unwrap();
            let v = limit_violations(&p, 0.0);
            assert!(v.is_empty(), "grasp {}: {v:?}", g.feix_id);
        }
    }

    #[test]
    fn limit_check_catches_an_overbent_finger() {
        let mut p = canonical_grasp(2).unwrap();
        p[col::M_PIPJ] = -1.9; // 109°
        assert_eq!(limit_violations(&p, 0.0).len(), 1);
        assert!(limit_violations(&p, 0.2).is_empty());
    }

    #[test]
    fn grasps_flex_the_fingers_and_extension_grasps_keep_pips_straight() {
        for g in CONTROLLED_GRASPS {
            let p = canonical_grasp(g.feix_id).unwrap();
            // Every grasp closes some finger joint by at least 40° beyond rest.
            let closes = col::MCP.iter().chain(col::PIP.iter()).any(|&c| p[c] < REST_MEAN_RAD[c] - 0.69);
            assert!(closes, "grasp {}", g.feix_id);
        }
        for g in [18, 22, 30] {
            let p = canonical_grasp(g).unwrap();
            for c in col::PIP {
                assert!(p[c] > -0.6, "grasp {g} PIP {c} = {}", p[c]);
            }
        }
        // The power sphere spreads ring and little like the real 01_11_ex03 grasp
        // (RM-AA 0.25, LR-AA 0.33 rad) and rolls the thumb to about −1.8 rad.
        let s = canonical_grasp(11).unwrap();
        assert!((s[col::RM_AA] - 0.25).abs() < 0.1 && (s[col::LR_AA] - 0.33).abs() < 0.15, "{s:?}");
        assert!((s[col::T_TMCJ] + 1.85).abs() < 0.2);
    }

    /// Joint positions (mm) of a posture on the database skeleton, wrist fixed.
    fn joints(p: &Posture) -> Vec<[f64; 3]> {
        use crate::kinematics::hand_model::{HandModel, WristMode, N_JOINTS};
        let mut out = vec![0.0; N_JOINTS * 3];
        HandModel::graspdb14_default().joint_positions_mm(p, WristMode::FixedRoot, &mut out);
        out.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect()
    }

    fn dist(a: [f64; 3], b: [f64; 3]) -> f64 {
        ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
    }

    /// Distance of point `p` from the segment `a`–`b`.
    fn seg_dist(p: [f64; 3], a: [f64; 3], b: [f64; 3]) -> f64 {
        let ab = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
        let ap = [p[0] - a[0], p[1] - a[1], p[2] - a[2]];
        let t = ((ab[0] * ap[0] + ab[1] * ap[1] + ab[2] * ap[2]) / (ab[0] * ab[0] + ab[1] * ab[1] + ab[2] * ab[2])).clamp(0.0, 1.0);
        dist(p, [a[0] + t * ab[0], a[1] + t * ab[1], a[2] + t * ab[2]])
    }

    // Skeleton joints (hand_model::JOINT_NAMES order).
    const TH_TIP: usize = 4;
    const IF_MCP: usize = 6;
    const IF_PIP: usize = 7;
    const IF_DIP: usize = 8;
    const IF_TIP: usize = 9;
    const TIPS: [usize; 4] = [9, 14, 19, 24];

    #[test]
    fn grasps_look_like_their_type_on_the_skeleton() {
        // Pinches and tripods: the thumb tip meets the index tip.
        for g in [6, 7, 8, 9, 14, 20] {
            let j = joints(&canonical_grasp(g).unwrap());
            let d = dist(j[TH_TIP], j[IF_TIP]);
            assert!(d < 35.0, "grasp {g}: thumb–index tips {d:.1} mm");
        }
        // Lateral pinch: the thumb tip on the side of the index's middle phalanx.
        let j = joints(&canonical_grasp(16).unwrap());
        let d = seg_dist(j[TH_TIP], j[IF_PIP], j[IF_DIP]);
        assert!(d < 15.0, "lateral: thumb tip {d:.1} mm from the index middle phalanx");
        // Power grasps curl the fingers under the palm (tips well below z = 0) …
        for g in [1, 2, 3, 4, 10, 11, 15, 31] {
            let j = joints(&canonical_grasp(g).unwrap());
            let z = TIPS.iter().map(|&t| j[t][2]).sum::<f64>() / 4.0;
            assert!(z < -35.0, "grasp {g}: mean fingertip z {z:.1} mm");
        }
        // … while the extension grasps keep the index straight beyond its MCP.
        let rest = joints(&{
            let mut r = REST_MEAN_RAD;
            complete(&mut r);
            r
        });
        let straight = dist(rest[IF_MCP], rest[IF_TIP]);
        for g in [17, 18, 22, 30] {
            let j = joints(&canonical_grasp(g).unwrap());
            let d = dist(j[IF_MCP], j[IF_TIP]);
            assert!(d > 0.97 * straight, "grasp {g}: index MCP–tip {d:.1} of {straight:.1} mm");
        }
        // The flat hand lies flat: fingertips within 30 mm of the palm plane.
        for &t in &TIPS {
            assert!(rest[t][2].abs() < 30.0, "rest tip {t}: z {:.1}", rest[t][2]);
        }
    }

    #[test]
    fn derived_columns_follow_the_database_rules() {
        // A real row of 01_11_ex03-rad-004-grasp-su04 (frame 1).
        let mut p: Posture = [
            -0.68112, 0.39393, -0.12843, -0.65260, -0.12928, -0.39393, 0.0, 0.0, -0.01725,
            -0.30668, 0.0, -0.03746, -0.08785, -0.44700, 0.0, -0.11090, 0.01663, -0.32760, 0.0,
            -0.17050, -0.23660, -0.35383, 0.11760,
        ];
        complete(&mut p);
        let want = [(col::I_DIPJ, -0.01731), (col::M_DIPJ, -0.02204), (col::R_DIPJ, -0.01205), (col::L_DIPJ, -0.02135), (col::I_AA, 0.18704)];
        for (c, v) in want {
            assert!((p[c] - v).abs() < 5e-5, "column {c}: {} vs {v}", p[c]);
        }
    }
}
