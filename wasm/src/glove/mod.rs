//! Data gloves (docs/gloves.md): byte-level framing of the glove protocols, their encoders (the
//! simulated glove), raw → angle calibration and the live capture that feeds the online
//! segmentation. Pure Rust: the Web Serial plumbing (port, baud rate, read loop, writing the
//! command bytes) stays in TypeScript and only passes byte chunks in.
//!
//! One interface for every protocol: [`Protocol::decoder`] gives a [`Decoder`] whose
//! `feed(&[u8])` takes chunks cut anywhere (one byte at a time included) and returns the
//! [`GloveRecord`]s completed by the chunk; it resynchronises after corrupted, shifted or
//! truncated records and counts them ([`Counters`]). [`Protocol::encode`] is the inverse
//! (records → bytes). Protocol facts: docs/gloves.md §1.3 (CyberGlove), §2.1
//! (OpenGloves).
//!
//! | protocol | record on the wire | modules |
//! |---|---|---|
//! | CyberGlove 8-bit stream (`S`) | `S`, 18 or 22 sensor bytes 1..254, optional status byte, NUL | [`cyber8`] |
//! | CyberGlove III 16-bit stream (`1S`) | 14-char timecode `HH:MM:SS:FF:nS`, 22 × u16 BE (1..4094), CR LF NUL | [`cyber16`] |
//! | OpenGloves ASCII | `A<v>B<v>…(AB)<v>…(AAA)<v>…\n` | [`opengloves`] |
//!
//! Every record keeps the raw values in the device's order and maps them into the 23
//! GraspDB14 columns ([`layout`]; NaN where the device has no sensor), so calibration,
//! files and the generator share one column order.
use crate::io::graspdb14::N_SENSORS;
use serde::{Deserialize, Serialize};
use std::fmt;

pub mod calibration;
pub mod cyber16;
pub mod cyber8;
pub mod import;
pub mod layout;
pub mod live;
pub mod opengloves;
pub mod simulate;

/// One decoded glove record.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct GloveRecord {
    /// Time stamp the device sent (s since midnight of the glove clock), when the protocol
    /// carries one (CyberGlove III timecode); `None` otherwise (the host stamps records).
    pub device_time_s: Option<f64>,
    /// Status bits: the CyberGlove status byte (bit 1 wrist switch, bit 2 light) when
    /// enabled; OpenGloves buttons H…O as bits 0…7. `None` when the record has none.
    pub status: Option<u8>,
    /// Raw values in the device's order (counts; see [`layout::channel_names`]). NaN for an
    /// OpenGloves channel absent from this record.
    pub raw: Vec<f64>,
    /// The raw values mapped into the 23 GraspDB14 columns (counts; [`layout`]); NaN for
    /// sensors the device lacks.
    pub columns: [f64; N_SENSORS],
}

/// What a decoder has seen so far.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Counters {
    /// Records decoded and returned.
    pub good: u64,
    /// Records that arrived but could not be decoded (corrupted, truncated, wrong length,
    /// out-of-range values); each module says exactly what counts.
    pub bad: u64,
    /// Records missing from the device's own sequence (CyberGlove III timecode gaps); 0 for
    /// protocols without a sequence (the host sees gaps in its own time stamps).
    pub dropped: u64,
    /// Bytes that belonged to no good record (bad records, noise, a partial first record).
    pub discarded_bytes: u64,
}

/// One delimiter-terminated piece of a byte stream, as the delimited framings read it
/// (CyberGlove 8-bit: NUL, OpenGloves: `\n`): its first `keep` bytes, its true length, and
/// whether a delimiter has been seen (the piece before the first one may be the tail of a
/// record the port opened into: never counted bad). The counting both framings share is in
/// [`Piece::reject`] and [`Piece::finish`].
pub(crate) struct Piece {
    /// The first bytes of the piece, at most `keep`.
    pub(crate) bytes: Vec<u8>,
    /// True length of the piece (delimiter excluded).
    pub(crate) len: usize,
    keep: usize,
    synced: bool,
}

impl Piece {
    /// An empty piece keeping at most `keep` bytes.
    pub(crate) fn new(keep: usize) -> Piece {
        Piece { bytes: Vec::with_capacity(keep), len: 0, keep, synced: false }
    }

    /// Feeds `bytes`; at every `delimiter` calls `end` with the finished piece, then starts
    /// the next one.
    pub(crate) fn feed(&mut self, bytes: &[u8], delimiter: u8, mut end: impl FnMut(&Piece)) {
        for &b in bytes {
            if b == delimiter {
                end(self);
                self.synced = true;
                self.bytes.clear();
                self.len = 0;
            } else {
                if self.bytes.len() < self.keep {
                    self.bytes.push(b);
                }
                self.len += 1;
            }
        }
    }

