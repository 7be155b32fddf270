//! Glove framing, calibration and online segmentation on the database's real recordings,
//! kept beside the repository (never copied into it; absent in a user's clone, where these
//! tests print `skipped:` and return).
use handseg::glove::calibration::{Calibration, PoseTargets};
use handseg::glove::live::LiveCapture;
use handseg::glove::simulate::{records_to_trial, trial_bytes};
use handseg::glove::{decode_all, Counters, Protocol};
use handseg::io::graspdb14::{parse_trial, Trial, N_SENSORS};
use handseg::kinematics::hand_model::HandModel;
use handseg::pipeline::online::OnlineSegmenter;
use handseg::pipeline::{segment_points, segment_trial, trial_points_mm, Method, Params, Wrist};
use handseg::segmentation::segment::OverlapRule;
use handseg::segmentation::sssm::Monotone;
use handseg::synth::postures::col;
use std::path::PathBuf;

const TRIALS: [&str; 6] = [
    "01_11_ex03-rad-004-grasp-su04.txt",
    "01_ex01-rad-002-grasp-su01.txt",
    "04_ex01-rad-045-grasp-su03.txt",
    "10_ex01-rad-003-grasp-su04.txt",
    "02_i_r_ex02-rad-021-grasp-su01.txt",
    "00_calib-rad-su01.txt",
];

fn real_dir() -> Option<PathBuf> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../shared/data/graspdb14");
    dir.is_dir().then_some(dir)
}

fn load(dir: &std::path::Path, name: &str) -> Trial {
    parse_trial(name, &std::fs::read_to_string(dir.join(name)).unwrap()).unwrap()
}

/// Chunk sizes from a small LCG: 1…64 bytes.
fn chunks(bytes: &[u8], seed: u64) -> Vec<&[u8]> {
    let mut state = seed;
    let mut out = Vec::new();
    let mut at = 0;
    while at < bytes.len() {
        state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        let len = 1 + (state >> 58) as usize;
        let end = (at + len).min(bytes.len());
        out.push(&bytes[at..end]);
        at = end;
    }
    out
}

#[test]
fn default_cyberglove_calibration_holds_every_real_value_without_clamping() {
    let Some(dir) = real_dir() else {
        println!("skipped: ../shared/data/graspdb14 not found");
        return;
    };
    let cal = Calibration::default_for(Protocol::Cyber8 { sensors: 22, status_byte: false });
    for name in TRIALS {
        let t = load(&dir, name);
        for i in 0..t.n_frames() {
            for c in cal.protocol.measured_columns() {
                let raw = (t.frame(i)[c] - cal.offset_rad[c]) / cal.gain_rad_per_count[c];
                assert!((1.0..=254.0).contains(&raw.round()), "{name} frame {i} column {c}: {raw}");
            }
        }
    }
}

#[test]
fn pose_targets_are_the_real_rest_and_fist() {
    let Some(dir) = real_dir() else {
        println!("skipped: ../shared/data/graspdb14 not found");
        return;
    };
    let t = load(&dir, TRIALS[0]);
    let rest: Vec<usize> = (0..24).chain(233..282).collect();
    let targets = PoseTargets::graspdb14();
    for c in 0..N_SENSORS {
        let mean = rest.iter().map(|&i| t.frame(i)[c]).sum::<f64>() / rest.len() as f64;
        assert!((mean - targets.flat_rad[c]).abs() < 6e-6, "flat column {c}: {mean}");
    }
    // The most-flexed frames over every real trial (a held fist: the same smallest sum).
    let mut frames: Vec<(f64, Vec<f64>)> = Vec::new();
    for name in TRIALS {
        let t = load(&dir, name);
        for i in 0..t.n_frames() {
            let f = t.frame(i);
            let flex: f64 = col::MCP.iter().chain(col::PIP.iter()).map(|&c| f[c]).sum();
            frames.push((flex, f.to_vec()));
        }
    }
    let least = frames.iter().map(|f| f.0).fold(f64::INFINITY, f64::min);
    let fist: Vec<&Vec<f64>> = frames.iter().filter(|f| f.0 <= least + 1e-6).map(|f| &f.1).collect();
    assert_eq!(fist.len(), 177);
    for c in 0..N_SENSORS {
        let mean = fist.iter().map(|f| f[c]).sum::<f64>() / fist.len() as f64;
        assert!((mean - targets.fist_rad[c]).abs() < 6e-6, "fist column {c}: {mean}");
    }
}

/// Largest difference per column between two trials' angles.
fn max_diff(a: &Trial, b: &Trial, c: usize) -> f64 {
    (0..a.n_frames()).map(|i| (a.frame(i)[c] - b.frame(i)[c]).abs()).fold(0.0, f64::max)
}

