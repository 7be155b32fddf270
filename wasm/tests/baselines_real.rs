//! The baselines (docs/baselines.md: `voegele`, `speed`) on the real annotated trial of
//! the database's real recordings (kept beside the repository, never copied into it); absent in a user's clone, where the tests print `skipped:`,
//! and on generated trials with known phases.
use handseg::baselines::voegele::{self, Growth, VoegeleParams};
use handseg::evaluation::evaluate::{evaluate_trial, summarise};
use handseg::kinematics::hand_model::HandModel;
use handseg::pipeline::{segment_trial, trial_points_mm, BaselineTrace, Method, Params, Search, Wrist};
use handseg::segmentation::neighbours::{neighbour_lists, search_radius_mm, SearchMethod};

mod common;

const ANNOTATED: &str = "01_11_ex03-rad-004-grasp-su04.txt";

#[test]
fn voegele_on_the_real_annotated_trial() {
    let Some((trial, annotation)) = common::annotated_trial() else { return };
    let model = HandModel::graspdb14_default();
    // Reference cuts 24, 81, 164, 233 (rest 1–24, reach, grasp 82–164, retract, rest 234–282).
    // The 2014 defaults find the grasp's start and end and the last rest's start, and miss
    // the 24-frame first rest: its off-band square (24 − 15 = 9 frames) holds 90 cells
    // at most, below the mass of 128, so the first forward region runs on into the grasp —
    // the short segment paper Table 2 says Vögele et al. miss.
    let seg = segment_trial(&trial, &model, &Params::for_method(Method::Voegele)).unwrap();
    assert_eq!(seg.cuts(), vec![76, 164, 225]);
    let Some(BaselineTrace::Voegele(t)) = &seg.baseline else { panic!("no trace") };
    assert_eq!(t.forward_ends, vec![163]);
    assert_eq!(t.backward_starts, vec![76, 225]);
    let e = evaluate_trial(&trial, &annotation, &model, &Params::for_method(Method::Voegele)).unwrap();
    let s = summarise(&[e]);
    println!(
        "voegele 2014 on {ANNOTATED}: overlap union {:.3}, cut localisation {:.2} ± {:.2}, {} cuts",
        s.overlap_union.mean, s.cut_localisation.mean, s.cut_localisation.std, s.number_of_cuts.mean
    );
    assert!((s.overlap_union.mean - 0.729).abs() < 0.001, "{s:?}");
    assert_eq!(s.cut_localisation.mean, 9.25);
    // The 2017 variant (band 1 s) is blind to both rests (24 and 49 frames, under the band).
    let tri = Params { voegele: VoegeleParams::variant(Growth::Triangle), ..Params::for_method(Method::Voegele) };
    assert_eq!(segment_trial(&trial, &model, &tri).unwrap().cuts(), vec![76, 164]);
    // Primitives split the grasp and the last rest: why they are off for grasps.
    let prim = Params { voegele: VoegeleParams { primitives: true, ..VoegeleParams::default() }, ..Params::for_method(Method::Voegele) };
    assert!(segment_trial(&trial, &model, &prim).unwrap().cuts().len() > 3);
    // The pipeline's lists are the kd-tree's; brute force gives the same cuts.
    let brute = Params { search: Search::BruteForce, ..Params::for_method(Method::Voegele) };
    assert_eq!(segment_trial(&trial, &model, &brute).unwrap().cuts(), vec![76, 164, 225]);
    // The very same neighbour sets as our method: lists built by hand agree.
    let points = trial_points_mm(&trial, &model, Wrist::Full).unwrap();
    let stacked = handseg::kinematics::features::stack(&points, 15, &handseg::kinematics::features::DEFAULT_OFFSETS).unwrap();
    let lists = neighbour_lists(&stacked, 75, search_radius_mm(4.25, 75), SearchMethod::KdTree).unwrap();
    assert_eq!(voegele::segment(&lists, &VoegeleParams::default().resolved()).activity_cuts, vec![76, 164, 225]);
}

#[test]
fn speed_on_the_real_annotated_trial() {
    let Some((trial, annotation)) = common::annotated_trial() else { return };
    let model = HandModel::graspdb14_default();
    // The same numbers as the synth helper's `segment_by_speed` (tests/synth_realism.rs).
    let seg = segment_trial(&trial, &model, &Params::for_method(Method::Speed)).unwrap();
    assert_eq!(seg.cuts(), vec![14, 83, 159, 244]);
    let direct = handseg::baselines::speed::segment_by_speed(&model, &trial.angles_rad, trial.rate_hz, &Default::default());
    assert_eq!(seg.segments(), direct.as_slice());
    let s = summarise(&[evaluate_trial(&trial, &annotation, &model, &Params::for_method(Method::Speed)).unwrap()]);
    assert!((s.overlap_union.mean - 0.782).abs() < 0.001 && s.cut_localisation.mean == 7.0, "{s:?}");
}

#[test]
fn baselines_on_generated_trials() {
    // Ten generated trials of one person (both set-ups): every method runs, and the
    // region growing cuts fewer times than the reference's four on average (paper Table 2:
    // 2.58 cuts).
    use handseg::synth::{generate_trial, plan_database, SetupChoice, SynthConfig};
    let plan = plan_database(&SynthConfig { subjects: 1, setup: SetupChoice::Both, seed: 11 });
    let model = HandModel::graspdb14_default();
    let trials: Vec<_> = (0..plan.len()).step_by(20).filter_map(|i| generate_trial(&plan, i)).take(10).collect();
    assert_eq!(trials.len(), 10);
    let mut cuts = 0usize;
    for t in &trials {
        let e = evaluate_trial(&t.trial, &t.annotation, &model, &Params::for_method(Method::Voegele)).unwrap();
        assert_eq!(e.scores.reference_number_of_cuts, 4, "{}", t.trial.name);
        cuts += e.scores.number_of_cuts;
        let s = evaluate_trial(&t.trial, &t.annotation, &model, &Params::for_method(Method::Speed)).unwrap();
        assert!(s.scores.number_of_cuts >= 2, "{}: {:?}", t.trial.name, s.segments);
    }
    println!("voegele: {cuts} cuts on 10 generated trials");
    assert!(cuts < 40, "{cuts}");
}
