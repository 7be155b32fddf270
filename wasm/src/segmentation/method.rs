//! The one small interface every segmentation method implements: "segment this trial's
//! features with these parameters → intervals". The pipeline (`crate::pipeline`) builds
//! what a method [`Needs`] — the per-frame 15-D points (paper §4.1), the SSSM from full
//! neighbour lists or banded (paper §4.2), its contours — and hands it over as a
//! [`MethodInput`]; the method returns its segments and whatever it computed on the way.
//!
//! The paper's method ([`ContourMethod`], paper §4.2–4.3) implements it here; the baselines
//! (`crate::baselines`) each in their own file, so a new method is one new file plus its
//! arm in the pipeline's dispatch (`crate::pipeline::Method`).
use crate::base::interval::Interval;
use crate::segmentation::segment::{self, FramePoints, SegmentParams, SegmentTrace};
use crate::segmentation::sssm::{Contours, Sssm};
use std::collections::HashMap;

/// What a method reads, so the pipeline builds only that.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Needs {
    /// The SSSM's contours (paper §4.2), from full lists or banded, whichever the
    /// parameters ask for.
    Contours,
    /// Full neighbour lists (kd-tree or brute force), whatever search the parameters ask
    /// for; no contours.
    FullLists,
    /// The per-frame 15-D points and their sample rate only: no neighbour search.
    Points,
}

/// What the pipeline hands a method.
pub struct MethodInput<'a> {
    /// Per-frame 15-D points, frame-major `n_frames × 15`, mm, relative to the wrist
    /// (paper §4.1). Filled for [`Needs::Points`] and for a [`ContourMethod`] that refines
    /// its borders ([`crate::segmentation::refine`]) or merges where the hand is still
    /// ([`crate::segmentation::still`]); empty otherwise.
    pub points_mm: &'a [f64],
    /// Sample rate of the points, Hz.
    pub rate_hz: f64,
    /// The SSSM: full lists for [`Needs::FullLists`]; for [`Needs::Points`] a banded stand-in
    /// that holds the points and computes nothing unless asked (the views draw it).
    pub sssm: &'a Sssm,
    /// Monotone contours per row for [`Needs::Contours`]; empty otherwise.
    pub contours: &'a Contours,
}

/// What a method returns: its segments and its trace.
pub struct MethodOutput<T> {
    /// The segments (rests and grasps): sorted, disjoint, half-open.
    pub segments: Vec<Interval>,
    /// What the method computed besides its segments, for the views.
    pub trace: T,
}

/// A segmentation method: the paper's or a baseline.
pub trait SegmentMethod {
    /// What the method computes besides its segments (shown by the views).
    type Trace;
    /// What the pipeline must build before [`SegmentMethod::segment`].
    fn needs(&self) -> Needs;
    /// Segments the input the pipeline built for [`SegmentMethod::needs`].
    fn segment(&self, input: &MethodInput<'_>) -> MethodOutput<Self::Trace>;
}

/// The paper's method from the contours on (paper §4.2–4.3): candidates, merges and the
/// reprojection test on the SSSM's squares, with the given contour-to-segment parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContourMethod {
    /// Ignoreband, overlap rule, reprojection and merge choices.
    pub params: SegmentParams,
}

impl SegmentMethod for ContourMethod {
    /// Candidates, merged lists and final segments.
    type Trace = SegmentTrace;

    fn needs(&self) -> Needs {
        Needs::Contours
    }

    fn segment(&self, input: &MethodInput<'_>) -> MethodOutput<SegmentTrace> {
        // Merges ask for the same squares again; count each once.
        let mut memo: HashMap<(Interval, u64), bool> = HashMap::new();
        let points = (!input.points_mm.is_empty()).then_some(FramePoints { points_mm: input.points_mm, rate_hz: input.rate_hz });
        let trace = segment_contours_with_points(input.sssm, input.contours, &self.params, &mut memo, points);
        MethodOutput { segments: trace.segments.clone(), trace }
    }
}

/// The paper's segment stage on `contours` of `sssm` with `p`. `memo` caches the
/// populated-square tests (keyed by square and threshold), valid for this SSSM only: the
/// parameter sweep (paper §6.1) shares it across ignorebands and reprojection.
pub fn segment_contours(sssm: &Sssm, contours: &Contours, p: &SegmentParams, memo: &mut HashMap<(Interval, u64), bool>) -> SegmentTrace {
    segment_contours_with_points(sssm, contours, p, memo, None)
}

/// [`segment_contours`] with the per-frame 15-D points for the border refinement
/// ([`crate::segmentation::refine`]) and the still merge ([`crate::segmentation::still`]).
pub fn segment_contours_with_points(
    sssm: &Sssm,
    contours: &Contours,
    p: &SegmentParams,
    memo: &mut HashMap<(Interval, u64), bool>,
    points: Option<FramePoints<'_>>,
) -> SegmentTrace {
    let mut populated = |iv: Interval, t: f64| *memo.entry((iv, t.to_bits())).or_insert_with(|| sssm.square_at_least(iv, t));
    segment::segment_with_points(&contours.start, &contours.end, &mut populated, p, points)
}
