//! The failure classes of the accuracy suite (bench/accuracy/README.md) as regression
//! tests on the real annotated trial, perturbed here the way bench/accuracy/perturb.py
//! perturbs it: a short rest at the trial's edge, a per-phase time warp, another sampling
//! rate; the last also on the real NinaPro trials and the West & Hogan recordings. The real recordings are kept beside the repository (never copied into it); when
//! they are absent these tests print `skipped:` and return.
use handseg::evaluation::evaluate::{evaluate_trial, TrialEvaluation};
use handseg::evaluation::measures::overlap_union_ratio;
use handseg::io::graspdb14::{reference_segments, AnnotatedInterval, Annotation, Trial, N_SENSORS};
use handseg::kinematics::hand_model::HandModel;
use handseg::pipeline::{Method, Params};

mod common;

fn evaluate(trial: &Trial, annotation: &Annotation, params: &Params) -> TrialEvaluation {
    evaluate_trial(trial, annotation, &HandModel::graspdb14_default(), params).unwrap()
}

/// Frames `[lo, hi)` of the trial, timestamps from the first kept frame, the annotation
/// clipped and shifted.
fn crop(trial: &Trial, annotation: &Annotation, lo: usize, hi: usize) -> (Trial, Annotation) {
    let t0 = trial.time_s[lo];
    let out = Trial {
        angles_rad: trial.angles_rad[lo * N_SENSORS..hi * N_SENSORS].to_vec(),
        switch: trial.switch[lo..hi].to_vec(),
        time_s: trial.time_s[lo..hi].iter().map(|t| t - t0).collect(),
        ..trial.clone()
    };
    let intervals = annotation
        .intervals
        .iter()
        .filter(|a| a.end_frame > lo && a.start_frame < hi)
        .map(|a| AnnotatedInterval { start_frame: a.start_frame.max(lo) - lo, end_frame: a.end_frame.min(hi) - lo, label: a.label.clone() })
        .collect();
    (out, Annotation { intervals })
}

/// The first rest cropped to its last `first` frames and the last rest to its first
/// `last` frames (perturb.py `crop-edge`: the frames next to the transitions kept).
fn crop_rests(trial: &Trial, annotation: &Annotation, first: Option<usize>, last: Option<usize>) -> (Trial, Annotation) {
    let a = &annotation.intervals;
    let lo = first.map_or(0, |k| a[0].end_frame - k);
    let hi = last.map_or(trial.n_frames(), |k| a[a.len() - 1].start_frame + k);
    crop(trial, annotation, lo, hi)
}

/// Every annotated phase resampled on its own by its factor (perturb.py `timewarp`: the new
/// frames' centres mapped into the phase, linear interpolation), timestamps at 60 Hz.
fn time_warp(trial: &Trial, annotation: &Annotation, factors: &[f64]) -> (Trial, Annotation) {
    let mut angles = Vec::new();
    let mut intervals = Vec::new();
    for (phase, &f) in annotation.intervals.iter().zip(factors) {
        let (a, b) = (phase.start_frame, phase.end_frame);
        let len = b - a;
        let new = ((len as f64 * f).round() as usize).max(1);
        let start = angles.len() / N_SENSORS;
        for k in 0..new {
            let pos = (a as f64 + (k as f64 + 0.5) * len as f64 / new as f64 - 0.5).clamp(a as f64, (b - 1) as f64);
            let (i, w) = (pos.floor() as usize, pos - pos.floor());
            let j = (i + 1).min(b - 1);
            angles.extend((0..N_SENSORS).map(|s| trial.frame(i)[s] * (1.0 - w) + trial.frame(j)[s] * w));
        }
        intervals.push(AnnotatedInterval { start_frame: start, end_frame: start + new, label: phase.label.clone() });
    }
    let n = angles.len() / N_SENSORS;
    let out = Trial { angles_rad: angles, switch: vec![trial.switch[0]; n], time_s: (0..n).map(|k| k as f64 / 60.0).collect(), rate_hz: 60.0, ..trial.clone() };
    (out, Annotation { intervals })
}

