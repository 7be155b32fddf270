//! The `handseg` preset against the paper's method on generated trials with known
//! annotations (docs/method.md §8: an improvement must win on generated data too).
use handseg::evaluation::evaluate::{evaluate_trial, summarise, TrialEvaluation};
use handseg::kinematics::hand_model::HandModel;
use handseg::pipeline::{Method, Params};
use handseg::synth::{generate_trial, plan_database, SynthTrial, SynthConfig};

/// One generated person's trials (125 controlled and 75 uncontrolled transports, seed 1) and
/// the database's hand model.
fn one_person() -> (Vec<SynthTrial>, HandModel) {
    let plan = plan_database(&SynthConfig { subjects: 1, ..SynthConfig::default() });
    ((0..plan.len()).filter_map(|k| generate_trial(&plan, k)).collect(), HandModel::graspdb14_default())
}

#[test]
fn handseg_beats_paper_on_generated_trials() {
    let (trials, model) = one_person();
    assert!(trials.len() >= 150, "{} trials", trials.len());
    let run = |method: Method| -> Vec<TrialEvaluation> {
        trials.iter().map(|t| evaluate_trial(&t.trial, &t.annotation, &model, &Params::for_method(method)).unwrap()).collect()
    };
    let paper = summarise(&run(Method::Paper));
    let ours = summarise(&run(Method::Handseg));
    println!("paper {paper:?}\nhandseg {ours:?}");
    assert!(ours.overlap_union.mean > paper.overlap_union.mean + 0.01, "{ours:?} vs {paper:?}");
    assert!(ours.cut_localisation.mean < paper.cut_localisation.mean, "{ours:?} vs {paper:?}");
    // Below the paper's level (Table 2: 0.838 overlap union, 5.09 frames): the generated
    // hand never stops (drift in rests and holds) and closes slowly, so the generated
    // data is harder than the paper's real trials (docs/synthetic.md; 0.739 and 13.9
    // frames for this person).
    assert!(ours.overlap_union.mean > 0.72 && ours.cut_localisation.mean < 15.0, "{ours:?}");
}

/// Keeping the agreed part of a pair reprojection refuses (docs/method.md §4 step 4): a held
/// posture that drifts (its square populated below 95 % as a whole) is still found, where the
/// paper's merge drops both lists' intervals and loses the grasp.
#[test]
fn keeping_the_agreed_part_finds_drifting_holds() {
    use handseg::base::interval::Interval;
    use handseg::io::graspdb14::reference_segments;
    let (trials, model) = one_person();
    let without = Params { keep_agreed_frames: Some(0), ..Params::default() };
    let iou = |a: &Interval, b: &Interval| a.overlap(b) as f64 / (a.end_frame.max(b.end_frame) - a.start_frame.min(b.start_frame)) as f64;
    let (mut found_default, mut found_without) = (0, 0);
    let (mut ou_default, mut ou_without) = (0.0, 0.0);
    for t in &trials {
        let refs = reference_segments(&t.annotation);
        let found = |e: &TrialEvaluation| refs.iter().filter(|r| e.segments.iter().any(|s| iou(r, s) >= 0.5)).count();
        let d = evaluate_trial(&t.trial, &t.annotation, &model, &Params::default()).unwrap();
        let w = evaluate_trial(&t.trial, &t.annotation, &model, &without).unwrap();
        found_default += found(&d);
        found_without += found(&w);
        ou_default += d.scores.mean_overlap_union();
        ou_without += w.scores.mean_overlap_union();
    }
    println!("rests and grasps found: {found_default} with, {found_without} without; overlap union {ou_default:.1} / {ou_without:.1}");
    assert!(found_default > found_without, "{found_default} vs {found_without}");
    assert!(ou_default > ou_without, "{ou_default} vs {ou_without}");
}

/// The short still parts (docs/method.md §4 step 4): where the moving hand breaks a grasp of an
/// uncontrolled transport into squares whose agreed parts are shorter than 20 frames, the
/// preset keeps the still ones, so fewer grasps are lost altogether and the cuts sit nearer
/// the reference than without them.
#[test]
fn short_still_parts_find_grasps_the_agreed_part_loses() {
    use handseg::io::graspdb14::reference_segments;
    let (trials, model) = one_person();
    let without = Params { short_agreed_frames: Some(0), ..Params::default() };
    let (mut lost_default, mut lost_without) = (0, 0);
    let (mut runs_default, mut runs_without) = (Vec::new(), Vec::new());
    for t in &trials {
        // The grasp: the reference's middle segment (rest, grasp, rest).
        let refs = reference_segments(&t.annotation);
        let Some(grasp) = refs.get(1) else { continue };
        let d = evaluate_trial(&t.trial, &t.annotation, &model, &Params::default()).unwrap();
        let w = evaluate_trial(&t.trial, &t.annotation, &model, &without).unwrap();
        lost_default += usize::from(!d.segments.iter().any(|s| s.overlap(grasp) > 0));
        lost_without += usize::from(!w.segments.iter().any(|s| s.overlap(grasp) > 0));
        runs_default.push(d);
        runs_without.push(w);
    }
    let (d, w) = (summarise(&runs_default), summarise(&runs_without));
    println!("grasps lost: {lost_default} with short still parts, {lost_without} without; with {d:?}\nwithout {w:?}");
    assert!(lost_default < lost_without, "{lost_default} vs {lost_without}");
    assert!(d.cut_localisation.mean < w.cut_localisation.mean, "{d:?} vs {w:?}");
    assert!(d.overlap_union.mean >= w.overlap_union.mean, "{d:?} vs {w:?}");
}
