//! The segmentation (paper §4) and its measures (§6.2) on the database's real recordings,
//! kept beside the repository (never copied into it; absent in a user's clone, where
//! these tests print `skipped:` and return).
use handseg::base::interval::Interval;
use handseg::evaluation::evaluate::evaluate_trial;
use handseg::evaluation::measures::overlap_union_ratio;
use handseg::io::graspdb14::{parse_annotation, parse_trial, reference_segments, Trial};
use handseg::kinematics::features::{stack, DEFAULT_OFFSETS, POINT_DIM};
use handseg::kinematics::hand_model::HandModel;
use handseg::segmentation::neighbours::{neighbour_lists, search_radius_mm, SearchMethod};
use handseg::pipeline::{
    segment_trial, trial_points_mm, Method, Params, Search, SegmentationJob, Stage, Wrist, HANDSEG_OFFSETS,
};
use handseg::segmentation::sssm::{Monotone, Sssm};
use std::path::PathBuf;

const ANNOTATED: &str = "01_11_ex03-rad-004-grasp-su04.txt";
const UNCONTROLLED: [&str; 2] = ["01_ex01-rad-002-grasp-su01.txt", "04_ex01-rad-045-grasp-su03.txt"];

fn real_dir() -> Option<PathBuf> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../shared/data/graspdb14");
    dir.is_dir().then_some(dir)
}

fn load(dir: &std::path::Path, name: &str) -> Trial {
    let text = std::fs::read_to_string(dir.join(name)).unwrap();
    parse_trial(name, &text).unwrap()
}

fn points(trial: &Trial, wrist: Wrist) -> Vec<f64> {
    trial_points_mm(trial, &HandModel::graspdb14_default(), wrist).unwrap()
}

#[test]
fn kd_tree_and_band_equal_brute_force_on_real_trials() {
    let Some(dir) = real_dir() else {
        println!("skipped: ../shared/data/graspdb14 not found");
        return;
    };
    for name in [ANNOTATED, UNCONTROLLED[0], UNCONTROLLED[1]] {
        let trial = load(&dir, name);
        for wrist in [Wrist::Full, Wrist::FixedRoot] {
            let p = points(&trial, wrist);
            let f = stack(&p, POINT_DIM, &DEFAULT_OFFSETS).unwrap();
            let dim = POINT_DIM * DEFAULT_OFFSETS.len();
            for radius_const in [3.5, 4.25, 5.5] {
                let r = search_radius_mm(radius_const, dim);
                let kd = neighbour_lists(&f, dim, r, SearchMethod::KdTree).unwrap();
                let bf = neighbour_lists(&f, dim, r, SearchMethod::BruteForce).unwrap();
                assert_eq!(kd.row_start, bf.row_start, "{name} {wrist:?} R={radius_const}");
                assert_eq!(kd.cols, bf.cols, "{name} {wrist:?} R={radius_const}");
                // The banded SSSM gives the same contours and square counts.
                let full = Sssm::from_lists(kd, r);
                let band = Sssm::banded(p.clone(), POINT_DIM, &DEFAULT_OFFSETS, r);
                for gap in [0, 1] {
                    for mode in [Monotone::RunningMax, Monotone::Outer, Monotone::Inner] {
                        assert_eq!(full.contours(gap, mode), band.contours(gap, mode), "{name} gap {gap} {mode:?}");
                    }
                }
                for iv in [Interval::new(0, 24), Interval::new(81, 164), Interval::new(30, 200)] {
                    assert_eq!(full.square_count(iv), band.square_count(iv), "{name} {iv:?}");
                }
            }
            // The `handseg` stacking, and squares that reach the last frame (both clamps).
            for offsets in [&DEFAULT_OFFSETS, &HANDSEG_OFFSETS] {
                let f = stack(&p, POINT_DIM, offsets).unwrap();
                let r = search_radius_mm(4.25, dim);
                let full = Sssm::from_lists(neighbour_lists(&f, dim, r, SearchMethod::BruteForce).unwrap(), r);
                let band = Sssm::banded(p.clone(), POINT_DIM, offsets, r);
                let n = trial.n_frames();
                for iv in [Interval::new(0, 70), Interval::new(n - 150, n), Interval::new(n - 9, n), Interval::new(0, n)] {
                    assert_eq!(full.square_count(iv), band.square_count(iv), "{name} {offsets:?} {iv:?}");
                    let d = full.square_density(iv);
                    for t in [0.5, d, d + 1e-9, 0.95] {
                        assert_eq!(full.square_at_least(iv, t), band.square_at_least(iv, t), "{name} {offsets:?} {iv:?} {t}");
                    }
                }
                assert_eq!(full.upper_populated_rows(0, n), band.upper_populated_rows(0, n), "{name} {offsets:?}");
            }
        }
    }
}

