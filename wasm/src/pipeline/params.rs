//! Every parameter of a segmentation ([`Params`], serde with every field defaulted, what
//! the browser and the command line pass), the presets applied ([`Resolved`]) and why a
//! segmentation could not run ([`PipelineError`]).
use super::method::Method;
use crate::base::cuts::OverlapReading;
use crate::baselines::speed::SpeedParams;
use crate::baselines::voegele::VoegeleParams;
use crate::kinematics::features::{FeatureError, POINT_DIM};
use crate::kinematics::hand_model::WristMode;
use crate::segmentation::neighbours::{search_radius_mm, NeighbourError};
use crate::segmentation::segment::{OverlapRule, SegmentParams};
use crate::segmentation::sssm::Monotone;
use crate::segmentation::still::{SpeedFrame, StillMerge};
use super::radius::SPREAD_QUANTILE;
use serde::{Deserialize, Serialize};
use std::fmt;

/// How the SSSM is built. All three give the same segments (tested); they differ in cost
/// and in what else they provide (docs/benchmarks.md).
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

/// The wrist mode of the hand model (docs/method.md §2), serde-friendly.
#[derive(Clone, Copy, Debug, PartialEq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Wrist {
    /// Wrist flexion and abduction applied (default).
    #[default]
    Full,
    /// Wrist rotations skipped.
    FixedRoot,
    /// Wrist angles multiplied by this weight, strictly between 0 and 1 (docs/method.md §8,
    /// "The wrist's weight").
    Weighted(f64),
}

impl Wrist {
    /// `full`, `fixed-root`, or a weight in [0, 1] (0 is `fixed-root`, 1 is `full`).
    pub fn parse(name: &str) -> Option<Wrist> {
        match name {
            "full" => Some(Wrist::Full),
            "fixed-root" => Some(Wrist::FixedRoot),
            _ => match name.parse::<f64>() {
                Ok(w) if w == 0.0 => Some(Wrist::FixedRoot),
                Ok(w) if w == 1.0 => Some(Wrist::Full),
                Ok(w) if w > 0.0 && w < 1.0 => Some(Wrist::Weighted(w)),
                _ => None,
            },
        }
    }

    /// The hand model's wrist mode.
    pub fn mode(self) -> WristMode {
        match self {
            Wrist::Full => WristMode::Full,
            Wrist::FixedRoot => WristMode::FixedRoot,
            Wrist::Weighted(w) => WristMode::Weighted(w),
        }
    }
}

