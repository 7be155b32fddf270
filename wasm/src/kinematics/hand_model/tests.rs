//! Tests of the hand model: rest pose, local frames, each rotation against the database
//! tools' procedure (an oracle), and the `.xmlskel` reader.
use super::*;

fn fk(angles: &[(usize, f64)], mode: WristMode) -> Vec<[f64; 3]> {
    let mut a = [0.0; N_SENSORS];
    for &(s, v) in angles {
        a[s] = v;
    }
    let mut out = [0.0; N_JOINTS * 3];
    HandModel::graspdb14_default().joint_positions_mm(&a, mode, &mut out);
    out.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect()
}

fn close(a: [f64; 3], b: [f64; 3]) -> bool {
    (0..3).all(|k| (a[k] - b[k]).abs() < 1e-9)
}

fn assert_at(p: &[[f64; 3]], joint: &str, want: [f64; 3]) {
    let j = JOINT_NAMES.iter().position(|&n| n == joint).unwrap();
    assert!(close(p[j], want), "{joint}: {:?} != {want:?}", p[j]);
}

const FRAC_PI_2: f64 = std::f64::consts::FRAC_PI_2;

#[test]
fn zero_angles_give_the_rest_pose() {
    for mode in [WristMode::Full, WristMode::FixedRoot] {
        let p = fk(&[], mode);
        for j in 0..N_JOINTS {
            assert_eq!(p[j], DEFAULT_REST_MM[j]);
        }
    }
    // Sensors that are not applied change nothing.
    assert_eq!(
        fk(&[(7, 0.8), (20, -0.9)], WristMode::Full),
        fk(&[], WristMode::Full)
    );
}

#[test]
fn local_frames_follow_the_tools() {
    let m = HandModel::graspdb14_default();
    // Middle finger bones run along −y: identity frames.
    assert_eq!(m.frames[12], IDENTITY);
    // if-mcp: bone (8, −70) from if-cmc → turned by asin(8/|b|); x ≈ +x, y = −bone.
    let len = (8.0f64 * 8.0 + 70.0 * 70.0).sqrt();
    let f = m.frames[6];
    assert!(
        close(f[0], [70.0 / len, 8.0 / len, 0.0]) && close(f[1], [-8.0 / len, 70.0 / len, 0.0]),
        "{f:?}"
    );
    // th-tmc takes the root's (identity) frame.
    assert_eq!(m.frames[1], IDENTITY);
}

#[test]
fn middle_mcp_flexion_folds_the_finger_to_the_palm() {
    // M-MCPJ = −π/2 (flexion, stored negative): +π/2 about x through mf-mcp.
    let p = fk(&[(8, -FRAC_PI_2)], WristMode::Full);
    assert_at(&p, "mf-mcp", [0.0, -104.0, 0.0]);
    assert_at(&p, "mf-pip", [0.0, -104.0, -47.0]);
    assert_at(&p, "mf-dip", [0.0, -104.0, -75.0]);
    assert_at(&p, "mf-tip", [0.0, -104.0, -96.0]);
    assert_at(&p, "if-pip", [27.0, -145.0, 0.0]);
    // Then M-PIPJ = −π/2 turns the distal part about the (now flexed) pip x axis.
    let p = fk(&[(8, -FRAC_PI_2), (9, -FRAC_PI_2)], WristMode::Full);
    assert_at(&p, "mf-dip", [0.0, -76.0, -47.0]);
    assert_at(&p, "mf-tip", [0.0, -55.0, -47.0]);
}

#[test]
fn index_mcp_flexion_moves_its_descendants_palmar_by_their_bone_offsets() {
    let p = fk(&[(4, -FRAC_PI_2)], WristMode::Full);
    let mcp = [22.0, -105.0, 0.0];
    let len = (8.0f64 * 8.0 + 70.0 * 70.0).sqrt();
    let u = [70.0 / len, 8.0 / len, 0.0];
    for (j, rest) in [
        (7, [27.0, -145.0, 0.0]),
        (8, [30.0, -167.0, 0.0]),
        (9, [33.0, -187.0, 0.0]),
    ] {
        let v = sub(rest, mcp);
        // +90° about u in the plane: v → (u·v)u + u × v; u × v = (0, 0, u_x v_y − u_y v_x).
        let along = u[0] * v[0] + u[1] * v[1];
        let z = u[0] * v[1] - u[1] * v[0];
        let want = [mcp[0] + along * u[0], mcp[1] + along * u[1], z];
        assert!(
            close(p[j], want),
            "{}: {:?} != {want:?}",
            JOINT_NAMES[j],
            p[j]
        );
        assert!(z < -39.0, "palmar side");
    }
    assert_at(&p, "mf-dip", [0.0, -179.0, 0.0]);
}

