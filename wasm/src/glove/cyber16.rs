//! CyberGlove III 16-bit stream (command `1S`; docs/gloves.md §1.3): 61 bytes per record —
//! 14 ASCII characters `HH:MM:SS:FF:nS` (FF = frame of a 30 Hz timecode, n = sub-index of
//! the frame-rate multiplier), 22 × uint16 big-endian (12-bit values, valid 1…4094; 0
//! marks a sensor error), then `CR LF NUL`. The 22 values are in the 22-sensor order
//! ([`super::layout::CYBER22_COLUMNS`]).
//!
//! Framing: a record is *framed* when its 14 characters match the timecode pattern
//! (digits, `:` at 2/5/8/11, `S` at 13) and bytes 58…60 are `0D 0A 00`; both together,
//! because the binary values may contain either alone. In sync, the decoder expects a
//! record at the next byte; a framed record whose content is invalid (a value 0 or above
//! 4094, an hour > 23, minute or second > 59, frame > 30) is one `bad` record and sync is
//! kept. When the expected record is not framed, sync is lost (one `bad` record) and the
//! decoder scans forward byte by byte for the next framed record; scanned bytes are
//! discarded. Bytes before the first framed record (the port opened mid-record) are
//! discarded without a bad count. At [`Decoder::finish`] the bytes of an unfinished record
//! are discarded, one bad record if the decoder was in sync.
//!
//! Time and drops: the record's tick is `((HH·60 + MM)·60 + SS)·30·M + FF·M + n` with the
//! multiplier M (`1m<M>`, frame rate 30·M Hz); consecutive records have consecutive ticks
//! whether FF and n count from 0 or 1. `device_time_s = tick / (30·M)`. A tick step of
//! d > 1 between good records counts d − 1 − (bad records in between) `dropped` records —
//! those that never arrived; a step ≤ 0 or above one minute is taken as a clock jump (set
//! clock, midnight), not as drops.
use super::layout::{cyber_columns, CYBER22_COLUMNS};
use super::{Counters, Decoder, GloveError, GloveRecord};
use crate::io::graspdb14::N_SENSORS;

/// Bytes per record.
pub const RECORD_LEN: usize = 61;
/// Length of the ASCII timecode.
pub const TIMECODE_LEN: usize = 14;
/// Values per record.
pub const N_VALUES: usize = 22;
/// Smallest valid value.
pub const MIN_VALUE: u16 = 1;
/// Largest valid value (12-bit; 4095 is not sent).
pub const MAX_VALUE: u16 = 4094;
/// The record terminator.
pub const TERMINATOR: [u8; 3] = [0x0D, 0x0A, 0x00];

/// True when byte `i` of a record may hold `b` as far as framing goes.
fn byte_fits(i: usize, b: u8) -> bool {
    match i {
        2 | 5 | 8 | 11 => b == b':',
        13 => b == b'S',
        0..=12 => b.is_ascii_digit(),
        58..=60 => b == TERMINATOR[i - 58],
        _ => true,
    }
}

/// True when `bytes` (at most one record) may begin a record.
fn prefix_framed(bytes: &[u8]) -> bool {
    bytes.iter().take(RECORD_LEN).enumerate().all(|(i, &b)| byte_fits(i, b))
}

fn digits(r: &[u8], at: usize) -> u32 {
    u32::from(r[at] - b'0') * 10 + u32::from(r[at + 1] - b'0')
}

/// The CyberGlove III stream decoder (module docs).
pub struct Cyber16Decoder {
    multiplier: u8,
    buf: Vec<u8>,
    synced: bool,
    prev_tick: Option<i64>,
    /// Bad records since the last good one (they are not counted as dropped).
    bad_since_good: u64,
    counters: Counters,
}

impl Cyber16Decoder {
    /// A decoder for frame-rate multiplier `multiplier` (30·M Hz).
    pub fn new(multiplier: u8) -> Cyber16Decoder {
        Cyber16Decoder { multiplier, buf: Vec::with_capacity(2 * RECORD_LEN), synced: false, prev_tick: None, bad_since_good: 0, counters: Counters::default() }
    }