/// Every parameter of the segmentation (docs/method.md §4, "Parameters"). `None` fields take the
/// value of the [`Method`] preset ([`Params::resolved`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Params {
    /// The preset for the open choices.
    pub method: Method,
    /// Search radius constant R in mm; r = R·√N (paper §4.2; docs/method.md §3). Default 4.25.
    pub radius_const_mm: f64,
    /// Ignoreband B in frames (paper §4.2). Default 4.
    pub ignoreband_frames: usize,
    /// The span a contour jump is measured over, frames at 60 Hz (paper §4.2: 1, consecutive
    /// rows; docs/method.md §4, "Lengths in time"). Default 1.
    pub ignoreband_span_frames: usize,
    /// Time-stacking offsets in frames (paper §4.1); `None`: the preset's (−6, −1, 0, 1, 6
    /// for `paper`/`paper-nr`, paper §6.2; −8, −1, 0, 1, 8 for `handseg`). Read them
    /// through [`Params::offsets`].
    pub offsets: Option<Vec<i32>>,
    /// Time-stacking offsets of a second, narrower scale run in the gaps between the
    /// segments (frames at 60 Hz; `crate::pipeline::gaps`, docs/method.md §4, "The gap
    /// scale"); `None`: off. Methods on the contours only.
    pub gap_offsets: Option<Vec<i32>>,
    /// The gap scale keeps a segment only if its spread is at most this times the median
    /// spread of the segments of the wide scale (`crate::pipeline::gaps`); 0 or below: no
    /// such test. Default 1.
    pub gap_spread_ratio: f64,
    /// Hand-model wrist mode (docs/method.md §2). Default full.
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
    /// The trial's borders as candidate ends (docs/method.md §4 step 3); `None`: the
    /// preset's.
    pub border_candidates: Option<bool>,
    /// Border refinement window in frames (0 = off; docs/method.md §4 step 5); `None`: the
    /// preset's.
    pub refine_frames: Option<usize>,
    /// Border refinement radius as a multiple of R·√15 (the one-frame radius at the
    /// segmentation's R); `None`: the preset's.
    pub refine_radius: Option<f64>,
    /// Keep a refused pair's common part of at least this many frames (0 = off;
    /// docs/method.md §4 step 4); `None`: the preset's.
    pub keep_agreed_frames: Option<usize>,
    /// Where reprojection refuses a pair and its common part is shorter than
    /// `keep_agreed_frames`, keep it when it is at least this many frames long (at 60 Hz),
    /// no segment overlaps it and it is as still as the segments found (0 = off;
    /// docs/method.md §4 step 4, "Short still parts"); `None`: the preset's (10 for `handseg`,
    /// off for the others). Offline only: the online segmentation runs without it.
    pub short_agreed_frames: Option<usize>,
    /// A short still part's spread may be at most this times the median spread of the
    /// segments found; 0 or below: no such test. Default 1.
    pub short_agreed_spread: f64,
    /// Merge touching segments where the smoothed peak speed at the cut is below this,
    /// mm/s (`Some(0.0)` or below disables it; docs/method.md §4 step 4); `None`: the
    /// preset's.
    pub still_merge_mm_s: Option<f64>,
    /// The frame the still merge measures the speed in (`forearm` or `hand`); `None`: the
    /// preset's.
    pub still_merge_frame: Option<SpeedFrame>,
    /// The still merge's window W, frames at 60 Hz (searched on either side of the cut,
    /// smoothing over `2·⌈W/2⌉ + 1` frames, touching within `W / 3`); `None`: the preset's.
    pub still_merge_window_frames: Option<usize>,
    /// Centred moving average of the 15-D points over this many frames at 60 Hz before
    /// anything else (0 or 1 = off; docs/method.md §4, "Lengths in time"). Offline only: the
    /// online segmentation refuses it.
    pub smooth_frames: usize,
    /// Adapt R to the trial's still spread (docs/method.md §4, "The radius adapted to the
    /// trial"): the segmentation's R becomes this gain times the spread (mm), held within
    /// [`Params::radius_adapt_min`]·R and [`Params::radius_adapt_max`]·R; `Some(0.0)` = off
    /// (R as given); `None`: the preset's (0.8 for `handseg`, off for the others). Offline
    /// only: the online segmentation runs at R as given.
    pub radius_adapt_gain: Option<f64>,
    /// The adapted R's floor, a multiple of R. Default 0.9.
    pub radius_adapt_min: f64,
    /// The adapted R's ceiling, a multiple of R. Default 1.75.
    pub radius_adapt_max: f64,
    /// The share of frames whose lagged distance the still spread reads, 0 < q < 1
    /// (`crate::pipeline::radius`). Default 0.25.
    pub radius_adapt_quantile: f64,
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
            ignoreband_span_frames: 1,
            offsets: None,
            gap_offsets: None,
            gap_spread_ratio: 1.0,
            wrist: Wrist::Full,
            search: Search::Band,
            reprojection: None,
            reprojection_threshold: 0.95,
            max_gap: None,
            monotone: None,
            overlap_rule: None,
            merge_neighbours_density: None,
            min_segment_frames: None,
            border_candidates: None,
            refine_frames: None,
            refine_radius: None,
            keep_agreed_frames: None,
            short_agreed_frames: None,
            short_agreed_spread: 1.0,
            still_merge_mm_s: None,
            still_merge_frame: None,
            still_merge_window_frames: None,
            smooth_frames: 0,
            radius_adapt_gain: None,
            radius_adapt_min: 0.9,
            radius_adapt_max: 1.75,
            radius_adapt_quantile: SPREAD_QUANTILE,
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

impl Params {
    /// The parameters for `method` with everything else at its default.
    pub fn for_method(method: Method) -> Params {
        Params { method, ..Params::default() }
    }

    /// The time-stacking offsets: the given ones, or the preset's ([`Method::preset`]:
    /// [`super::HANDSEG_OFFSETS`] for `handseg`, the paper's [`crate::kinematics::features::DEFAULT_OFFSETS`] for every
    /// other method).
    pub fn offsets(&self) -> &[i32] {
        match &self.offsets {
            Some(o) => o,
            None => self.method.preset().offsets,
        }
    }

    /// The radius adaptation's gain: the given one, or the preset's; 0 = off.
    pub fn radius_adapt_gain(&self) -> f64 {
        self.radius_adapt_gain.unwrap_or(self.method.preset().radius_adapt_gain)
    }

    /// These parameters with R fixed as given (the radius adaptation off).
    pub fn with_fixed_radius(&self) -> Params {
        Params { radius_adapt_gain: Some(0.0), ..self.clone() }
    }

    /// What a stream can run of these parameters: R fixed as given and no short still parts,
    /// both of which read the whole trial (the online segmentation, docs/method.md §9).
    pub fn for_stream(&self) -> Params {
        Params { short_agreed_frames: Some(0), ..self.with_fixed_radius() }
    }

