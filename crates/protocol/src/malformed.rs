//! Why a line was rejected, and the tally by reason. Malformed input is
//! counted and skipped, never fatal: real streams start with noise, cut
//! lines in half and flip bits.

use core::fmt;

/// The reason one line was not a well-formed packet.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Malformed {
    /// Not 11 fields (v1) nor 16 fields starting with `v2` (v2).
    FieldCount,
    /// A field that should be a decimal integer is not (empty, `+5`, `1.5`, `abc`).
    NotANumber,
    /// A number outside the signed 16-bit range (or outside 0..=255 for v2 status fields).
    OutOfRange,
    /// The sensor id is not exactly two decimal digits.
    BadId,
    /// A byte outside printable ASCII: binary noise, NUL, a stray control character.
    NonAscii,
    /// Longer than [`crate::decoder::MAX_LINE_BYTES`]: the line is dropped up to its newline.
    TooLong,
    /// A v2 line whose CRC does not match its fields.
    BadChecksum,
}

impl Malformed {
    /// Every reason, in a fixed order (for tables and JSON).
    pub const ALL: [Malformed; 7] = [
        Malformed::FieldCount,
        Malformed::NotANumber,
        Malformed::OutOfRange,
        Malformed::BadId,
        Malformed::NonAscii,
        Malformed::TooLong,
        Malformed::BadChecksum,
    ];

    /// The snake_case key used in `jointlab inspect --json` (`docs/cli.md`).
    pub const fn key(self) -> &'static str {
        match self {
            Malformed::FieldCount => "field_count",
            Malformed::NotANumber => "not_a_number",
            Malformed::OutOfRange => "out_of_range",
            Malformed::BadId => "bad_id",
            Malformed::NonAscii => "non_ascii",
            Malformed::TooLong => "too_long",
            Malformed::BadChecksum => "bad_checksum",
        }
    }

    const fn index(self) -> usize {
        self as usize
    }
}

impl fmt::Display for Malformed {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Malformed::FieldCount => "wrong number of fields",
            Malformed::NotANumber => "a field is not a whole number",
            Malformed::OutOfRange => "a number is out of range",
            Malformed::BadId => "the sensor id is not two digits",
            Malformed::NonAscii => "non-printable or non-ASCII bytes",
            Malformed::TooLong => "line too long",
            Malformed::BadChecksum => "checksum mismatch",
        })
    }
}

/// How many lines were rejected, by reason.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct MalformedCounts {
    counts: [u64; Malformed::ALL.len()],
}

impl MalformedCounts {
    pub const fn new() -> Self {
        Self {
            counts: [0; Malformed::ALL.len()],
        }
    }

    pub fn add(&mut self, reason: Malformed) {
        self.counts[reason.index()] += 1;
    }

    pub fn get(&self, reason: Malformed) -> u64 {
        self.counts[reason.index()]
    }

    pub fn total(&self) -> u64 {
        self.counts.iter().sum()
    }

    /// The reasons that occurred, with their counts, in [`Malformed::ALL`] order.
    pub fn nonzero(&self) -> impl Iterator<Item = (Malformed, u64)> + '_ {
        Malformed::ALL
            .into_iter()
            .map(|r| (r, self.get(r)))
            .filter(|&(_, n)| n > 0)
    }

    /// The reasons that occurred, the most frequent first (ties in
    /// [`Malformed::ALL`] order): the first is what is mainly wrong.
    #[cfg(feature = "alloc")]
    pub fn by_count(&self) -> alloc::vec::Vec<(Malformed, u64)> {
        let mut out: alloc::vec::Vec<(Malformed, u64)> = self.nonzero().collect();
        out.sort_by_key(|&(_, n)| core::cmp::Reverse(n));
        out
    }

    /// Every reason with its count, the most frequent first:
    /// `400 wrong number of fields, 12 a field is not a whole number`.
    #[cfg(feature = "alloc")]
    pub fn describe(&self) -> alloc::string::String {
        let parts: alloc::vec::Vec<alloc::string::String> = self
            .by_count()
            .into_iter()
            .map(|(r, n)| alloc::format!("{n} {r}"))
            .collect();
        parts.join(", ")
    }

    /// Adds another tally to this one.
    pub fn merge(&mut self, other: &MalformedCounts) {
        for (mine, theirs) in self.counts.iter_mut().zip(other.counts) {
            *mine += theirs;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_most_frequent_reason_comes_first() {
        let mut c = MalformedCounts::default();
        c.add(Malformed::FieldCount);
        for _ in 0..3 {
            c.add(Malformed::BadChecksum);
        }
        c.add(Malformed::NotANumber);
        assert_eq!(
            c.by_count(),
            [
                (Malformed::BadChecksum, 3),
                (Malformed::FieldCount, 1),
                (Malformed::NotANumber, 1)
            ]
        );
        assert_eq!(
            c.describe(),
            "3 checksum mismatch, 1 wrong number of fields, 1 a field is not a whole number"
        );
    }

    #[test]
    fn counts_by_reason_and_total() {
        let mut c = MalformedCounts::default();
        c.add(Malformed::FieldCount);
        c.add(Malformed::NotANumber);
        c.add(Malformed::NotANumber);
        assert_eq!(c.total(), 3);
        assert_eq!(c.get(Malformed::NotANumber), 2);
        let seen: alloc::vec::Vec<_> = c.nonzero().collect();
        assert_eq!(
            seen,
            [(Malformed::FieldCount, 1), (Malformed::NotANumber, 2)]
        );
    }
}