#[test]
fn wrist_flexion_moves_everything_unless_the_root_is_fixed() {
    // W-FE = −π/2: +π/2 about x through the root: (x, y, 0) → (x, 0, y).
    let p = fk(&[(21, -FRAC_PI_2)], WristMode::Full);
    assert_at(&p, "root", [0.0, 0.0, 0.0]);
    for j in 1..N_JOINTS {
        let [x, y, _] = DEFAULT_REST_MM[j];
        assert!(close(p[j], [x, 0.0, y]), "{}", JOINT_NAMES[j]);
    }
    assert_eq!(
        fk(&[(21, -FRAC_PI_2)], WristMode::FixedRoot),
        fk(&[], WristMode::Full)
    );
    // W-AA = π/2: −π/2 about z: (x, y) → (y, −x).
    let p = fk(&[(22, FRAC_PI_2)], WristMode::Full);
    assert_at(&p, "mf-tip", [-200.0, 0.0, 0.0]);
    // Wrist flexion happens after the fingers: a flexed middle finger is carried along.
    let p = fk(&[(8, -FRAC_PI_2), (21, -FRAC_PI_2)], WristMode::Full);
    assert_at(&p, "mf-tip", [0.0, 96.0, -104.0]);
}

#[test]
fn a_weighted_wrist_turns_the_hand_by_that_fraction_of_its_angles() {
    let pose = [(1, -0.4), (8, -0.9), (13, -0.7), (21, -0.6), (22, 0.3)];
    let scaled = |w: f64| -> Vec<(usize, f64)> { pose.iter().map(|&(s, v)| (s, if s >= 21 { w * v } else { v })).collect() };
    for w in [0.25, 0.5, 0.75] {
        let got = fk(&pose, WristMode::Weighted(w));
        let want = fk(&scaled(w), WristMode::Full);
        assert!(got.iter().zip(&want).all(|(a, b)| close(*a, *b)), "w = {w}");
        // The fingers' own rotations are untouched: it differs from full and from fixed-root.
        assert!(!close(got[14], fk(&pose, WristMode::Full)[14]));
        assert!(!close(got[14], fk(&pose, WristMode::FixedRoot)[14]));
    }
    assert_eq!(fk(&pose, WristMode::Weighted(1.0)), fk(&pose, WristMode::Full));
    assert_eq!(fk(&pose, WristMode::Weighted(0.0)), fk(&pose, WristMode::FixedRoot));
}

#[test]
fn thumb_roll_turns_the_thumb_about_y_through_th_tmc() {
    // T-TMCJ = −π/2: +π/2 about y through (27, −31, 0): (dx, dy, 0) → (0, dy, −dx).
    let p = fk(&[(0, -FRAC_PI_2)], WristMode::Full);
    assert_at(&p, "th-tmc", [27.0, -31.0, 0.0]);
    assert_at(&p, "th-mcp", [27.0, -71.0, -24.0]);
    assert_at(&p, "th-tip", [27.0, -121.0, -54.0]);
    assert_at(&p, "if-tip", [33.0, -187.0, 0.0]);
}

#[test]
fn thumb_abduction_uses_the_mcp_axis_unturned_by_its_own_flexion() {
    // T-MCPJ = −π/2 about th-mcp's x, then TI-AA = −π/2 about th-mcp's z (still +z).
    let p = fk(&[(1, -FRAC_PI_2), (3, -FRAC_PI_2)], WristMode::Full);
    let l = (24.0f64 * 24.0 + 40.0 * 40.0).sqrt();
    let u = [40.0 / l, 24.0 / l];
    let v = [16.0, -27.0];
    let along = u[0] * v[0] + u[1] * v[1];
    let flexed = [along * u[0], along * u[1], u[0] * v[1] - u[1] * v[0]];
    let want = [51.0 - flexed[1], -71.0 + flexed[0], flexed[2]];
    assert_at(&p, "th-ip", want);
    assert!((want[0] - 51.0882).abs() < 1e-3 && (want[2] + 31.384).abs() < 1e-3);
}

