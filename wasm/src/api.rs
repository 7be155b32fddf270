//! The only file that uses `wasm-bindgen`: a thin face over the pure core for the
//! browser's compute worker. Arrays cross as flat, copied typed arrays; every function
//! documents the layout and units of what it returns.
use wasm_bindgen::prelude::*;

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
