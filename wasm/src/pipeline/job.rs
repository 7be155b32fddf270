//! The pipeline run in steps ([`SegmentationJob`]) or at once ([`segment_points`],
//! [`segment_trial`]), and what it produces ([`Segmentation`]).
use super::method::{Implementation, Method};
use super::params::{Params, PipelineError, Resolved, Search, Wrist};
use super::gaps::fill_gaps;
use super::radius::adapted_radius_const_mm;
use crate::base::cuts::segments_to_cuts;
use crate::base::interval::Interval;
use crate::baselines::voegele::VoegeleTrace;
use crate::io::graspdb14::{AngleUnits, Trial};
use crate::kinematics::features::{self, FeatureError, POINT_DIM};
use crate::kinematics::hand_model::{self, HandModel};
use crate::segmentation::method::{segment_contours_with_points, MethodInput, Needs};
use crate::segmentation::neighbours::{search_radius_mm, NeighbourSearch, SearchMethod, KD_TREE_DIMS};
use crate::segmentation::segment::{FramePoints, SegmentTrace};
use crate::segmentation::sssm::{Contours, Sssm};
use serde::{Deserialize, Serialize};
use std::collections::HashMap;

/// The stage a [`SegmentationJob`] is in.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Stage {
    /// Fixed-radius neighbour search (full lists only).
    Neighbours,
    /// Row runs around the diagonal.
    Contours,
    /// Candidates, merges, reprojection.
    Segments,
    /// Finished; [`SegmentationJob::result`] holds the segmentation.
    Done,
}

/// How far a job has come: `done` of `total` rows in `stage`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Progress {
    /// The stage the next step will work on.
    pub stage: Stage,
    /// Rows done in this stage.
    pub done: usize,
    /// Rows in this stage.
    pub total: usize,
}

/// One finished segmentation: the SSSM, its contours, every intermediate list, and the
/// segments (paper §4). What the browser views draw.
pub struct Segmentation {
    /// The method that made it.
    pub method: Method,
    /// Parameters after applying the method preset.
    pub resolved: Resolved,
    /// Stacked feature dimension N.
    pub dim: usize,
    /// The time-stacking offsets used, in frames at the trial's rate (the parameters'
    /// offsets are frames at 60 Hz: docs/method.md §4, "Lengths in time").
    pub offsets: Vec<i32>,
    /// R in mm as this segmentation used it: `params.radius_const_mm`, or the radius adapted to
    /// the trial (`crate::pipeline::radius`).
    pub radius_const_mm: f64,
    /// Search radius r = R·√N in mm.
    pub radius_mm: f64,
    /// The SSSM (lists or banded).
    pub sssm: Sssm,
    /// Monotone contours per row; empty for the methods that do not use them
    /// ([`Method::uses_contours`]).
    pub contours: Contours,
    /// Candidates, merged lists and final segments (only `segments` for the baselines).
    pub trace: SegmentTrace,
    /// What a baseline computed besides its segments.
    pub baseline: Option<BaselineTrace>,
}

/// The intermediate results of a baseline method.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum BaselineTrace {
    /// Both region-growing passes, cuts and primitive borders ([`crate::baselines::voegele`]).
    Voegele(VoegeleTrace),
    /// The smoothed mean feature-point speed per frame, mm/s, `n_frames` values.
    Speed {
        /// Smoothed speed per frame, mm/s.
        smoothed_mm_s: Vec<f64>,
    },
}

impl Segmentation {
    /// Number of frames.
    pub fn n_frames(&self) -> usize {
        self.sssm.n_frames()
    }

    /// The segments (rests and grasps): sorted, disjoint, half-open.
    pub fn segments(&self) -> &[Interval] {
        &self.trace.segments
    }

    /// The cuts of the segments (paper §6.2, [`segments_to_cuts`]).
    pub fn cuts(&self) -> Vec<usize> {
        segments_to_cuts(self.segments(), self.n_frames())
    }

