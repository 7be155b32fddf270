//! Live capture: glove bytes → records → calibrated angles → forward kinematics → online
//! segmentation, in one object so the browser side stays thin (it passes the chunks a Web
//! Serial reader returns and polls what to draw). The 3D view draws
//! [`LiveCapture::last_joint_positions_mm`], the same positions the features come from.
//!
//! Everything received is kept (raw values as `f32`, exact for counts up to 2²⁴; status and
//! device times), so a recording can be recalibrated and saved at any time — also after a
//! disconnect — as a GraspDB14 trial ([`LiveCapture::trial`]) with its raw sidecar
//! ([`LiveCapture::raw_sidecar_csv`]). The saved trial, segmented offline, gives the online
//! segments (tested), because the angles are rounded to the file's 5 decimals first.
use super::calibration::Calibration;
use super::simulate::{switch_of, trial_from_angles};
use super::{layout, Counters, Decoder, GloveError, GloveRecord, Protocol};
use crate::io::graspdb14::{ParseError, Trial, N_SENSORS};
use crate::kinematics::features::points_from_joints;
use crate::kinematics::hand_model::{HandModel, WristMode, FEATURE_JOINTS, N_JOINTS};
use crate::pipeline::online::OnlineSegmenter;
use crate::pipeline::{Params, PipelineError};

/// A live glove stream (module docs).
pub struct LiveCapture {
    protocol: Protocol,
    decoder: Box<dyn Decoder>,
    calibration: Calibration,
    model: HandModel,
    wrist: WristMode,
    online: OnlineSegmenter,
    n_channels: usize,
    raw: Vec<f32>,
    status: Vec<Option<u8>>,
    device_time_s: Vec<Option<f64>>,
    host_time_ms: Vec<f64>,
    joints: Vec<f64>,
    records: Vec<GloveRecord>,
}

impl LiveCapture {
    /// A capture of `protocol` calibrated by `calibration` (same protocol), forward
    /// kinematics by `model`, segmented online with `params`.
    pub fn new(protocol: Protocol, calibration: Calibration, model: HandModel, params: &Params) -> Result<LiveCapture, GloveError> {
        calibration.check()?;
        if calibration.protocol != protocol {
            return Err(GloveError(format!("the calibration is for {:?}, not {protocol:?}", calibration.protocol)));
        }
        let online = OnlineSegmenter::new(params).map_err(|e| GloveError(e.to_string()))?;
        let wrist = params.wrist.mode();
        Ok(LiveCapture {
            n_channels: layout::channel_names(&protocol).len(),
            decoder: protocol.decoder()?,
            protocol,
            calibration,
            model,
            wrist,
            online,
            raw: Vec::new(),
            status: Vec::new(),
            device_time_s: Vec::new(),
            host_time_ms: Vec::new(),
            joints: vec![0.0; N_JOINTS * 3],
            records: Vec::new(),
        })
    }

    /// Takes the next chunk of bytes, received at `host_time_ms` (the page's clock), and
    /// returns how many frames it completed. Each frame is calibrated, put through the
    /// hand model and pushed to the online segmentation.
    pub fn feed(&mut self, bytes: &[u8], host_time_ms: f64) -> Result<usize, PipelineError> {
        let mut records = std::mem::take(&mut self.records);
        records.clear();
        self.decoder.feed(bytes, &mut records);
        let n = records.len();
        let result = records.iter().try_for_each(|r| self.push_record(r, host_time_ms));
        self.records = records;
        result.map(|()| n)
    }

    fn push_record(&mut self, r: &GloveRecord, host_time_ms: f64) -> Result<(), PipelineError> {
        let angles = self.calibration.angles_rad(&r.columns);
        self.model.joint_positions_mm(&angles, self.wrist, &mut self.joints);
        let point = points_from_joints(&self.joints, N_JOINTS, &FEATURE_JOINTS, 0)?;
        self.online.push_point(&point)?;
        self.raw.extend(r.raw.iter().map(|&v| v as f32));
        self.status.push(r.status);
        self.device_time_s.push(r.device_time_s);
        self.host_time_ms.push(host_time_ms);
        Ok(())
    }

    /// Ends the stream (stop pressed, glove disconnected): unfinished bytes are counted and
    /// the online segmentation finishes, equal to the offline one.
    pub fn finish(&mut self) {
        self.decoder.finish();
        self.online.finish();
    }

    /// The protocol.
    pub fn protocol(&self) -> Protocol {
        self.protocol
    }

    /// Frames received.
    pub fn n_frames(&self) -> usize {
        self.host_time_ms.len()
    }

    /// The decoder's counters (good, bad, dropped records, discarded bytes).
    pub fn counters(&self) -> Counters {
        self.decoder.counters()
    }

    /// The online segmentation (segments, contours, delays).
    pub fn online(&self) -> &OnlineSegmenter {
        &self.online
    }

    /// Joint positions of the last frame, `N_JOINTS × 3` mm in the wrist frame (zeros
    /// before the first frame).
    pub fn last_joint_positions_mm(&self) -> &[f64] {
        &self.joints
    }

