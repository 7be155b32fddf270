//! Benchmarks and fuzzing.
pub mod bench;
pub mod fuzz;
pub mod online_bench;
