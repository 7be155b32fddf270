//! CyberGlove 8-bit streaming (command `S`; docs/gloves.md §1.3, followed exactly): each record
//! is `0x53` (`S`), n sensor bytes (n = 18 or 22, values 1…254, never 0), an optional
//! status byte (command `U 1`), then `0x00`. Because no sensor byte is 0, NUL is an
//! unambiguous terminator: the decoder splits the stream on NUL and accepts a piece only if
//! it starts with `S` and has exactly 1 + n (+1) bytes. It never resynchronises on a 0x53
//! byte (83 is a legal sensor value).
//!
//! Counting (exact, tested):
//! - a valid piece is a `good` record; its bytes and NUL are not discarded;
//! - any other non-empty piece after the first NUL is one `bad` record (wrong length,
//!   first byte not `S`, a sensor byte 255; a NUL inside a record splits it into two bad
//!   pieces; a command reply between records also counts here — flush before streaming);
//! - the piece before the first NUL (the port opened mid-record) is discarded without
//!   counting it bad, unless it is a valid record;
//! - an empty piece (two NULs in a row) only discards its NUL;
//! - at [`Decoder::finish`], unterminated bytes after a NUL are one bad record.
//!
//! `discarded_bytes` counts every byte (NULs included) outside good records. The stream has
//! no sequence number, so `dropped` stays 0. A status byte of 0 cannot be sent (it would
//! end the record); the encoder refuses it.
use super::layout::{cyber_columns, CYBER18_COLUMNS, CYBER22_COLUMNS};
use super::{Counters, Decoder, GloveError, GloveRecord, Piece};
use crate::io::graspdb14::N_SENSORS;

/// Smallest valid sensor byte.
pub const MIN_VALUE: u8 = 1;
/// Largest valid sensor byte.
pub const MAX_VALUE: u8 = 254;
/// First byte of a streamed record.
pub const RECORD_START: u8 = b'S';

/// The 8-bit stream decoder (module docs).
pub struct Cyber8Decoder {
    columns: &'static [usize],
    status_byte: bool,
    /// The current piece, kept up to one record length.
    piece: Piece,
    counters: Counters,
}

impl Cyber8Decoder {
    /// A decoder for 22 (`wide`) or 18 sensors, with or without the status byte.
    pub fn new(wide: bool, status_byte: bool) -> Cyber8Decoder {
        let columns: &'static [usize] = if wide { &CYBER22_COLUMNS } else { &CYBER18_COLUMNS };
        // A record before its NUL: `S`, the sensor bytes, the status byte when enabled.
        let record_len = 1 + columns.len() + usize::from(status_byte);
        Cyber8Decoder { columns, status_byte, piece: Piece::new(record_len), counters: Counters::default() }
    }
}

/// Decodes a finished piece into `out`, or counts it (module docs).
fn end_piece(p: &Piece, columns: &'static [usize], status_byte: bool, counters: &mut Counters, out: &mut Vec<GloveRecord>) {
    let n = columns.len();
    let sensors = p.bytes.get(1..1 + n).filter(|_| p.len == 1 + n + usize::from(status_byte) && p.bytes.first() == Some(&RECORD_START));
    match sensors {
        Some(s) if s.iter().all(|&b| b <= MAX_VALUE) => {
            let raw: Vec<f64> = s.iter().map(|&b| f64::from(b)).collect();
            let columns = cyber_columns(&raw, columns);
            let status = if status_byte { p.bytes.get(1 + n).copied() } else { None };
            out.push(GloveRecord { device_time_s: None, status, raw, columns });
            counters.good += 1;
        }
        _ => p.reject(counters, p.len > 0),
    }
}

impl Decoder for Cyber8Decoder {
    fn feed(&mut self, bytes: &[u8], out: &mut Vec<GloveRecord>) {
        let (columns, status_byte, counters) = (self.columns, self.status_byte, &mut self.counters);
        self.piece.feed(bytes, 0, |p| end_piece(p, columns, status_byte, counters, out));
    }

    fn finish(&mut self) {
        self.piece.finish(&mut self.counters);
    }

    fn counters(&self) -> Counters {
        self.counters
    }
}

