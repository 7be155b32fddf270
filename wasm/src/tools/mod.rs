//! Benchmarks and fuzzing (docs/benchmarks.md), behind the `tools` cargo feature so the
//! library's default build is the core alone: the command line requires the feature, the
//! browser build (wasm/build-wasm.mjs) turns it on for its benchmark exports, and
//! `cargo test` turns it on through the crate's dev-dependency on itself.
//! [`mod@bench`] times the offline pipeline stage by stage, [`online_bench`] the live path
//! frame by frame, [`fuzz`] mutates every parser's input.
pub mod bench;
pub mod fuzz;
pub mod online_bench;