    /// The segments as flat half-open pairs `[start_frame, end_frame, …]` (0-based,
    /// `2 × segments` values), sorted: what the browser's views draw.
    pub fn segments_flat(&self) -> Vec<u32> {
        self.segments().iter().flat_map(|s| [s.start_frame as u32, s.end_frame as u32]).collect()
    }

    /// The contours as flat `[s_0, e_0, s_1, e_1, …]` (0-based inclusive frame indices,
    /// `2 × n_frames` values; lower contour `s`, upper contour `e`, paper Fig. 2 b); empty
    /// for the methods that do not use contours.
    pub fn contours_flat(&self) -> Vec<u32> {
        self.contours.start.iter().zip(&self.contours.end).flat_map(|(&s, &e)| [s as u32, e as u32]).collect()
    }

    /// RGBA8 image of the SSSM window `[row0, row1) × [col0, col1)` at `width × height`
    /// (see [`crate::segmentation::raster::render_rgba`]).
    pub fn sssm_rgba(&self, row0: usize, row1: usize, col0: usize, col1: usize, width: usize, height: usize) -> Vec<u8> {
        crate::segmentation::raster::render_rgba(&self.sssm, row0, row1, col0, col1, width, height)
    }

    /// Populated fraction of the full SSSM, when it is backed by full lists.
    pub fn populated_fraction(&self) -> Option<f64> {
        self.sssm.lists().map(|l| l.populated_fraction())
    }
}

enum JobState {
    Neighbours(Box<NeighbourSearch>),
    Contours { sssm: Sssm, start: Vec<usize>, end: Vec<usize> },
    Segments { sssm: Sssm, contours: Contours },
    Done(Box<Segmentation>),
    Taken,
}

/// The pipeline from features on, in steps (see module docs).
pub struct SegmentationJob {
    method: Method,
    /// The method's implementation (the dispatch, [`Implementation::of`]).
    implementation: Implementation,
    /// The per-frame points, kept for the methods that need only them ([`Needs::Points`])
    /// and for the border refinement and the still merge (`crate::segmentation::refine`,
    /// `crate::segmentation::still`) and the gap scale (`crate::pipeline::gaps`); empty
    /// otherwise.
    points_mm: Vec<f64>,
    rate_hz: f64,
    resolved: Resolved,
    offsets: Vec<i32>,
    /// The gap scale's offsets at the trial's rate (`crate::pipeline::gaps`); `None`: off.
    gap_offsets: Option<Vec<i32>>,
    /// The gap scale's spread ratio (`Params::gap_spread_ratio`; 0 or below: no test).
    gap_spread_ratio: f64,
    dim: usize,
    /// R as this trial's segmentation uses it (adapted to the trial where the method adapts
    /// it, `crate::pipeline::radius`), mm.
    radius_const_mm: f64,
    radius_mm: f64,
    n_frames: usize,
    state: JobState,
}

impl SegmentationJob {
    /// A job on per-frame 15-D points (frame-major `n_frames × 15`, mm, relative to the
    /// wrist), sampled at GraspDB14's nominal [`NOMINAL_RATE_HZ`] (see
    /// [`SegmentationJob::from_points_at`]).
    pub fn from_points(points_mm: &[f64], params: &Params) -> Result<SegmentationJob, PipelineError> {
        SegmentationJob::from_points_at(points_mm, NOMINAL_RATE_HZ, params)
    }

