//! THE orchestration of paper §4 that the command line and the browser (`api.rs`) both
//! call, so they can never disagree:
//! trial → joint positions → 15-D points → stacked features → neighbour sets → SSSM →
//! contours → segments (→ scores against an annotation, paper §6.2).
//!
//! Every [`Method`] goes through it on the same 15-D points: the paper's presets on the
//! SSSM contours, `voegele` ([`crate::baselines::voegele`]) on the same neighbour sets as full lists,
//! `speed` ([`crate::baselines::speed`]) on the points' speed alone.
//!
//! [`SegmentationJob`] runs it in steps (`step(max_rows)` returns [`Progress`]) so a worker
//! can post progress and stay cancellable; [`segment_points`] and [`segment_trial`] run
//! it at once. [`Params`] (serde, every field defaulted) holds every choice; [`Method`]
//! picks a preset for the choices the paper leaves open, and any field can override it.
use crate::kinematics::features::{self, FeatureError, DEFAULT_OFFSETS, POINT_DIM};
use crate::io::graspdb14::{AngleUnits, Annotation, Trial};
use crate::kinematics::hand_model::{self, HandModel, WristMode};
use crate::base::interval::Interval;
use crate::evaluation::measures::{self, OverlapReading, Summary, TrialScores};
use crate::segmentation::neighbours::{search_radius_mm, NeighbourError, NeighbourSearch, SearchMethod, KD_TREE_DIMS};
use crate::segmentation::segment::{self, OverlapRule, SegmentParams, SegmentTrace};
use crate::baselines::speed::{self, SpeedParams};
use crate::segmentation::sssm::{Contours, Monotone, Sssm};
use crate::baselines::voegele::{self, VoegeleParams, VoegeleTrace};
use serde::{Deserialize, Serialize};
use std::fmt;

pub mod online;

/// A preset for the open choices of the method (issue 3: `paper`, `paper-nr`, `handseg`),
/// or one of the baselines it is compared with (issue 7: `voegele`, `speed`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Method {
    /// The paper's method with the reprojection test (paper §4.3 "extended").
    Paper,
    /// The paper's method without reprojection ("nr", paper Table 2).
    PaperNr,
    /// Our default: the paper plus the improvements that beat it (README, issue 3 point 7).
    #[default]
    Handseg,
    /// Vögele, Krüger, Klein 2014 (paper Table 2's baseline) on the same neighbour sets
    /// ([`crate::baselines::voegele`], parameters [`Params::voegele`]).
    Voegele,
    /// Speed threshold on the same 15-D points ([`crate::baselines::speed`], parameters
    /// [`Params::speed`]).
    Speed,
}

impl Method {
    /// Every method, in the order the comparison tables list them.
    pub const ALL: [Method; 5] = [Method::Paper, Method::PaperNr, Method::Handseg, Method::Voegele, Method::Speed];

    /// The method named `paper`, `paper-nr`, `handseg`, `voegele` or `speed`.
    pub fn parse(name: &str) -> Option<Method> {
        Method::ALL.into_iter().find(|m| m.name() == name)
    }

    /// The name as the command line spells it.
    pub fn name(self) -> &'static str {
        match self {
            Method::Paper => "paper",
            Method::PaperNr => "paper-nr",
            Method::Handseg => "handseg",
            Method::Voegele => "voegele",
            Method::Speed => "speed",
        }
    }

    /// True for the methods that segment from the SSSM contours (paper §4.2–4.3).
    pub fn uses_contours(self) -> bool {
        matches!(self, Method::Paper | Method::PaperNr | Method::Handseg)
    }
}

/// How the SSSM is built. All three give the same segments (tested); they differ in cost
/// and in what else they provide (README "Benchmark").
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Search {
    /// Banded SSSM (default): only the runs around the diagonal and the squares the merge
    /// step reprojects, computed on demand; linear in the trial length.
    #[default]
    Band,
    /// Full neighbour lists by kd-tree (paper §4.2); O(n²) at N = 75, gives the populated
    /// fraction.
    KdTree,
    /// Full neighbour lists by brute force.
    BruteForce,
}

/// The wrist mode of the hand model (method.md §2), serde-friendly.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Wrist {
    /// Wrist flexion and abduction applied (default).
    #[default]
    Full,
    /// Wrist rotations skipped.
    FixedRoot,
}

