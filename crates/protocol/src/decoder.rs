//! The streaming line decoder: feed it byte chunks split anywhere (a serial
//! port hands over whatever it has), get packets and rejections out.
//!
//! Memory is bounded: at most [`MAX_LINE_BYTES`] of a partial line are kept;
//! a longer line is dropped up to its newline and counted once as
//! [`Malformed::TooLong`]. Blank lines (such as the empty line between `\r\n\r\n`)
//! are not data and are not counted as malformed.

use crate::line::parse_line;
use crate::malformed::{Malformed, MalformedCounts};
use crate::packet::Packet;
use crate::report::{self, DongleReport};

/// The longest line kept; a v2 line is at most 104 bytes.
pub const MAX_LINE_BYTES: usize = 160;

/// What one complete line turned out to be.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Decoded {
    Packet(Packet),
    Malformed(Malformed),
    /// The project's dongle's counters (see [`crate::report`]).
    Report(DongleReport),
}

/// Splits a byte stream into lines and parses each one.
#[derive(Clone, Debug)]
pub struct LineDecoder {
    partial: [u8; MAX_LINE_BYTES],
    partial_len: usize,
    /// Set while skipping the rest of an over-long line.
    discarding: bool,
    packets: u64,
    malformed: MalformedCounts,
    last_report: Option<DongleReport>,
}

impl Default for LineDecoder {
    fn default() -> Self {
        Self::new()
    }
}

impl LineDecoder {
    pub const fn new() -> Self {
        Self {
            partial: [0; MAX_LINE_BYTES],
            partial_len: 0,
            discarding: false,
            packets: 0,
            malformed: MalformedCounts::new(),
            last_report: None,
        }
    }

    /// Feeds a chunk; `on_line` hears every complete line, in order.
    pub fn feed(&mut self, mut bytes: &[u8], mut on_line: impl FnMut(Decoded)) {
        while let Some(newline) = bytes.iter().position(|&b| b == b'\n') {
            let (head, rest) = bytes.split_at(newline);
            bytes = &rest[1..];
            if self.discarding {
                self.discarding = false;
                continue;
            }
            if self.partial_len == 0 {
                // Fast path: the whole line is inside this chunk, no copy.
                self.finish_line(head, &mut on_line);
            } else if self.append(head) {
                let len = core::mem::take(&mut self.partial_len);
                let line = self.partial;
                self.finish_line(&line[..len], &mut on_line);
            } else {
                // The line grew too long in this chunk, and it ends here.
                self.discarding = false;
                self.report(Malformed::TooLong, &mut on_line);
            }
        }
        if !self.discarding && !self.append(bytes) {
            // Over-long: report once now, skip the rest up to the next newline.
            self.report(Malformed::TooLong, &mut on_line);
        }
    }

    /// Ends the stream: a last line without a newline (the end of a file) is
    /// parsed as if it had one.
    pub fn finish(&mut self, on_line: impl FnMut(Decoded)) {
        if self.partial_len > 0 && !self.discarding {
            self.feed(b"\n", on_line);
        }
        self.partial_len = 0;
        self.discarding = false;
    }

    /// Well-formed packets so far.
    pub fn packets(&self) -> u64 {
        self.packets
    }

    /// The newest counter line of the project's dongle, if one came.
    pub fn dongle_report(&self) -> Option<DongleReport> {
        self.last_report
    }

    /// Rejected lines so far, by reason.
    pub fn malformed(&self) -> &MalformedCounts {
        &self.malformed
    }

    /// Appends to the partial line; `false` (and the partial dropped) if it
    /// would exceed the bound.
    fn append(&mut self, bytes: &[u8]) -> bool {
        let end = self.partial_len + bytes.len();
        if end > MAX_LINE_BYTES {
            self.partial_len = 0;
            self.discarding = true;
            return false;
        }
        self.partial[self.partial_len..end].copy_from_slice(bytes);
        self.partial_len = end;
        true
    }

    fn finish_line(&mut self, line: &[u8], on_line: &mut impl FnMut(Decoded)) {
        if line.len() > MAX_LINE_BYTES {
            self.report(Malformed::TooLong, on_line);
            return;
        }
        if line.is_empty() || line == b"\r" {
            return;
        }
        let text = line.strip_suffix(b"\r").unwrap_or(line);
        if text.starts_with(report::PREFIX) {
            if let Some(report) = DongleReport::parse(text) {
                self.last_report = Some(report);
                on_line(Decoded::Report(report));
                return;
            }
        }
        match parse_line(line) {
            Ok(packet) => {
                self.packets += 1;
                on_line(Decoded::Packet(packet));
            }
            Err(reason) => self.report(reason, on_line),
        }
    }