/// Appends one record: `S`, the device's columns of `columns` (counts, rounded, clamped to
/// 1…254), the status byte when given, NUL.
pub fn encode(columns: &[f64; N_SENSORS], wide: bool, status: Option<u8>, out: &mut Vec<u8>) -> Result<(), GloveError> {
    let cols: &[usize] = if wide { &CYBER22_COLUMNS } else { &CYBER18_COLUMNS };
    out.push(RECORD_START);
    for &c in cols {
        let v = columns[c];
        if !v.is_finite() {
            return Err(GloveError(format!("column {c} has no raw value ({v}) to encode")));
        }
        out.push(v.round().clamp(f64::from(MIN_VALUE), f64::from(MAX_VALUE)) as u8);
    }
    if let Some(s) = status {
        if s == 0 {
            return Err(GloveError("a status byte of 0 would end the record early".into()));
        }
        out.push(s);
    }
    out.push(0);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::super::test_util::{assert_split_invariant, decode_chunked};
    use super::super::Protocol;
    use super::*;

    const P18: Protocol = Protocol::Cyber8 { sensors: 18, status_byte: false };
    const P22S: Protocol = Protocol::Cyber8 { sensors: 22, status_byte: true };

    /// Record k of a fixture: sensor s holds 1 + (7k + 13s) mod 254 (83 = 'S' occurs).
    fn value(k: usize, s: usize) -> u8 {
        (1 + (7 * k + 13 * s) % 254) as u8
    }

    fn record(k: usize, n: usize, status: Option<u8>) -> Vec<u8> {
        let mut r = vec![b'S'];
        r.extend((0..n).map(|s| value(k, s)));
        r.extend(status);
        r.push(0);
        r
    }

    fn stream(records: usize, n: usize, status: bool) -> Vec<u8> {
        (0..records).flat_map(|k| record(k, n, status.then_some(2 + k as u8 % 3))).collect()
    }

    fn check_values(recs: &[GloveRecord], first_k: usize, n: usize) {
        let cols: &[usize] = if n == 22 { &CYBER22_COLUMNS } else { &CYBER18_COLUMNS };
        for (i, r) in recs.iter().enumerate() {
            let k = first_k + i;
            assert_eq!(r.raw.len(), n);
            for s in 0..n {
                assert_eq!(r.raw[s], value(k, s) as f64, "record {k} sensor {s}");
                assert_eq!(r.columns[cols[s]], value(k, s) as f64);
            }
        }
    }

    #[test]
    fn valid_streams_decode_exactly() {
        let bytes = stream(40, 18, false);
        assert!(bytes.contains(&b'S') && bytes.iter().skip(1).filter(|&&b| b == b'S').count() > 40, "fixture holds 83 as a value");
        let (r, c) = decode_chunked(&P18, &bytes, bytes.len());
        assert_eq!(c, Counters { good: 40, bad: 0, dropped: 0, discarded_bytes: 0 });
        check_values(&r, 0, 18);
        assert!(r[0].columns[6].is_nan() && r[0].columns[7].is_nan() && r[0].status.is_none());

        let bytes = stream(30, 22, true);
        let (r, c) = decode_chunked(&P22S, &bytes, bytes.len());
        assert_eq!(c, Counters { good: 30, bad: 0, dropped: 0, discarded_bytes: 0 });
        check_values(&r, 0, 22);
        assert_eq!(r[4].status, Some(2 + 4 % 3));
        assert_eq!(record(0, 22, Some(1)).len(), 25);
        assert_eq!(record(0, 18, None).len(), 20);
    }

    #[test]
    fn chunk_boundaries_do_not_matter() {
        let mut bytes = stream(6, 18, false);
        // With faults in it too: a short record, garbage, a NUL in a record.
        bytes.extend([b'S', 5, 6, 0, 9, 9, 9]);
        bytes.extend(record(6, 18, None));
        let mut cut = record(7, 18, None);
        cut[9] = 0;
        bytes.extend(cut);
        bytes.extend(record(8, 18, None));
        assert_split_invariant(&P18, &bytes);
        assert_split_invariant(&P22S, &stream(5, 22, true));
    }

    #[test]
    fn shifted_streams_resync_at_the_first_nul() {
        let bytes = stream(10, 18, false);
        for shift in 1..20 {
            let (r, c) = decode_chunked(&P18, &bytes[shift..], 3);
            // The partial first record is dropped silently; the other 9 decode.
            assert_eq!(c, Counters { good: 9, bad: 0, dropped: 0, discarded_bytes: (20 - shift) as u64 }, "shift {shift}");
            check_values(&r, 1, 18);
        }
    }

    #[test]
    fn corrupted_truncated_and_garbage_are_counted() {
        let mut bytes = Vec::new();
        bytes.extend(record(0, 18, None));
        // A record missing two sensor bytes (truncated on the wire).
        let mut short = record(1, 18, None);
        short.drain(5..7);
        bytes.extend(&short);
        bytes.extend(record(2, 18, None));
        // Garbage between records: a command echo, a 255 byte in a record, an empty piece.
        bytes.extend(b"T\0");
        let mut bad255 = record(3, 18, None);
        bad255[4] = 255;
        bytes.extend(&bad255);
        bytes.push(0);
        bytes.extend(record(4, 18, None));
        // A NUL inside a record: two bad pieces.
        let mut split = record(5, 18, None);
        split[10] = 0;
        bytes.extend(&split);
        // First byte corrupted.
        let mut nos = record(6, 18, None);
        nos[0] = b'X';
        bytes.extend(&nos);
        bytes.extend(record(7, 18, None));
        // A truncated record at the end of the stream.
        bytes.extend(&record(8, 18, None)[..12]);
        let (r, c) = decode_chunked(&P18, &bytes, 1);
        let ks: Vec<f64> = r.iter().map(|r| r.raw[0]).collect();
        assert_eq!(ks, [0, 2, 4, 7].iter().map(|&k| value(k, 0) as f64).collect::<Vec<_>>());
        check_values(&r[3..], 7, 18);
        let discarded = 18 + 2 + 20 + 1 + 20 + 20 + 12;
        assert_eq!(c, Counters { good: 4, bad: 7, dropped: 0, discarded_bytes: discarded });
    }

    #[test]
    fn encoder_round_trips_and_refuses_what_it_cannot_send() {
        let mut cols = [f64::NAN; N_SENSORS];
        for (s, &c) in CYBER22_COLUMNS.iter().enumerate() {
            cols[c] = value(3, s) as f64 + 0.3;
        }
        let mut out = Vec::new();
        encode(&cols, true, Some(2), &mut out).unwrap();
        assert_eq!(out, record(3, 22, Some(2)));
        let mut clamp = cols;
        clamp[0] = 400.0;
        clamp[1] = -3.0;
        out.clear();
        encode(&clamp, false, None, &mut out).unwrap();
        assert_eq!((out[1], out[2], out.len()), (254, 1, 20));
        assert!(encode(&[f64::NAN; N_SENSORS], false, None, &mut out).is_err());
        assert!(encode(&cols, false, Some(0), &mut out).is_err());
    }
}