#[test]
fn bone_lengths_are_preserved() {
    let m = HandModel::graspdb14_default();
    let angles: Vec<f64> = (0..N_SENSORS * 50)
        .map(|i| ((i * 37 % 101) as f64 / 50.0 - 1.0) * 1.5)
        .collect();
    for mode in [WristMode::Full, WristMode::FixedRoot] {
        let all = trial_joint_positions_mm(&m, &angles, mode);
        assert_eq!(all.len(), 50 * N_JOINTS * 3);
        for frame in all.chunks_exact(N_JOINTS * 3) {
            for j in 1..N_JOINTS {
                let p = PARENTS[j].unwrap();
                let d = norm(sub(
                    [frame[3 * j], frame[3 * j + 1], frame[3 * j + 2]],
                    [frame[3 * p], frame[3 * p + 1], frame[3 * p + 2]],
                ));
                assert!((d - m.bone_length_mm(j)).abs() < 1e-9);
            }
        }
    }
}

/// The tools' procedure, literally: quaternions `q p q⁻¹`, every descendant's position
/// and frame rotated at every step, descendants found by walking the parents.
fn oracle(angles: &[f64], mode: WristMode) -> Vec<[f64; 3]> {
    type Quat = [f64; 4];
    let mul = |a: Quat, b: Quat| -> Quat {
        [
            a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
            a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
            a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
            a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0],
        ]
    };
    let turn = |q: Quat, v: [f64; 3]| -> [f64; 3] {
        let r = mul(mul(q, [0.0, v[0], v[1], v[2]]), [q[0], -q[1], -q[2], -q[3]]);
        [r[1], r[2], r[3]]
    };
    let m = HandModel::graspdb14_default();
    let mut pos = m.rest_mm.to_vec();
    let mut frames = m.frames.to_vec();
    let below = |d: usize, j: usize| {
        let mut a = PARENTS[d];
        while let Some(k) = a {
            if k == j {
                return true;
            }
            a = PARENTS[k];
        }
        false
    };
    for (s, step) in SENSOR_TO_JOINT.iter().enumerate() {
        let Some((j, axis)) = *step else { continue };
        if j == ROOT && mode == WristMode::FixedRoot {
            continue;
        }
        let u = frames[j][axis.column()];
        let half = -angles[s] / 2.0;
        let q = [
            half.cos(),
            u[0] * half.sin(),
            u[1] * half.sin(),
            u[2] * half.sin(),
        ];
        let centre = pos[j];
        for d in (0..N_JOINTS).filter(|&d| below(d, j)) {
            let r = turn(q, sub(pos[d], centre));
            pos[d] = [r[0] + centre[0], r[1] + centre[1], r[2] + centre[2]];
            frames[d] = frames[d].map(|c| turn(q, c));
        }
    }
    pos
}

#[test]
fn matches_the_tools_procedure_on_random_poses() {
    let mut state = 0x9E37_79B9_7F4A_7C15u64;
    for _ in 0..300 {
        let mut a = [0.0; N_SENSORS];
        for v in a.iter_mut() {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            *v = (state % 4001) as f64 / 1000.0 - 2.0;
        }
        for mode in [WristMode::Full, WristMode::FixedRoot] {
            let want = oracle(&a, mode);
            let mut out = [0.0; N_JOINTS * 3];
            HandModel::graspdb14_default().joint_positions_mm(&a, mode, &mut out);
            for j in 0..N_JOINTS {
                assert!(
                    close([out[3 * j], out[3 * j + 1], out[3 * j + 2]], want[j]),
                    "{a:?}"
                );
            }
        }
    }
}

#[test]
fn short_input_and_output_do_not_panic() {
    let m = HandModel::graspdb14_default();
    let mut out = [f64::NAN; 7];
    m.joint_positions_mm(&[0.3], WristMode::Full, &mut out);
    assert_eq!(&out[..3], &[0.0, 0.0, 0.0]);
    assert_eq!(
        trial_joint_positions_mm(&m, &[0.0; N_SENSORS + 5], WristMode::Full).len(),
        N_JOINTS * 3
    );
    assert_eq!(m.bone_length_mm(99), 0.0);
}