    /// A job on per-frame 15-D points sampled at `rate_hz` (a rate that is not a positive
    /// number counts as [`NOMINAL_RATE_HZ`]). The parameters' frame lengths are frames at
    /// 60 Hz, turned into frames at `rate_hz` here ([`Params::at_rate`]). For full lists it
    /// stacks the points and builds the kd-tree; banded, the points are kept unstacked;
    /// `speed` needs neither.
    pub fn from_points_at(points_mm: &[f64], rate_hz: f64, params: &Params) -> Result<SegmentationJob, PipelineError> {
        params.check()?;
        let params = &params.at_rate(rate_hz);
        if points_mm.len() % POINT_DIM != 0 {
            return Err(PipelineError::Features(FeatureError(format!("{} values are not a whole number of 15-D points", points_mm.len()))));
        }
        if let Some(bad) = points_mm.iter().find(|v| !v.is_finite()) {
            return Err(PipelineError::Features(FeatureError(format!("feature value {bad} is not finite"))));
        }
        let smoothed;
        let points_mm = if params.smooth_frames > 1 {
            smoothed = smooth_points(points_mm, params.smooth_frames);
            &smoothed[..]
        } else {
            points_mm
        };
        let adapted;
        let params = if params.radius_adapt_gain() > 0.0 {
            adapted = Params { radius_const_mm: adapted_radius_const_mm(params, points_mm, rate_hz), ..params.with_fixed_radius() };
            &adapted
        } else {
            params
        };
        let dim = POINT_DIM * params.offsets().len();
        let n_frames = points_mm.len() / POINT_DIM;
        let radius_mm = search_radius_mm(params.radius_const_mm, dim);
        let implementation = Implementation::of(params);
        let needs = implementation.needs();
        let lists = match (params.search, needs) {
            (Search::Band, Needs::FullLists) if KD_TREE_DIMS.contains(&dim) => Some(SearchMethod::KdTree),
            (Search::Band, Needs::FullLists) => Some(SearchMethod::BruteForce),
            (Search::Band, _) => None,
            (Search::KdTree, _) => Some(SearchMethod::KdTree),
            (Search::BruteForce, _) => Some(SearchMethod::BruteForce),
        };
        let rate_hz = if rate_hz.is_finite() && rate_hz > 0.0 { rate_hz } else { NOMINAL_RATE_HZ };
        let seg = params.resolved().segment;
        let gap_offsets = params.gap_offsets.clone().filter(|_| params.method.uses_contours());
        let reads_points = params.method.uses_contours() && (seg.refine_frames > 0 || seg.short_agreed_frames > 0 || seg.still_merge.is_some() || gap_offsets.is_some());
        let kept_points = if needs == Needs::Points || reads_points { points_mm.to_vec() } else { Vec::new() };
        let state = match lists {
            // A method on the points alone needs no SSSM: the banded one (the points,
            // nothing computed) stands in for display.
            _ if needs == Needs::Points => {
                JobState::Segments { sssm: Sssm::banded(points_mm.to_vec(), POINT_DIM, params.offsets(), radius_mm), contours: no_contours() }
            }
            Some(method) => {
                let stacked = features::stack(points_mm, POINT_DIM, params.offsets())?;
                JobState::Neighbours(Box::new(NeighbourSearch::new(&stacked, dim, radius_mm, method)?))
            }
            None => JobState::Contours {
                sssm: Sssm::banded(points_mm.to_vec(), POINT_DIM, params.offsets(), radius_mm),
                start: Vec::with_capacity(n_frames),
                end: Vec::with_capacity(n_frames),
            },
        };
        Ok(SegmentationJob {
            method: params.method,
            implementation,
            points_mm: kept_points,
            rate_hz,
            resolved: params.resolved(),
            offsets: params.offsets().to_vec(),
            gap_offsets,
            gap_spread_ratio: params.gap_spread_ratio,
            dim,
            radius_const_mm: params.radius_const_mm,
            radius_mm,
            n_frames,
            state,
        })
    }

    /// A job on a trial: forward kinematics with `model` (docs/method.md §2), the 15-D points
    /// (paper §4.1), then [`SegmentationJob::from_points`]. Trials in raw counts are refused.
    pub fn from_trial(trial: &Trial, model: &HandModel, params: &Params) -> Result<SegmentationJob, PipelineError> {
        let points = trial_points_mm(trial, model, params.wrist)?;
        SegmentationJob::from_points_at(&points, trial.rate_hz, params)
    }

    /// Number of frames of the trial.
    pub fn n_frames(&self) -> usize {
        self.n_frames
    }

