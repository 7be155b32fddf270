//! The heap counters and test hooks of the browser build (web/src/wasm/core.ts `coreHeap`,
//! `debugHook`), and the benchmark under WASM (scripts/bench*.mjs, docs/benchmarks.md):
//! the same `tools::bench::bench_run` the native `handseg bench` times, with
//! `performance.now()` as the clock and the heap counted by [`crate::base::heap`], as the
//! native binary counts it.
use crate::base::heap::{self, CountingAlloc};
#[cfg(feature = "tools")]
use super::params_from_json;
#[cfg(feature = "tools")]
use crate::{
    io::graspdb14,
    kinematics::hand_model::HandModel,
    pipeline::Search,
    tools::{bench::{bench_run, long_trial_angles}, online_bench::bench_online},
};
use wasm_bindgen::prelude::*;

#[cfg(feature = "tools")]
#[wasm_bindgen]
extern "C" {
    #[wasm_bindgen(js_namespace = performance, js_name = now)]
    fn performance_now() -> f64;
}

/// The WASM heap, counted (the same allocator the command line installs).
#[global_allocator]
static GLOBAL: CountingAlloc = CountingAlloc;

/// Heap bytes of the WASM core: `[live, peak since the last reset]`.
#[wasm_bindgen]
pub fn heap_bytes() -> Vec<f64> {
    vec![heap::live_bytes() as f64, heap::peak_bytes() as f64]
}

/// Resets the heap high-water mark of [`heap_bytes`] to the bytes live now.
#[wasm_bindgen]
pub fn heap_reset_peak() {
    heap::reset_peak();
}

/// Test hook for the out-of-memory handling (the end-to-end fault tests): reserves `chunk_mib` MiB
/// blocks, at most `max_chunks`, without touching them (so no RAM is used). When the linear
/// memory cannot grow any more the allocator fails and the instance aborts (`unreachable`),
/// exactly as a real out-of-memory would; when the cap comes first the blocks are freed and
/// the MiB reserved returned. `chunk_mib` is capped at 1024 (one allocation ≤ `isize::MAX`).
/// Only with the `debug-hooks` feature (on in the browser build, wasm/build-wasm.mjs).
#[cfg(feature = "debug-hooks")]
#[wasm_bindgen]
pub fn debug_exhaust_memory(chunk_mib: u32, max_chunks: u32) -> u32 {
    let chunk_mib = chunk_mib.clamp(1, 1024);
    let mut held: Vec<Vec<u8>> = Vec::new();
    for _ in 0..max_chunks {
        held.push(Vec::with_capacity(chunk_mib as usize * 1024 * 1024 - 1));
        std::hint::black_box(&held);
    }
    held.len() as u32 * chunk_mib
}

/// A long trial for the benchmark: the given GraspDB14 trial texts concatenated in turn to
/// `n_frames` frames (`tools::bench::long_trial_angles`). Only with the `tools` feature
/// (on in the browser build, wasm/build-wasm.mjs).
#[cfg(feature = "tools")]
#[wasm_bindgen]
pub struct BenchTrial {
    angles_rad: Vec<f64>,
}

#[cfg(feature = "tools")]
#[wasm_bindgen]
impl BenchTrial {
    /// Parses `texts` (one per name in `names`) and builds the `n_frames`-frame trial.
    pub fn build(names: Vec<String>, texts: Vec<String>, n_frames: u32) -> Result<BenchTrial, JsError> {
        let trials = names
            .iter()
            .zip(&texts)
            .map(|(n, t)| graspdb14::parse_trial(n, t).map_err(|e| JsError::new(&e.to_string())))
            .collect::<Result<Vec<_>, _>>()?;
        let sources: Vec<&[f64]> = trials.iter().map(|t| t.angles_rad.as_slice()).collect();
        Ok(BenchTrial { angles_rad: long_trial_angles(&sources, n_frames as usize) })
    }

    /// Runs the pipeline once with `search` (`band`, `kd-tree`, `brute-force`) and
    /// `params_json`; returns the JSON of `tools::bench::BenchRow` plus `peak_bytes` (heap
    /// high-water mark during the run above what was live before, bytes).
    pub fn run(&self, search: &str, params_json: &str) -> Result<String, JsError> {
        let params = params_from_json(params_json)?;
        let search: Search = serde_json::from_value(serde_json::Value::String(search.into()))
            .map_err(|_| JsError::new(&format!("unknown search '{search}'")))?;
        let base = heap::live_bytes();
        heap::reset_peak();
        let mut now = performance_now;
        let row = bench_run(&self.angles_rad, &HandModel::graspdb14_default(), &params, search, &mut now)
            .map_err(|e| JsError::new(&e.to_string()))?;
        let peak = heap::peak_bytes().saturating_sub(base);
        let mut v = serde_json::to_value(&row).map_err(|e| JsError::new(&e.to_string()))?;
        v["peak_bytes"] = serde_json::json!(peak);
        Ok(v.to_string())
    }

    /// The online benchmark (`tools::online_bench::bench_online`): this trial
    /// streamed frame by frame through forward kinematics, the point and the online update,
    /// each frame timed with `performance.now()`. Returns the JSON of
    /// `tools::online_bench::OnlineBenchReport` plus `heap_live_bytes` (WASM heap in use at the end
    /// of every minute of stream, bytes, one per minute).
    pub fn run_online(&self, params_json: &str, frames_per_minute: u32) -> Result<String, JsError> {
        let params = params_from_json(params_json)?;
        let mut now = performance_now;
        let mut live = Vec::new();
        let mut on_minute = |_: usize| live.push(heap::live_bytes());
        let report = bench_online(&self.angles_rad, &HandModel::graspdb14_default(), &params, frames_per_minute as usize, &mut now, &mut on_minute)
            .map_err(|e| JsError::new(&e.to_string()))?;
        let mut v = serde_json::to_value(&report).map_err(|e| JsError::new(&e.to_string()))?;
        v["heap_live_bytes"] = serde_json::json!(live);
        Ok(v.to_string())
    }
}