#[test]
fn populated_fraction_with_r_in_mm() {
    let Some(dir) = real_dir() else {
        println!("skipped: ../shared/data/graspdb14 not found");
        return;
    };
    // docs/method.md §3: with features in mm and R = 4.25, r ≈ 36.8 mm and about 17–20 % of the
    // SSSM is populated. We measure 17.1 % on the annotated trial.
    let trial = load(&dir, ANNOTATED);
    let paper = Params { search: Search::KdTree, ..Params::for_method(Method::Paper) };
    let seg = segment_trial(&trial, &HandModel::graspdb14_default(), &paper).unwrap();
    assert!((seg.radius_mm - 36.806).abs() < 0.01, "r = {}", seg.radius_mm);
    let frac = seg.populated_fraction().unwrap();
    assert!((0.16..0.20).contains(&frac), "populated fraction {frac}");
    // Read as centimetres (R = 42.5 mm) the matrix is nearly full: no structure.
    let cm = Params { radius_const_mm: 42.5, ..paper };
    let seg = segment_trial(&trial, &HandModel::graspdb14_default(), &cm).unwrap();
    assert!(seg.populated_fraction().unwrap() > 0.95);
}

#[test]
fn annotated_trial_is_rest_grasp_rest_with_four_cuts() {
    let Some(dir) = real_dir() else {
        println!("skipped: ../shared/data/graspdb14 not found");
        return;
    };
    let trial = load(&dir, ANNOTATED);
    let annot_text = std::fs::read_to_string(dir.join("01_11_ex03-rad-004-grasp-su04_annot.txt")).unwrap();
    let annotation = parse_annotation("annot", &annot_text, Some(trial.n_frames())).unwrap();
    let reference = reference_segments(&annotation);
    assert_eq!(reference, vec![Interval::new(0, 24), Interval::new(81, 164), Interval::new(233, 282)]);
    let model = HandModel::graspdb14_default();
    for method in [Method::Paper, Method::PaperNr, Method::Handseg] {
        for wrist in [Wrist::Full, Wrist::FixedRoot] {
            let params = Params { wrist, ..Params::for_method(method) };
            let e = evaluate_trial(&trial, &annotation, &model, &params).unwrap();
            assert_eq!(e.segments.len(), 3, "{method:?} {wrist:?}: {:?}", e.segments);
            assert_eq!(e.scores.number_of_cuts, 4, "{method:?} {wrist:?}");
            // Each found segment is the matching rest / grasp / rest.
            for (found, want) in e.segments.iter().zip(&reference) {
                assert!(overlap_union_ratio(found, want) > 0.6, "{method:?} {wrist:?}: {found:?} vs {want:?}");
            }
            // Paper Table 2: 0.838 ± 0.151 overlap union, 5.09 ± 6.85 frames.
            assert!(e.scores.mean_overlap_union() > 0.8, "{method:?} {wrist:?}: {:?}", e.scores);
            assert!(e.scores.mean_cut_localisation_frames() < 8.0, "{method:?} {wrist:?}: {:?}", e.scores);
        }
    }
    // The values docs/method.md reports (wrist full).
    let paper = evaluate_trial(&trial, &annotation, &model, &Params::for_method(Method::Paper)).unwrap();
    assert_eq!(paper.segments, vec![Interval::new(0, 17), Interval::new(76, 163), Interval::new(231, 282)]);
    assert!((paper.scores.mean_overlap_union() - 0.874).abs() < 0.001);
    assert_eq!(paper.scores.cut_localisation_frames, vec![7.0, 5.0, 1.0, 2.0]);
    // Issue 3 point 7: `handseg` beats `paper` here (and on generated data,
    // tests/segment_synth.rs): a better overlap union and cut localisation, 4 cuts.
    // The border refinement (docs/method.md §4 step 5) moves the first rest's end from 16 to
    // 18 and the grasp's from 162 to 163.
    let ours = evaluate_trial(&trial, &annotation, &model, &Params::default()).unwrap();
    assert_eq!(ours.segments, vec![Interval::new(0, 18), Interval::new(78, 163), Interval::new(232, 282)]);
    assert_eq!(ours.scores.cut_localisation_frames, vec![6.0, 3.0, 1.0, 1.0]);
    assert!(ours.scores.mean_overlap_union() > paper.scores.mean_overlap_union(), "{:?}", ours.scores);
    assert!(ours.scores.mean_cut_localisation_frames() < paper.scores.mean_cut_localisation_frames());
}

/// Rest → grasp → rest: three segments, the first starting the trial, the last ending it,
/// four cuts, and the grasp holding the most flexed frame (mean MCP/PIP flexion most
/// negative).
fn assert_rest_grasp_rest(trial: &Trial, params: &Params, what: &str) {
    let seg = segment_trial(trial, &HandModel::graspdb14_default(), params).unwrap();
    let n = trial.n_frames();
    let s = seg.segments();
    assert_eq!(s.len(), 3, "{what}: {s:?}");
    assert_eq!(s[0].start_frame, 0, "{what}: first rest starts the trial");
    assert_eq!(s[2].end_frame, n, "{what}: last rest ends the trial");
    assert_eq!(seg.cuts().len(), 4, "{what}");
    let flex = |i: usize| -> f64 { [4, 5, 8, 9, 12, 13, 16, 17].iter().map(|&k| trial.frame(i)[k]).sum() };
    let most = (0..n).min_by(|&a, &b| flex(a).total_cmp(&flex(b))).unwrap();
    assert!((s[1].start_frame..s[1].end_frame).contains(&most), "{what}: {s:?}, most flexed {most}");
}

