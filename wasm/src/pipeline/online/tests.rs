//! Tests of the online segmentation: equal to the offline pipeline on synthetic and real
//! trials for every preset and option, final segments never change, delays.
use super::*;
use crate::pipeline::{segment_points, Method};
use crate::segmentation::segment::OverlapRule;
use crate::segmentation::still::SpeedFrame;

/// 15-D points: rests, holds and ramps of various lengths with a little deterministic
/// wobble, so bands, gaps and merges all occur.
fn motion(seed: u64) -> Vec<f64> {
    let mut state = seed.wrapping_mul(6364136223846793005).wrapping_add(1);
    let mut rnd = move || {
        state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (state >> 33) as f64 / (1u64 << 31) as f64
    };
    let mut level = 0.0;
    let mut x = Vec::new();
    for _ in 0..8 {
        let hold = 20 + (rnd() * 60.0) as usize;
        for _ in 0..hold {
            x.push(level + (rnd() - 0.5) * 3.0);
        }
        let target = (rnd() - 0.5) * 200.0;
        let ramp = 8 + (rnd() * 30.0) as usize;
        for k in 0..ramp {
            x.push(level + (target - level) * k as f64 / ramp as f64);
        }
        level = target;
    }
    x.iter().enumerate().flat_map(|(i, &v)| (0..POINT_DIM).map(move |d| v * (1.0 + 0.1 * d as f64) + (i % 3) as f64 * 0.2)).collect()
}

fn online(points: &[f64], params: &Params) -> (OnlineSegmenter, Vec<Vec<Interval>>) {
    let mut o = OnlineSegmenter::new(params).unwrap();
    let mut history = Vec::new();
    for p in points.chunks_exact(POINT_DIM) {
        o.push_point(p).unwrap();
        history.push(o.final_segments().to_vec());
    }
    o.finish();
    (o, history)
}

fn param_variants() -> Vec<Params> {
    let mut v: Vec<Params> = [Method::Paper, Method::PaperNr, Method::Handseg].into_iter().map(Params::for_method).collect();
    v.push(Params { max_gap: Some(1), ..Params::default() });
    v.push(Params { monotone: Some(Monotone::RunningMax), merge_neighbours_density: Some(0.7), ..Params::default() });
    v.push(Params { monotone: Some(Monotone::Outer), ..Params::default() });
    v.push(Params { overlap_rule: Some(OverlapRule::Smaller), min_segment_frames: Some(15), ..Params::default() });
    v.push(Params { offsets: Some(vec![-3, 0, 2]), radius_const_mm: 3.0, ignoreband_frames: 2, ..Params::default() });
    // Border candidates and the border refinement (docs/method.md §4 steps 3, 5).
    v.push(Params { border_candidates: Some(true), refine_frames: Some(8), refine_radius: Some(0.5), ..Params::default() });
    v.push(Params {
        border_candidates: Some(true),
        refine_frames: Some(12),
        refine_radius: Some(2.0),
        min_segment_frames: Some(15),
        ..Params::for_method(Method::Paper)
    });
    v.push(Params { border_candidates: Some(true), refine_frames: Some(5), merge_neighbours_density: Some(0.0), ..Params::for_method(Method::PaperNr) });
    // The agreed part of a refused pair (docs/method.md §4 step 4), short and long.
    v.push(Params { keep_agreed_frames: Some(1), ..Params::for_method(Method::Paper) });
    v.push(Params { keep_agreed_frames: Some(6), reprojection_threshold: 0.99, ..Params::default() });
    // The still merge (docs/method.md §4 step 4), in both frames, with and without the
    // neighbour merge before it.
    v.push(Params { still_merge_mm_s: Some(150.0), ..Params::default() });
    v.push(Params { still_merge_mm_s: Some(400.0), still_merge_frame: Some(SpeedFrame::Hand), still_merge_window_frames: Some(10), ..Params::default() });
    v.push(Params { still_merge_mm_s: Some(1000.0), merge_neighbours_density: Some(0.0), ..Params::default() });
    v.push(Params { still_merge_mm_s: Some(1000.0), still_merge_frame: Some(SpeedFrame::Hand), ..Params::for_method(Method::PaperNr) });
    v
}

#[test]
fn online_equals_offline_at_other_rates() {
    // The stream's rate scales every frame length as offline (pipeline/rate.rs).
    let pts = motion(4);
    for rate in [30.0, 100.0, 120.0] {
        for params in param_variants() {
            let offline = crate::pipeline::segment_points_at(&pts, rate, &params.for_stream()).unwrap();
            let mut o = OnlineSegmenter::new_at(&params, rate).unwrap();
            for p in pts.chunks_exact(POINT_DIM) {
                o.push_point(p).unwrap();
            }
            o.finish();
            assert_eq!(o.segments(), offline.segments(), "{rate} Hz {params:?}");
        }
    }
}