/// The trial resampled at `rate` Hz on its recorded timestamps (perturb.py `rate-*`:
/// linear interpolation between the recorded frames, new timestamps k / rate, each
/// annotation boundary at the midpoint time of its two frames moved to the first new frame
/// at or after it).
fn resample(trial: &Trial, annotation: &Annotation, rate: f64) -> (Trial, Annotation) {
    let t = &trial.time_s;
    let n = (t[t.len() - 1] * rate + 1e-9).floor() as usize + 1;
    let mut angles = Vec::with_capacity(n * N_SENSORS);
    let mut i = 0;
    for k in 0..n {
        let tk = k as f64 / rate;
        while i + 2 < t.len() && t[i + 1] <= tk {
            i += 1;
        }
        let w = if t[i + 1] > t[i] { ((tk - t[i]) / (t[i + 1] - t[i])).clamp(0.0, 1.0) } else { 0.0 };
        angles.extend((0..N_SENSORS).map(|s| trial.frame(i)[s] * (1.0 - w) + trial.frame(i + 1)[s] * w));
    }
    let moved = |p: usize| -> usize {
        if p == 0 || p >= t.len() {
            return if p == 0 { 0 } else { n };
        }
        let tau = 0.5 * (t[p - 1] + t[p]);
        (0..n).find(|&k| k as f64 / rate >= tau).unwrap_or(n)
    };
    let intervals = annotation
        .intervals
        .iter()
        .map(|a| AnnotatedInterval { start_frame: moved(a.start_frame), end_frame: moved(a.end_frame), label: a.label.clone() })
        .collect();
    let out = Trial { angles_rad: angles, switch: vec![trial.switch[0]; n], time_s: (0..n).map(|k| k as f64 / rate).collect(), rate_hz: rate, ..trial.clone() };
    (out, Annotation { intervals })
}

/// Time of a cut at boundary position `p` (between frames p − 1 and p): the midpoint of
/// their timestamps.
fn cut_time(trial: &Trial, p: usize) -> f64 {
    0.5 * (trial.time_s[p - 1] + trial.time_s[p])
}

fn cuts(e: &TrialEvaluation) -> Vec<usize> {
    handseg::base::cuts::segments_to_cuts(&e.segments, e.frames)
}

/// The times (s) of the cuts `params` makes in the trial.
fn cut_times(trial: &Trial, annotation: &Annotation, params: &Params) -> Vec<f64> {
    cuts(&evaluate(trial, annotation, params)).iter().map(|&p| cut_time(trial, p)).collect()
}

/// Each reference segment (rest, grasp, rest) matched by a computed one with IoU ≥ 0.5.
fn assert_rest_grasp_rest(e: &TrialEvaluation, annotation: &Annotation, what: &str) {
    assert_eq!(e.scores.number_of_cuts, 4, "{what}: {:?}", e.segments);
    for r in reference_segments(annotation) {
        let best = e.segments.iter().map(|s| overlap_union_ratio(s, &r)).fold(0.0, f64::max);
        assert!(best >= 0.5, "{what}: reference {r:?} best IoU {best:.2} in {:?}", e.segments);
    }
}

#[test]
fn a_cropped_edge_rest_is_found() {
    let Some((trial, annotation)) = common::annotated_trial() else { return };
    let params = Params::default();
    // The first rest (24 frames, 0.4 s) cropped to 0.35, 0.3 and 0.25 s; the last one (49
    // frames) to 0.25 s; both at once.
    for (first, last) in [(Some(21), None), (Some(18), None), (Some(15), None), (None, Some(15)), (Some(15), Some(15))] {
        let (t, a) = crop_rests(&trial, &annotation, first, last);
        let e = evaluate(&t, &a, &params);
        assert_rest_grasp_rest(&e, &a, &format!("first rest {first:?}, last rest {last:?} frames"));
    }
    // The preset before border candidates, refinement and the adapted radius lost the first
    // rest cropped to 0.35 s (no start-list candidate: docs/method.md §4 step 3).
    let (t, a) = crop_rests(&trial, &annotation, Some(21), None);
    let old = Params { border_candidates: Some(false), refine_frames: Some(0), ..Params::default().with_fixed_radius() };
    let e = evaluate(&t, &a, &old);
    assert!(e.segments[0].start_frame > 0, "{:?}", e.segments);
}

