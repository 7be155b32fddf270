//! The still merge (docs/method.md §4 step 4) on real NinaPro DB1 sequences, built from the raw
//! sessions kept beside the repository (never copied into it) as the accuracy suite builds
//! them (bench/accuracy/data.py `ninapro_seq`: one movement's ten repetitions with the rests
//! between them and 1 s before and after, resampled 100 → 60 Hz by linear interpolation at
//! native positions `n0 + k·100/60`, labels from the nearest native frame). When the sessions
//! are absent the test prints `skipped:` and returns.
use handseg::base::interval::Interval;
use handseg::evaluation::measures::overlap_union_ratio;
use handseg::glove::import::{import_recording, ImportOptions};
use handseg::io::graspdb14::{Trial, N_SENSORS};
use handseg::kinematics::hand_model::HandModel;
use handseg::pipeline::{segment_trial, Params};
use std::path::PathBuf;

const NATIVE_HZ: f64 = 100.0;
const RATE_HZ: f64 = 60.0;

/// The sequence of `movement` of subject `subject` at 60 Hz and its labelled rests, or None
/// when the raw sessions are absent.
fn sequence(subject: u32, movement: &str) -> Option<(Trial, Vec<Interval>)> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../shared/data/ninapro-db1/raw");
    if !dir.is_dir() {
        println!("skipped: {} not found", dir.display());
        return None;
    }
    let name = format!("S{subject}_A1_E1.mat");
    let bytes = std::fs::read(dir.join(&name)).unwrap();
    let mut r = import_recording(&name, &bytes, &ImportOptions::default()).unwrap();
    let t = r.trials.remove(0);
    let (native, annotation) = (t.trial, t.annotation.unwrap());
    // Per native frame: 0 rest, 1 this movement, 2 another.
    let mut label = vec![0u8; native.n_frames()];
    for iv in &annotation.intervals {
        let v = if iv.label == ".rest" { 0 } else if iv.label.starts_with(&format!("move-{movement}-r")) { 1 } else { 2 };
        label[iv.start_frame..iv.end_frame].iter_mut().for_each(|x| *x = v);
    }
    let first = label.iter().position(|&v| v == 1).unwrap();
    let last = label.iter().rposition(|&v| v == 1).unwrap() + 1;
    let (n0, n1) = (first.saturating_sub(NATIVE_HZ as usize), (last + NATIVE_HZ as usize).min(native.n_frames()));
    let n = ((n1 - 1 - n0) as f64 * RATE_HZ / NATIVE_HZ).floor() as usize + 1;
    let mut angles = Vec::with_capacity(n * N_SENSORS);
    let mut rest = Vec::with_capacity(n);
    for k in 0..n {
        let pos = n0 as f64 + k as f64 * NATIVE_HZ / RATE_HZ;
        let (i, w) = (pos.floor() as usize, pos - pos.floor());
        let j = (i + 1).min(native.n_frames() - 1);
        angles.extend((0..N_SENSORS).map(|s| {
            let (a, b) = (native.frame(i)[s], native.frame(j)[s]);
            let v = a * (1.0 - w) + b * w;
            if v.is_finite() { v } else { 0.0 }
        }));
        rest.push(label[(pos.round() as usize).min(native.n_frames() - 1)] == 0);
    }
    let mut rests = Vec::new();
    let mut k = 0;
    while k < n {
        let e = (k..n).find(|&j| rest[j] != rest[k]).unwrap_or(n);
        if rest[k] {
            rests.push(Interval::new(k, e));
        }
        k = e;
    }
    let trial = Trial {
        name: format!("npdb1seq_s{subject:02}_{movement}"),
        angles_rad: angles,
        switch: vec![1; n],
        time_s: (0..n).map(|k| k as f64 / RATE_HZ).collect(),
        rate_hz: RATE_HZ,
        dropped_samples: 0,
        ..native
    };
    Some((trial, rests))
}

fn best_iou(segments: &[Interval], rest: &Interval) -> f64 {
    segments.iter().map(|s| overlap_union_ratio(s, rest)).fold(0.0, f64::max)
}

/// A long rest that the glove's slow drift splits into two touching segments is one segment
/// with the still merge (the peak speed at the cut is 3.6 mm/s in the first sequence, 6.1 in
/// the second), and no other segment of the sequence changes but the ones it joins.
#[test]
fn a_rest_split_by_drift_is_merged_on_real_sequences() {
    // (subject, movement, the labelled rest that is split, 0-based in the sequence's rests,
    // the still merge's threshold in mm/s)
    for (subject, movement, split, speed_mm_s) in [(3, "ring-flexion", 1, 6.0), (2, "middle-flexion", 7, 8.0)] {
        let Some((trial, rests)) = sequence(subject, movement) else { return };
        let model = HandModel::graspdb14_default();
        // At R fixed (4.25 mm): the radius adapted to the trial (0.9 R on these calm
        // sequences) keeps the first of these rests whole without the merge.
        let fixed = Params::default().with_fixed_radius();
        let plain = segment_trial(&trial, &model, &fixed).unwrap();
        let still = segment_trial(&trial, &model, &Params { still_merge_mm_s: Some(speed_mm_s), ..fixed.clone() }).unwrap();
        let (a, b) = (plain.segments(), still.segments());
        let what = format!("S{subject} {movement}");
        assert_eq!(rests.len(), 11, "{what}: {rests:?}");
        let r = rests[split];
        // Without the merge: two touching segments inside the rest, neither covering half of it.
        let inside: Vec<&Interval> = a.iter().filter(|s| s.overlap(&r) > 0).collect();
        assert!(inside.windows(2).any(|w| w[0].end_frame == w[1].start_frame), "{what}: {r:?} in {inside:?}");
        assert!(best_iou(a, &r) < 0.5, "{what}: {r:?} in {inside:?}");
        // With it: found.
        assert!(best_iou(b, &r) >= 0.5, "{what}: {r:?} in {:?}", b.iter().filter(|s| s.overlap(&r) > 0).collect::<Vec<_>>());
        // Every other rest found before is found after, and every segment after is a segment
        // before or the hull of touching ones.
        for (k, q) in rests.iter().enumerate() {
            if best_iou(a, q) >= 0.5 {
                assert!(best_iou(b, q) >= 0.5, "{what}: rest {k} {q:?} lost");
            }
        }
        for s in b {
            let parts: Vec<&Interval> = a.iter().filter(|p| p.start_frame >= s.start_frame && p.end_frame <= s.end_frame).collect();
            assert!(!parts.is_empty() && parts[0].start_frame == s.start_frame && parts[parts.len() - 1].end_frame == s.end_frame, "{what}: {s:?} from {parts:?}");
            assert!(parts.windows(2).all(|w| w[1].start_frame - w[0].end_frame <= 2), "{what}: {s:?} joins {parts:?}");
        }
        assert!(b.len() < a.len(), "{what}");
    }
}