impl Wrist {
    /// `full` or `fixed-root`.
    pub fn parse(name: &str) -> Option<Wrist> {
        match name {
            "full" => Some(Wrist::Full),
            "fixed-root" => Some(Wrist::FixedRoot),
            _ => None,
        }
    }

    fn mode(self) -> WristMode {
        match self {
            Wrist::Full => WristMode::Full,
            Wrist::FixedRoot => WristMode::FixedRoot,
        }
    }
}

/// Every parameter of the segmentation (README "Segmentation"). `None` fields take the
/// value of the [`Method`] preset ([`Params::resolved`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Params {
    /// The preset for the open choices.
    pub method: Method,
    /// Search radius constant R in mm; r = R·√N (paper §4.2; method.md §3). Default 4.25.
    pub radius_const_mm: f64,
    /// Ignoreband B in frames (paper §4.2). Default 4.
    pub ignoreband_frames: usize,
    /// Time-stacking offsets in frames (paper §4.1); `None`: the preset's (−6, −1, 0, 1, 6
    /// for `paper`/`paper-nr`, paper §6.2; −8, −1, 0, 1, 8 for `handseg`). Read them
    /// through [`Params::offsets`].
    pub offsets: Option<Vec<i32>>,
    /// Hand-model wrist mode (method.md §2). Default full.
    pub wrist: Wrist,
    /// How the SSSM is built. Default band. The `voegele` method needs full lists: with
    /// `band` it uses the kd-tree (brute force for dimensions the kd-tree lacks).
    pub search: Search,
    /// Reprojection on/off (paper §4.3); `None`: on for `paper`/`handseg`, off for `paper-nr`.
    pub reprojection: Option<bool>,
    /// Reprojection threshold (paper §4.3: 0.95).
    pub reprojection_threshold: f64,
    /// Contour gap tolerance in cells (0 = strict); `None`: the preset's.
    pub max_gap: Option<usize>,
    /// Contour monotonicity reading; `None`: the preset's.
    pub monotone: Option<Monotone>,
    /// "More than half their widths" reading; `None`: the preset's.
    pub overlap_rule: Option<OverlapRule>,
    /// Merge consecutive segments whose hull square is at least this populated
    /// (`Some(0.0)` or below disables it); `None`: the preset's.
    pub merge_neighbours_density: Option<f64>,
    /// Minimum segment length in frames (0 = off); `None`: the preset's.
    pub min_segment_frames: Option<usize>,
    /// Overlap union reading for scores (paper §6.2).
    pub overlap_reading: OverlapReading,
    /// Parameters of the `voegele` method (defaults documented as ours there).
    pub voegele: VoegeleParams,
    /// Parameters of the `speed` method (its wrist mode is [`Params::wrist`]).
    pub speed: SpeedParams,
}

impl Default for Params {
    fn default() -> Params {
        Params {
            method: Method::default(),
            radius_const_mm: 4.25,
            ignoreband_frames: 4,
            offsets: None,
            wrist: Wrist::Full,
            search: Search::Band,
            reprojection: None,
            reprojection_threshold: 0.95,
            max_gap: None,
            monotone: None,
            overlap_rule: None,
            merge_neighbours_density: None,
            min_segment_frames: None,
            overlap_reading: OverlapReading::BestIou,
            voegele: VoegeleParams::default(),
            speed: SpeedParams::default(),
        }
    }
}

/// The contour and segment parameters after applying the method preset.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Resolved {
    /// Contour gap tolerance in cells.
    pub max_gap: usize,
    /// Contour monotonicity reading.
    pub monotone: Monotone,
    /// Everything from contours to segments.
    pub segment: SegmentParams,
}

/// The `handseg` preset (issue 3 point 7; README "Beyond the paper"): the paper's method
/// with a wider time stacking (outer offsets ±8 instead of ±6 frames: each feature vector
/// spans 17 frames, 0.28 s, so a short wrist turn while an object is carried or a slow
/// drift no longer opens a square of its own), inner contours (tighter segment borders,
/// which alone show paper §7's splits) and the neighbour merge at 0.8 (heals those
/// splits). Against `paper` (same R, B, reprojection): on the real annotated trial 0.875 /
/// 3.50 frames / 4 cuts vs 0.874 / 3.75 / 4; on the 2 000 generated trials (seed 1)
/// controlled 0.813 / 7.50 / 4.16 vs 0.782 / 9.38 / 4.24 and uncontrolled 0.797 / 8.24 /
/// 4.40 vs 0.767 / 9.88 / 4.50; the real uncontrolled transports 01_ex01 and 04_ex01 give
/// rest → grasp → rest (the paper's method over-segments both).
pub const HANDSEG_OFFSETS: [i32; 5] = [-8, -1, 0, 1, 8];
const HANDSEG_MAX_GAP: usize = 0;
const HANDSEG_MONOTONE: Monotone = Monotone::Inner;
const HANDSEG_OVERLAP_RULE: OverlapRule = OverlapRule::Each;
const HANDSEG_MERGE_NEIGHBOURS: Option<f64> = Some(0.8);
const HANDSEG_MIN_SEGMENT_FRAMES: usize = 0;

