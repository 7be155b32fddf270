//! Recordings other than GraspDB14 text for the browser (web/src/wasm/core.ts
//! `importRecording`, `inspectRecording`; docs/formats.md "Other recordings"): a MATLAB or
//! CSV/TSV file opened by the core's one importer (`glove::import`), each trial handed back
//! as GraspDB14 text with its labels as a GraspDB14 annotation, so the library stores and
//! opens it like any other trial.
use crate::glove::import::{import_recording_with, ninapro_calibration, ImportOptions};
use crate::io::graspdb14::{write_annotation, write_trial};
use crate::io::mat::{looks_like_mat, parse_mat};
use crate::io::recording::mat_layout::variables;
use crate::io::recording::ninapro::{is_ninapro, read_ninapro};
use crate::io::recording::table::parse_table;
use serde_json::json;
use wasm_bindgen::prelude::*;

fn options_from_json(json: &str) -> Result<ImportOptions, JsError> {
    if json.trim().is_empty() {
        return Ok(ImportOptions::default());
    }
    serde_json::from_str(json).map_err(|e| JsError::new(&format!("import options: {e}")))
}

/// Opens the recording `name` (its bytes) with `options_json` (`glove::import::ImportOptions`
/// as JSON, every field optional; empty = guess everything). `companion_name` and
/// `companion` are a second MAT file holding the times (empty name = none). Answers JSON
/// `{"trials":[{"name","format","formatLabel","detail","nFrames","rateHz","clockRestarts",
/// "trialText","annotationText"|null}],"calibration":{…}|null}`; errors are the reader's
/// `file: variable: problem` or `file:line: problem`.
#[wasm_bindgen]
pub fn import_recording(name: &str, bytes: &[u8], companion_name: &str, companion: &[u8], options_json: &str) -> Result<String, JsError> {
    let options = options_from_json(options_json)?;
    let companions: Vec<(&str, &[u8])> = if companion_name.is_empty() { Vec::new() } else { vec![(companion_name, companion)] };
    let import = import_recording_with(name, bytes, &companions, &options).map_err(|e| JsError::new(&e.to_string()))?;
    let trials: Vec<serde_json::Value> = import
        .trials
        .iter()
        .map(|t| {
            json!({
                "name": t.trial.name,
                "format": t.format,
                "formatLabel": t.format.label(),
                "detail": t.detail,
                "nFrames": t.trial.n_frames(),
                "rateHz": t.trial.rate_hz,
                "clockRestarts": t.clock_restarts,
                "trialText": write_trial(&t.trial),
                "annotationText": t.annotation.as_ref().map(write_annotation),
            })
        })
        .collect();
    Ok(json!({ "trials": trials, "calibration": import.calibration }).to_string())
}

/// What a picker needs to know of a recording before opening it: JSON
/// `{"kind":"mat","ninapro":bool,"variables":[{name,describe,data,time,cells,columns}],
/// "calibration":{…}|null}` (NinaPro's default calibration for this session) for a
/// MATLAB file, `{"kind":"table","header":[…],"signature":"…","automatic":bool,"tsv":bool}`
/// for CSV/TSV text. Errors are the reader's.
#[wasm_bindgen]
pub fn inspect_recording(name: &str, bytes: &[u8]) -> Result<String, JsError> {
    let err = |e: crate::io::graspdb14::ParseError| JsError::new(&e.to_string());
    if looks_like_mat(bytes) || name.to_ascii_lowercase().ends_with(".mat") {
        let file = parse_mat(name, bytes).map_err(err)?;
        let calibration = if is_ninapro(&file) {
            let session = read_ninapro(name, &file, None).map_err(err)?;
            Some(ninapro_calibration(&session.recording.values, &session.movement))
        } else {
            None
        };
        return Ok(json!({ "kind": "mat", "ninapro": is_ninapro(&file), "variables": variables(&file), "calibration": calibration }).to_string());
    }
    let text = std::str::from_utf8(bytes).map_err(|e| JsError::new(&format!("{name}: not text (byte {} is not UTF-8) and not a MAT file", e.valid_up_to())))?;
    let table = parse_table(name, text).map_err(err)?;
    Ok(json!({
        "kind": "table",
        "header": table.header,
        "signature": table.signature(),
        "automatic": table.automatic_mapping().is_some(),
        "tsv": table.tsv,
        "time": table.time_column().map(|(c, _)| table.header[c].clone()),
    })
    .to_string())
}
