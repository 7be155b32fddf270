//! The methods the pipeline runs (paper §4 and the baselines of paper Table 2), their
//! presets for the choices the paper leaves open, and the dispatch from a [`Method`] to
//! its implementation behind the one interface
//! ([`crate::segmentation::method::SegmentMethod`]).
use super::job::BaselineTrace;
use super::params::Params;
use crate::baselines::{speed::SpeedParams, voegele};
use crate::kinematics::features::DEFAULT_OFFSETS;
use crate::segmentation::method::{ContourMethod, MethodInput, Needs, SegmentMethod};
use crate::segmentation::segment::{OverlapRule, SegmentTrace};
use crate::segmentation::sssm::Monotone;
use crate::segmentation::still::SpeedFrame;
use serde::{Deserialize, Serialize};

/// A preset for the open choices of the paper's method (`paper`, `paper-nr`, `handseg`),
/// or one of the baselines it is compared with (`voegele`, `speed`; paper Table 2).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Method {
    /// The paper's method with the reprojection test (paper §4.3 "extended").
    Paper,
    /// The paper's method without reprojection ("nr", paper Table 2).
    PaperNr,
    /// Our default: the paper plus the improvements that beat it ([`HANDSEG_OFFSETS`],
    /// docs/method.md).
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

    /// The choices this method's preset makes for the [`Params`] fields left `None`. The
    /// baselines do not use the contour choices; they resolve as `paper`.
    pub fn preset(self) -> Preset {
        let paper = Preset {
            offsets: &DEFAULT_OFFSETS,
            reprojection: true,
            max_gap: 0,
            monotone: Monotone::RunningMax,
            overlap_rule: OverlapRule::Each,
            merge_neighbours_density: None,
            min_segment_frames: 0,
            border_candidates: false,
            refine_frames: 0,
            refine_radius: 1.0,
            keep_agreed_frames: 0,
            short_agreed_frames: 0,
            still_merge_mm_s: None,
            still_merge_frame: SpeedFrame::Forearm,
            still_merge_window_frames: STILL_MERGE_WINDOW_FRAMES,
            radius_adapt_gain: 0.0,
        };
        match self {
            Method::Paper | Method::Voegele | Method::Speed => paper,
            Method::PaperNr => Preset { reprojection: false, ..paper },
            Method::Handseg => Preset {
                offsets: &HANDSEG_OFFSETS,
                reprojection: true,
                max_gap: HANDSEG_MAX_GAP,
                monotone: HANDSEG_MONOTONE,
                overlap_rule: HANDSEG_OVERLAP_RULE,
                merge_neighbours_density: HANDSEG_MERGE_NEIGHBOURS,
                min_segment_frames: HANDSEG_MIN_SEGMENT_FRAMES,
                border_candidates: HANDSEG_BORDER_CANDIDATES,
                refine_frames: HANDSEG_REFINE_FRAMES,
                refine_radius: HANDSEG_REFINE_RADIUS,
                keep_agreed_frames: HANDSEG_KEEP_AGREED_FRAMES,
                short_agreed_frames: HANDSEG_SHORT_AGREED_FRAMES,
                still_merge_mm_s: HANDSEG_STILL_MERGE_MM_S,
                still_merge_frame: HANDSEG_STILL_MERGE_FRAME,
                still_merge_window_frames: STILL_MERGE_WINDOW_FRAMES,
                radius_adapt_gain: HANDSEG_RADIUS_ADAPT_GAIN,
            },
        }
    }
}

/// What a [`Method`] preset chooses for the open points of paper §4 (the [`Params`] fields
/// left `None`; docs/method.md lists the decisions).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Preset {
    /// Time-stacking offsets in frames (paper §4.1).
    pub offsets: &'static [i32],
    /// Reprojection test on or off (paper §4.3).
    pub reprojection: bool,
    /// Contour gap tolerance in cells (0 = strict).
    pub max_gap: usize,
    /// Contour monotonicity reading.
    pub monotone: Monotone,
    /// "More than half their widths" reading (paper §4.3).
    pub overlap_rule: OverlapRule,
    /// Neighbour merge threshold (`None`: off).
    pub merge_neighbours_density: Option<f64>,
    /// Minimum segment length in frames (0 = off).
    pub min_segment_frames: usize,
    /// The trial's borders as candidate ends.
    pub border_candidates: bool,
    /// Border refinement window in frames (0 = off).
    pub refine_frames: usize,
    /// Border refinement radius, a multiple of R·√15.
    pub refine_radius: f64,
    /// Least length of a refused pair's common part that is kept (0 = off).
    pub keep_agreed_frames: usize,
    /// Least length of a refused pair's shorter common part kept where nothing else was
    /// found and it is as still as the segments (0 = off).
    pub short_agreed_frames: usize,
    /// Still merge speed threshold, mm/s (`None`: off).
    pub still_merge_mm_s: Option<f64>,
    /// The frame the still merge measures the speed in.
    pub still_merge_frame: SpeedFrame,
    /// The still merge's window, frames at 60 Hz.
    pub still_merge_window_frames: usize,
    /// Gain of the radius adapted to the trial's still spread (0 = off; docs/method.md §4).
    pub radius_adapt_gain: f64,
}

