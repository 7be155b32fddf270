//! OpenGloves / LucidGloves ASCII protocol (docs/gloves.md §2.1; key table of Monado's
//! `alpha_encoding.cpp`): one record per line ending in `\n` (a `\r` before it is
//! ignored). A line is a run of keys, each followed by its decimal value:
//! curls `A`…`E`, splays `(AB)`…`(EB)`, joints `(AAA)`…`(EAD)`, joystick `F`/`G` and
//! trigger `P` (values read and ignored), and the buttons `H`…`O`, present only while
//! pressed and without a value (bits 0…7 of [`GloveRecord::status`]). Values are
//! 0…`analog_max` (1023 AVR, 4095 ESP32). Channel order and columns: [`super::layout`].
//!
//! Counting (exact, tested):
//! - a line that parses is a `good` record; it must hold at least one finger value;
//! - after the first `\n`, any other non-empty line is one `bad` record: a byte other than
//!   `A`–`Z`, `(`, `)`, digits; an unknown or unclosed key; a finger key without a value or
//!   a button with one; a value above `analog_max` or longer than 5 digits; a key twice
//!   (two lines run together after a lost `\n`); no finger value; longer than 512 bytes;
//! - the line before the first `\n` (the port opened mid-line) is discarded without a bad
//!   count unless it parses;
//! - empty lines only discard their bytes; at [`Decoder::finish`] an unterminated line is one
//!   bad record. `dropped` stays 0 (no sequence number).
use super::layout::{opengloves_columns, N_OPENGLOVES_CHANNELS, OPENGLOVES_JOINT0};
use super::{Counters, Decoder, GloveError, GloveRecord, Piece};
use crate::io::graspdb14::N_SENSORS;

/// Longest line accepted, in bytes.
pub const MAX_LINE: usize = 512;
/// Most digits a value may have.
const MAX_DIGITS: usize = 5;

/// What a key stands for.
enum Key {
    /// One of our 30 channels.
    Channel(usize),
    /// Joystick or trigger value, ignored.
    Extra,
    /// Button bit 0…7.
    Button(u8),
}

/// The key spelt by `name` (without parentheses for single letters).
fn key(name: &[u8]) -> Option<Key> {
    let finger = |b: u8| (b'A'..=b'E').contains(&b).then(|| usize::from(b - b'A'));
    match *name {
        [b] if (b'A'..=b'E').contains(&b) => Some(Key::Channel(usize::from(b - b'A'))),
        [b'F'] | [b'G'] | [b'P'] => Some(Key::Extra),
        [b] if (b'H'..=b'O').contains(&b) => Some(Key::Button(b - b'H')),
        [b'(', f, b'B', b')'] => finger(f).map(|f| Key::Channel(5 + f)),
        [b'(', f, b'A', j, b')'] if (b'A'..=b'D').contains(&j) => {
            finger(f).map(|f| Key::Channel(OPENGLOVES_JOINT0 + 4 * f + usize::from(j - b'A')))
        }
        _ => None,
    }
}

/// Parses one line (without `\n` and `\r`): the channels (NaN = absent) and button bits.
fn parse_line(line: &[u8], analog_max: u16) -> Option<([f64; N_OPENGLOVES_CHANNELS], u8)> {
    let mut raw = [f64::NAN; N_OPENGLOVES_CHANNELS];
    let mut buttons = 0u8;
    let mut extras_seen = [false; 3];
    let mut any_finger = false;
    let mut i = 0;
    while i < line.len() {
        let start = i;
        if line[i] == b'(' {
            let close = line[i..].iter().position(|&b| b == b')')?;
            i += close + 1;
        } else if line[i].is_ascii_uppercase() {
            i += 1;
        } else {
            return None;
        }
        let name = &line[start..i];
        let digits_start = i;
        while i < line.len() && line[i].is_ascii_digit() {
            i += 1;
        }
        let digits = &line[digits_start..i];
        if digits.len() > MAX_DIGITS {
            return None;
        }
        let value: Option<u32> = (!digits.is_empty()).then(|| digits.iter().fold(0u32, |v, &d| v * 10 + u32::from(d - b'0')));
        match (key(name)?, value) {
            (Key::Channel(c), Some(v)) if v <= u32::from(analog_max) && raw[c].is_nan() => {
                raw[c] = f64::from(v);
                any_finger = true;
            }
            (Key::Extra, Some(v)) if v <= u32::from(analog_max) => {
                let slot = match name[0] {
                    b'F' => 0,
                    b'G' => 1,
                    _ => 2,
                };
                if std::mem::replace(&mut extras_seen[slot], true) {
                    return None;
                }
            }
            (Key::Button(bit), None) if buttons & (1 << bit) == 0 => buttons |= 1 << bit,
            _ => return None,
        }
    }
    any_finger.then_some((raw, buttons))
}