#[test]
fn online_equals_offline_on_generated_motion() {
    for seed in 1..6 {
        let pts = motion(seed);
        for params in param_variants() {
            let offline = segment_points(&pts, &params.for_stream()).unwrap();
            let (o, history) = online(&pts, &params);
            assert_eq!(o.segments(), offline.segments(), "seed {seed} {params:?}");
            assert_eq!(o.final_contours().0, &offline.contours.start[..]);
            assert_eq!(o.final_contours().1, &offline.contours.end[..]);
            // Final segments never change: each list is a prefix of the next.
            for w in history.windows(2) {
                assert!(w[1].starts_with(&w[0]), "seed {seed}: {:?} then {:?}", w[0], w[1]);
            }
            // And of the end result.
            assert!(o.final_segments().starts_with(history.last().unwrap()));
            if params.monotone != Some(Monotone::Outer) {
                assert!(!history.last().unwrap().is_empty() || offline.segments().len() <= 1, "seed {seed}: nothing reported while streaming");
            }
        }
    }
}

#[test]
fn still_holds_like_the_gloves_dead_band() {
    // Exactly constant holds (the bound path: δ = 0) of up to 900 frames, ramps between,
    // and one hold that drifts very slowly (the bound grows until it needs a real test).
    let mut x: Vec<f64> = Vec::new();
    for (k, (len, level)) in [(900usize, 0.0), (300, 80.0), (40, -30.0), (600, 10.0)].into_iter().enumerate() {
        let from = x.last().copied().unwrap_or(level);
        x.extend((0..25).map(|t| from + (level - from) * t as f64 / 25.0));
        x.extend((0..len).map(|t| if k == 1 { level + t as f64 * 0.002 } else { level }));
    }
    let pts: Vec<f64> = x.iter().flat_map(|&v| (0..POINT_DIM).map(move |d| v * (1.0 + 0.05 * d as f64))).collect();
    for params in param_variants() {
        let offline = segment_points(&pts, &params.for_stream()).unwrap();
        let (o, _) = online(&pts, &params);
        assert_eq!(o.segments(), offline.segments(), "{params:?}");
        assert_eq!(o.final_contours().1, &offline.contours.end[..]);
    }
}

#[test]
fn bounded_squares_equal_the_offline_test() {
    let mut pts = motion(3);
    // A still stretch too, where the bounds settle every square.
    let still = pts[..POINT_DIM].repeat(150);
    pts.extend(still);
    let n = pts.len() / POINT_DIM;
    let (o, _) = online(&pts, &Params::default());
    let sssm = Sssm::banded(pts.clone(), POINT_DIM, Params::default().offsets(), o.radius_mm);
    let mut checked = 0;
    for a in (0..n).step_by(23) {
        for len in [1, 2, 7, 30, 61, 140, 400] {
            let iv = Interval::new(a, (a + len).min(n));
            for t in [0.0, 0.5, 0.8, 0.95, 1.0, 1.01] {
                assert_eq!(o.square_at_least(iv, t), sssm.square_at_least(iv, t), "{iv:?} {t}");
                checked += 1;
            }
        }
    }
    assert!(checked > 1000);
}

#[test]
fn cells_and_mask_follow_the_offline_sssm() {
    let pts = motion(1);
    let n = pts.len() / POINT_DIM;
    let params = Params::default();
    let mut o = OnlineSegmenter::new(&params).unwrap();
    let half = n / 2;
    for f in pts.chunks_exact(POINT_DIM).take(half) {
        o.push_point(f).unwrap();
    }
    let sssm = Sssm::banded(pts.clone(), POINT_DIM, params.offsets(), o.radius_mm);
    let lead = *params.offsets().iter().max().unwrap() as usize;
    let (mut populated, mut checked) = (0, 0);
    for i in (0..half).step_by(3) {
        for j in (0..half).step_by(5) {
            let c = o.cell_populated(i, j);
            if i.max(j) + lead >= half {
                assert_eq!(c, None, "({i}, {j}) is not final");
            } else {
                assert_eq!(c, Some(sssm.distance_mm(i, j).is_some()), "({i}, {j})");
                populated += usize::from(c == Some(true));
                checked += 1;
            }
        }
    }
    assert!(populated > 10 && populated < checked, "{populated} of {checked}");
    let (size, mask) = o.mask(64);
    assert_eq!((size, mask.len()), (64, 64 * 64));
    assert_eq!(mask[0], 1, "the diagonal is populated");
    assert_eq!(mask[64 * 64 - 1], 2, "the last cell is not final");
    assert!(mask.iter().all(|&v| v <= 2));
    assert_eq!(o.cell_populated(half, 0), None);
    o.finish();
    assert_eq!(o.cell_populated(half - 1, half - 1), Some(true));
}

#[test]
fn edges_and_errors() {
    let params = Params::default();
    let mut o = OnlineSegmenter::new(&params).unwrap();
    o.finish();
    assert!(o.segments().is_empty());
    assert!(o.push_point(&[0.0; POINT_DIM]).is_err());
    // Shorter than the stacking reach, one frame, constant.
    for n in [1, 3, 7, 12] {
        let pts = vec![1.0; n * POINT_DIM];
        let (o, _) = online(&pts, &params);
        assert_eq!(o.segments(), segment_points(&pts, &params.for_stream()).unwrap().segments(), "{n} frames");
    }
    let mut o = OnlineSegmenter::new(&params).unwrap();
    assert!(o.push_point(&[0.0; 3]).is_err());
    let mut bad = [0.0; POINT_DIM];
    bad[2] = f64::NAN;
    assert!(o.push_point(&bad).is_err());
    assert_eq!(o.n_frames(), 0);
    assert!(OnlineSegmenter::new(&Params { radius_const_mm: 0.0, ..Params::default() }).is_err());
}