#[test]
fn uncontrolled_trials_are_rest_grasp_rest() {
    let Some(dir) = real_dir() else {
        println!("skipped: ../shared/data/graspdb14 not found");
        return;
    };
    for name in UNCONTROLLED {
        let trial = load(&dir, name);
        // The default (`handseg`, wrist full): the wider stacking keeps the carried grasp
        // whole (docs/method.md §8).
        assert_rest_grasp_rest(&trial, &Params::default(), &format!("{name} default"));
        // In the hand's own frame (fixed-root) every method finds it.
        for method in [Method::Paper, Method::PaperNr, Method::Handseg] {
            let params = Params { wrist: Wrist::FixedRoot, ..Params::for_method(method) };
            assert_rest_grasp_rest(&trial, &params, &format!("{name} {method:?} fixed-root"));
        }
    }
    // Wrist full, the paper's method over-segments both: the transport's wrist flexion
    // (01_ex01) and a slow stretch of the retraction split them.
    for name in UNCONTROLLED {
        let trial = load(&dir, name);
        let paper = segment_trial(&trial, &HandModel::graspdb14_default(), &Params::for_method(Method::Paper)).unwrap();
        assert!(paper.segments().len() > 3, "{name}: {:?}", paper.segments());
    }
    // 10_ex01 (bottle crate) is not one transport: the hand changes shape several times
    // while holding (the data set's own notes). It still starts and ends in a rest.
    let trial = load(&dir, "10_ex01-rad-003-grasp-su04.txt");
    let seg = segment_trial(&trial, &HandModel::graspdb14_default(), &Params::default()).unwrap();
    let s = seg.segments();
    assert!(s.len() > 3 && s[0].start_frame == 0 && s[s.len() - 1].end_frame == trial.n_frames(), "{s:?}");
}

#[test]
fn handseg_keeps_the_grasp_of_04_ex01_whole() {
    let Some(dir) = real_dir() else {
        println!("skipped: ../shared/data/graspdb14 not found");
        return;
    };
    // Wrist full: the paper's method splits the mug's grasp at frame 127 (1-based); the
    // `handseg` preset finds rest, grasp, rest.
    let trial = load(&dir, UNCONTROLLED[1]);
    let model = HandModel::graspdb14_default();
    let paper = segment_trial(&trial, &model, &Params::for_method(Method::Paper)).unwrap();
    assert_eq!(paper.segments(), [Interval::new(0, 32), Interval::new(74, 126), Interval::new(126, 143), Interval::new(223, 276)]);
    let ours = segment_trial(&trial, &model, &Params::for_method(Method::Handseg)).unwrap();
    assert_eq!(ours.segments(), [Interval::new(0, 34), Interval::new(74, 140), Interval::new(227, 276)]);
    // At R fixed (4.25 mm) the final rest starts earlier, while the hand still opens.
    let fixed = segment_trial(&trial, &model, &Params::for_method(Method::Handseg).with_fixed_radius()).unwrap();
    assert_eq!(fixed.segments(), [Interval::new(0, 34), Interval::new(74, 142), Interval::new(215, 276)]);
}

#[test]
fn steps_band_and_lists_give_one_segmentation() {
    let Some(dir) = real_dir() else {
        println!("skipped: ../shared/data/graspdb14 not found");
        return;
    };
    let model = HandModel::graspdb14_default();
    for name in ["10_ex01-rad-003-grasp-su04.txt", ANNOTATED] {
        let trial = load(&dir, name);
        let kd = Params { search: Search::KdTree, ..Params::default() };
        let at_once = segment_trial(&trial, &model, &kd).unwrap();
        let band = segment_trial(&trial, &model, &Params::default()).unwrap();
        assert_eq!(at_once.segments(), band.segments(), "{name}");
        assert_eq!(at_once.contours, band.contours, "{name}");
        // Stepped in chunks of 100 rows, reporting every stage in order.
        for (params, want) in [
            (&kd, vec![Stage::Neighbours, Stage::Contours, Stage::Segments, Stage::Done]),
            (&Params::default(), vec![Stage::Contours, Stage::Segments, Stage::Done]),
        ] {
            let mut job = SegmentationJob::from_trial(&trial, &model, params).unwrap();
            let mut stages = vec![job.progress().stage];
            while !job.is_done() {
                let p = job.step(100);
                assert!(p.done <= p.total);
                if stages.last() != Some(&p.stage) {
                    stages.push(p.stage);
                }
            }
            assert_eq!(stages, want);
            assert_eq!(job.result().unwrap().segments(), at_once.segments());
        }
    }
}
