//! Clustering on hand-made feature sequences with known structure.
use super::*;
use super::measures::score_set;
use crate::kinematics::features::DEFAULT_OFFSETS;

const DIM: usize = 15;
/// The paper's stacking: the hand-made 15-D points are stacked to 75-D by the job.
const OFFSETS: [i32; 5] = DEFAULT_OFFSETS;

/// Deterministic pseudo-random numbers in [0, 1) (xorshift); the clustering modules' tests share it.
pub(super) struct Rng(pub(super) u64);
impl Rng {
    pub(super) fn next(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
    pub(super) fn range(&mut self, lo: usize, hi: usize) -> usize {
        lo + (self.next() * (hi - lo) as f64) as usize
    }
}

/// How a trial's grasp looks.
#[derive(Clone, Copy)]
enum Grasp {
    /// A static posture: 40 mm along feature dimension `k`, plus `extra` mm along dim 14.
    Static { k: usize, extra: f64 },
    /// A posture drifting 60 mm along dimension 13 during the grasp, forwards or backwards.
    Drift { forwards: bool },
}

struct Made {
    points: Vec<f64>,
    segments: Vec<Interval>,
}

/// Rest (20–40 frames), transition (15), grasp (30–90), transition (15), rest (20–50),
/// each frame with ±1.5 mm uniform noise per dimension (stacked to 75-D by the default
/// offsets: r = 4.25·√75 ≈ 36.8 mm; noise alone gives ~10 mm).
fn make_trial(grasp: Grasp, rng: &mut Rng) -> Made {
    let lens = [rng.range(20, 40), 15, rng.range(30, 90), 15, rng.range(20, 50)];
    let grasp_at = |t: f64| -> [f64; DIM] {
        let mut p = [0.0; DIM];
        match grasp {
            Grasp::Static { k, extra } => {
                p[k] = 40.0;
                p[14] += extra;
            }
            Grasp::Drift { forwards } => {
                p[12] = 40.0;
                p[13] = 60.0 * if forwards { t } else { 1.0 - t };
            }
        }
        p
    };
    let mut points = Vec::new();
    let mut segments = Vec::new();
    let mut frame = 0;
    for (phase, &len) in lens.iter().enumerate() {
        for f in 0..len {
            let t = f as f64 / (len - 1) as f64;
            let p: [f64; DIM] = match phase {
                0 | 4 => [0.0; DIM],
                2 => grasp_at(t),
                1 => grasp_at(0.0).map(|v| v * t),
                _ => grasp_at(1.0).map(|v| v * (1.0 - t)),
            };
            points.extend(p.iter().map(|v| v + (rng.next() - 0.5) * 3.0));
        }
        if phase % 2 == 0 {
            segments.push(Interval::new(frame, frame + len));
        }
        frame += len;
    }
    Made { points, segments }
}

/// Five trials of each kind, interleaved (trial `t` is of kind `t % kinds.len()`).
fn make_set(kinds: &[Grasp], seed: u64) -> Vec<Made> {
    let mut rng = Rng(seed);
    (0..5 * kinds.len()).map(|t| make_trial(kinds[t % kinds.len()], &mut rng)).collect()
}

fn run(set: &[Made], params: &ClusterParams) -> ClusterResult {
    let trials: Vec<SegmentedTrial> = set.iter().map(|m| SegmentedTrial { points_mm: &m.points, segments: &m.segments }).collect();
    cluster_set(&trials, &OFFSETS, params).unwrap()
}

fn params(criterion: Criterion) -> ClusterParams {
    ClusterParams { criterion, ..ClusterParams::default() }
}

#[test]
fn static_grasps_cluster_by_class_with_both_criteria() {
    let kinds: Vec<Grasp> = (0..4).map(|k| Grasp::Static { k, extra: 0.0 }).collect();
    let set = make_set(&kinds, 1);
    let class: Vec<u32> = (0..20).map(|t| t % 4).collect();
    for criterion in [Criterion::Area, Criterion::Path] {
        let r = run(&set, &params(criterion));
        // One rest cluster and one per grasp: 5 segment clusters.
        assert_eq!(r.n_segment_clusters, 5, "{criterion:?}");
        for t in 0..20 {
            let s = &r.segment_cluster[r.trial_segment_start[t]..r.trial_segment_start[t + 1]];
            assert_eq!(s[0], s[2], "{criterion:?}: both rests of trial {t} in one cluster");
            assert_eq!(r.sequences[t], vec![s[0], s[1], s[0]], "{criterion:?}");
            // Same grasp ⇔ same cluster.
            let other = &r.segment_cluster[r.trial_segment_start[(t + 4) % 20]..];
            assert_eq!(s[1], other[1]);
        }
        assert_eq!(r.n_trial_clusters, 4);
        let scores = score_set(&r.trial_cluster, &class).unwrap();
        assert_eq!((scores.found, scores.correct, scores.unidentified), (20, 20, 0));
        assert_eq!((scores.precision, scores.recall, scores.ari), (1.0, 1.0, 1.0));
        // 20 trials × 3 segments; pairs of different trials: C(60,2) − 20·C(3,2).
        assert_eq!(r.pairs_compared, 60 * 59 / 2 - 20 * 3);
        assert!(r.edges.windows(2).all(|w| (w[0].a, w[0].b) < (w[1].a, w[1].b)));
    }
}

#[test]
fn close_postures_merge_and_lone_trials_stay_unidentified() {
    // Kinds 0 and 1 differ by 8 mm (< r): one cluster. A trial of its own kind is alone.
    let kinds = [Grasp::Static { k: 0, extra: 0.0 }, Grasp::Static { k: 0, extra: 8.0 }, Grasp::Static { k: 2, extra: 0.0 }];
    let mut set = make_set(&kinds, 2);
    let mut rng = Rng(99);
    set.push(make_trial(Grasp::Static { k: 5, extra: 0.0 }, &mut rng));
    let mut class: Vec<u32> = (0..15).map(|t| t % 3).collect();
    class.push(7);
    for criterion in [Criterion::Area, Criterion::Path] {
        let r = run(&set, &params(criterion));
        let s = score_set(&r.trial_cluster, &class).unwrap();
        assert_eq!((s.clusters, s.classes, s.trials), (2, 4, 16), "{criterion:?}");
        assert_eq!((s.found, s.correct, s.incorrect, s.unidentified), (15, 10, 5, 1), "{criterion:?}");
        // Pairs: C(10,2) + C(5,2) = 55 in clusters, 2·C(5,2) + C(5,2) = 30 true.
        assert!((s.precision - 30.0 / 55.0).abs() < 1e-12);
        assert_eq!(s.recall, 1.0);
    }
}

#[test]
fn path_coverage_follows_the_motion_and_area_coverage_does_not() {
    // Grasps that drift 60 mm during the segment: frames match only along a band, so
    // the populated area of a block is well under 0.66, but a warping path follows the
    // band when both drift the same way and finds none when they drift oppositely.
    let set = make_set(&[Grasp::Drift { forwards: true }, Grasp::Drift { forwards: false }], 3);
    let class: Vec<u32> = (0..10).map(|t| t % 2).collect();
    let path = run(&set, &params(Criterion::Path));
    let s = score_set(&path.trial_cluster, &class).unwrap();
    assert_eq!((s.clusters, s.found, s.correct), (2, 10, 10));
    assert_eq!(path.n_segment_clusters, 3);
    // Every grasp–grasp edge of the path criterion has a small area.
    let grasp = |seg: u32| seg % 3 == 1;
    let grasp_edges: Vec<&SegmentEdge> = path.edges.iter().filter(|e| grasp(e.a) && grasp(e.b)).collect();
    assert_eq!(grasp_edges.len(), 2 * 10, "C(5,2) pairs per direction");
    assert!(grasp_edges.iter().all(|e| e.area < 0.66), "{:?}", grasp_edges.iter().map(|e| e.area).collect::<Vec<_>>());
    let area = run(&set, &params(Criterion::Area));
    let s = score_set(&area.trial_cluster, &class).unwrap();
    // Each grasp is a cluster of its own: every trial's sequence is unique.
    assert_eq!(area.n_segment_clusters, 1 + 10);
    assert_eq!((s.clusters, s.unidentified), (0, 10));
}

#[test]
fn steps_give_the_same_result_as_one_go() {
    let kinds: Vec<Grasp> = (0..3).map(|k| Grasp::Static { k, extra: 0.0 }).collect();
    let set = make_set(&kinds, 4);
    let trials: Vec<SegmentedTrial> = set.iter().map(|m| SegmentedTrial { points_mm: &m.points, segments: &m.segments }).collect();
    let p = params(Criterion::Path);
    let once = cluster_set(&trials, &OFFSETS, &p).unwrap();
    let mut job = ClusterJob::new(&trials, &OFFSETS, &p).unwrap();
    assert_eq!(job.n_segments(), 45);
    let total = job.progress().total_pairs;
    assert_eq!(total, 45 * 44 / 2 - 15 * 3);
    let mut last = 0;
    let mut steps = 0;
    while !job.is_done() {
        let pr = job.step(50).unwrap();
        assert!(pr.pairs_done > last && pr.pairs_done <= total);
        last = pr.pairs_done;
        steps += 1;
    }
    assert_eq!(last, total);
    assert!(steps >= total / 90, "{steps} steps");
    assert_eq!(job.finish().unwrap(), once);
    // The kd-tree and the brute force find the same cells: the same result, bit for bit.
    for search in [CrossSearch::KdTree, CrossSearch::BruteForce] {
        let other = cluster_set(&trials, &OFFSETS, &ClusterParams { search, ..p }).unwrap();
        assert_eq!(other, once, "{search:?}");
    }
    assert!(once.neighbour_entries > 10_000, "{}", once.neighbour_entries);
}

#[test]
fn parts_merged_in_any_order_equal_one_job() {
    // The decomposition a worker pool uses: part k of n (segments a ≡ k mod n), merged.
    let set = make_set(&[Grasp::Static { k: 0, extra: 0.0 }, Grasp::Drift { forwards: true }, Grasp::Static { k: 0, extra: 8.0 }], 5);
    let trials: Vec<SegmentedTrial> = set.iter().map(|m| SegmentedTrial { points_mm: &m.points, segments: &m.segments }).collect();
    let segments: Vec<&[Interval]> = set.iter().map(|m| m.segments.as_slice()).collect();
    for criterion in [Criterion::Area, Criterion::Path] {
        let p = params(criterion);
        let once = cluster_set(&trials, &OFFSETS, &p).unwrap();
        assert!(!once.edges.is_empty());
        for n in [1, 2, 3, 7, 60] {
            let mut parts: Vec<ClusterPart> = (0..n)
                .map(|k| {
                    let mut job = ClusterJob::new_part(&trials, &OFFSETS, &p, Partition { index: k, count: n }).unwrap();
                    let total = job.progress().total_pairs;
                    job.step(17).unwrap();
                    let part = job.finish_part().unwrap();
                    assert_eq!(part.pairs_compared, total);
                    part
                })
                .collect();
            assert_eq!(parts.iter().map(|q| q.pairs_compared).sum::<usize>(), once.pairs_compared, "n = {n}");
            parts.reverse();
            assert_eq!(merge_parts(&segments, &p, parts).unwrap(), once, "{criterion:?}, {n} parts");
        }
    }
    let p = params(Criterion::Path);
    assert!(ClusterJob::new_part(&trials, &OFFSETS, &p, Partition { index: 2, count: 2 }).is_err());
    assert!(ClusterJob::new_part(&trials, &OFFSETS, &p, Partition { index: 0, count: 0 }).is_err());
    let part = ClusterJob::new_part(&trials, &OFFSETS, &p, Partition::WHOLE).unwrap().finish_part().unwrap();
    assert!(merge_parts(&segments[..2], &p, vec![part]).is_err(), "edges beyond the segments given");
}

#[test]
fn unstacked_points_and_all_searches_agree_on_the_drift_set() {
    // Offsets [0]: the points themselves (r = 4.25·√15); and the drifting grasps, where the
    // bounding balls prune less.
    let set = make_set(&[Grasp::Drift { forwards: true }, Grasp::Drift { forwards: false }, Grasp::Static { k: 3, extra: 0.0 }], 8);
    let trials: Vec<SegmentedTrial> = set.iter().map(|m| SegmentedTrial { points_mm: &m.points, segments: &m.segments }).collect();
    for offsets in [&[0][..], &[-6, -1, 0, 1, 6], &[-3, 3]] {
        for criterion in [Criterion::Area, Criterion::Path] {
            let p = ClusterParams { criterion, ..ClusterParams::default() };
            let blocks = cluster_set(&trials, offsets, &p).unwrap();
            assert!(!blocks.edges.is_empty());
            for search in [CrossSearch::KdTree, CrossSearch::BruteForce] {
                assert_eq!(cluster_set(&trials, offsets, &ClusterParams { search, ..p }).unwrap(), blocks, "{offsets:?} {criterion:?} {search:?}");
            }
        }
    }
}

#[test]
fn segment_order_and_sequences() {
    // Segments given out of order map back in input order; sequences follow start frames.
    let kinds = [Grasp::Static { k: 0, extra: 0.0 }];
    let mut set = make_set(&kinds, 5);
    set[0].segments.reverse();
    let r = run(&set, &params(Criterion::Area));
    let first = &r.segment_cluster[0..3];
    assert_eq!(first[0], first[2]);
    assert_ne!(first[0], first[1]);
    assert_eq!(r.sequences[0], r.sequences[1]);
    assert_eq!(r.trial_cluster, vec![0; 5]);
}

#[test]
fn trial_grouping_rules() {
    // Rest 0; grasps 1, 2. A trial with only rests must not chain the classes together.
    let seqs = vec![vec![0, 1, 0], vec![0, 1, 0], vec![0, 2, 0], vec![0, 2, 0], vec![0]];
    assert_eq!(group_trials(&seqs, 0.75, 2), (vec![0, 0, 1, 1, 2], 3));
    assert_eq!(group_trials(&seqs, 0.75, 1).1, 1);
    // Two classes share two of three ids: joined at 2/3, not at 0.75.
    assert_eq!(group_trials(&seqs[..4], 0.66, 2).1, 1);
    assert_eq!(group_trials(&[vec![], vec![]], 0.0, 0).1, 2);
}

#[test]
fn bad_input_is_an_error() {
    let m = make_trial(Grasp::Static { k: 0, extra: 0.0 }, &mut Rng(6));
    let ok = [SegmentedTrial { points_mm: &m.points, segments: &m.segments }];
    let p = ClusterParams::default();
    assert!(ClusterJob::new(&ok, &OFFSETS, &p).is_ok());
    let n = m.points.len() / DIM;
    let outside = [Interval::new(n - 2, n + 1)];
    let err = ClusterJob::new(&[SegmentedTrial { points_mm: &m.points, segments: &outside }], &OFFSETS, &p).err().unwrap();
    assert!(err.to_string().contains("trial 0"), "{err}");
    let empty = [Interval::new(3, 3)];
    assert!(ClusterJob::new(&[SegmentedTrial { points_mm: &m.points, segments: &empty }], &OFFSETS, &p).is_err());
    assert!(ClusterJob::new(&[SegmentedTrial { points_mm: &m.points[1..], segments: &[] }], &OFFSETS, &p).is_err());
    let mut nan = m.points.clone();
    nan[5] = f64::NAN;
    assert!(ClusterJob::new(&[SegmentedTrial { points_mm: &nan, segments: &m.segments }], &OFFSETS, &p).is_err());
    assert!(ClusterJob::new(&ok, &[], &p).is_err());
    assert!(ClusterJob::new(&ok, &OFFSETS, &ClusterParams { coverage_threshold: 66.0, ..p }).is_err());
    assert!(ClusterJob::new(&ok, &OFFSETS, &ClusterParams { radius_const_mm: 0.0, ..p }).is_err());
    // A set without segments clusters to nothing, without failing.
    let r = cluster_set(&[SegmentedTrial { points_mm: &m.points, segments: &[] }], &OFFSETS, &p).unwrap();
    assert_eq!((r.n_segment_clusters, r.sequences.clone(), r.trial_cluster.clone()), (0, vec![vec![]], vec![0]));
    // Params round-trip through JSON with defaults for missing fields.
    let q: ClusterParams = serde_json::from_str(r#"{"criterion":"area","lcs_threshold":0.8}"#).unwrap();
    assert_eq!(q, ClusterParams { criterion: Criterion::Area, lcs_threshold: 0.8, ..ClusterParams::default() });
}
