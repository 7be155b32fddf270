//! The hand model against the database's own skeleton file and over every real trial
//! (kept beside the repository, never copied into it).
use handseg::io::graspdb14::parse_trial;
use handseg::kinematics::hand_model::{
    trial_joint_positions_mm, HandModel, WristMode, FEATURE_JOINTS, N_JOINTS, PARENTS, ROOT,
};
use std::path::PathBuf;

fn real_dir() -> Option<PathBuf> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../shared/data/graspdb14");
    dir.is_dir().then_some(dir)
}

fn dist(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y) * (x - y))
        .sum::<f64>()
        .sqrt()
}

#[test]
fn the_database_skeleton_file_is_the_built_in_model() {
    let Some(dir) = real_dir() else {
        println!("skipped: ../shared/data/graspdb14 not found");
        return;
    };
    let text = std::fs::read_to_string(dir.join("default.xmlskel")).unwrap();
    let parsed =
        HandModel::from_xmlskel("default.xmlskel", &text).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(parsed, HandModel::graspdb14_default());
}

/// Sum of rest bone lengths from the root to `j`.
fn chain_length_mm(m: &HandModel, j: usize) -> f64 {
    let mut len = 0.0;
    let mut k = j;
    while let Some(p) = PARENTS[k] {
        len += m.bone_length_mm(k);
        k = p;
    }
    len
}

#[test]
fn every_real_trial_gives_an_anatomically_possible_hand() {
    let Some(dir) = real_dir() else {
        println!("skipped: ../shared/data/graspdb14 not found");
        return;
    };
    let m = HandModel::graspdb14_default();
    let rest = m.rest_positions_mm();
    // Bounds from the skeleton: a feature point is at most its straightened chain away from
    // the root; a DIP at least |MCP| − (MCP→PIP + PIP→DIP) away (the MCP is rigid with the
    // root); the thumb tip at least |TMC| − its three bones (≤ 0 here, so only ≥ 0).
    let max_mm: Vec<f64> = FEATURE_JOINTS
        .iter()
        .map(|&j| chain_length_mm(&m, j))
        .collect();
    let min_mm: Vec<f64> = FEATURE_JOINTS
        .iter()
        .map(|&j| {
            let base = if j == 4 { 1 } else { j - 2 };
            let reach: f64 = (base + 1..=j).map(|k| m.bone_length_mm(k)).sum();
            (rest[base].iter().map(|v| v * v).sum::<f64>().sqrt() - reach).max(0.0)
        })
        .collect();
    assert!(
        max_mm[2] > 178.0 && min_mm[2] > 28.0,
        "{max_mm:?} {min_mm:?}"
    );
    let mut trials = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let name = entry.unwrap().file_name().to_string_lossy().into_owned();
        if !name.ends_with(".txt") || name.ends_with("_annot.txt") {
            continue;
        }
        trials += 1;
        let t = parse_trial(&name, &std::fs::read_to_string(dir.join(&name)).unwrap()).unwrap();
        for mode in [WristMode::Full, WristMode::FixedRoot] {
            let all = trial_joint_positions_mm(&m, &t.angles_rad, mode);
            assert_eq!(all.len(), t.n_frames() * N_JOINTS * 3);
            let mut min_dip_gap = f64::MAX;
            for (f, frame) in all.chunks_exact(N_JOINTS * 3).enumerate() {
                let p = |j: usize| &frame[3 * j..3 * j + 3];
                assert_eq!(p(ROOT), &[0.0, 0.0, 0.0]);
                for j in 1..N_JOINTS {
                    let parent = PARENTS[j].unwrap();
                    let d = dist(p(j), p(parent));
                    assert!(
                        (d - m.bone_length_mm(j)).abs() < 1e-9,
                        "{name} frame {f} joint {j}: {d}"
                    );
                }
                for (k, &j) in FEATURE_JOINTS.iter().enumerate() {
                    let d = dist(p(j), p(ROOT));
                    assert!(
                        d <= max_mm[k] + 1e-9 && d >= min_mm[k],
                        "{name} frame {f} joint {j}: {d} mm"
                    );
                }
                // The four finger DIPs never meet (real fingers are ~15 mm thick).
                for a in 1..5 {
                    for b in a + 1..5 {
                        min_dip_gap =
                            min_dip_gap.min(dist(p(FEATURE_JOINTS[a]), p(FEATURE_JOINTS[b])));
                    }
                }
            }
            assert!(
                min_dip_gap > 10.0,
                "{name} {mode:?}: DIPs {min_dip_gap} mm apart"
            );
        }
    }
    assert_eq!(trials, 6);
}

#[test]
fn the_annotated_grasp_curls_the_fingers_palmar_and_spans_29_cm() {
    let Some(dir) = real_dir() else {
        println!("skipped: ../shared/data/graspdb14 not found");
        return;
    };
    let name = "01_11_ex03-rad-004-grasp-su04.txt";
    let t = parse_trial(name, &std::fs::read_to_string(dir.join(name)).unwrap()).unwrap();
    let m = HandModel::graspdb14_default();
    // Sign convention: in the grasp (frames 82–164, a power sphere on a ball) the DIPs are
    // on the palmar side (−z), well below where they are at rest (frames 1–24).
    let fixed = trial_joint_positions_mm(&m, &t.angles_rad, WristMode::FixedRoot);
    let mean_dip_z = |frames: std::ops::Range<usize>| {
        let n = frames.len() as f64;
        frames
            .map(|f| {
                FEATURE_JOINTS[1..]
                    .iter()
                    .map(|&j| fixed[(f * N_JOINTS + j) * 3 + 2])
                    .sum::<f64>()
                    / 4.0
            })
            .sum::<f64>()
            / n
    };
    let (rest_z, grasp_z) = (mean_dip_z(0..24), mean_dip_z(81..164));
    assert!(
        grasp_z < -25.0 && grasp_z < rest_z - 20.0,
        "rest {rest_z:.1} mm, grasp {grasp_z:.1} mm"
    );

    // docs/method.md §3: the largest distance between two 75-D feature vectors ([f(i−6), f(i−1),
    // f(i), f(i+1), f(i+6)], indices clamped) of this trial is about 29 cm.
    let full = trial_joint_positions_mm(&m, &t.angles_rad, WristMode::Full);
    let n = t.n_frames();
    let point = |f: usize| -> Vec<f64> {
        FEATURE_JOINTS
            .iter()
            .flat_map(|&j| full[(f * N_JOINTS + j) * 3..(f * N_JOINTS + j) * 3 + 3].to_vec())
            .collect()
    };
    let stacked: Vec<Vec<f64>> = (0..n as i64)
        .map(|i| {
            [-6, -1, 0, 1, 6]
                .iter()
                .flat_map(|o| point((i + o).clamp(0, n as i64 - 1) as usize))
                .collect()
        })
        .collect();
    let mut widest = 0.0f64;
    for a in &stacked {
        for b in &stacked {
            widest = widest.max(dist(a, b));
        }
    }
    assert!((280.0..300.0).contains(&widest), "widest {widest:.1} mm");
}
