//! The synthetic database against the real GraspDB14 trials (docs/synthetic.md):
//! what `synth` claims to have learned from the real files is re-measured here, generated
//! trials read back through the database reader, and generated statistics are compared
//! with the real ones within tolerances explained at each check.
//!
//! The real files are kept beside the repository (never copied into it); when they are
//! absent the tests print `skipped: …` and pass.
use handseg::base::cuts::OverlapReading;
use handseg::baselines::speed::{segment_by_speed, SpeedParams};
use handseg::evaluation::measures::{score_trial, summarise, TrialScores};
use handseg::io::graspdb14::reference_segments;
use handseg::io::graspdb14::{parse_annotation, parse_trial, write_trial, Annotation, Trial, N_SENSORS};
use handseg::kinematics::hand_model::HandModel;
use handseg::synth::postures::{col, dip_from_pip, ABDUCTION_COUPLING, REST_MEAN_RAD, REST_PERSON_SD_RAD};
use handseg::synth::sensor::{ABDUCTION_DIFF_STEP_RAD, GRID_STEP_RAD};
use handseg::synth::stats::{set_stats, SetStats};
use handseg::synth::{generate_trial, plan_database, SetupChoice, SynthConfig, SynthTrial};
use std::path::PathBuf;

/// The four real transport trials (ex01, ex03) and the annotated one.
const REAL_TRANSPORTS: [&str; 4] = [
    "01_11_ex03-rad-004-grasp-su04.txt",
    "01_ex01-rad-002-grasp-su01.txt",
    "04_ex01-rad-045-grasp-su03.txt",
    "10_ex01-rad-003-grasp-su04.txt",
];

fn real_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../shared/data/graspdb14")
}

/// The real transport trials with their annotations, or `None` (and a `skipped:` line)
/// when the folder is absent.
fn real_trials() -> Option<Vec<(Trial, Option<Annotation>)>> {
    let dir = real_dir();
    if !dir.is_dir() {
        println!("skipped: {} is absent (real GraspDB14 trials)", dir.display());
        return None;
    }
    let mut out = Vec::new();
    for name in REAL_TRANSPORTS {
        let text = std::fs::read_to_string(dir.join(name)).ok()?;
        let trial = parse_trial(name, &text).ok()?;
        let annot = name.replace(".txt", "_annot.txt");
        let annotation = std::fs::read_to_string(dir.join(&annot))
            .ok()
            .and_then(|t| parse_annotation(&annot, &t, Some(trial.n_frames())).ok());
        out.push((trial, annotation));
    }
    Some(out)
}

/// A spread sample of the 10-person database (seed 1): every 10th trial, 200 trials.
fn generated_sample() -> Vec<SynthTrial> {
    let plan = plan_database(&SynthConfig::default());
    (0..plan.len()).step_by(10).filter_map(|k| generate_trial(&plan, k)).collect()
}

fn stats_of(pairs: &[(&Trial, Option<&Annotation>)]) -> SetStats {
    set_stats(pairs, &HandModel::graspdb14_default())
}

#[test]
fn learned_constants_hold_on_the_real_files() {
    let Some(real) = real_trials() else { return };
    // Rest: mean of the medians of the first and of the last 10 frames (postures.rs).
    let mut sum = [0.0; N_SENSORS];
    let mut count = 0.0;
    for (t, _) in &real {
        let n = t.n_frames();
        for range in [0..10, n - 10..n] {
            for c in 0..N_SENSORS {
                let mut v: Vec<f64> = range.clone().map(|i| t.frame(i)[c]).collect();
                v.sort_by(f64::total_cmp);
                sum[c] += 0.5 * (v[4] + v[5]);
            }
            count += 1.0;
        }
    }
    for c in 0..N_SENSORS {
        if REST_MEAN_RAD[c] != 0.0 {
            assert!((sum[c] / count - REST_MEAN_RAD[c]).abs() < 0.002, "rest column {c}: {} vs {}", sum[c] / count, REST_MEAN_RAD[c]);
        }
    }
    // Grids, abduction differences, derived columns: exact on every frame.
    for (t, _) in &real {
        for i in 0..t.n_frames() {
            let f = t.frame(i);
            for c in 0..N_SENSORS {
                if GRID_STEP_RAD[c] > 0.0 {
                    let k = f[c] / GRID_STEP_RAD[c];
                    assert!((k - k.round()).abs() < 1e-6, "{} frame {i} column {c}", t.name);
                }
            }
            let diffs = [f[col::I_AA] - f[col::MI_AA], f[col::MI_AA] - f[col::RM_AA], f[col::RM_AA] - f[col::LR_AA]];
            for (d, s) in diffs.iter().zip(ABDUCTION_DIFF_STEP_RAD) {
                assert!((d / s - (d / s).round()).abs() < 1e-6, "{} frame {i}: abduction difference {d}", t.name);
            }
            assert!((f[col::I_AA] + ABDUCTION_COUPLING * f[col::MI_AA] + f[col::RM_AA]).abs() < 3e-5);
            for (dip, pip) in col::DIP.iter().zip(col::PIP) {
                assert!((f[*dip] - dip_from_pip(f[pip])).abs() < 2e-5, "{} frame {i} DIP {dip}", t.name);
            }
        }
    }
}