impl Params {
    /// The parameters for `method` with everything else at its default.
    pub fn for_method(method: Method) -> Params {
        Params { method, ..Params::default() }
    }

    /// The time-stacking offsets: the given ones, or the preset's ([`HANDSEG_OFFSETS`] for
    /// `handseg`, the paper's [`DEFAULT_OFFSETS`] for every other method).
    pub fn offsets(&self) -> &[i32] {
        match (&self.offsets, self.method) {
            (Some(o), _) => o,
            (None, Method::Handseg) => &HANDSEG_OFFSETS,
            (None, _) => &DEFAULT_OFFSETS,
        }
    }

    /// Applies the method preset to the fields left `None`.
    pub fn resolved(&self) -> Resolved {
        let (gap, mono, rule, merge, min_len, reproject) = match self.method {
            // The baselines do not use these; they resolve as `paper`.
            Method::Paper | Method::Voegele | Method::Speed => (0, Monotone::RunningMax, OverlapRule::Each, None, 0, true),
            Method::PaperNr => (0, Monotone::RunningMax, OverlapRule::Each, None, 0, false),
            Method::Handseg => {
                (HANDSEG_MAX_GAP, HANDSEG_MONOTONE, HANDSEG_OVERLAP_RULE, HANDSEG_MERGE_NEIGHBOURS, HANDSEG_MIN_SEGMENT_FRAMES, true)
            }
        };
        let merge = match self.merge_neighbours_density {
            Some(d) if d > 0.0 => Some(d),
            Some(_) => None,
            None => merge,
        };
        Resolved {
            max_gap: self.max_gap.unwrap_or(gap),
            monotone: self.monotone.unwrap_or(mono),
            segment: SegmentParams {
                ignoreband_frames: self.ignoreband_frames,
                overlap_rule: self.overlap_rule.unwrap_or(rule),
                reprojection: self.reprojection.unwrap_or(reproject),
                reprojection_threshold: self.reprojection_threshold,
                merge_neighbours_density: merge,
                min_segment_frames: self.min_segment_frames.unwrap_or(min_len),
            },
        }
    }

    /// Checks the parameters (what every segmentation, offline or online, checks first).
    pub fn check(&self) -> Result<(), PipelineError> {
        if !(self.radius_const_mm.is_finite() && self.radius_const_mm > 0.0) {
            return Err(PipelineError::Params(format!("radius constant R = {} mm must be a positive number", self.radius_const_mm)));
        }
        if self.offsets().is_empty() {
            return Err(PipelineError::Params("the offset list is empty".into()));
        }
        if !(0.0..=1.0).contains(&self.reprojection_threshold) {
            return Err(PipelineError::Params(format!("reprojection threshold {} is not in [0, 1]", self.reprojection_threshold)));
        }
        let v = &self.voegele;
        if !(v.primitive_slope_min.is_finite() && v.primitive_slope_max.is_finite() && v.primitive_slope_min <= v.primitive_slope_max) {
            return Err(PipelineError::Params(format!(
                "voegele primitive slope range [{}, {}] is not an ordered pair of numbers",
                v.primitive_slope_min, v.primitive_slope_max
            )));
        }
        if !(self.speed.threshold_mm_s.is_finite() && self.speed.threshold_mm_s >= 0.0) {
            return Err(PipelineError::Params(format!("speed threshold {} mm/s must be a non-negative number", self.speed.threshold_mm_s)));
        }
        Ok(())
    }
}

/// Why a segmentation could not run.
#[derive(Clone, Debug, PartialEq)]
pub enum PipelineError {
    /// A parameter out of range.
    Params(String),
    /// The trial cannot be turned into features (e.g. raw counts instead of radians).
    Trial(String),
    /// Feature building failed.
    Features(FeatureError),
    /// The neighbour search cannot run (e.g. unsupported dimension for the kd-tree).
    Neighbours(NeighbourError),
}