    /// Counts a finished piece that is no record: its bytes and delimiter are discarded, and
    /// it is one bad record when `counted` (it held something) and a delimiter came before it.
    pub(crate) fn reject(&self, counters: &mut Counters, counted: bool) {
        counters.discarded_bytes += self.len as u64 + 1;
        if self.synced && counted {
            counters.bad += 1;
        }
    }

    /// Ends the stream: unterminated bytes are discarded, one bad record after a delimiter.
    pub(crate) fn finish(&mut self, counters: &mut Counters) {
        if self.len > 0 {
            counters.discarded_bytes += self.len as u64;
            if self.synced {
                counters.bad += 1;
            }
        }
        self.bytes.clear();
        self.len = 0;
    }
}

/// A byte-level state machine for one protocol (module docs).
pub trait Decoder {
    /// Takes the next chunk of the byte stream (any length, cut anywhere) and appends the
    /// records it completes to `out`, in order.
    fn feed(&mut self, bytes: &[u8], out: &mut Vec<GloveRecord>);
    /// Ends the stream: bytes of an unfinished record are counted (bad, discarded).
    fn finish(&mut self);
    /// The counters so far.
    fn counters(&self) -> Counters;
}

/// A glove protocol and its settings.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum Protocol {
    /// CyberGlove I/II (and III in compatibility mode) 8-bit streaming, command `S`.
    Cyber8 {
        /// Sensors per record: 18 or 22.
        sensors: u8,
        /// The glove appends its status byte (command `U 1`).
        status_byte: bool,
    },
    /// CyberGlove III 16-bit stream, command `1S`.
    Cyber16 {
        /// Frame-rate multiplier (`1m<n>`, ×30 Hz): 2 for 60 Hz. Used to count dropped
        /// records from the timecode.
        multiplier: u8,
    },
    /// OpenGloves (LucidGloves) ASCII lines.
    OpenGloves {
        /// Largest analog value: 1023 (AVR firmware) or 4095 (ESP32).
        analog_max: u16,
    },
}

/// A protocol setting, encoder input or calibration that does not fit.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct GloveError(pub String);

impl fmt::Display for GloveError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "glove: {}", self.0)
    }
}

impl std::error::Error for GloveError {}

impl Protocol {
    /// The protocol for a command-line name: `cyber8` (18 sensors, no status byte — the
    /// GraspDB14 glove), `cyber8-22`, `cyber16` (×2 = 60 Hz), `opengloves` (1023).
    pub fn parse(name: &str) -> Option<Protocol> {
        match name {
            "cyber8" => Some(Protocol::Cyber8 { sensors: 18, status_byte: false }),
            "cyber8-22" => Some(Protocol::Cyber8 { sensors: 22, status_byte: false }),
            "cyber16" => Some(Protocol::Cyber16 { multiplier: 2 }),
            "opengloves" => Some(Protocol::OpenGloves { analog_max: 1023 }),
            _ => None,
        }
    }

    /// Checks the settings (18 or 22 sensors, multiplier 1…9, analog maximum ≥ 1).
    pub fn check(&self) -> Result<(), GloveError> {
        match *self {
            Protocol::Cyber8 { sensors, .. } if sensors != 18 && sensors != 22 => {
                Err(GloveError(format!("a CyberGlove sends 18 or 22 sensors, not {sensors}")))
            }
            Protocol::Cyber16 { multiplier } if !(1..=9).contains(&multiplier) => {
                Err(GloveError(format!("the CyberGlove III frame-rate multiplier is 1…9, not {multiplier}")))
            }
            Protocol::OpenGloves { analog_max: 0 } => Err(GloveError("the OpenGloves analog maximum must be at least 1".into())),
            _ => Ok(()),
        }
    }

    /// A decoder for this protocol (module docs).
    pub fn decoder(&self) -> Result<Box<dyn Decoder>, GloveError> {
        self.check()?;
        Ok(match *self {
            Protocol::Cyber8 { sensors, status_byte } => Box::new(cyber8::Cyber8Decoder::new(sensors == 22, status_byte)),
            Protocol::Cyber16 { multiplier } => Box::new(cyber16::Cyber16Decoder::new(multiplier)),
            Protocol::OpenGloves { analog_max } => Box::new(opengloves::OpenGlovesDecoder::new(analog_max)),
        })
    }