    /// Where the job stands, without working.
    pub fn progress(&self) -> Progress {
        match &self.state {
            JobState::Neighbours(s) => Progress { stage: Stage::Neighbours, done: s.rows_done(), total: self.n_frames },
            JobState::Contours { start, .. } => Progress { stage: Stage::Contours, done: start.len(), total: self.n_frames },
            JobState::Segments { .. } => Progress { stage: Stage::Segments, done: 0, total: 1 },
            JobState::Done(_) | JobState::Taken => Progress { stage: Stage::Done, done: 1, total: 1 },
        }
    }

    /// Works on at most `max_rows` rows of the current stage (the segment stage is one
    /// step); returns the progress after the step.
    pub fn step(&mut self, max_rows: usize) -> Progress {
        let state = std::mem::replace(&mut self.state, JobState::Taken);
        self.state = match state {
            JobState::Neighbours(mut search) => {
                search.step(max_rows);
                if search.is_done() {
                    let sssm = Sssm::from_lists(search.finish(), self.radius_mm);
                    if self.implementation.needs() == Needs::Contours {
                        JobState::Contours { sssm, start: Vec::with_capacity(self.n_frames), end: Vec::with_capacity(self.n_frames) }
                    } else {
                        JobState::Segments { sssm, contours: no_contours() }
                    }
                } else {
                    JobState::Neighbours(search)
                }
            }
            JobState::Contours { sssm, mut start, mut end } => {
                let from = start.len();
                let to = from.saturating_add(max_rows.max(1)).min(self.n_frames);
                for (s, e) in sssm.row_runs(from, to, self.resolved.max_gap) {
                    start.push(s);
                    end.push(e);
                }
                if start.len() >= self.n_frames {
                    let contours = Contours::from_runs(start, end, self.resolved.monotone);
                    JobState::Segments { sssm, contours }
                } else {
                    JobState::Contours { sssm, start, end }
                }
            }
            JobState::Segments { sssm, contours } => {
                let (trace, baseline) = self.segments_of(&sssm, &contours);
                JobState::Done(Box::new(Segmentation {
                    method: self.method,
                    resolved: self.resolved,
                    dim: self.dim,
                    offsets: self.offsets.clone(),
                    radius_const_mm: self.radius_const_mm,
                    radius_mm: self.radius_mm,
                    sssm,
                    contours,
                    trace,
                    baseline,
                }))
            }
            done => done,
        };
        self.progress()
    }

    /// The segment stage of the job's method (the dispatch, [`Implementation::segment`]).
    /// With the gap scale on, its segments are added to the trace's final segments.
    fn segments_of(&self, sssm: &Sssm, contours: &Contours) -> (SegmentTrace, Option<BaselineTrace>) {
        let input = MethodInput { points_mm: &self.points_mm, rate_hz: self.rate_hz, sssm, contours };
        let (mut trace, baseline) = self.implementation.segment(&input);
        trace.segments = self.with_gap_scale(trace.segments, &self.resolved);
        (trace, baseline)
    }

    /// `segments` with the gap scale's segments added (`crate::pipeline::gaps`), when it is on.
    fn with_gap_scale(&self, segments: Vec<Interval>, resolved: &Resolved) -> Vec<Interval> {
        match &self.gap_offsets {
            Some(o) => fill_gaps(&self.points_mm, self.rate_hz, &segments, &self.offsets, o, self.radius_const_mm, resolved, self.gap_spread_ratio),
            None => segments,
        }
    }

    /// The segments for the contour and segment choices of `params` (candidates,
    /// reprojection, merges; paper §4.3) once the job's contours are done (stage
    /// [`Stage::Segments`], a method that uses contours); None otherwise. `params` is resolved
    /// at the job's rate and with the job's R (adapted to the trial where the method adapts it,
    /// `crate::pipeline::radius`), so only the choices after the contours come from it. The
    /// contours and the neighbour search depend on R only, so the parameter sweep
    /// (`evaluation::sweep`, paper §6.1) shares them across B and reprojection. `memo` caches
    /// the populated-square tests (keyed by square and threshold; valid for this job's SSSM
    /// only). The gap scale, if on, is the job's (its offsets are not read from `params`).
    pub fn segments_with(&self, params: &Params, memo: &mut HashMap<(Interval, u64), bool>) -> Option<Vec<Interval>> {
        let resolved = &Params { radius_const_mm: self.radius_const_mm, ..params.with_fixed_radius() }.at_rate(self.rate_hz).resolved();
        match &self.state {
            JobState::Segments { sssm, contours } if self.method.uses_contours() => {
                let points = (!self.points_mm.is_empty()).then_some(FramePoints { points_mm: &self.points_mm, rate_hz: self.rate_hz });
                let segments = segment_contours_with_points(sssm, contours, &resolved.segment, memo, points).segments;
                Some(self.with_gap_scale(segments, resolved))
            }
            _ => None,
        }
    }