/// The OpenGloves line decoder (module docs).
pub struct OpenGlovesDecoder {
    analog_max: u16,
    /// The current line, kept up to one byte over [`MAX_LINE`].
    line: Piece,
    counters: Counters,
}

impl OpenGlovesDecoder {
    /// A decoder for values 0…`analog_max`.
    pub fn new(analog_max: u16) -> OpenGlovesDecoder {
        OpenGlovesDecoder { analog_max, line: Piece::new(MAX_LINE + 1), counters: Counters::default() }
    }
}

/// Decodes a finished line into `out`, or counts it (module docs).
fn end_line(line: &Piece, analog_max: u16, counters: &mut Counters, out: &mut Vec<GloveRecord>) {
    let body = line.bytes.strip_suffix(b"\r").unwrap_or(&line.bytes);
    let parsed = if line.len > MAX_LINE { None } else { parse_line(body, analog_max) };
    match parsed {
        Some((raw, buttons)) => {
            let columns = opengloves_columns(&raw);
            out.push(GloveRecord { device_time_s: None, status: Some(buttons), raw: raw.to_vec(), columns });
            counters.good += 1;
        }
        None => line.reject(counters, !body.is_empty()),
    }
}

impl Decoder for OpenGlovesDecoder {
    fn feed(&mut self, bytes: &[u8], out: &mut Vec<GloveRecord>) {
        let (analog_max, counters) = (self.analog_max, &mut self.counters);
        self.line.feed(bytes, b'\n', |l| end_line(l, analog_max, counters, out));
    }

    fn finish(&mut self) {
        self.line.finish(&mut self.counters);
    }

    fn counters(&self) -> Counters {
        self.counters
    }
}