    /// Appends the bytes of one record: `columns` are raw counts in GraspDB14 order (only
    /// the device's columns are read; they are rounded and clamped to
    /// [`Protocol::count_range`]), `status` as in [`GloveRecord::status`], `frame` the
    /// record's index from the stream start (the CyberGlove III timecode counts it).
    pub fn encode(&self, columns: &[f64; N_SENSORS], status: Option<u8>, frame: u64, out: &mut Vec<u8>) -> Result<(), GloveError> {
        self.check()?;
        match *self {
            Protocol::Cyber8 { sensors, status_byte } => cyber8::encode(columns, sensors == 22, status_byte.then(|| status.unwrap_or(1)), out),
            Protocol::Cyber16 { multiplier } => cyber16::encode(columns, multiplier, frame, out),
            Protocol::OpenGloves { analog_max } => opengloves::encode(columns, status, analog_max, out),
        }
    }

    /// The valid raw counts `(lowest, highest)`: 1…254 (8-bit), 1…4094 (12-bit), 0…max
    /// (OpenGloves).
    pub fn count_range(&self) -> (f64, f64) {
        match *self {
            Protocol::Cyber8 { .. } => (cyber8::MIN_VALUE as f64, cyber8::MAX_VALUE as f64),
            Protocol::Cyber16 { .. } => (cyber16::MIN_VALUE as f64, cyber16::MAX_VALUE as f64),
            Protocol::OpenGloves { analog_max } => (0.0, analog_max as f64),
        }
    }

    /// The GraspDB14 columns this device measures itself (ascending).
    pub fn measured_columns(&self) -> Vec<usize> {
        match *self {
            Protocol::Cyber8 { sensors: 22, .. } | Protocol::Cyber16 { .. } => layout::CYBER22_COLUMNS.to_vec(),
            Protocol::Cyber8 { .. } => layout::CYBER18_COLUMNS.to_vec(),
            Protocol::OpenGloves { .. } => {
                let mut c: Vec<usize> = layout::OPENGLOVES_COLUMNS.iter().filter_map(|&c| c).collect();
                c.sort_unstable();
                c.dedup();
                c
            }
        }
    }

    /// Bytes the host sends to start streaming (see [`commands`]).
    pub fn start_command(&self) -> &'static [u8] {
        match self {
            Protocol::Cyber8 { .. } => commands::CYBER8_START,
            Protocol::Cyber16 { .. } => commands::CYBER16_START,
            Protocol::OpenGloves { .. } => commands::OPENGLOVES_START,
        }
    }

    /// Bytes the host sends to stop streaming (see [`commands`]).
    pub fn stop_command(&self) -> &'static [u8] {
        match self {
            Protocol::Cyber8 { .. } | Protocol::Cyber16 { .. } => commands::CYBERGLOVE_STOP,
            Protocol::OpenGloves { .. } => commands::OPENGLOVES_STOP,
        }
    }

    /// Default serial baud rate: 115200 for all three (docs/gloves.md §1.1, §2.1; a user setting).
    pub fn default_baud_rate(&self) -> u32 {
        115_200
    }
}

/// Command bytes the TypeScript side writes to the port (docs/gloves.md §1.2). The glove echoes
/// set commands, so flush the input before `START`.
pub mod commands {
    /// CyberGlove: start 8-bit streaming (`S`).
    pub const CYBER8_START: &[u8] = b"S";
    /// CyberGlove III: start the 16-bit stream (`1S`, with the NUL OpenAI's driver sends).
    pub const CYBER16_START: &[u8] = b"1S\0";
    /// CyberGlove: stop streaming (^C, 0x03).
    pub const CYBERGLOVE_STOP: &[u8] = &[0x03];
    /// CyberGlove: sample period for 60 Hz, `T` w1 w2 with period = w1·w2/115200 s
    /// (w1 = 1920, w2 = 1, big-endian words).
    pub const CYBERGLOVE_PERIOD_60HZ: &[u8] = &[b'T', 0x07, 0x80, 0x00, 0x01];
    /// CyberGlove: append the status byte to every record (`U` 1).
    pub const CYBERGLOVE_STATUS_ON: &[u8] = &[b'U', 1];
    /// CyberGlove III: frame-rate multiplier 2 (60 Hz, `1m2`).
    pub const CYBER16_60HZ: &[u8] = b"1m2";
    /// OpenGloves firmware streams from power-on: nothing to send.
    pub const OPENGLOVES_START: &[u8] = b"";
    /// OpenGloves has no stop command (close the port).
    pub const OPENGLOVES_STOP: &[u8] = b"";
}