    /// True when the segmentation is ready.
    pub fn is_done(&self) -> bool {
        matches!(self.state, JobState::Done(_))
    }

    /// The finished segmentation (None before the job is done).
    pub fn result(&self) -> Option<&Segmentation> {
        match &self.state {
            JobState::Done(s) => Some(s),
            _ => None,
        }
    }

    /// Runs the remaining steps and returns the segmentation.
    pub fn finish(mut self) -> Segmentation {
        while !self.is_done() {
            self.step(usize::MAX);
        }
        match std::mem::replace(&mut self.state, JobState::Taken) {
            JobState::Done(s) => *s,
            // `step` leaves `Taken` only while it runs, and the loop above ends on `Done`.
            _ => unreachable!("a finished job holds its segmentation"),
        }
    }
}

/// Each of the 15 coordinates of frame-major `n × 15` points averaged over a centred window
/// of `window` frames ([`crate::base::smooth::smooth`]).
fn smooth_points(points_mm: &[f64], window: usize) -> Vec<f64> {
    let n = points_mm.len() / POINT_DIM;
    let mut out = vec![0.0; points_mm.len()];
    for d in 0..POINT_DIM {
        let column: Vec<f64> = (0..n).map(|i| points_mm[i * POINT_DIM + d]).collect();
        for (i, v) in crate::base::smooth::smooth(&column, window).into_iter().enumerate() {
            out[i * POINT_DIM + d] = v;
        }
    }
    out
}

/// GraspDB14's nominal sample rate (docs/method.md §1), used where no trial gives one.
pub const NOMINAL_RATE_HZ: f64 = 60.0;

fn no_contours() -> Contours {
    Contours { start: Vec::new(), end: Vec::new() }
}

/// The per-frame 15-D points of a trial (paper §4.1): frame-major `n_frames × 15`, mm.
pub fn trial_points_mm(trial: &Trial, model: &HandModel, wrist: Wrist) -> Result<Vec<f64>, PipelineError> {
    if trial.units == AngleUnits::RawCounts {
        return Err(PipelineError::Trial(format!(
            "{}: the trial holds raw sensor counts, not radians; the hand model needs calibrated angles",
            trial.name
        )));
    }
    let joints = hand_model::trial_joint_positions_mm(model, &trial.angles_rad, wrist.mode());
    Ok(features::points_from_joints(&joints, hand_model::N_JOINTS, &hand_model::FEATURE_JOINTS, 0)?)
}

/// Segments per-frame 15-D points sampled at the nominal 60 Hz at once (see
/// [`SegmentationJob::from_points`]; [`segment_points_at`] for another rate).
pub fn segment_points(points_mm: &[f64], params: &Params) -> Result<Segmentation, PipelineError> {
    Ok(SegmentationJob::from_points(points_mm, params)?.finish())
}

/// Segments per-frame 15-D points sampled at `rate_hz` at once (see
/// [`SegmentationJob::from_points_at`]).
pub fn segment_points_at(points_mm: &[f64], rate_hz: f64, params: &Params) -> Result<Segmentation, PipelineError> {
    Ok(SegmentationJob::from_points_at(points_mm, rate_hz, params)?.finish())
}

/// Segments a trial at once (see [`SegmentationJob::from_trial`]).
pub fn segment_trial(trial: &Trial, model: &HandModel, params: &Params) -> Result<Segmentation, PipelineError> {
    Ok(SegmentationJob::from_trial(trial, model, params)?.finish())
}