#[test]
fn a_time_warped_trial_keeps_its_four_cuts() {
    let Some((trial, annotation)) = common::annotated_trial() else { return };
    // Factors per phase (rest, reach, grasp, retract, rest) in perturb.py's range U(0.6, 1.6):
    // a shortened first rest (the warps that cost the old preset its first cut: 0.64–0.84 of
    // 24 frames), faster or slower transitions and grasps, and draws of a fixed LCG.
    let mut sets: Vec<[f64; 5]> = vec![
        [0.64, 1.0, 1.0, 1.0, 1.0],
        [0.7, 0.6, 1.6, 0.6, 0.7],
        [0.84, 1.6, 0.6, 1.6, 1.2],
        [1.6, 0.6, 0.6, 0.6, 0.6],
        [0.6, 1.6, 1.6, 1.6, 1.6],
    ];
    let mut state = 0x2545_f491_4f6c_dd1du64;
    for _ in 0..10 {
        let mut f = [0.0; 5];
        for x in &mut f {
            state = state.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
            *x = 0.6 + (state >> 11) as f64 / (1u64 << 53) as f64;
        }
        sets.push(f);
    }
    for factors in sets {
        let (t, a) = time_warp(&trial, &annotation, &factors);
        let e = evaluate(&t, &a, &Params::default());
        assert_rest_grasp_rest(&e, &a, &format!("warp {factors:?}"));
    }
}

#[test]
fn a_resampled_trial_gives_the_same_cuts() {
    let Some((trial, annotation)) = common::annotated_trial() else { return };
    for method in [Method::Handseg, Method::Paper, Method::PaperNr] {
        let params = Params::for_method(method);
        let times60 = cut_times(&trial, &annotation, &params);
        for rate in [30.0, 100.0, 120.0] {
            let (t, a) = resample(&trial, &annotation, rate);
            let times = cut_times(&t, &a, &params);
            assert_eq!(times.len(), times60.len(), "{method:?} {rate} Hz: {times:?} vs {times60:?}");
            // paper-nr at 120 Hz starts the last rest 48 ms early: the jump taken over two rows
            // finds a candidate between two 60 Hz rows of the contour's gradual climb there.
            let tolerance_s = if (method, rate) == (Method::PaperNr, 120.0) { 0.05 } else { 0.033 };
            for (x, y) in times.iter().zip(&times60) {
                assert!((x - y).abs() <= tolerance_s + 1e-9, "{method:?} {rate} Hz: cut at {x:.3} s vs {y:.3} s at 60 Hz");
            }
        }
    }
    // The perturbation itself keeps the reference within a frame of its times.
    let (t, a) = resample(&trial, &annotation, 30.0);
    assert_eq!(reference_segments(&a).len(), 3);
    assert!((cut_time(&t, a.intervals[1].start_frame) - cut_time(&trial, annotation.intervals[1].start_frame)).abs() <= 1.0 / 30.0);
}

/// The 40 real NinaPro trials (`../shared/data/ninapro-db1/trials/`, 60 Hz) with their
/// annotations, or None (printing `skipped:`) when they are absent.
fn ninapro_trials() -> Option<Vec<(Trial, Annotation)>> {
    let dir = common::shared("ninapro-db1/trials")?;
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| e.unwrap().file_name().to_string_lossy().strip_suffix("_annot.txt").map(str::to_owned))
        .collect();
    names.sort();
    Some(names.iter().map(|n| common::read_annotated(&dir, n)).collect())
}

