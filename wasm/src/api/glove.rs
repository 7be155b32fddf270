//! Data gloves in the browser (web/src/wasm/core.ts and the live worker; docs/gloves.md):
//! the live capture with its online segmentation, the simulated glove and the calibration
//! helpers. Protocols and calibrations cross as JSON (serde of `glove::Protocol`, e.g.
//! `{"kind":"cyber8","sensors":18,"status_byte":true}`, and
//! `glove::calibration::Calibration`).
use super::params_from_json;
use crate::glove::calibration::{fit_two_pose, Calibration, PoseTargets};
use crate::glove::live::LiveCapture;
use crate::glove::simulate::trial_records;
use crate::glove::{commands, layout, Protocol};
use crate::io::graspdb14::{self, N_SENSORS};
use crate::kinematics::hand_model::HandModel;
use wasm_bindgen::prelude::*;

fn protocol_from_json(json: &str) -> Result<Protocol, JsError> {
    let p: Protocol = serde_json::from_str(json).map_err(|e| JsError::new(&format!("glove protocol: {e}")))?;
    p.check().map_err(|e| JsError::new(&e.to_string()))?;
    Ok(p)
}

/// The calibration in `json`, or the protocol's default when `json` is empty.
fn calibration_or_default(protocol: Protocol, json: &str) -> Result<Calibration, JsError> {
    if json.trim().is_empty() {
        return Ok(Calibration::default_for(protocol));
    }
    let cal = Calibration::from_json("calibration", json).map_err(|e| JsError::new(&e.to_string()))?;
    if cal.protocol != protocol {
        return Err(JsError::new(&format!("the calibration is for {:?}, not {protocol:?}", cal.protocol)));
    }
    cal.check().map_err(|e| JsError::new(&e.to_string()))?;
    Ok(cal)
}

/// What the TypeScript side needs to drive a glove of `protocol_json`, as JSON:
/// `{channels: [names in the device's order], measured_columns: [GraspDB14 columns],
/// start: [bytes], stop: [bytes], setup: [[bytes], …] (commands to send before start),
/// baud_rate, count_range: [lowest, highest]}`.
#[wasm_bindgen]
pub fn glove_protocol_info(protocol_json: &str) -> Result<String, JsError> {
    let p = protocol_from_json(protocol_json)?;
    let setup: Vec<&[u8]> = match p {
        Protocol::Cyber8 { status_byte, .. } => {
            let mut s = vec![commands::CYBERGLOVE_PERIOD_60HZ];
            if status_byte {
                s.push(commands::CYBERGLOVE_STATUS_ON);
            }
            s
        }
        Protocol::Cyber16 { .. } => vec![commands::CYBER16_60HZ],
        Protocol::OpenGloves { .. } => vec![],
    };
    Ok(serde_json::json!({
        "channels": layout::channel_names(&p),
        "measured_columns": p.measured_columns(),
        "start": p.start_command(),
        "stop": p.stop_command(),
        "setup": setup,
        "baud_rate": p.default_baud_rate(),
        "count_range": [p.count_range().0, p.count_range().1],
    })
    .to_string())
}

/// The default calibration of `protocol_json` (`Calibration::default_for`) as JSON, with
/// `glove` and `person` set.
#[wasm_bindgen]
pub fn default_calibration_json(protocol_json: &str, glove: &str, person: &str) -> Result<String, JsError> {
    let mut cal = Calibration::default_for(protocol_from_json(protocol_json)?);
    cal.glove = glove.to_string();
    cal.person = person.to_string();
    Ok(cal.to_json())
}

/// Checks a calibration JSON against `protocol_json` and returns it normalised; errors name
/// the problem.
#[wasm_bindgen]
pub fn check_calibration_json(protocol_json: &str, calibration_json: &str) -> Result<String, JsError> {
    Ok(calibration_or_default(protocol_from_json(protocol_json)?, calibration_json)?.to_json())
}