    /// Decodes a framed record; `None` when its content is invalid.
    fn decode(&self, r: &[u8]) -> Option<(i64, Vec<f64>)> {
        let (hh, mm, ss, ff) = (digits(r, 0), digits(r, 3), digits(r, 6), digits(r, 9));
        let sub = u32::from(r[12] - b'0');
        if hh > 23 || mm > 59 || ss > 59 || ff > 30 {
            return None;
        }
        let mut raw = Vec::with_capacity(N_VALUES);
        for k in 0..N_VALUES {
            let v = u16::from_be_bytes([r[TIMECODE_LEN + 2 * k], r[TIMECODE_LEN + 2 * k + 1]]);
            if !(MIN_VALUE..=MAX_VALUE).contains(&v) {
                return None;
            }
            raw.push(f64::from(v));
        }
        let m = i64::from(self.multiplier);
        let secs = i64::from((hh * 60 + mm) * 60 + ss);
        Some(((secs * 30 + i64::from(ff)) * m + i64::from(sub), raw))
    }
}

impl Decoder for Cyber16Decoder {
    fn feed(&mut self, bytes: &[u8], out: &mut Vec<GloveRecord>) {
        self.buf.extend_from_slice(bytes);
        let mut pos = 0;
        while self.buf.len() - pos >= RECORD_LEN {
            let rec = &self.buf[pos..pos + RECORD_LEN];
            if prefix_framed(rec) {
                match self.decode(rec) {
                    Some((tick, raw)) => {
                        if let Some(prev) = self.prev_tick {
                            let d = tick - prev;
                            if d > 1 && d <= 60 * 30 * i64::from(self.multiplier) {
                                self.counters.dropped += ((d - 1) as u64).saturating_sub(self.bad_since_good);
                            }
                        }
                        self.prev_tick = Some(tick);
                        self.bad_since_good = 0;
                        let columns = cyber_columns(&raw, &CYBER22_COLUMNS);
                        let time = tick as f64 / (30.0 * f64::from(self.multiplier));
                        out.push(GloveRecord { device_time_s: Some(time), status: None, raw, columns });
                        self.counters.good += 1;
                    }
                    None => {
                        self.counters.bad += 1;
                        self.bad_since_good += 1;
                        self.counters.discarded_bytes += RECORD_LEN as u64;
                    }
                }
                self.synced = true;
                pos += RECORD_LEN;
            } else {
                if self.synced {
                    self.counters.bad += 1;
                    self.bad_since_good += 1;
                    self.synced = false;
                }
                let next = (pos + 1..self.buf.len()).find(|&q| prefix_framed(&self.buf[q..])).unwrap_or(self.buf.len());
                self.counters.discarded_bytes += (next - pos) as u64;
                pos = next;
            }
        }
        // Unsynced, bytes that cannot begin a record need not wait.
        if !self.synced {
            let next = (pos..self.buf.len()).find(|&q| prefix_framed(&self.buf[q..])).unwrap_or(self.buf.len());
            self.counters.discarded_bytes += (next - pos) as u64;
            pos = next;
        }
        self.buf.drain(..pos);
    }

    fn finish(&mut self) {
        if !self.buf.is_empty() {
            self.counters.discarded_bytes += self.buf.len() as u64;
            if self.synced {
                self.counters.bad += 1;
            }
            self.buf.clear();
        }
    }

    fn counters(&self) -> Counters {
        self.counters
    }
}

