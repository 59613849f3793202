//! The dongle's counter line, printed once a second in v2 mode between the
//! packet lines:
//!
//! ```text
//! dongle,received=1234,corrupted=2,dropped=17
//! ```
//!
//! `received`: radio packets that passed the CRC; `corrupted`: payloads
//! that failed it (or had a bad magic byte or id); `dropped`: packets a
//! sequence number says were sent but never arrived. All count from the
//! dongle's start. The thesis's v1 mode prints no such line, so software
//! that knows only v1 lines never sees one.

use core::fmt;

/// The line's first field.
pub const PREFIX: &[u8] = b"dongle,";

#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct DongleReport {
    pub received: u32,
    pub corrupted: u32,
    pub dropped: u32,
}

impl DongleReport {
    /// Writes the line, without its line ending.
    pub fn format(&self, out: &mut impl fmt::Write) -> fmt::Result {
        write!(
            out,
            "dongle,received={},corrupted={},dropped={}",
            self.received, self.corrupted, self.dropped
        )
    }

    /// Parses a line (its line ending already removed); `None` unless it is
    /// exactly a report line.
    pub fn parse(line: &[u8]) -> Option<Self> {
        let rest = line.strip_prefix(PREFIX)?;
        let mut fields = rest.split(|&b| b == b',');
        let mut value = |key: &[u8]| -> Option<u32> {
            let field = fields.next()?;
            let digits = field.strip_prefix(key)?.strip_prefix(b"=")?;
            if digits.is_empty() || digits.len() > 10 || !digits.iter().all(u8::is_ascii_digit) {
                return None;
            }
            digits.iter().try_fold(0u32, |acc, &d| {
                acc.checked_mul(10)?.checked_add(u32::from(d - b'0'))
            })
        };
        let report = Self {
            received: value(b"received")?,
            corrupted: value(b"corrupted")?,
            dropped: value(b"dropped")?,
        };
        fields.next().is_none().then_some(report)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use alloc::string::String;

    #[test]
    fn round_trips_and_rejects_near_misses() {
        let report = DongleReport {
            received: 4_000_000_000,
            corrupted: 2,
            dropped: 17,
        };
        let mut line = String::new();
        report.format(&mut line).unwrap();
        assert_eq!(line, "dongle,received=4000000000,corrupted=2,dropped=17");
        assert_eq!(DongleReport::parse(line.as_bytes()), Some(report));
        for bad in [
            "dongle,received=1,corrupted=2",
            "dongle,received=1,corrupted=2,dropped=3,extra=4",
            "dongle,received=1,dropped=2,corrupted=3",
            "dongle,received=-1,corrupted=2,dropped=3",
            "dongle,received=4294967296,corrupted=2,dropped=3",
            "dongle,received=,corrupted=2,dropped=3",
            "11,1,2,3,4,5,6,7,8,9,10",
        ] {
            assert_eq!(DongleReport::parse(bad.as_bytes()), None, "{bad}");
        }
    }
}
