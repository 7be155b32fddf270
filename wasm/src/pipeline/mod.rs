//! THE orchestration of paper §4 that the command line and the browser (`api`) both call,
//! so they can never disagree:
//! trial → joint positions → 15-D points → stacked features → neighbour sets → SSSM →
//! contours → segments. Scoring against an annotation (paper §6.2) is the layer above
//! (`crate::evaluation`), which calls this one.
//!
//! Every [`Method`] goes through it on the same 15-D points: the paper's presets on the
//! SSSM contours ([`crate::segmentation`]), `voegele` ([`crate::baselines::voegele`]) on
//! the same neighbour sets as full lists, `speed` ([`crate::baselines::speed`]) on the
//! points' speed alone — each behind the one interface
//! [`crate::segmentation::method::SegmentMethod`], dispatched in `method.rs`.
//!
//! [`SegmentationJob`] runs it in steps (`step(max_rows)` returns [`Progress`]) so a worker
//! can post progress and stay cancellable; [`segment_points`] and [`segment_trial`] run
//! it at once. [`Params`] (serde, every field defaulted) holds every choice; [`Method`]
//! picks a preset ([`Method::preset`]) for the choices the paper leaves open, and any field
//! can override it; [`presets`] publishes the presets and defaults as one JSON document.
//! [`online`] is the same segmentation frame by frame (a live glove).
pub mod gaps;
mod job;
mod method;
pub mod online;
mod params;
pub mod presets;
pub mod radius;
pub mod rate;
#[cfg(test)]
mod tests;

pub use job::{segment_points, segment_points_at, segment_trial, trial_points_mm, BaselineTrace, Progress, Segmentation, SegmentationJob, Stage, NOMINAL_RATE_HZ};
pub use method::{Method, Preset, HANDSEG_OFFSETS};
pub use params::{Params, PipelineError, Resolved, Search, Wrist};