/// Appends record number `frame` of a stream started at midnight: timecode from the frame
/// index at 30·`multiplier` Hz (FF 1…30, n 0…M−1), the 22 device columns of `columns`
/// (counts, rounded, clamped to 1…4094), `CR LF NUL`.
pub fn encode(columns: &[f64; N_SENSORS], multiplier: u8, frame: u64, out: &mut Vec<u8>) -> Result<(), GloveError> {
    let m = u64::from(multiplier.max(1));
    let sub = frame % m;
    let f = frame / m;
    let ff = f % 30 + 1;
    let secs = f / 30;
    let (hh, mm, ss) = ((secs / 3600) % 24, (secs / 60) % 60, secs % 60);
    out.extend(format!("{hh:02}:{mm:02}:{ss:02}:{ff:02}:{sub}S").bytes());
    for &c in &CYBER22_COLUMNS {
        let v = columns[c];
        if !v.is_finite() {
            return Err(GloveError(format!("column {c} has no raw value ({v}) to encode")));
        }
        let v = v.round().clamp(f64::from(MIN_VALUE), f64::from(MAX_VALUE)) as u16;
        out.extend(v.to_be_bytes());
    }
    out.extend(TERMINATOR);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::super::test_util::{assert_split_invariant, decode_chunked};
    use super::super::Protocol;
    use super::*;

    const P: Protocol = Protocol::Cyber16 { multiplier: 2 };

    /// Value of sensor s in record k: spans the 12-bit range and hits bytes 0x0D, 0x0A, 0x00.
    fn value(k: usize, s: usize) -> f64 {
        (1 + (k * 977 + s * 181) % 4094) as f64
    }

    fn columns(k: usize) -> [f64; N_SENSORS] {
        let mut c = [f64::NAN; N_SENSORS];
        for (s, &col) in CYBER22_COLUMNS.iter().enumerate() {
            c[col] = value(k, s);
        }
        c
    }

    fn record(k: usize) -> Vec<u8> {
        let mut out = Vec::new();
        encode(&columns(k), 2, k as u64, &mut out).unwrap();
        out
    }

    fn stream(n: usize) -> Vec<u8> {
        (0..n).flat_map(record).collect()
    }

    fn check(r: &GloveRecord, k: usize) {
        assert_eq!(r.raw.len(), N_VALUES);
        for s in 0..N_VALUES {
            assert_eq!(r.raw[s], value(k, s), "record {k} sensor {s}");
        }
        assert_eq!(r.columns[22], value(k, 21));
        assert!(r.columns[7].is_nan());
        // Tick k + M at 60 Hz.
        assert_eq!(r.device_time_s, Some((k + 2) as f64 / 60.0));
    }

    #[test]
    fn records_decode_exactly() {
        let bytes = stream(100);
        assert_eq!(record(0).len(), RECORD_LEN);
        assert_eq!(&record(0)[..14], b"00:00:00:01:0S");
        assert_eq!(&record(61)[..14], b"00:00:01:01:1S");
        // The values contain terminator bytes and a whole fake terminator somewhere.
        assert!(bytes.iter().filter(|&&b| b == 0).count() > 150);
        let (r, c) = decode_chunked(&P, &bytes, bytes.len());
        assert_eq!(c, Counters { good: 100, bad: 0, dropped: 0, discarded_bytes: 0 });
        for (k, rec) in r.iter().enumerate() {
            check(rec, k);
        }
    }

    #[test]
    fn chunk_boundaries_do_not_matter() {
        let mut bytes = stream(3);
        bytes.extend(b"xx:");
        bytes.extend(&record(3)[..30]);
        bytes.extend(stream(6).split_off(4 * RECORD_LEN));
        assert_split_invariant(&P, &bytes);
    }

    #[test]
    fn shifted_streams_resync() {
        let bytes = stream(8);
        for shift in 1..RECORD_LEN {
            let (r, c) = decode_chunked(&P, &bytes[shift..], 5);
            assert_eq!(c, Counters { good: 7, bad: 0, dropped: 0, discarded_bytes: (RECORD_LEN - shift) as u64 }, "shift {shift}");
            for (i, rec) in r.iter().enumerate() {
                check(rec, i + 1);
            }
        }
    }

    #[test]
    fn corruption_truncation_garbage_and_drops() {
        let mut bytes = Vec::new();
        bytes.extend(record(0));
        // A flipped timecode byte: sync lost, found again at the next record.
        let mut r1 = record(1);
        r1[2] = b';';
        bytes.extend(&r1);
        bytes.extend(record(2));
        // A value of 0 (the glove's error mark): framed, bad, sync kept.
        let mut r3 = record(3);
        r3[20] = 0;
        r3[21] = 0;
        bytes.extend(&r3);
        // A record cut short on the wire, then garbage between records.
        bytes.extend(&record(4)[..40]);
        bytes.extend(b"\r\n\0garbage:12:");
        bytes.extend(record(5));
        // Records 6 and 7 lost: two drops.
        bytes.extend(record(8));
        // A truncated record at the end.
        bytes.extend(&record(9)[..50]);
        let (r, c) = decode_chunked(&P, &bytes, 7);
        let ks = [0, 2, 5, 8];
        assert_eq!(r.len(), ks.len());
        for (rec, &k) in r.iter().zip(&ks) {
            check(rec, k);
        }
        let discarded = RECORD_LEN + RECORD_LEN + 40 + 14 + 50;
        assert_eq!(c, Counters { good: 4, bad: 4, dropped: 2, discarded_bytes: discarded as u64 });
    }
}