    fn report(&mut self, reason: Malformed, on_line: &mut impl FnMut(Decoded)) {
        self.malformed.add(reason);
        on_line(Decoded::Malformed(reason));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use alloc::vec;
    use alloc::vec::Vec;

    const LINE: &[u8] = b"11,21283,68,213,16283,-103,-120,42,123,-28,194\r\n";

    fn decode_all(chunks: &[&[u8]]) -> (Vec<Decoded>, LineDecoder) {
        let mut decoder = LineDecoder::new();
        let mut out = Vec::new();
        for chunk in chunks {
            decoder.feed(chunk, |d| out.push(d));
        }
        (out, decoder)
    }

    #[test]
    fn dongle_reports_are_neither_packets_nor_malformed() {
        let (out, decoder) = decode_all(&[
            LINE,
            b"dongle,received=1,corrupted=0,dropped=0\r\n",
            b"dongle,received=9,corrupted=2,dropped=3\r\n",
            b"dongle,received=x\r\n",
        ]);
        assert!(matches!(out[0], Decoded::Packet(_)));
        let expected = DongleReport {
            received: 9,
            corrupted: 2,
            dropped: 3,
        };
        assert_eq!(out[2], Decoded::Report(expected));
        assert!(matches!(out[3], Decoded::Malformed(_)));
        assert_eq!(decoder.dongle_report(), Some(expected));
        assert_eq!((decoder.packets(), decoder.malformed().total()), (1, 1));
    }

    #[test]
    fn a_line_split_at_every_byte_gives_one_packet() {
        for split in 0..=LINE.len() {
            let (head, tail) = LINE.split_at(split);
            let (out, decoder) = decode_all(&[head, tail]);
            assert_eq!(out.len(), 1, "split at {split}");
            assert!(matches!(out[0], Decoded::Packet(_)));
            assert_eq!(decoder.packets(), 1);
        }
    }

    #[test]
    fn half_line_at_connect_is_counted_then_stream_flows() {
        let (out, decoder) = decode_all(&[b"3,-120,42,123,-28,194\n", LINE, LINE]);
        assert_eq!(out[0], Decoded::Malformed(Malformed::FieldCount));
        assert_eq!(decoder.packets(), 2);
        assert_eq!(decoder.malformed().total(), 1);
    }

    #[test]
    fn a_megabyte_without_newline_is_one_too_long_and_memory_stays_bounded() {
        let noise = vec![b'7'; 1 << 20];
        let (out, decoder) = decode_all(&[&noise, &noise[..1000], b"\n", LINE]);
        assert_eq!(out, [Decoded::Malformed(Malformed::TooLong), out[1]]);
        assert!(matches!(out[1], Decoded::Packet(_)));
        assert_eq!(decoder.malformed().get(Malformed::TooLong), 1);
        assert!(core::mem::size_of::<LineDecoder>() < 512);
    }

    #[test]
    fn a_line_that_grows_too_long_across_chunks_is_reported_and_the_next_line_kept() {
        let long = [b'5'; 100];
        // The second chunk holds the end of the long line and a whole good line.
        let second = [&long[..], b"\n", LINE].concat();
        let (out, decoder) = decode_all(&[&long, &second]);
        assert_eq!(out.len(), 2);
        assert_eq!(out[0], Decoded::Malformed(Malformed::TooLong));
        assert_eq!(decoder.packets(), 1);
    }

    #[test]
    fn binary_noise_and_nul_bytes_never_panic_and_are_counted() {
        let mut noise = Vec::new();
        let mut x: u32 = 12345;
        for _ in 0..100_000 {
            x = x.wrapping_mul(1_103_515_245).wrapping_add(12345);
            noise.push((x >> 16) as u8);
        }
        noise.extend_from_slice(b"\0\0\0\n");
        let (_, decoder) = decode_all(&[&noise, LINE]);
        assert_eq!(decoder.packets(), 1);
        assert!(decoder.malformed().total() > 0);
    }

    #[test]
    fn blank_lines_are_not_malformed() {
        let (out, decoder) = decode_all(&[b"\n\r\n\n", LINE, b"\r\n"]);
        assert_eq!(out.len(), 1);
        assert_eq!(decoder.malformed().total(), 0);
    }

    #[test]
    fn finish_parses_a_last_line_without_newline() {
        let mut decoder = LineDecoder::new();
        let mut n = 0;
        decoder.feed(&LINE[..LINE.len() - 2], |_| n += 1);
        assert_eq!(n, 0);
        decoder.finish(|_| n += 1);
        assert_eq!(n, 1);
    }
}
