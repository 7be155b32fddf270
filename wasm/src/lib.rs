//! handseg: automatic temporal segmentation and clustering of articulated hand motion,
//! after Stollenwerk, Vögele, Krüger, Hinkenjann and Klein, "Automatic Temporal
//! Segmentation of Articulated Hand Motion", ICCSA 2016.
//!
//! Data flows one way through the modules:
//! GraspDB14 bytes → [`graspdb14`] → [`hand_model`] → features → neighbours → SSSM →
//! segments → metrics. The core knows nothing of the browser; `api` (compiled for
//! `wasm32` only) is the single binding file, `bin/handseg.rs` the command line.
//!
//! Conventions: frame intervals are half-open `[start_frame, end_frame)` and 0-based
//! inside the crate; 1-based inclusive numbers appear only at the GraspDB14 file edge.
//! Lengths are millimetres, angles radians, rates hertz, and names say so.
#![warn(missing_docs)]

#[cfg(target_arch = "wasm32")]
pub mod api;

pub mod base;
pub mod baselines;
pub mod cluster;
pub mod evaluation;
pub mod glove;
pub mod io;
pub mod kinematics;
pub mod pipeline;
pub mod segmentation;
pub mod synth;
pub mod tools;