impl fmt::Display for PipelineError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PipelineError::Params(m) => write!(f, "parameters: {m}"),
            PipelineError::Trial(m) => write!(f, "{m}"),
            PipelineError::Features(e) => write!(f, "{e}"),
            PipelineError::Neighbours(e) => write!(f, "{e}"),
        }
    }
}

impl std::error::Error for PipelineError {}

impl From<FeatureError> for PipelineError {
    fn from(e: FeatureError) -> PipelineError {
        PipelineError::Features(e)
    }
}

impl From<NeighbourError> for PipelineError {
    fn from(e: NeighbourError) -> PipelineError {
        PipelineError::Neighbours(e)
    }
}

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

    /// The cuts of the segments (paper §6.2, [`metrics::segments_to_cuts`]).
    pub fn cuts(&self) -> Vec<usize> {
        measures::segments_to_cuts(self.segments(), self.n_frames())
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
    voegele: VoegeleParams,
    speed: SpeedParams,
    /// The per-frame points and their rate, for the `speed` method only.
    speed_input: Option<(Vec<f64>, f64)>,
    resolved: Resolved,
    dim: usize,
    radius_mm: f64,
    n_frames: usize,
    state: JobState,
}

impl SegmentationJob {
    /// A job on per-frame 15-D points (frame-major `n_frames × 15`, mm, relative to the
    /// wrist), sampled at GraspDB14's nominal [`NOMINAL_RATE_HZ`] (only the `speed` method
    /// uses the rate; see [`SegmentationJob::from_points_at`]).
    pub fn from_points(points_mm: &[f64], params: &Params) -> Result<SegmentationJob, PipelineError> {
        SegmentationJob::from_points_at(points_mm, NOMINAL_RATE_HZ, params)
    }

    /// A job on per-frame 15-D points sampled at `rate_hz` (a rate that is not a positive
    /// number counts as [`NOMINAL_RATE_HZ`]). For full lists it stacks them and builds the
    /// kd-tree; banded, the points are kept unstacked; `speed` needs neither.
    pub fn from_points_at(points_mm: &[f64], rate_hz: f64, params: &Params) -> Result<SegmentationJob, PipelineError> {
        params.check()?;
        if points_mm.len() % POINT_DIM != 0 {
            return Err(PipelineError::Features(FeatureError(format!("{} values are not a whole number of 15-D points", points_mm.len()))));
        }
        if let Some(bad) = points_mm.iter().find(|v| !v.is_finite()) {
            return Err(PipelineError::Features(FeatureError(format!("feature value {bad} is not finite"))));
        }
        let dim = POINT_DIM * params.offsets().len();
        let n_frames = points_mm.len() / POINT_DIM;
        let radius_mm = search_radius_mm(params.radius_const_mm, dim);
        let lists = match (params.search, params.method) {
            (Search::Band, Method::Voegele) if KD_TREE_DIMS.contains(&dim) => Some(SearchMethod::KdTree),
            (Search::Band, Method::Voegele) => Some(SearchMethod::BruteForce),
            (Search::Band, _) => None,
            (Search::KdTree, _) => Some(SearchMethod::KdTree),
            (Search::BruteForce, _) => Some(SearchMethod::BruteForce),
        };
        let rate_hz = if rate_hz.is_finite() && rate_hz > 0.0 { rate_hz } else { NOMINAL_RATE_HZ };
        let speed_input = (params.method == Method::Speed).then(|| (points_mm.to_vec(), rate_hz));
        let state = match lists {
            // The speed method needs no SSSM: the banded one (the points, nothing computed)
            // stands in for display.
            _ if params.method == Method::Speed => {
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
            voegele: params.voegele.clone(),
            speed: SpeedParams { wrist: params.wrist.mode(), ..params.speed },
            speed_input,
            resolved: params.resolved(),
            dim,
            radius_mm,
            n_frames,
            state,
        })
    }