const SKEL: &str = "<skeleton><units><length>mm</length></units>
<joint><name>root</name><position>0 0 0</position>
 <joint><name>th-tmc</name><position>27 -31 0</position><joint><name>th-mcp</name><position>51 -71 0</position><joint><name>th-ip</name><position>67 -98 0</position><joint><name>th-tip</name><position>81 -121 0</position></joint></joint></joint></joint>
 <joint><name>if-cmc</name><position>14 -35 0</position><joint><name>if-mcp</name><position>22 -105 0</position><joint><name>if-pip</name><position>27 -145 0</position><joint><name>if-dip</name><position>30 -167 0</position><joint><name>if-tip</name><position>33 -187 0</position></joint></joint></joint></joint></joint>
 <joint><name>mf-cmc</name><position>0 -37 0</position><joint><name>mf-mcp</name><position>0 -104 0</position><joint><name>mf-pip</name><position>0 -151 0</position><joint><name>mf-dip</name><position>0 -179 0</position><joint><name>mf-tip</name><position>0 -200 0</position></joint></joint></joint></joint></joint>
 <joint><name>rf-cmc</name><position>-11 -36 0</position><joint><name>rf-mcp</name><position>-18 -97 0</position><joint><name>rf-pip</name><position>-23 -140 0</position><joint><name>rf-dip</name><position>-26 -166 0</position><joint><name>rf-tip</name><position>-28 -189 0</position></joint></joint></joint></joint></joint>
 <joint><name>lf-cmc</name><position>-18 -32 0</position><joint><name>lf-mcp</name><position>-33 -86 0</position><joint><name>lf-pip</name><position>-42 -119 0</position><joint><name>lf-dip</name><position>-47 -136 0</position><joint><name>lf-tip</name><position>-53 -156 0</position></joint></joint></joint></joint></joint>
</joint></skeleton>";

#[test]
fn xmlskel_reads_the_default_layout_and_reports_problems() {
    let m = HandModel::from_xmlskel("s.xmlskel", SKEL).unwrap();
    assert_eq!(m, HandModel::graspdb14_default());
    let moved = SKEL.replace(
        "<position>0 0 0</position>",
        "<position>10 10 10</position>",
    );
    assert_eq!(
        HandModel::from_xmlskel("s", &moved)
            .unwrap()
            .rest_positions_mm()[4],
        [71.0, -131.0, -10.0]
    );
    let cases = [
        (
            SKEL.replace("mm</length>", "cm</length>"),
            Some(1),
            "only mm",
        ),
        (
            SKEL.replace("27 -31 0", "27 -31"),
            Some(3),
            "needs 3 numbers, found 2",
        ),
        (
            SKEL.replace("27 -31 0", "27 x 0"),
            Some(3),
            "'x' is not a finite number",
        ),
        (
            SKEL.replace("<name>if-tip</name>", "<name>if-nail</name>"),
            Some(4),
            "unknown joint 'if-nail'",
        ),
        (
            SKEL.replace("<name>if-tip</name>", "<name>th-tip</name>"),
            Some(4),
            "'th-tip' appears twice",
        ),
        (
            SKEL.replace("</skeleton>", ""),
            Some(8),
            "element 'skeleton' from line 1 is not closed",
        ),
        (
            SKEL.replace("</name><position>0 -37 0", "</nome><position>0 -37 0"),
            Some(5),
            "expected '</name>' closing line 5",
        ),
        (
            SKEL.replace("-33 -86 0", "-18 -32 0"),
            None,
            "zero-length bone",
        ),
        (
            SKEL.replacen("<joint><name>th-mcp", "<!-- unclosed", 1),
            Some(3),
            "unterminated comment",
        ),
    ];
    for (text, line, needle) in cases {
        let e = HandModel::from_xmlskel("s", &text).unwrap_err();
        assert_eq!(e.line, line, "{e}");
        assert!(e.message.contains(needle), "{e}");
    }
    // Swapping two tips' names puts each under the wrong chain.
    let swapped = SKEL
        .replace("<name>th-tip</name>", "<name>TMP</name>")
        .replace("<name>if-tip</name>", "<name>th-tip</name>")
        .replace("<name>TMP</name>", "<name>if-tip</name>");
    let e = HandModel::from_xmlskel("s", &swapped).unwrap_err();
    assert_eq!(
        (e.line, e.message.as_str()),
        (
            Some(3),
            "joint 'if-tip' is under 'th-ip', expected 'if-dip'"
        )
    );
}

#[test]
fn xmlskel_reader_never_panics_on_mutations() {
    let mut state = 0x2545_F491_4F6C_DD1Du64;
    let mut next = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        state
    };
    let alphabet = b"<>/!-? joint0.9\n";
    for _ in 0..2000 {
        let mut bytes = SKEL.as_bytes().to_vec();
        for _ in 0..(next() % 6) {
            let at = (next() as usize) % bytes.len();
            bytes[at] = alphabet[(next() as usize) % alphabet.len()];
        }
        let text = String::from_utf8_lossy(&bytes);
        let _ = HandModel::from_xmlskel("m", &text);
    }
}
