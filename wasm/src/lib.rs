//! handseg: automatic temporal segmentation and clustering of articulated hand motion,
//! after Stollenwerk, Vögele, Krüger, Hinkenjann and Klein, "Automatic Temporal
//! Segmentation of Articulated Hand Motion", ICCSA 2016 (docs/method.md,
//! docs/architecture.md).
//!
//! # The layers
//!
//! Each folder is a layer. The table lists them from the bottom up: a layer uses only
//! itself and the layers listed before it (the layers of one row are independent of each
//! other). `tests/layers.rs` fails, naming the file and the import, when a module uses a
//! layer listed after or beside its own.
//!
//! | layer | what it holds | paper |
//! |---|---|---|
//! | [`base`] | the small shared types: frame intervals, cuts and the overlap reading, the counting allocator | §6.2 |
//! | [`io`] | bytes ↔ records: GraspDB14 file names, trials and annotations, the annotation formats (`_annot.txt`, JSON, CSV, `.eaf`), one XML reader, MATLAB files and other recordings (NinaPro, CSV/TSV logs) | §3 |
//! | [`kinematics`] | the hand model (forward kinematics) and the feature points and their time stacking | §4.1 |
//! | [`segmentation`] | the paper's method: neighbour sets, the SSSM (banded or full), contours and segments, the SSSM image, and the one method interface every method implements | §4.2–4.3 |
//! | [`baselines`] | one file per baseline method behind that interface (Vögele et al., speed threshold) | Table 2 |
//! | [`pipeline`] | THE orchestration (trial → features → SSSM → segments), the method presets and their dispatch, online segmentation | §4 |
//! | [`evaluation`] | the measures, a trial scored against its annotation, the scoreboard, the parameter sweep, the SSSM view | §6.1–6.2 |
//! | [`cluster`], [`synth`] | the clustering of segments and trials; the generated database | §5, §6.3 |
//! | [`glove`] | data gloves: serial framings, calibration, live capture; the importer of recording files (raw counts → angles) | docs/gloves.md, docs/formats.md |
//! | `tools` | benchmarks and fuzzing, behind the `tools` feature (the command line and the browser build turn it on) | docs/benchmarks.md |
//! | `api` | the browser face (wasm-bindgen, compiled for `wasm32` only), one file per area | |
//!
//! Two thin faces stand on the same core: `api` for the browser's workers and
//! `src/bin/handseg/` for the command line (docs/cli.md), so they can never disagree.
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
#[cfg(feature = "tools")]
pub mod tools;