/// Decodes a whole byte stream at once (tests, the command line): records and counters.
pub fn decode_all(protocol: &Protocol, bytes: &[u8]) -> Result<(Vec<GloveRecord>, Counters), GloveError> {
    let mut d = protocol.decoder()?;
    let mut out = Vec::new();
    d.feed(bytes, &mut out);
    d.finish();
    Ok((out, d.counters()))
}

#[cfg(test)]
pub(crate) mod test_util {
    use super::*;

    /// Feeds `bytes` to a fresh decoder in chunks of `chunk` bytes.
    pub fn decode_chunked(p: &Protocol, bytes: &[u8], chunk: usize) -> (Vec<GloveRecord>, Counters) {
        let mut d = p.decoder().unwrap();
        let mut out = Vec::new();
        for c in bytes.chunks(chunk.max(1)) {
            d.feed(c, &mut out);
        }
        d.finish();
        (out, d.counters())
    }

    /// Feeds `bytes` split once at `at`.
    pub fn decode_split(p: &Protocol, bytes: &[u8], at: usize) -> (Vec<GloveRecord>, Counters) {
        let mut d = p.decoder().unwrap();
        let mut out = Vec::new();
        d.feed(&bytes[..at], &mut out);
        d.feed(&bytes[at..], &mut out);
        d.finish();
        (out, d.counters())
    }

    /// Records equal, NaN == NaN.
    pub fn same_records(a: &[GloveRecord], b: &[GloveRecord]) -> bool {
        let eq = |x: &f64, y: &f64| x == y || (x.is_nan() && y.is_nan());
        a.len() == b.len()
            && a.iter().zip(b).all(|(r, s)| {
                r.device_time_s == s.device_time_s
                    && r.status == s.status
                    && r.raw.len() == s.raw.len()
                    && r.raw.iter().zip(&s.raw).all(|(x, y)| eq(x, y))
                    && r.columns.iter().zip(&s.columns).all(|(x, y)| eq(x, y))
            })
    }

    /// Every split point and every chunk size 1…7 give the same records and counters as
    /// one chunk.
    pub fn assert_split_invariant(p: &Protocol, bytes: &[u8]) {
        let (whole, wc) = decode_chunked(p, bytes, bytes.len());
        for at in 0..=bytes.len() {
            let (r, c) = decode_split(p, bytes, at);
            assert!(same_records(&r, &whole), "split at {at}");
            assert_eq!(c, wc, "split at {at}");
        }
        for chunk in 1..8 {
            let (r, c) = decode_chunked(p, bytes, chunk);
            assert!(same_records(&r, &whole), "chunk {chunk}");
            assert_eq!(c, wc, "chunk {chunk}");
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn protocols_parse_and_check() {
        assert_eq!(Protocol::parse("cyber8"), Some(Protocol::Cyber8 { sensors: 18, status_byte: false }));
        assert_eq!(Protocol::parse("cyber16"), Some(Protocol::Cyber16 { multiplier: 2 }));
        assert_eq!(Protocol::parse("x"), None);
        assert!(Protocol::Cyber8 { sensors: 20, status_byte: false }.decoder().is_err());
        assert!(Protocol::Cyber16 { multiplier: 0 }.check().is_err());
        assert!(Protocol::OpenGloves { analog_max: 0 }.check().is_err());
        assert_eq!(Protocol::parse("cyber8").unwrap().measured_columns().len(), 18);
        assert_eq!(Protocol::parse("cyber16").unwrap().measured_columns().len(), 22);
        assert_eq!(Protocol::parse("opengloves").unwrap().measured_columns(), vec![0, 1, 2, 3, 4, 5, 6, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19]);
        // Serde: tagged, kebab-case.
        let p: Protocol = serde_json::from_str(r#"{"kind":"cyber8","sensors":22,"status_byte":true}"#).unwrap();
        assert_eq!(p, Protocol::Cyber8 { sensors: 22, status_byte: true });
        assert_eq!(Protocol::parse("cyber8").unwrap().start_command(), b"S");
        assert_eq!(Protocol::parse("cyber16").unwrap().stop_command(), &[3]);
        // 60 Hz: 1920 · 1 / 115200 s.
        let c = commands::CYBERGLOVE_PERIOD_60HZ;
        let w1 = u16::from_be_bytes([c[1], c[2]]) as f64;
        let w2 = u16::from_be_bytes([c[3], c[4]]) as f64;
        assert!((w1 * w2 / 115_200.0 - 1.0 / 60.0).abs() < 1e-12);
    }
}
