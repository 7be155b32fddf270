//! The benchmark core (docs/benchmarks.md): the very pipeline of [`crate::pipeline`], timed
//! stage by stage with a clock the caller passes in (`std::time::Instant` natively,
//! `performance.now()` in the browser or Node), so native and WASM time the same code.
//!
//! Long trials are made by [`long_trial_angles`]: real trials concatenated in turn until
//! the length is reached, each copy perturbed by a small deterministic offset per sensor
//! (±0.01 rad) so that copies are not exact duplicates of one another.
use crate::kinematics::features::{self, POINT_DIM};
use crate::kinematics::hand_model::{self, HandModel};
use crate::pipeline::{Params, PipelineError, Search, SegmentationJob, Stage};
use serde::{Deserialize, Serialize};

/// Timings (ms) of one run of the pipeline.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BenchRow {
    /// Frames segmented.
    pub frames: usize,
    /// How the SSSM was built.
    pub search: Search,
    /// Forward kinematics and 15-D points (ms).
    pub features_ms: f64,
    /// Time stacking plus the full-list neighbour search with kd-tree construction (ms;
    /// only the stacking when banded).
    pub neighbours_ms: f64,
    /// Row runs around the diagonal (ms): from the lists, or searched when banded.
    pub runs_ms: f64,
    /// Monotone contours, candidates, merges, reprojection (ms).
    pub segments_ms: f64,
    /// Everything (ms).
    pub total_ms: f64,
    /// Entries of the full neighbour lists (None when banded).
    pub list_entries: Option<usize>,
    /// Number of segments found.
    pub segments: usize,
}

/// `n_frames` frames of sensor angles (frame-major `n_frames × N_SENSORS`, rad) made from
/// the `sources` (each frame-major, rad) as the module docs describe.
pub fn long_trial_angles(sources: &[&[f64]], n_frames: usize) -> Vec<f64> {
    let n_sensors = crate::io::graspdb14::N_SENSORS;
    let mut out = Vec::with_capacity(n_frames * n_sensors);
    let mut copy = 0u64;
    let usable: Vec<&[f64]> = sources.iter().copied().filter(|s| s.len() >= n_sensors).collect();
    if usable.is_empty() {
        return out;
    }
    while out.len() < n_frames * n_sensors {
        let src = usable[(copy as usize) % usable.len()];
        // Offsets from a small LCG: deterministic, in [-0.01, 0.01] rad.
        let mut state = copy.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        let offsets: Vec<f64> = (0..n_sensors)
            .map(|_| {
                state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
                ((state >> 33) as f64 / (1u64 << 31) as f64 - 0.5) * 0.02
            })
            .collect();
        for frame in src.chunks_exact(n_sensors) {
            if out.len() >= n_frames * n_sensors {
                break;
            }
            out.extend(frame.iter().zip(&offsets).map(|(a, o)| a + o));
        }
        copy += 1;
    }
    out
}

/// Runs the pipeline on `angles_rad` (frame-major, rad) with `params` and `search`, timing
/// each stage with `now_ms` (a monotonic clock in milliseconds).
pub fn bench_run(angles_rad: &[f64], model: &HandModel, params: &Params, search: Search, now_ms: &mut dyn FnMut() -> f64) -> Result<BenchRow, PipelineError> {
    let params = Params { search, ..params.clone() };
    let t0 = now_ms();
    let mode = params.wrist.mode();
    let joints = hand_model::trial_joint_positions_mm(model, angles_rad, mode);
    let points = features::points_from_joints(&joints, hand_model::N_JOINTS, &hand_model::FEATURE_JOINTS, 0)?;
    let t1 = now_ms();
    let mut job = SegmentationJob::from_points(&points, &params)?;
    let t2 = now_ms();
    let frames = points.len() / POINT_DIM;
    // Stacking and kd-tree construction (in `from_points`) count as neighbour search.
    let mut times = [t2 - t1, 0.0, 0.0];
    let mut last = t2;
    loop {
        let stage = job.progress().stage;
        if stage == Stage::Done {
            break;
        }
        job.step(usize::MAX);
        let t = now_ms();
        let slot = match stage {
            Stage::Neighbours => 0,
            Stage::Contours => 1,
            _ => 2,
        };
        times[slot] += t - last;
        last = t;
    }
    let seg = job.finish();
    Ok(BenchRow {
        frames,
        search,
        features_ms: t1 - t0,
        neighbours_ms: times[0],
        runs_ms: times[1],
        segments_ms: times[2],
        total_ms: last - t0,
        list_entries: seg.sssm.lists().map(|l| l.n_entries()),
        segments: seg.segments().len(),
    })
}