#[test]
fn generated_trials_read_back_exactly_and_repeat_byte_for_byte() {
    let plan = plan_database(&SynthConfig { subjects: 2, setup: SetupChoice::Both, seed: 9 });
    assert_eq!(plan.len(), 400);
    let mut hash = 0u64;
    for k in (0..plan.len()).step_by(13) {
        let t = generate_trial(&plan, k).unwrap();
        // The reader reads what the generator wrote; writing it again gives the same bytes.
        let back = parse_trial(&t.trial.name, &t.trial_text).unwrap();
        assert_eq!(back, t.trial);
        assert_eq!(write_trial(&back), t.trial_text);
        assert_eq!(back.meta.grasp_id.is_some(), t.spec.setup == handseg::synth::SynthSetup::Controlled);
        assert_eq!(back.meta.subject, Some(t.spec.subject));
        let a = parse_annotation(&t.annotation_name(), &t.annotation_text(), Some(back.n_frames())).unwrap();
        assert_eq!(a, t.annotation);
        for b in t.trial_text.bytes().chain(t.annotation_text().bytes()) {
            hash = (hash ^ u64::from(b)).wrapping_mul(0x0100_0000_01B3);
        }
        // A trial does not depend on which trials were generated before it.
        assert_eq!(generate_trial(&plan, k).unwrap(), t);
    }
    let mut again = 0u64;
    for k in (0..plan.len()).step_by(13) {
        let t = generate_trial(&plan, k).unwrap();
        for b in t.trial_text.bytes().chain(t.annotation_text().bytes()) {
            again = (again ^ u64::from(b)).wrapping_mul(0x0100_0000_01B3);
        }
    }
    assert_eq!(hash, again);
}