#[test]
fn real_trials_survive_every_protocol_as_bytes() {
    let Some(dir) = real_dir() else {
        println!("skipped: ../shared/data/graspdb14 not found");
        return;
    };
    let protocols = [
        Protocol::Cyber8 { sensors: 18, status_byte: false },
        Protocol::Cyber8 { sensors: 22, status_byte: true },
        Protocol::Cyber16 { multiplier: 2 },
        Protocol::OpenGloves { analog_max: 1023 },
    ];
    for name in TRIALS {
        let trial = load(&dir, name);
        for p in protocols {
            let cal = Calibration::default_for(p);
            let bytes = trial_bytes(&trial, &p, &cal).unwrap();
            let (records, counters) = decode_all(&p, &bytes).unwrap();
            assert_eq!(counters, Counters { good: trial.n_frames() as u64, ..Counters::default() }, "{name} {p:?}");
            // Cut anywhere: the same records.
            let mut d = p.decoder().unwrap();
            let mut again = Vec::new();
            for c in chunks(&bytes, 7) {
                d.feed(c, &mut again);
            }
            d.finish();
            assert_eq!(d.counters(), counters);
            assert_eq!(again.len(), records.len());
            assert!(again.iter().zip(&records).all(|(a, b)| a.raw.iter().zip(&b.raw).all(|(x, y)| x == y || (x.is_nan() && y.is_nan()))));
            let back = records_to_trial(name, &records, &p, &cal, 60.0).unwrap();
            assert_eq!(back.n_frames(), trial.n_frames());
            for c in 0..N_SENSORS {
                let d = max_diff(&back, &trial, c);
                let measured = p.measured_columns().contains(&c);
                let bound = match (p, c) {
                    // The columns on the database's own grid come back exactly.
                    (Protocol::Cyber8 { .. } | Protocol::Cyber16 { .. }, _) if handseg::synth::sensor::GRID_STEP_RAD[c] > 0.0 => 0.0,
                    // Estimated DIPs: the database's rule on the same PIP.
                    (Protocol::Cyber8 { sensors: 18, .. }, 6 | 10 | 14 | 18) => 1e-5 + 1e-12,
                    // I-AA from two quantised abductions.
                    (_, 7) => 0.01,
                    (Protocol::OpenGloves { .. }, 20..=22) => f64::INFINITY,
                    _ if measured => cal.gain_rad_per_count[c].abs() / 2.0 + 1e-5,
                    _ => f64::INFINITY,
                };
                assert!(d <= bound, "{name} {p:?} column {c}: {d} > {bound}");
            }
            if matches!(p, Protocol::Cyber8 { status_byte: true, .. }) {
                assert_eq!(back.switch, trial.switch, "{name}: the switch rides in the status byte");
            }
        }
    }
}

fn variants() -> Vec<Params> {
    let mut v: Vec<Params> = [Method::Paper, Method::PaperNr, Method::Handseg].into_iter().map(Params::for_method).collect();
    v.push(Params { max_gap: Some(1), ..Params::default() });
    v.push(Params { monotone: Some(Monotone::RunningMax), merge_neighbours_density: Some(0.8), ..Params::default() });
    v.push(Params { monotone: Some(Monotone::Outer), ..Params::default() });
    v.push(Params { overlap_rule: Some(OverlapRule::Smaller), min_segment_frames: Some(20), ..Params::default() });
    v.push(Params { wrist: Wrist::FixedRoot, radius_const_mm: 5.5, ignoreband_frames: 2, ..Params::default() });
    v
}

