//! Tests of the pipeline: presets, every search and method on synthetic points, errors.
use super::*;
use crate::base::interval::Interval;
use crate::baselines::speed::SpeedParams;
use crate::kinematics::features::POINT_DIM;

/// 15-D points of a synthetic motion: rest, linear move, hold, move back, rest.
fn rest_move_hold_points() -> Vec<f64> {
    let mut x = Vec::new();
    let mut push = |v: f64, frames: usize| x.extend(std::iter::repeat(v).take(frames));
    push(0.0, 60);
    let mut ramp: Vec<f64> = (0..40).map(|k| k as f64 * 2.5).collect();
    let hold = 100.0;
    let back: Vec<f64> = ramp.iter().rev().copied().collect();
    x.append(&mut ramp);
    x.extend(std::iter::repeat(hold).take(80));
    x.extend(back);
    x.extend(std::iter::repeat(0.0).take(60));
    x.iter().flat_map(|&v| [v; POINT_DIM]).collect()
}

#[test]
fn presets_and_overrides() {
    let p = Params::for_method(Method::PaperNr).resolved();
    assert!(!p.segment.reprojection);
    assert_eq!(p.max_gap, 0);
    let q = Params { max_gap: Some(2), merge_neighbours_density: Some(0.0), ..Params::for_method(Method::Paper) }.resolved();
    assert_eq!(q.max_gap, 2);
    assert!(q.segment.reprojection);
    assert_eq!(q.segment.merge_neighbours_density, None);
    assert_eq!(Method::parse("paper-nr"), Some(Method::PaperNr));
    assert_eq!(Method::parse("x"), None);
    assert_eq!(Method::Handseg.name(), "handseg");
    // Serde: every field defaulted, kebab-case names.
    let p: Params = serde_json::from_str(r#"{"method": "paper", "search": "band", "radius_const_mm": 5.0}"#).unwrap();
    assert_eq!((p.method, p.search, p.radius_const_mm, p.ignoreband_frames), (Method::Paper, Search::Band, 5.0, 4));
}

#[test]
fn wrist_modes_parse_and_a_weight_out_of_range_is_refused() {
    assert_eq!(Wrist::parse("full"), Some(Wrist::Full));
    assert_eq!(Wrist::parse("fixed-root"), Some(Wrist::FixedRoot));
    assert_eq!(Wrist::parse("0.75"), Some(Wrist::Weighted(0.75)));
    assert_eq!(Wrist::parse("1"), Some(Wrist::Full));
    assert_eq!(Wrist::parse("0"), Some(Wrist::FixedRoot));
    for bad in ["1.5", "-0.1", "NaN", "half"] {
        assert_eq!(Wrist::parse(bad), None, "{bad}");
    }
    let p: Params = serde_json::from_str(r#"{"wrist": {"weighted": 0.5}}"#).unwrap();
    assert_eq!(p.wrist.mode(), crate::kinematics::hand_model::WristMode::Weighted(0.5));
    let bad = Params { wrist: Wrist::Weighted(f64::NAN), ..Params::default() };
    assert!(bad.check().unwrap_err().to_string().contains("wrist weight"));
}

#[test]
fn synthetic_points_give_rest_hold_rest() {
    let pts = rest_move_hold_points();
    let n = pts.len() / POINT_DIM;
    for search in [Search::KdTree, Search::BruteForce, Search::Band] {
        for method in [Method::Paper, Method::PaperNr, Method::Handseg] {
            let seg = segment_points(&pts, &Params { search, ..Params::for_method(method) }).unwrap();
            let s = seg.segments();
            assert_eq!(s.len(), 3, "{search:?} {method:?}: {s:?}");
            assert_eq!(seg.segments_flat().len(), 6);
            assert_eq!(seg.contours_flat().len(), 2 * n);
            assert_eq!(seg.sssm_rgba(0, n, 0, n, 10, 10).len(), 400);
            // The hold [100, 180) and the rests, within the 6-frame stacking reach.
            assert!(s[0].start_frame == 0 && s[0].end_frame.abs_diff(60) <= 6, "{s:?}");
            assert!(s[1].start_frame.abs_diff(100) <= 6 && s[1].end_frame.abs_diff(180) <= 6, "{s:?}");
            assert!(s[2].end_frame == n && s[2].start_frame.abs_diff(220) <= 6, "{s:?}");
        }
    }
}

#[test]
fn smoothing_segments_the_averaged_points_and_only_offline() {
    // A step signal like a glove's dead band: the hold's points flicker by 6 mm.
    let mut pts = rest_move_hold_points();
    for (i, v) in pts.iter_mut().enumerate() {
        let frame = i / POINT_DIM;
        if (100..180).contains(&frame) && frame % 3 == 0 {
            *v += 6.0;
        }
    }
    let n = pts.len() / POINT_DIM;
    // The oracle: every coordinate averaged over 5 frames by hand (shrinking at the ends).
    let mut averaged = vec![0.0; pts.len()];
    for i in 0..n {
        let (a, b) = (i.saturating_sub(2), (i + 3).min(n));
        for d in 0..POINT_DIM {
            averaged[i * POINT_DIM + d] = (a..b).map(|j| pts[j * POINT_DIM + d]).sum::<f64>() / (b - a) as f64;
        }
    }
    let smooth = Params { smooth_frames: 5, ..Params::default() };
    let got = segment_points(&pts, &smooth).unwrap();
    let want = segment_points(&averaged, &Params::default()).unwrap();
    assert_eq!(got.segments(), want.segments());
    assert_ne!(segment_points(&pts, &Params::default()).unwrap().contours_flat(), got.contours_flat());
    // Lengths in time: 5 frames at 60 Hz are 3 at 30 Hz and 10 at 120 Hz.
    assert_eq!(smooth.at_rate(30.0).smooth_frames, 3);
    assert_eq!(smooth.at_rate(120.0).smooth_frames, 10);
    let err = crate::pipeline::online::OnlineSegmenter::new(&smooth).err().unwrap();
    assert!(err.to_string().contains("not available in the online segmentation"), "{err}");
}

#[test]
fn baselines_run_through_the_same_pipeline() {
    let pts = rest_move_hold_points();
    let n = pts.len() / POINT_DIM;
    // Vögele et al.: full lists whatever the search asks, no contours, its own trace.
    for search in [Search::Band, Search::KdTree, Search::BruteForce] {
        let seg = segment_points(&pts, &Params { search, ..Params::for_method(Method::Voegele) }).unwrap();
        assert!(seg.sssm.lists().is_some(), "{search:?}");
        assert!(seg.contours_flat().is_empty());
        let Some(BaselineTrace::Voegele(t)) = &seg.baseline else { panic!("no voegele trace") };
        assert_eq!(t.segments, seg.segments());
        // Rest 60, move 40, hold 80, move 40, rest 60: the region growing cuts after
        // the first rest and the hold (forward) and before the hold and the last
        // rest (backward), within the stall and the stacking reach.
        let c = seg.cuts();
        assert_eq!(c.len(), 4, "{search:?}: {c:?}");
        for (cut, want) in c.iter().zip([60, 100, 180, 220]) {
            assert!(cut.abs_diff(want) <= 8, "{search:?}: {c:?}");
        }
    }
    // Speed: every coordinate moves 2.5 mm per frame, each point 2.5·√3 mm: 150·√3 mm/s
    // at 60 Hz while moving; rests and hold are 0.
    let seg = segment_points(&pts, &Params::for_method(Method::Speed)).unwrap();
    assert!(seg.contours_flat().is_empty() && seg.sssm.lists().is_none());
    let Some(BaselineTrace::Speed { smoothed_mm_s }) = &seg.baseline else { panic!("no speed trace") };
    assert_eq!(smoothed_mm_s.len(), n);
    assert!((smoothed_mm_s[80] - 150.0 * 3f64.sqrt()).abs() < 1e-9, "{}", smoothed_mm_s[80]);
    // The moving frames are [61, 101) and [180, 220); a 9-frame average exceeds 30 mm/s
    // once 2 of its frames move at 260 mm/s, which widens each run by 3 frames.
    assert_eq!(seg.cuts(), vec![58, 104, 177, 223]);
    // The rate scales the speed: at 6 Hz the motion is 26 mm/s, below the threshold.
    let slow = SegmentationJob::from_points_at(&pts, 6.0, &Params::for_method(Method::Speed)).unwrap().finish();
    assert_eq!(slow.segments(), &[Interval::new(0, n)]);
    // Names and serde.
    for m in Method::ALL {
        assert_eq!(Method::parse(m.name()), Some(m));
    }
    let p: Params = serde_json::from_str(r#"{"method": "voegele", "voegele": {"growth": "triangle"}, "speed": {"threshold_mm_s": 12.5}}"#).unwrap();
    assert_eq!((p.method, p.voegele.growth, p.speed.threshold_mm_s), (Method::Voegele, crate::baselines::voegele::Growth::Triangle, 12.5));
    let bad = Params { speed: SpeedParams { threshold_mm_s: f64::NAN, ..SpeedParams::default() }, ..Params::for_method(Method::Speed) };
    assert!(segment_points(&pts, &bad).err().unwrap().to_string().contains("speed threshold"));
}

#[test]
fn errors_name_the_problem() {
    let pts = rest_move_hold_points();
    let ten: Vec<i32> = (0..10).collect();
    let e = segment_points(&pts, &Params { offsets: Some(ten.clone()), search: Search::KdTree, ..Params::default() }).err().unwrap();
    assert!(e.to_string().contains("supports stacked dimensions"), "{e}");
    // The banded search takes any dimension.
    assert!(segment_points(&pts, &Params { offsets: Some(ten), search: Search::Band, ..Params::default() }).is_ok());
    let e = segment_points(&pts, &Params { radius_const_mm: -1.0, ..Params::default() }).err().unwrap();
    assert!(e.to_string().contains("radius"), "{e}");
    let e = segment_points(&pts[..20], &Params::default()).err().unwrap();
    assert!(matches!(e, PipelineError::Features(_)), "{e}");
    let mut bad = pts.clone();
    bad[3] = f64::NAN;
    assert!(segment_points(&bad, &Params { search: Search::Band, ..Params::default() }).is_err());
    assert!(segment_points(&bad, &Params::default()).is_err());
}