/// The `handseg` preset (docs/method.md §8, beyond the paper): the paper's method
/// with a wider time stacking (outer offsets ±8 instead of ±6 frames at 60 Hz: each feature
/// vector spans 0.28 s, so a short wrist turn while an object is carried or a slow drift no
/// longer opens a square of its own), inner contours (tighter segment borders, which alone
/// show paper §7's splits), the neighbour merge at 0.8 (heals those splits), the trial's
/// borders as candidate ends (a short rest at a trial's edge is found as an inner one is)
/// and each border refined from the unstacked points over up to 10 frames at 0.4·R·√15
/// (the stacking moves a square's border inwards by up to its outer offset), and where
/// reprojection refuses a pair, the pair's common part of at least 20 frames kept (a held
/// posture that drifts is not lost), a shorter one of at least 10 where no segment was
/// found and it is as still as the segments (a grasp a moving hand breaks into short squares
/// is found in part), and R adapted to how still the trial's hand is (a calm
/// hand searched tighter, a restless one wider). Checked by leave-one-person-out selections over
/// generated and real people with every perturbation of the accuracy suite
/// (bench/accuracy/README.md; figures and the choice in docs/method.md §8).
pub const HANDSEG_OFFSETS: [i32; 5] = [-8, -1, 0, 1, 8];
const HANDSEG_MAX_GAP: usize = 0;
const HANDSEG_MONOTONE: Monotone = Monotone::Inner;
const HANDSEG_OVERLAP_RULE: OverlapRule = OverlapRule::Each;
const HANDSEG_MERGE_NEIGHBOURS: Option<f64> = Some(0.8);
const HANDSEG_MIN_SEGMENT_FRAMES: usize = 0;
const HANDSEG_BORDER_CANDIDATES: bool = true;
const HANDSEG_REFINE_FRAMES: usize = 10;
const HANDSEG_REFINE_RADIUS: f64 = 0.4;
const HANDSEG_KEEP_AGREED_FRAMES: usize = 20;
const HANDSEG_SHORT_AGREED_FRAMES: usize = 10;
const HANDSEG_STILL_MERGE_MM_S: Option<f64> = None;
const HANDSEG_STILL_MERGE_FRAME: SpeedFrame = SpeedFrame::Forearm;
/// R = 0.8 × the trial's still spread, within 0.9–1.75 × R (`crate::pipeline::radius`;
/// the floor and ceiling are [`Params`] defaults).
const HANDSEG_RADIUS_ADAPT_GAIN: f64 = 0.8;
/// The still merge's window W at 60 Hz for every preset (0.1 s: searched on either side
/// of the cut; smoothing over 7 frames; touching within 2 frames).
const STILL_MERGE_WINDOW_FRAMES: usize = 6;


/// A method's implementation, built from the parameters: the one place that maps a
/// [`Method`] to the file that implements it.
pub(crate) enum Implementation {
    /// The paper's method from the contours on (`paper`, `paper-nr`, `handseg`).
    Contours(ContourMethod),
    /// Vögele et al. ([`crate::baselines::voegele`]).
    Voegele(voegele::Resolved),
    /// The speed threshold ([`crate::baselines::speed`]).
    Speed(SpeedParams),
}

impl Implementation {
    /// The implementation of `params.method` with its parameters resolved.
    pub(crate) fn of(params: &Params) -> Implementation {
        match params.method {
            Method::Paper | Method::PaperNr | Method::Handseg => Implementation::Contours(ContourMethod { params: params.resolved().segment }),
            Method::Voegele => Implementation::Voegele(params.voegele.resolved()),
            Method::Speed => Implementation::Speed(SpeedParams { wrist: params.wrist.mode(), ..params.speed }),
        }
    }

    /// What the pipeline must build for it.
    pub(crate) fn needs(&self) -> Needs {
        match self {
            Implementation::Contours(m) => m.needs(),
            Implementation::Voegele(m) => m.needs(),
            Implementation::Speed(m) => m.needs(),
        }
    }

    /// Its segments as the pipeline's trace, plus a baseline's own trace.
    pub(crate) fn segment(&self, input: &MethodInput<'_>) -> (SegmentTrace, Option<BaselineTrace>) {
        match self {
            Implementation::Contours(m) => (m.segment(input).trace, None),
            Implementation::Voegele(m) => {
                let out = m.segment(input);
                (SegmentTrace { segments: out.segments, ..SegmentTrace::default() }, Some(BaselineTrace::Voegele(out.trace)))
            }
            Implementation::Speed(m) => {
                let out = m.segment(input);
                (SegmentTrace { segments: out.segments, ..SegmentTrace::default() }, Some(BaselineTrace::Speed { smoothed_mm_s: out.trace }))
            }
        }
    }
}