#[test]
fn online_segmentation_equals_offline_on_real_trials() {
    let Some(dir) = real_dir() else {
        println!("skipped: ../shared/data/graspdb14 not found");
        return;
    };
    let model = HandModel::graspdb14_default();
    let mut delays: [Vec<usize>; 3] = Default::default();
    let mut counts = [(0usize, 0usize); 3];
    let mut stable_delays: [Vec<usize>; 3] = Default::default();
    for name in TRIALS {
        let trial = load(&dir, name);
        for (k, params) in variants().into_iter().enumerate() {
            let points = trial_points_mm(&trial, &model, params.wrist).unwrap();
            let offline = segment_points(&points, &params.for_stream()).unwrap();
            let mut online = OnlineSegmenter::new(&params).unwrap();
            let mut reported = Vec::new();
            // Per offline segment: the last frame at which the online output lacked it.
            let mut absent_at = vec![None; offline.segments().len()];
            for (frame, p) in points.chunks_exact(15).enumerate() {
                online.push_point(p).unwrap();
                assert!(online.final_segments().starts_with(&reported), "{name}: a final segment changed");
                reported = online.final_segments().to_vec();
                let now = online.segments();
                for (s, a) in offline.segments().iter().zip(absent_at.iter_mut()) {
                    if !now.contains(s) {
                        *a = Some(frame);
                    }
                }
            }
            let final_before_end = online.final_segments().len();
            online.finish();
            assert_eq!(online.segments(), offline.segments(), "{name} {params:?}");
            assert_eq!(online.final_contours().1, &offline.contours.end[..], "{name}");
            let n = trial.n_frames();
            // Stable from the frame after it was last absent; the last segment ends with the
            // stream.
            let stable: Vec<usize> = offline
                .segments()
                .iter()
                .zip(&absent_at)
                .filter_map(|(s, a)| {
                    let from = a.map_or(0, |f| f + 1);
                    (from < n).then(|| (from + 1).saturating_sub(s.end_frame))
                })
                .collect();
            if k < 3 {
                println!(
                    "{name} {}: {} segments, {} stable while streaming, {final_before_end} final",
                    params.method.name(),
                    offline.segments().len(),
                    stable.len()
                );
                // The last segment ends with the stream; the one before it may share a border
                // with it (cut in the middle of their overlap) and wait for it.
                assert!(stable.len() + 2 >= offline.segments().len(), "{name} {params:?}: {} of {} stable", stable.len(), offline.segments().len());
                counts[k].0 += final_before_end;
                counts[k].1 += offline.segments().len();
                stable_delays[k].extend(stable);
            }
            if k < 3 {
                delays[k].extend_from_slice(online.delays_frames());
            }
        }
    }
    for k in 0..3 {
        let name = ["paper", "paper-nr", "handseg"][k];
        let (fin, total) = counts[k];
        let (s, d) = (&mut stable_delays[k], &mut delays[k]);
        s.sort_unstable();
        d.sort_unstable();
        let q = |v: &[usize], f: f64| v[((v.len() - 1) as f64 * f) as usize];
        println!(
            "{name}: {total} segments; {} stable while streaming, from {} frames after their end (median; 90th percentile {}, max {}); \
             {fin} final while streaming, {} frames after their end (median; 90th percentile {}, max {})",
            s.len(), q(s, 0.5), q(s, 0.9), s[s.len() - 1], q(d, 0.5), q(d, 0.9), d[d.len() - 1]
        );
        assert!(q(s, 0.5) <= 16, "{name}: {s:?}");
    }
}

#[test]
fn a_simulated_glove_streams_a_real_trial_live_and_the_recording_segments_alike() {
    let Some(dir) = real_dir() else {
        println!("skipped: ../shared/data/graspdb14 not found");
        return;
    };
    let model = HandModel::graspdb14_default();
    for name in [TRIALS[0], TRIALS[3]] {
        let trial = load(&dir, name);
        for p in [Protocol::Cyber8 { sensors: 18, status_byte: true }, Protocol::OpenGloves { analog_max: 1023 }] {
            let cal = Calibration::default_for(p);
            let bytes = trial_bytes(&trial, &p, &cal).unwrap();
            let mut live = LiveCapture::new(p, cal, model.clone(), &Params::default()).unwrap();
            for (k, c) in chunks(&bytes, 11).into_iter().enumerate() {
                live.feed(c, k as f64).unwrap();
            }
            live.finish();
            let saved = live.trial(name, 60.0).unwrap();
            assert_eq!(saved.n_frames(), trial.n_frames());
            // Live, R is as given (the adapted radius needs the whole trial).
            let offline = segment_trial(&saved, &model, &Params::default().for_stream()).unwrap();
            assert_eq!(live.online().segments(), offline.segments(), "{name} {p:?}");
            if matches!(p, Protocol::Cyber8 { .. }) {
                // The columns on the database grid come back exactly; the abductions within
                // half a count; the segments equal those of the source with the paper's
                // method, and with the default on the annotated trial. (On 10_ex01 the
                // default's segment 654–745 is a merge whose hull is 93.6 % populated, next
                // to the 95 % reprojection threshold: the half-count abduction change of the
                // recording flips it.)
                let grid = (0..N_SENSORS).filter(|&c| handseg::synth::sensor::GRID_STEP_RAD[c] > 0.0);
                assert!(grid.into_iter().all(|c| max_diff(&saved, &trial, c) == 0.0));
                let paper = Params::for_method(Method::Paper);
                let (ours, theirs) = (segment_trial(&saved, &model, &paper).unwrap(), segment_trial(&trial, &model, &paper).unwrap());
                assert_eq!(ours.segments(), theirs.segments(), "{name} paper");
                if name == TRIALS[0] {
                    let source = segment_trial(&trial, &model, &Params::default()).unwrap();
                    assert_eq!(offline.segments(), source.segments(), "{name}");
                }
            }
        }
    }
}