    /// Applies the method preset ([`Method::preset`]) to the fields left `None`.
    pub fn resolved(&self) -> Resolved {
        let preset = self.method.preset();
        let merge = match self.merge_neighbours_density {
            Some(d) if d > 0.0 => Some(d),
            Some(_) => None,
            None => preset.merge_neighbours_density,
        };
        let still_merge = match self.still_merge_mm_s.or(preset.still_merge_mm_s) {
            Some(v) if v > 0.0 => Some(StillMerge {
                speed_mm_s: v,
                frame: self.still_merge_frame.unwrap_or(preset.still_merge_frame),
                window_frames: self.still_merge_window_frames.unwrap_or(preset.still_merge_window_frames),
            }),
            _ => None,
        };
        Resolved {
            max_gap: self.max_gap.unwrap_or(preset.max_gap),
            monotone: self.monotone.unwrap_or(preset.monotone),
            segment: SegmentParams {
                ignoreband_frames: self.ignoreband_frames,
                ignoreband_span_rows: self.ignoreband_span_frames,
                overlap_rule: self.overlap_rule.unwrap_or(preset.overlap_rule),
                reprojection: self.reprojection.unwrap_or(preset.reprojection),
                reprojection_threshold: self.reprojection_threshold,
                merge_neighbours_density: merge,
                min_segment_frames: self.min_segment_frames.unwrap_or(preset.min_segment_frames),
                border_candidates: self.border_candidates.unwrap_or(preset.border_candidates),
                refine_frames: self.refine_frames.unwrap_or(preset.refine_frames),
                refine_radius_mm: search_radius_mm(self.radius_const_mm, POINT_DIM) * self.refine_radius.unwrap_or(preset.refine_radius),
                keep_agreed_frames: self.keep_agreed_frames.unwrap_or(preset.keep_agreed_frames),
                short_agreed_frames: self.short_agreed_frames.unwrap_or(preset.short_agreed_frames),
                short_agreed_spread: self.short_agreed_spread,
                still_merge,
            },
        }
    }

    /// Checks the parameters (what every segmentation, offline or online, checks first).
    pub fn check(&self) -> Result<(), PipelineError> {
        if !(self.radius_const_mm.is_finite() && self.radius_const_mm > 0.0) {
            return Err(PipelineError::Params(format!("radius constant R = {} mm must be a positive number", self.radius_const_mm)));
        }
        if let Some(g) = self.radius_adapt_gain {
            if !(g.is_finite() && g >= 0.0) {
                return Err(PipelineError::Params(format!("radius adaptation gain {g} must be a non-negative number")));
            }
        }
        if !(self.radius_adapt_min.is_finite() && self.radius_adapt_max.is_finite() && 0.0 < self.radius_adapt_min && self.radius_adapt_min <= self.radius_adapt_max) {
            return Err(PipelineError::Params(format!(
                "adapted radius range {} … {} (multiples of R) is not an ordered pair of positive numbers",
                self.radius_adapt_min, self.radius_adapt_max
            )));
        }
        if !(self.radius_adapt_quantile > 0.0 && self.radius_adapt_quantile < 1.0) {
            return Err(PipelineError::Params(format!(
                "the adapted radius's still-spread quantile {} must lie strictly between 0 and 1",
                self.radius_adapt_quantile
            )));
        }
        if self.ignoreband_span_frames == 0 {
            return Err(PipelineError::Params("the ignoreband's span must be at least one frame".into()));
        }
        if self.offsets().is_empty() {
            return Err(PipelineError::Params("the offset list is empty".into()));
        }
        if !self.gap_spread_ratio.is_finite() {
            return Err(PipelineError::Params(format!("the gap scale's spread ratio {} must be a number", self.gap_spread_ratio)));
        }
        if !self.short_agreed_spread.is_finite() {
            return Err(PipelineError::Params(format!("the short still parts' spread ratio {} must be a number", self.short_agreed_spread)));
        }
        if self.gap_offsets.as_ref().is_some_and(|o| o.is_empty()) {
            return Err(PipelineError::Params("the gap scale's offset list is empty".into()));
        }
        if let Wrist::Weighted(w) = self.wrist {
            if !(0.0..=1.0).contains(&w) {
                return Err(PipelineError::Params(format!("wrist weight {w} is not in [0, 1]")));
            }
        }
        if let Some(f) = self.refine_radius {
            if !(f.is_finite() && f > 0.0) {
                return Err(PipelineError::Params(format!("border refinement radius factor {f} must be a positive number")));
            }
        }
        if let Some(v) = self.still_merge_mm_s {
            if !v.is_finite() {
                return Err(PipelineError::Params(format!("still merge speed {v} mm/s must be a number")));
            }
        }
        if self.still_merge_window_frames == Some(0) {
            return Err(PipelineError::Params("the still merge's window must be at least one frame".into()));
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

