//! Clustering (paper §5) on the database's real recordings, kept beside
//! the repository (never copied into it; absent in a user's clone, where these tests
//! print `skipped:` and return).
//!
//! Known truth from real data: the annotated trial, an exact copy and a copy slowed down
//! by 1.4 (every frame resampled) are one motion, so their segments must match (and, by
//! path coverage, the three trials form one cluster), whatever the other trials do.
use handseg::base::interval::Interval;
use handseg::cluster::input::{prepare_trial, SegmentSource};
use handseg::cluster::measures::score_set;
use handseg::cluster::sets::ClassKey;
use handseg::cluster::{cluster_set, ClusterParams, Criterion, SegmentedTrial};
use handseg::io::graspdb14::{parse_annotation, parse_trial, Trial};
use handseg::kinematics::features::{DEFAULT_OFFSETS, POINT_DIM};
use handseg::kinematics::hand_model::HandModel;
use handseg::pipeline::{trial_points_mm, Params, Wrist};
use std::path::PathBuf;

const ANNOTATED: &str = "01_11_ex03-rad-004-grasp-su04.txt";
const OTHERS: [&str; 3] = ["01_ex01-rad-002-grasp-su01.txt", "04_ex01-rad-045-grasp-su03.txt", "10_ex01-rad-003-grasp-su04.txt"];

fn real_dir() -> Option<PathBuf> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../shared/data/graspdb14");
    dir.is_dir().then_some(dir)
}

fn load(dir: &std::path::Path, name: &str) -> Trial {
    let text = std::fs::read_to_string(dir.join(name)).unwrap();
    parse_trial(name, &text).unwrap()
}

#[test]
fn a_trial_its_copy_and_a_slowed_copy_form_one_cluster() {
    let Some(dir) = real_dir() else {
        println!("skipped: ../shared/data/graspdb14 not found");
        return;
    };
    let model = HandModel::graspdb14_default();
    let params = Params::default();
    let trial = load(&dir, ANNOTATED);
    let annot_name = "01_11_ex03-rad-004-grasp-su04_annot.txt";
    let annotation = parse_annotation(annot_name, &std::fs::read_to_string(dir.join(annot_name)).unwrap(), Some(trial.n_frames())).unwrap();
    let original = prepare_trial(&trial, Some(&annotation), &model, &params, SegmentSource::Reference).unwrap();
    assert_eq!(original.segments, vec![Interval::new(0, 24), Interval::new(81, 164), Interval::new(233, 282)]);
    assert_eq!(ClassKey::Object.class_of(&trial.meta), Some(1));

    // Slowed copy: frame k shows the original at k / 1.4 (nearest frame), segments scaled.
    let points = trial_points_mm(&trial, &model, Wrist::Full).unwrap();
    assert_eq!(points, original.points_mm);
    let n = trial.n_frames();
    let slow_n = (n as f64 * 1.4) as usize;
    let mut slow_points = Vec::with_capacity(slow_n * POINT_DIM);
    for k in 0..slow_n {
        let i = ((k as f64 / 1.4).round() as usize).min(n - 1);
        slow_points.extend_from_slice(&points[i * POINT_DIM..(i + 1) * POINT_DIM]);
    }
    let scale = |s: &Interval| Interval::new((s.start_frame as f64 * 1.4) as usize, ((s.end_frame as f64 * 1.4) as usize).min(slow_n));
    let slow_segments: Vec<Interval> = original.segments.iter().map(scale).collect();

    let others: Vec<_> = OTHERS
        .iter()
        .map(|name| prepare_trial(&load(&dir, name), None, &model, &params, SegmentSource::Computed).unwrap())
        .collect();
    let mut views = vec![original.view(), original.view(), SegmentedTrial { points_mm: &slow_points, segments: &slow_segments }];
    views.extend(others.iter().map(|p| p.view()));

    for criterion in [Criterion::Area, Criterion::Path] {
        let r = cluster_set(&views, &DEFAULT_OFFSETS, &ClusterParams { criterion, ..ClusterParams::default() }).unwrap();
        // The grasp of all three copies is one cluster, distinct from the rests.
        let seq = &r.sequences[0];
        assert_eq!(seq.len(), 3, "{criterion:?}: {seq:?}");
        assert_ne!(seq[0], seq[1]);
        assert_eq!(r.sequences[1][1], seq[1], "{criterion:?}");
        assert_eq!(r.sequences[2][1], seq[1], "{criterion:?}: the slowed copy");
        if criterion == Criterion::Area {
            // The annotated first rest ends in the reach as the stacked features see it
            // (f(i+6) looks ahead): its own square is only 61 % populated, below 0.66, so
            // even its exact copy is no area match. Grasp and final rest still are.
            assert_eq!(r.sequences[1][2], seq[2]);
            continue;
        }
        // Path coverage follows the well-matched part and covers ≥ 66 %: all three copies
        // have the same sequence and form one trial cluster.
        assert_eq!(&r.sequences[1], seq, "{criterion:?}");
        assert_eq!(&r.sequences[2], seq, "{criterion:?}: the slowed copy");
        assert_eq!(r.trial_cluster[0], r.trial_cluster[1]);
        assert_eq!(r.trial_cluster[0], r.trial_cluster[2]);
        // Classes: the three copies are class 1; the others their objects (1, 4, 10).
        let classes = [1, 1, 1, 1, 4, 10];
        let s = score_set(&r.trial_cluster, &classes).unwrap();
        assert!(s.found >= 3 && s.clusters >= 1, "{criterion:?}: {s:?}");
    }
}