#[test]
fn generated_statistics_match_the_real_trials() {
    let Some(real) = real_trials() else { return };
    let gen = generated_sample();
    let rp: Vec<(&Trial, Option<&Annotation>)> = real.iter().map(|(t, a)| (t, a.as_ref())).collect();
    let gp: Vec<(&Trial, Option<&Annotation>)> = gen.iter().map(|t| (&t.trial, Some(&t.annotation))).collect();
    let (r, g) = (stats_of(&rp), stats_of(&gp));

    // Glove: same grid, same dead band (the modal change is 4 grid steps in both).
    assert_eq!(g.on_grid_share, 1.0);
    for c in 0..N_SENSORS {
        if GRID_STEP_RAD[c] > 0.0 {
            assert!((g.grid_rad[c] - r.grid_rad[c]).abs() < 1e-9, "grid {c}");
            assert!((g.modal_change_rad[c] - r.modal_change_rad[c]).abs() < 1e-9, "modal change {c}");
        }
    }
    // Changes of 4–5 steps dominate (real 0.90); generated reach and retract are a little
    // faster on average, so we allow 0.65. Changes of 1–3 steps stay rare (real 0.03).
    assert!(r.change_classes[1] + r.change_classes[2] > 0.85);
    assert!(g.change_classes[1] + g.change_classes[2] > 0.65, "{:?}", g.change_classes);
    assert!(g.change_classes[0] < 0.08, "{:?}", g.change_classes);
    // How often values change: within ±35 % of the real 73 per 1000 sensor-frames.
    assert!((g.changes_per_1000 / r.changes_per_1000 - 1.0).abs() < 0.35, "{} vs {}", g.changes_per_1000, r.changes_per_1000);
    // Flicker is rare in both (real 0.1 per 1000 sensor-frames; a noisy model would give tens).
    assert!(g.flicker_per_1000 < 1.0 && r.flicker_per_1000 < 1.0);
    // Derived columns follow the database's rules as closely as the real files.
    assert!(g.dip_rule_max_rad <= 2e-5 && g.abduction_rule_max_rad <= 3e-5);

    // Sampling: 15/16/31/32 ms shares within 0.04 of the real ones, 60 Hz.
    for k in 0..5 {
        assert!((g.step_ms_shares[k] - r.step_ms_shares[k]).abs() < 0.04, "{:?} vs {:?}", g.step_ms_shares, r.step_ms_shares);
    }
    assert!((g.rate_hz - r.rate_hz).abs() < 0.3);

    // Fingertip speeds: the 75th–99th percentiles within a factor 1.5 of the real ones
    // (4 real trials leave the median uncertain). A tenth of the frames is still or nearly
    // so in both: the real 10th percentile is 0, the generated one under 1 mm/s.
    for k in 3..6 {
        let ratio = g.speed_mm_s[k] / r.speed_mm_s[k];
        assert!((1.0 / 1.5..1.5).contains(&ratio), "speed percentile {k}: {:?} vs {:?}", g.speed_mm_s, r.speed_mm_s);
    }
    assert!(g.speed_mm_s[0] < 1.0 && r.speed_mm_s[0] == 0.0, "{:?} vs {:?}", g.speed_mm_s, r.speed_mm_s);

    // Ranges: the generated extremes come within 0.6 rad of the real ones on every
    // column. Four real trials of three people fix the extremes loosely: they depend on
    // the grasp, and a person 2 sd from the learned rest spread (T-MCPJ: sd 0.24 rad)
    // already shifts an extreme by 0.5 rad; a trial whose PIP drift is scaled up 2.5
    // times (`drift::COLUMN_SPREAD`) wanders 0.15 rad (sd) around a flexed grasp.
    // The wrist flexion is the exception: in uncontrolled transport the generated forearm
    // turns the object 1–3 more times (sd 0.15 rad each, added up), which reaches 0.65 rad
    // beyond the four real transports' −0.35…0 (docs/synthetic.md, "Known differences").
    for c in 0..N_SENSORS {
        let (rl, rh) = r.range_rad[c];
        let (gl, gh) = g.range_rad[c];
        let tol = if c == col::W_FE { 0.7 } else { 0.6 };
        assert!((gl - rl).abs() < tol && (gh - rh).abs() < tol, "column {c}: real {rl:.2}..{rh:.2}, generated {gl:.2}..{gh:.2}");
    }

    // Phases: the median generated phase within a factor 2 of the real annotated trial's.
    for k in 0..5 {
        let real_len = r.phase_frames[k][0] as f64;
        let gen_median = handseg::synth::stats::median(&g.phase_frames[k]);
        assert!((0.5..2.0).contains(&(gen_median / real_len)), "phase {k}: {gen_median} vs {real_len}");
    }

    // Rest: the first frames of generated trials sit where the real rests do (mean within
    // half the between-person spread plus 0.03 rad).
    for c in 0..N_SENSORS {
        if REST_MEAN_RAD[c] == 0.0 {
            continue;
        }
        let m = gen.iter().map(|t| t.trial.frame(0)[c]).sum::<f64>() / gen.len() as f64;
        assert!((m - REST_MEAN_RAD[c]).abs() < 0.5 * REST_PERSON_SD_RAD[c] + 0.03, "rest column {c}: {m}");
    }
}

