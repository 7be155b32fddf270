//! The `handseg` preset against the paper's method on generated trials with known
//! annotations (docs/method.md §8: an improvement must win on generated data too).
use handseg::evaluation::evaluate::{evaluate_trial, summarise, TrialEvaluation};
use handseg::kinematics::hand_model::HandModel;
use handseg::pipeline::{Method, Params};
use handseg::synth::{generate_trial, plan_database, SynthConfig};

#[test]
fn handseg_beats_paper_on_generated_trials() {
    // One generated person: 125 controlled and 75 uncontrolled transports.
    let plan = plan_database(&SynthConfig { subjects: 1, ..SynthConfig::default() });
    let model = HandModel::graspdb14_default();
    let trials: Vec<_> = (0..plan.len()).filter_map(|k| generate_trial(&plan, k)).collect();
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