#[test]
fn real_ninapro_trials_at_higher_rates_keep_their_cuts() {
    // A contour jump is taken over one frame at 60 Hz, i.e. over two rows at 100 and 120 Hz
    // (segmentation/segment.rs, "Candidates"). Taken between consecutive rows, a jump that the
    // 60 Hz trial shows between two rows is split over the interpolated rows, each step within
    // the scaled ignoreband, and cuts go missing: 25 of the 40 trials kept them at 100 Hz.
    let Some(trials) = ninapro_trials() else { return };
    assert_eq!(trials.len(), 40);
    let params = Params::default();
    let at60: Vec<Vec<f64>> = trials.iter().map(|(t, a)| cut_times(t, a, &params)).collect();
    for (rate, least) in [(100.0, 30), (120.0, 34)] {
        let mut same = 0;
        for ((trial, annotation), at60) in trials.iter().zip(&at60) {
            let (t, a) = resample(trial, annotation, rate);
            let times = cut_times(&t, &a, &params);
            same += usize::from(times.len() == at60.len() && times.iter().zip(at60).all(|(x, y)| (x - y).abs() <= 0.0334));
        }
        println!("{rate} Hz: {same} of 40 trials keep their cuts");
        assert!(same >= least, "{rate} Hz: {same} of 40 trials keep their cuts (at least {least})");
    }
}

#[test]
fn real_west_recordings_keep_most_cuts_between_60_and_120_hz() {
    // A second real glove set, recorded at 33–172 Hz by seven people (`../shared/data/west-r2g`,
    // docs/method.md §4, "Lengths in time"): each of the 35 recordings (four reach-and-grasp
    // takes back to back) re-sampled to 60 and to 120 Hz. Trial by trial the cuts rarely all
    // agree (a long hold splits where the rate decides), so this asserts the share of single
    // cuts that keep a partner within 33 ms, and that the two rates cut about as often.
    use handseg::glove::import::{import_recording_with, ImportOptions};
    let Some(dir) = common::shared("west-r2g/raw") else { return };
    let x = std::fs::read(dir.join("X_R2G_SUBJECTbyOBJECT_raw.mat")).unwrap();
    let t = std::fs::read(dir.join("t_R2G_SUBJECTbyOBJECT_raw.mat")).unwrap();
    let r = import_recording_with("X_R2G_SUBJECTbyOBJECT_raw.mat", &x, &[("t_R2G_SUBJECTbyOBJECT_raw.mat", &t)], &ImportOptions::default()).unwrap();
    assert_eq!(r.trials.len(), 35);
    let params = Params::default();
    let (mut kept, mut all, mut cuts60, mut cuts120) = (0, 0, 0, 0);
    for imported in &r.trials {
        let mut trial = imported.trial.clone();
        let t0 = trial.time_s[0];
        trial.time_s.iter_mut().for_each(|s| *s -= t0);
        let whole = Annotation { intervals: vec![AnnotatedInterval { start_frame: 0, end_frame: trial.n_frames(), label: ".take".into() }] };
        let (a, wa) = resample(&trial, &whole, 60.0);
        let (b, wb) = resample(&trial, &whole, 120.0);
        let (ta, tb) = (cut_times(&a, &wa, &params), cut_times(&b, &wb, &params));
        let near = |x: f64, ys: &[f64]| ys.iter().any(|y| (x - y).abs() <= 0.0334);
        kept += ta.iter().filter(|&&x| near(x, &tb)).count() + tb.iter().filter(|&&x| near(x, &ta)).count();
        all += ta.len() + tb.len();
        cuts60 += ta.len();
        cuts120 += tb.len();
    }
    let share = kept as f64 / all as f64;
    println!("35 West recordings: {cuts60} cuts at 60 Hz, {cuts120} at 120 Hz, {:.1} % with a partner within 33 ms", 100.0 * share);
    // The default keeps 81 % with 487 / 533 cuts; paper-nr keeps 76–83 % per group of rates
    // (docs/method.md §4, "Lengths in time").
    assert!(share >= 0.75, "{:.1} % of the cuts keep a partner within 33 ms (at least 75 %)", 100.0 * share);
    let ratio = cuts120 as f64 / cuts60 as f64;
    assert!((0.85..=1.15).contains(&ratio), "{cuts120} cuts at 120 Hz against {cuts60} at 60 Hz");
}
