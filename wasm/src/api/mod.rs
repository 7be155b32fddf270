//! The browser face: a thin skin over the pure core for the browser's compute worker, one
//! file per area as web/src/wasm/core.ts groups them (trial, segmentation, synthesis,
//! glove, analysis, clustering, bench; recordings from other formats). The only module that uses `wasm-bindgen`; compiled
//! for `wasm32` alone. Arrays cross as flat, copied typed arrays; every function documents
//! the layout and units of what it returns. Errors are `JsError`s whose message is the
//! reader's own `file:line: message`.
use crate::pipeline::Params;
use wasm_bindgen::prelude::*;

mod analysis;
mod bench;
mod clustering;
mod glove;
mod recording;
mod segmentation;
mod synthesis;
mod trial;

/// Installs the panic hook so a Rust panic shows its message in the console.
#[wasm_bindgen(start)]
pub fn start() {
    console_error_panic_hook::set_once();
}

/// The crate version, for the about box and for checking that the worker loaded.
#[wasm_bindgen]
pub fn version() -> String {
    env!("CARGO_PKG_VERSION").to_string()
}

/// Parses the segmentation parameters (JSON of `pipeline::Params`, every field optional,
/// e.g. `{"method":"paper","radius_const_mm":4.25,"offsets":[-6,-1,0,1,6]}`).
fn params_from_json(json: &str) -> Result<Params, JsError> {
    serde_json::from_str(json).map_err(|e| JsError::new(&format!("parameters: {e}")))
}
