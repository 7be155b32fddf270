//! The online benchmark core (docs/benchmarks.md, "Online segmentation"): the cost per incoming frame of the live
//! path — forward kinematics of the frame, its 15-D point, [`OnlineSegmenter::push_point`]
//! — over a long stream, timed with a clock the caller passes in (`std::time::Instant`
//! natively, `performance.now()` in the browser), so native and WASM time the same code.
//! Every `frames_per_minute` frames the caller's `on_minute` runs (the command line samples
//! VmHWM / RSS there, the browser the WASM memory size).
use crate::io::graspdb14::N_SENSORS;
use crate::kinematics::features::points_from_joints;
use crate::kinematics::hand_model::{HandModel, FEATURE_JOINTS, N_JOINTS};
use crate::pipeline::online::OnlineSegmenter;
use crate::pipeline::{Params, PipelineError};
use serde::{Deserialize, Serialize};

/// Time per frame over a span of frames (µs).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FrameCost {
    /// Frames in the span.
    pub frames: usize,
    /// Mean time per frame (µs).
    pub mean_us: f64,
    /// 99th percentile (µs).
    pub p99_us: f64,
    /// Largest (µs).
    pub max_us: f64,
}

impl FrameCost {
    fn of(times_us: &[f32]) -> FrameCost {
        if times_us.is_empty() {
            return FrameCost { frames: 0, mean_us: 0.0, p99_us: 0.0, max_us: 0.0 };
        }
        let mut sorted = times_us.to_vec();
        sorted.sort_by(f32::total_cmp);
        let sum: f64 = times_us.iter().map(|&t| f64::from(t)).sum();
        let at = |q: f64| f64::from(sorted[((sorted.len() - 1) as f64 * q).round() as usize]);
        FrameCost { frames: times_us.len(), mean_us: sum / times_us.len() as f64, p99_us: at(0.99), max_us: at(1.0) }
    }
}

/// One minute of stream.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MinuteRow {
    /// Minute of stream (1-based).
    pub minute: usize,
    /// Frames received by the end of the minute.
    pub frames: usize,
    /// Cost per frame within the minute.
    pub cost: FrameCost,
    /// Final segments by the end of the minute.
    pub final_segments: usize,
    /// Pending segments at the end of the minute.
    pub pending_segments: usize,
    /// Frames before the last certain cut.
    pub committed_frames: usize,
}

/// The whole run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct OnlineBenchReport {
    /// Frames streamed.
    pub frames: usize,
    /// Frames per minute of stream (the rate × 60).
    pub frames_per_minute: usize,
    /// Cost per frame over the whole stream.
    pub cost: FrameCost,
    /// Per minute.
    pub minutes: Vec<MinuteRow>,
    /// Time of [`OnlineSegmenter::finish`] (ms).
    pub finish_ms: f64,
    /// Segments after the end (equal to the offline segmentation).
    pub segments: usize,
    /// Frames that took longer than one sample period (60 s / `frames_per_minute`): the
    /// worker then lags and catches up on the next frames.
    pub over_period_frames: usize,
    /// Delays of the final segments reported while streaming (frames after their end):
    /// median, 90th percentile, largest.
    pub final_delay_frames: [usize; 3],
}

/// Streams `angles_rad` (frame-major `n × 23`, rad) frame by frame through the live path
/// (module docs) and times each frame with `now_ms`.
pub fn bench_online(
    angles_rad: &[f64],
    model: &HandModel,
    params: &Params,
    frames_per_minute: usize,
    now_ms: &mut dyn FnMut() -> f64,
    on_minute: &mut dyn FnMut(usize),
) -> Result<OnlineBenchReport, PipelineError> {
    let mode = params.wrist.mode();
    let per_minute = frames_per_minute.max(1);
    let mut online = OnlineSegmenter::new(params)?;
    let mut joints = vec![0.0; N_JOINTS * 3];
    let n = angles_rad.len() / N_SENSORS;
    let mut times = Vec::with_capacity(n);
    let mut minutes = Vec::new();
    for (k, frame) in angles_rad.chunks_exact(N_SENSORS).enumerate() {
        let t0 = now_ms();
        model.joint_positions_mm(frame, mode, &mut joints);
        let point = points_from_joints(&joints, N_JOINTS, &FEATURE_JOINTS, 0)?;
        online.push_point(&point)?;
        let t1 = now_ms();
        times.push(((t1 - t0) * 1000.0) as f32);
        if (k + 1) % per_minute == 0 || k + 1 == n {
            let minute = k / per_minute + 1;
            minutes.push(MinuteRow {
                minute,
                frames: k + 1,
                cost: FrameCost::of(&times[(minute - 1) * per_minute..]),
                final_segments: online.final_segments().len(),
                pending_segments: online.pending_segments().len(),
                committed_frames: online.committed_frames(),
            });
            on_minute(minute);
        }
    }
    let mut delays = online.delays_frames().to_vec();
    delays.sort_unstable();
    let q = |f: f64| delays.get(((delays.len().saturating_sub(1)) as f64 * f) as usize).copied().unwrap_or(0);
    let final_delay_frames = [q(0.5), q(0.9), q(1.0)];
    let t0 = now_ms();
    online.finish();
    let finish_ms = now_ms() - t0;
    let period_us = 60e6 / per_minute as f64;
    let over_period_frames = times.iter().filter(|&&t| f64::from(t) > period_us).count();
    Ok(OnlineBenchReport {
        frames: n,
        over_period_frames,
        frames_per_minute: per_minute,
        cost: FrameCost::of(&times),
        minutes,
        finish_ms,
        segments: online.segments().len(),
        final_delay_frames,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_fake_clock_gives_exact_figures() {
        // 250 frames of a still hand; the clock advances 0.5 ms per reading.
        let angles = vec![0.0; 250 * N_SENSORS];
        let mut t = 0.0;
        let mut clock = || {
            t += 0.5;
            t
        };
        let mut seen = Vec::new();
        let r = bench_online(&angles, &HandModel::graspdb14_default(), &Params::default(), 100, &mut clock, &mut |m| seen.push(m)).unwrap();
        assert_eq!(seen, vec![1, 2, 3]);
        assert_eq!(r.frames, 250);
        assert_eq!(r.cost, FrameCost { frames: 250, mean_us: 500.0, p99_us: 500.0, max_us: 500.0 });
        assert_eq!(r.minutes[2].frames, 250);
        assert_eq!(r.minutes[2].cost.frames, 50);
        assert_eq!(r.finish_ms, 0.5);
        assert_eq!(r.segments, 1);
    }
}