/// `calibration_json` with the lines of a two-point table CSV applied
/// (`Calibration::with_table_csv`: `sensor,raw_a,angle_a_rad,raw_b,angle_b_rad`); errors
/// name `table_name`, the line and the problem.
#[wasm_bindgen]
pub fn calibration_with_table(calibration_json: &str, table_name: &str, table_csv: &str) -> Result<String, JsError> {
    let cal = Calibration::from_json("calibration", calibration_json).map_err(|e| JsError::new(&e.to_string()))?;
    Ok(cal.with_table_csv(table_name, table_csv).map_err(|e| JsError::new(&e.to_string()))?.to_json())
}

/// The two-pose fit (`calibration::fit_two_pose`, the database's pose targets): `flat_raw`,
/// `fist_raw` mean raw counts in GraspDB14 column order (23 values, NaN where not measured),
/// `prior_json` the calibration whose gains the offset-only columns keep. Returns JSON
/// `{calibration, report: {kinds, warnings}}`.
#[wasm_bindgen]
pub fn fit_two_pose_json(prior_json: &str, flat_raw: Vec<f64>, fist_raw: Vec<f64>) -> Result<String, JsError> {
    let prior = Calibration::from_json("calibration", prior_json).map_err(|e| JsError::new(&e.to_string()))?;
    let col = |v: &[f64]| -> Result<[f64; N_SENSORS], JsError> {
        <[f64; N_SENSORS]>::try_from(v).map_err(|_| JsError::new(&format!("a pose needs {N_SENSORS} raw means, not {}", v.len())))
    };
    let (cal, report) = fit_two_pose(&col(&flat_raw)?, &col(&fist_raw)?, &PoseTargets::graspdb14(), &prior, 3.0)
        .map_err(|e| JsError::new(&e.to_string()))?;
    let cal: serde_json::Value = serde_json::from_str(&cal.to_json()).map_err(|e| JsError::new(&e.to_string()))?;
    Ok(serde_json::json!({ "calibration": cal, "report": report }).to_string())
}

/// The bytes a glove of `protocol_json` calibrated by `calibration_json` (empty: the
/// default) would send while the hand moves as the GraspDB14 trial `text` (the simulated
/// glove, `glove::simulate::trial_records`).
#[wasm_bindgen]
pub struct GloveBytes {
    bytes: Vec<u8>,
    ends: Vec<u32>,
    rate_hz: f64,
}

#[wasm_bindgen]
impl GloveBytes {
    /// Encodes trial `name` / `text`; errors name the file, line and problem.
    pub fn simulate(name: &str, text: &str, protocol_json: &str, calibration_json: &str) -> Result<GloveBytes, JsError> {
        let p = protocol_from_json(protocol_json)?;
        let cal = calibration_or_default(p, calibration_json)?;
        let trial = graspdb14::parse_trial(name, text).map_err(|e| JsError::new(&e.to_string()))?;
        let (bytes, ends) = trial_records(&trial, &p, &cal).map_err(|e| JsError::new(&e.to_string()))?;
        Ok(GloveBytes { bytes, ends: ends.iter().map(|&e| e as u32).collect(), rate_hz: trial.rate_hz })
    }

    /// The whole byte stream.
    pub fn bytes(&self) -> Vec<u8> {
        self.bytes.clone()
    }

    /// End offset (exclusive) of every record in [`GloveBytes::bytes`], one per frame.
    pub fn record_ends(&self) -> Vec<u32> {
        self.ends.clone()
    }

    /// The trial's sample rate (Hz): send one record per 1/rate s.
    pub fn rate_hz(&self) -> f64 {
        self.rate_hz
    }
}

/// A live glove stream (`glove::live::LiveCapture`): byte chunks in, calibrated frames,
/// joint positions, the online segmentation and the recording out. Free it when done.
#[wasm_bindgen]
pub struct LiveSession {
    capture: LiveCapture,
}

#[wasm_bindgen]
impl LiveSession {
    /// A session for `protocol_json`, calibrated by `calibration_json` (empty: the
    /// protocol's default), segmented online with `params_json` (`pipeline::Params`).
    #[wasm_bindgen(constructor)]
    pub fn new(protocol_json: &str, calibration_json: &str, params_json: &str) -> Result<LiveSession, JsError> {
        let p = protocol_from_json(protocol_json)?;
        let cal = calibration_or_default(p, calibration_json)?;
        let params = params_from_json(params_json)?;
        let capture = LiveCapture::new(p, cal, HandModel::graspdb14_default(), &params).map_err(|e| JsError::new(&e.to_string()))?;
        Ok(LiveSession { capture })
    }