/// Appends one line: the five curls (the mean of each finger's three joints), the splays
/// (the middle splay at mid-range), joints 0…2 of every finger, the pressed buttons of
/// `status`, `\n`. `columns` are counts in GraspDB14 order, rounded and clamped to
/// 0…`analog_max`.
pub fn encode(columns: &[f64; N_SENSORS], status: Option<u8>, analog_max: u16, out: &mut Vec<u8>) -> Result<(), GloveError> {
    use std::fmt::Write;
    let max = f64::from(analog_max);
    let count = |c: usize| -> Result<u32, GloveError> {
        let v = columns[c];
        if !v.is_finite() {
            return Err(GloveError(format!("column {c} has no raw value ({v}) to encode")));
        }
        Ok(v.round().clamp(0.0, max) as u32)
    };
    const JOINTS: [[usize; 3]; 5] = [[0, 1, 2], [4, 5, 6], [8, 9, 10], [12, 13, 14], [16, 17, 18]];
    let mut line = String::with_capacity(160);
    for (f, joints) in JOINTS.iter().enumerate() {
        let mut sum = 0u32;
        for &c in joints {
            sum += count(c)?;
        }
        let _ = write!(line, "{}{}", char::from(b'A' + f as u8), (f64::from(sum) / 3.0).round() as u32);
    }
    let splays = [Some(3), Some(11), None, Some(15), Some(19)];
    for (f, c) in splays.iter().enumerate() {
        let v = match c {
            Some(c) => count(*c)?,
            None => u32::from(analog_max).div_ceil(2),
        };
        let _ = write!(line, "({}B){v}", char::from(b'A' + f as u8));
    }
    for (f, joints) in JOINTS.iter().enumerate() {
        for (j, &c) in joints.iter().enumerate() {
            let _ = write!(line, "({}A{}){}", char::from(b'A' + f as u8), char::from(b'A' + j as u8), count(c)?);
        }
    }
    let buttons = status.unwrap_or(0);
    for bit in 0..8u8 {
        if buttons & (1 << bit) != 0 {
            line.push(char::from(b'H' + bit));
        }
    }
    line.push('\n');
    out.extend(line.bytes());
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::super::test_util::{assert_split_invariant, decode_chunked};
    use super::super::Protocol;
    use super::*;

    const P: Protocol = Protocol::OpenGloves { analog_max: 1023 };

    fn columns(k: usize) -> [f64; N_SENSORS] {
        let mut c = [f64::NAN; N_SENSORS];
        for (i, v) in c.iter_mut().enumerate() {
            *v = ((k * 131 + i * 47) % 1024) as f64;
        }
        c
    }

    fn line(k: usize) -> Vec<u8> {
        let mut out = Vec::new();
        encode(&columns(k), Some((k % 4) as u8), 1023, &mut out).unwrap();
        out
    }

    fn check(r: &GloveRecord, k: usize) {
        let c = columns(k);
        for col in P.measured_columns() {
            assert_eq!(r.columns[col], c[col], "record {k} column {col}");
        }
        for col in [7, 20, 21, 22] {
            assert!(r.columns[col].is_nan());
        }
        assert_eq!(r.status, Some((k % 4) as u8));
        assert_eq!(r.raw.len(), N_OPENGLOVES_CHANNELS);
        assert!(r.raw[13].is_nan(), "joint 3 is not sent");
        assert_eq!(r.raw[7], 512.0, "middle splay at mid-range");
    }

    #[test]
    fn lines_decode_exactly() {
        let l = String::from_utf8(line(0)).unwrap();
        assert!(l.starts_with("A47B235C423D611E799(AB)141(BB)517(CB)512(DB)705(EB)893(AAA)0(AAB)47(AAC)94(BAA)188"), "{l}");
        let bytes: Vec<u8> = (0..50).flat_map(line).collect();
        let (r, c) = decode_chunked(&P, &bytes, bytes.len());
        assert_eq!(c, Counters { good: 50, bad: 0, dropped: 0, discarded_bytes: 0 });
        for (k, rec) in r.iter().enumerate() {
            check(rec, k);
        }
        // Curl-only lines (the common firmware default), CR LF endings, buttons, extras.
        let (r, c) = decode_chunked(&P, b"A0B1023C5D6E7F512G3P9HIO\r\nA10B20C30D40E50\n", 64);
        assert_eq!(c.good, 2);
        assert_eq!((r[0].columns[4], r[0].columns[5], r[0].columns[6]), (1023.0, 1023.0, 1023.0));
        assert_eq!(r[0].columns[0], 0.0);
        assert!(r[0].columns[3].is_nan());
        assert_eq!(r[0].status, Some(0b1000_0011));
        assert_eq!(r[1].status, Some(0));
    }

    #[test]
    fn chunk_boundaries_do_not_matter() {
        let mut bytes: Vec<u8> = (0..3).flat_map(line).collect();
        bytes.extend(b"A1x\n\nB7(BA\r\n");
        bytes.extend(line(3));
        assert_split_invariant(&P, &bytes);
    }

    #[test]
    fn shifted_streams_resync() {
        let bytes: Vec<u8> = (0..6).flat_map(line).collect();
        let first = line(0).len();
        for shift in 1..first {
            let (r, c) = decode_chunked(&P, &bytes[shift..], 11);
            let tail = &line(0)[shift..];
            // A shifted line may still parse (e.g. cut right before a key): then it is good.
            let tail_parses = parse_line(&tail[..tail.len() - 1], 1023).is_some();
            let expect_good = 5 + u64::from(tail_parses);
            let discarded = if tail_parses { 0 } else { tail.len() as u64 };
            assert_eq!(c, Counters { good: expect_good, bad: 0, dropped: 0, discarded_bytes: discarded }, "shift {shift}");
            for (rec, k) in r.iter().rev().zip((1..6).rev()) {
                check(rec, k);
            }
        }
    }

    #[test]
    fn corrupted_truncated_and_garbage_lines_are_counted() {
        let mut bytes = Vec::new();
        bytes.extend(line(0));
        let mut l1 = line(1);
        l1[3] = b'x'; // a corrupted digit
        bytes.extend(&l1);
        bytes.extend(line(2));
        let mut l3 = line(3);
        l3.pop(); // lost '\n': runs into line 4 → duplicate keys
        bytes.extend(&l3);
        bytes.extend(line(4));
        bytes.extend(b"A2000\n"); // above analog_max
        bytes.extend(b"(AB\n"); // unclosed key
        bytes.extend(b"Q5\n"); // unknown key
        bytes.extend(b"A\n"); // curl without value
        bytes.extend(b"H5A1\n"); // button with value
        bytes.extend(b"HI\n"); // no finger value
        bytes.extend(b"\r\n\n"); // empty lines
        bytes.extend(std::iter::repeat(b'A').take(600)); // overlong
        bytes.push(b'\n');
        bytes.extend(line(5));
        bytes.extend(&line(6)[..20]); // cut at the end
        let (r, c) = decode_chunked(&P, &bytes, 13);
        assert_eq!(r.len(), 3);
        for (rec, k) in r.iter().zip([0, 2, 5]) {
            check(rec, k);
        }
        let discarded = l1.len() + l3.len() + line(4).len() + 6 + 4 + 3 + 2 + 5 + 3 + 3 + 601 + 20;
        assert_eq!(c, Counters { good: 3, bad: 10, dropped: 0, discarded_bytes: discarded as u64 });
    }

    #[test]
    fn encoder_clamps_and_refuses_nan() {
        let mut c = columns(0);
        c[0] = -5.0;
        c[1] = 5000.0;
        let mut out = Vec::new();
        encode(&c, None, 1023, &mut out).unwrap();
        let (r, _) = decode_chunked(&P, &out, 100);
        assert_eq!((r[0].columns[0], r[0].columns[1]), (0.0, 1023.0));
        c[21] = f64::NAN; // not sent: fine
        assert!(encode(&c, None, 1023, &mut out).is_ok());
        c[4] = f64::NAN;
        assert!(encode(&c, None, 1023, &mut out).is_err());
    }
}