    /// A job on a trial: forward kinematics with `model` (method.md §2), the 15-D points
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
                    if self.method.uses_contours() {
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

    /// The segment stage of the job's method.
    fn segments_of(&self, sssm: &Sssm, contours: &Contours) -> (SegmentTrace, Option<BaselineTrace>) {
        match (self.method, sssm.lists(), &self.speed_input) {
            (Method::Voegele, Some(lists), _) => {
                let t = voegele::segment(lists, &self.voegele.resolved());
                (SegmentTrace { segments: t.segments.clone(), ..SegmentTrace::default() }, Some(BaselineTrace::Voegele(t)))
            }
            (Method::Speed, _, Some((points, rate_hz))) => {
                let smoothed = speed::smooth(&speed::points_speed_mm_s(points, *rate_hz), self.speed.smooth_frames);
                let segments = speed::still_segments(&smoothed, &self.speed);
                (SegmentTrace { segments, ..SegmentTrace::default() }, Some(BaselineTrace::Speed { smoothed_mm_s: smoothed }))
            }
            _ => {
                // Merges ask for the same squares again; count each once.
                let mut memo: std::collections::HashMap<(Interval, u64), bool> = std::collections::HashMap::new();
                let mut populated = |iv: Interval, t: f64| *memo.entry((iv, t.to_bits())).or_insert_with(|| sssm.square_at_least(iv, t));
                (segment::segment(&contours.start, &contours.end, &mut populated, &self.resolved.segment), None)
            }
        }
    }

    /// The segments with other contour-to-segment parameters `p` (ignoreband,
    /// reprojection, merges; paper §4.3) once the job's contours are done (stage
    /// [`Stage::Segments`], a method that uses contours); None otherwise. The contours and
    /// the neighbour search depend on R only, so the parameter sweep ([`crate::evaluation::sweep`],
    /// paper §6.1) shares them across B and reprojection. `memo` caches the populated-square
    /// tests (keyed by square and threshold; valid for this job's SSSM only).
    pub fn segments_with(&self, p: &SegmentParams, memo: &mut std::collections::HashMap<(Interval, u64), bool>) -> Option<Vec<Interval>> {
        match &self.state {
            JobState::Segments { sssm, contours } if self.method.uses_contours() => {
                let mut populated = |iv: Interval, t: f64| *memo.entry((iv, t.to_bits())).or_insert_with(|| sssm.square_at_least(iv, t));
                Some(segment::segment(&contours.start, &contours.end, &mut populated, p).segments)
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

/// GraspDB14's nominal sample rate (method.md §1), used where no trial gives one.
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

/// Segments per-frame 15-D points at once (see [`SegmentationJob::from_points`]).
pub fn segment_points(points_mm: &[f64], params: &Params) -> Result<Segmentation, PipelineError> {
    Ok(SegmentationJob::from_points(points_mm, params)?.finish())
}

/// Segments a trial at once (see [`SegmentationJob::from_trial`]).
pub fn segment_trial(trial: &Trial, model: &HandModel, params: &Params) -> Result<Segmentation, PipelineError> {
    Ok(SegmentationJob::from_trial(trial, model, params)?.finish())
}

/// The reference segments (rests and grasps: labels starting with `.`) of an annotation.
pub fn reference_segments(annotation: &Annotation) -> Vec<Interval> {
    annotation
        .intervals
        .iter()
        .filter(|a| a.is_segment())
        .map(|a| Interval::new(a.start_frame, a.end_frame))
        .collect()
}

/// One evaluated trial.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TrialEvaluation {
    /// Trial name.
    pub name: String,
    /// Number of frames.
    pub frames: usize,
    /// Computed segments (half-open, 0-based).
    pub segments: Vec<Interval>,
    /// The measures against the annotation.
    pub scores: TrialScores,
}

/// Segments a trial and scores it against its annotation (paper §6.2).
pub fn evaluate_trial(trial: &Trial, annotation: &Annotation, model: &HandModel, params: &Params) -> Result<TrialEvaluation, PipelineError> {
    let seg = segment_trial(trial, model, params)?;
    let reference = reference_segments(annotation);
    let scores = measures::score_trial(&reference, seg.segments(), seg.n_frames(), params.overlap_reading);
    Ok(TrialEvaluation { name: trial.name.clone(), frames: seg.n_frames(), segments: seg.segments().to_vec(), scores })
}

/// Mean ± std of the measures over evaluated trials (paper Table 2).
pub fn summarise(trials: &[TrialEvaluation]) -> Summary {
    let scores: Vec<TrialScores> = trials.iter().map(|t| t.scores.clone()).collect();
    measures::summarise(&scores)
}

#[cfg(test)]
mod tests {
    use super::*;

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
}