/// Speed-baseline scores of trials against their reference annotations.
fn baseline_scores(trials: &[(&Trial, &Annotation)]) -> Vec<TrialScores> {
    let model = HandModel::graspdb14_default();
    trials
        .iter()
        .map(|(t, a)| {
            let computed = segment_by_speed(&model, &t.angles_rad, t.rate_hz, &SpeedParams::default());
            score_trial(&reference_segments(a), &computed, t.n_frames(), OverlapReading::BestIou)
        })
        .collect()
}

#[test]
fn a_speed_threshold_does_not_segment_generated_data_better_than_real_data() {
    let Some(real) = real_trials() else { return };
    let real_annotated: Vec<(&Trial, &Annotation)> = real.iter().filter_map(|(t, a)| a.as_ref().map(|a| (t, a))).collect();
    assert_eq!(real_annotated.len(), 1);
    let gen = generated_sample();
    let gen_annotated: Vec<(&Trial, &Annotation)> = gen.iter().map(|t| (&t.trial, &t.annotation)).collect();
    let r = summarise(&baseline_scores(&real_annotated));
    let g = summarise(&baseline_scores(&gen_annotated));
    // On the real trial the baseline reaches overlap 0.78 and cut localisation 7.0 ± 3.7
    // frames with the right 4 cuts. Generated data must not be much easier: overlap at
    // most 0.05 higher, cut localisation at most 3 frames better (the real value is a mean
    // of 4 cuts: standard error 1.8 frames), and not fewer cuts than the reference's 4.
    assert!(g.overlap_union.mean < r.overlap_union.mean + 0.05, "overlap {:?} vs {:?}", g.overlap_union, r.overlap_union);
    assert!(g.cut_localisation.mean > r.cut_localisation.mean - 3.0, "cuts {:?} vs {:?}", g.cut_localisation, r.cut_localisation);
    assert!(g.number_of_cuts.mean >= 4.0);
    // … yet the baseline finds the phases at all (the data is not noise).
    assert!(g.overlap_union.mean > 0.5, "{:?}", g.overlap_union);
}

/// The real recordings the realism test uses: every GraspDB14 trial but the calibration
/// stream (four transports and the single-action `02_i_r_ex02`).
fn realism_real() -> Option<Vec<Trial>> {
    let dir = real_dir();
    if !dir.is_dir() {
        println!("skipped: {} is absent (real GraspDB14 trials)", dir.display());
        return None;
    }
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .ok()?
        .filter_map(|e| e.ok()?.file_name().into_string().ok())
        .filter(|n| n.ends_with(".txt") && !n.ends_with("_annot.txt") && !n.contains("calib"))
        .collect();
    names.sort();
    names.iter().map(|n| parse_trial(n, &std::fs::read_to_string(dir.join(n)).ok()?).ok()).collect()
}

#[test]
fn a_random_forest_hardly_tells_generated_windows_from_real_ones() {
    use handseg::synth::realism::{realism_test, recording_windows, FeatureSet, RealismParams, Sample};
    let Some(real) = realism_real() else { return };
    assert_eq!(real.len(), 5);
    // The realism test's generated set (seed 5, two people, both set-ups), every 4th trial.
    let plan = plan_database(&SynthConfig { subjects: 2, setup: SetupChoice::Both, seed: 5 });
    let gen: Vec<Sample> = (0..plan.len())
        .step_by(4)
        .map(|k| {
            let t = generate_trial(&plan, k).unwrap();
            let stratum = u64::from(t.spec.subject) * 2 + u64::from(t.spec.setup == handseg::synth::SynthSetup::Controlled);
            Sample { windows: recording_windows(&t.trial.angles_rad), stratum }
        })
        .collect();
    let real: Vec<Sample> = real.iter().map(|t| Sample { windows: recording_windows(&t.angles_rad), stratum: 0 }).collect();
    let params = RealismParams { trees: 30, ..RealismParams::default() };
    let r = realism_test(&real, &gen, &[FeatureSet::Dynamics], &params);
    println!("{r:?}");
    // The generator before the drift and the speed caps gave 0.95 on dynamics (postures
    // and both: 1.00; after: 0.97, not asserted); bench/realism.py (200 trees) measures
    // the same within a few hundredths (docs/synthetic.md, "The realism test").
    assert!(r[0].auc < 0.8, "dynamics {r:?}");
    assert_eq!(r[0].fold_auc.len(), 5);
}