    /// Host receive times, ms, one per frame.
    pub fn host_time_ms(&self) -> &[f64] {
        &self.host_time_ms
    }

    /// The raw values of frame `i` in the device's order (empty outside the stream).
    pub fn raw_frame(&self, i: usize) -> Vec<f64> {
        let k = self.n_channels;
        self.raw.get(i * k..(i + 1) * k).map(|s| s.iter().map(|&v| f64::from(v)).collect()).unwrap_or_default()
    }

    /// Calibrated angles of frame `i` (rad, GraspDB14 order); `calibration` may differ from
    /// the live one (recalibration).
    pub fn angles_rad(&self, i: usize, calibration: &Calibration) -> [f64; N_SENSORS] {
        calibration.angles_rad(&layout::columns_of(&self.protocol, &self.raw_frame(i)))
    }

    fn record(&self, i: usize) -> GloveRecord {
        let raw = self.raw_frame(i);
        GloveRecord { device_time_s: self.device_time_s[i], status: self.status[i], columns: layout::columns_of(&self.protocol, &raw), raw }
    }

    /// Everything received so far as a GraspDB14 trial named `name`, calibrated with the
    /// live calibration; times from the device clock when every record has one, else
    /// `k / rate_hz`.
    pub fn trial(&self, name: &str, rate_hz: f64) -> Result<Trial, ParseError> {
        let mut angles = Vec::with_capacity(self.n_frames() * N_SENSORS);
        let mut switch = Vec::with_capacity(self.n_frames());
        for i in 0..self.n_frames() {
            let r = self.record(i);
            angles.extend_from_slice(&self.calibration.angles_rad(&r.columns));
            switch.push(switch_of(&r, &self.protocol));
        }
        let device: Option<Vec<f64>> = self.device_time_s.iter().copied().collect();
        trial_from_angles(name, angles, switch, device.as_deref(), rate_hz)
    }

    /// The raw sidecar CSV of everything received ([`super::simulate::raw_sidecar_csv`]).
    pub fn raw_sidecar_csv(&self) -> String {
        let records: Vec<GloveRecord> = (0..self.n_frames()).map(|i| self.record(i)).collect();
        super::simulate::raw_sidecar_csv(&records, &self.protocol)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::glove::simulate::trial_bytes;
    use crate::pipeline::segment_trial;

    #[test]
    fn a_stream_fed_in_pieces_is_kept_calibrated_and_segmented() {
        // A made-up trial: rest, fist, rest, on the default 8-bit grid.
        let p = Protocol::Cyber8 { sensors: 18, status_byte: true };
        let cal = Calibration::default_for(p);
        let targets = crate::glove::calibration::PoseTargets::graspdb14();
        let mut angles = Vec::new();
        let mut switch = Vec::new();
        for k in 0..300 {
            let s = match k {
                0..=79 => 0.0,
                80..=119 => (k - 80) as f64 / 40.0,
                120..=199 => 1.0,
                200..=239 => (240 - k) as f64 / 40.0,
                _ => 0.0,
            };
            let a: Vec<f64> = (0..N_SENSORS).map(|c| targets.flat_rad[c] + s * (targets.fist_rad[c] - targets.flat_rad[c])).collect();
            let raw = cal.raw_from_angles(&a);
            angles.extend_from_slice(&cal.angles_rad(&raw));
            switch.push(i32::from(k % 50 < 25));
        }
        let trial = trial_from_angles("live.txt", angles, switch, None, 60.0).unwrap();
        let bytes = trial_bytes(&trial, &p, &cal).unwrap();
        let mut live = LiveCapture::new(p, cal.clone(), HandModel::graspdb14_default(), &Params::default()).unwrap();
        let mut frames = 0;
        for (k, chunk) in bytes.chunks(37).enumerate() {
            frames += live.feed(chunk, k as f64 * 10.0).unwrap();
        }
        assert_eq!(frames, 300);
        let during = live.online().segments().len();
        live.finish();
        assert_eq!(live.counters(), Counters { good: 300, bad: 0, dropped: 0, discarded_bytes: 0 });
        let saved = live.trial("live.txt", 60.0).unwrap();
        assert_eq!(saved.angles_rad, trial.angles_rad);
        assert_eq!(saved.switch, trial.switch);
        let offline = segment_trial(&saved, &HandModel::graspdb14_default(), &Params::default().for_stream()).unwrap();
        assert_eq!(live.online().segments(), offline.segments());
        assert_eq!(offline.segments().len(), 3, "{:?}", offline.segments());
        assert!(during >= 2, "rest and fist reported while streaming");
        assert_eq!(live.angles_rad(5, &cal), *<&[f64; N_SENSORS]>::try_from(trial.frame(5)).unwrap());
        assert_eq!(live.raw_sidecar_csv().lines().count(), 301);
        assert_eq!(live.host_time_ms().len(), 300);
        let other = Protocol::Cyber16 { multiplier: 2 };
        assert!(LiveCapture::new(other, cal, HandModel::graspdb14_default(), &Params::default()).is_err());
    }
}