    /// Takes the next chunk of bytes received at `host_time_ms`; returns the frames it
    /// completed.
    pub fn feed(&mut self, bytes: &[u8], host_time_ms: f64) -> Result<u32, JsError> {
        self.capture.feed(bytes, host_time_ms).map(|n| n as u32).map_err(|e| JsError::new(&e.to_string()))
    }

    /// Ends the stream: the online segmentation finishes (equal to the offline one).
    pub fn finish(&mut self) {
        self.capture.finish();
    }

    /// Frames received.
    pub fn n_frames(&self) -> u32 {
        self.capture.n_frames() as u32
    }

    /// Decoder counters `[good, bad, dropped, discarded_bytes]` (records, records, records,
    /// bytes).
    pub fn counters(&self) -> Vec<f64> {
        let c = self.capture.counters();
        vec![c.good as f64, c.bad as f64, c.dropped as f64, c.discarded_bytes as f64]
    }

    /// Joint positions of the last frame, `N_JOINTS × 3`, mm, wrist frame.
    pub fn joint_positions_mm(&self) -> Vec<f32> {
        self.capture.last_joint_positions_mm().iter().map(|&v| v as f32).collect()
    }

    /// Final segments (never change), flat `[start, end)` frame pairs, 0-based.
    pub fn final_segments(&self) -> Vec<u32> {
        self.capture.online().final_segments().iter().flat_map(|s| [s.start_frame as u32, s.end_frame as u32]).collect()
    }

    /// Pending segments after the final ones (may still change), flat `[start, end)` pairs.
    pub fn pending_segments(&self) -> Vec<u32> {
        self.capture.online().pending_segments().iter().flat_map(|s| [s.start_frame as u32, s.end_frame as u32]).collect()
    }

    /// Delay of every final segment reported while streaming: frames from its end until it
    /// was reported.
    pub fn delays_frames(&self) -> Vec<u32> {
        self.capture.online().delays_frames().iter().map(|&d| d as u32).collect()
    }

    /// Changes whenever the segments change.
    pub fn revision(&self) -> f64 {
        self.capture.online().revision() as f64
    }

    /// A picture of the SSSM so far (`OnlineSegmenter::mask`): `[size, size·size values]`
    /// row-major, 1 populated, 0 empty, 2 not final yet; `size` ≤ `max_size` and ≤ frames.
    pub fn sssm_mask(&self, max_size: u32) -> Vec<u8> {
        let (size, mask) = self.capture.online().mask(max_size.min(1024) as usize);
        let mut out = Vec::with_capacity(mask.len() + 4);
        out.extend_from_slice(&(size as u32).to_le_bytes());
        out.extend(mask);
        out
    }

    /// Mean raw counts of frames `[from, to)` in GraspDB14 column order (23 values, NaN
    /// where the device has no sensor): the calibration wizard's poses.
    pub fn raw_means(&self, from: u32, to: u32) -> Vec<f64> {
        let (from, to) = (from as usize, (to as usize).min(self.capture.n_frames()));
        let mut sum = [0.0; N_SENSORS];
        let protocol = self.capture.protocol();
        for i in from..to {
            let cols = layout::columns_of(&protocol, &self.capture.raw_frame(i));
            for (s, v) in sum.iter_mut().zip(cols) {
                *s += v;
            }
        }
        let k = to.saturating_sub(from).max(1) as f64;
        sum.iter().map(|s| if to > from { s / k } else { f64::NAN }).collect()
    }

    /// Everything received as GraspDB14 trial text named `name` (times `k / rate_hz`
    /// unless the device stamps records).
    pub fn trial_text(&self, name: &str, rate_hz: f64) -> Result<String, JsError> {
        self.capture.trial(name, rate_hz).map(|t| graspdb14::write_trial(&t)).map_err(|e| JsError::new(&e.to_string()))
    }

    /// The raw sidecar CSV of everything received (`frame,device_time_s,status,<channels>`).
    pub fn raw_sidecar_csv(&self) -> String {
        self.capture.raw_sidecar_csv()
    }
}
