//! One line at a time: the streaming parser of a recording's lines, its
//! rows and its fatal errors.

use super::metadata::{shortened, Metadata};
use super::{COLUMNS, HEADER, HEADER_WITH_STATUS, STATUS_COLUMNS};
use crate::line::{parse_v1_fields, V1_FIELDS};
use crate::malformed::Malformed;
use crate::packet::Packet;
use alloc::string::{String, ToString};
use alloc::vec::Vec;
use core::fmt;

/// The longest line a file reader keeps, bytes: a data row is under 100,
/// a metadata line at most a trial's notes. A longer line is read past,
/// not kept ([`super::RecordingBuilder::cut_line`]).
pub const MAX_FILE_LINE_BYTES: usize = 64 * 1024;

/// What a file whose lines end in a carriage return alone is told.
pub(super) const CR_ONLY: &str = "the lines end with a carriage return alone (an old Mac format): save the file with LF or CRLF line ends";

/// One data row.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Row {
    /// When the line reached the computer, ms (any origin); `None` when unknown.
    pub host_ms: Option<f64>,
    pub packet: Packet,
}

/// What one line of a recording is.
#[derive(Clone, Debug, PartialEq)]
pub enum Item {
    /// A `# key=value` line before the data (already stored in [`RecordingParser::metadata`]).
    Metadata,
    /// The header line.
    Header,
    Row(Row),
    /// A data row that is not well formed: counted and skipped.
    Malformed(Malformed),
    /// A blank line, or a comment after the data.
    Skipped,
}

/// A recording that cannot be read as it says it is; names the line (1-based).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct RecordingError {
    pub line: u64,
    pub message: String,
}

impl fmt::Display for RecordingError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "line {}: {}", self.line, self.message)
    }
}

#[cfg(feature = "std")]
impl std::error::Error for RecordingError {}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Form {
    /// Still in the metadata lines.
    Undecided,
    /// After [`HEADER`], or [`HEADER_WITH_STATUS`] (`true`).
    Header {
        status: bool,
    },
    Bare,
}

/// Parses a recording one line at a time (no I/O; see [`read`] for files).
#[derive(Clone, Debug)]
pub struct RecordingParser {
    /// Reused for every row: building one costs more than parsing a row.
    csv: csv_core::Reader,
    form: Form,
    line: u64,
    metadata: Metadata,
}

impl Default for RecordingParser {
    fn default() -> Self {
        Self::new()
    }
}

impl RecordingParser {
    pub fn new() -> Self {
        Self {
            csv: csv_core::Reader::new(),
            form: Form::Undecided,
            line: 0,
            metadata: Metadata::default(),
        }
    }

    /// The metadata read so far.
    pub fn metadata(&self) -> &Metadata {
        &self.metadata
    }

    /// `true` once a header line was read (host times are a column).
    pub fn has_header(&self) -> bool {
        matches!(self.form, Form::Header { .. })
    }

    /// 1-based number of the last line parsed.
    pub fn line_number(&self) -> u64 {
        self.line
    }

    /// Parses the next line (without its `\n`; a trailing `\r` is fine).
    pub fn parse_line(&mut self, line: &[u8]) -> Result<Item, RecordingError> {
        self.line += 1;
        let line = line.strip_suffix(b"\r").unwrap_or(line);
        // A byte-order mark (what Excel writes for "CSV UTF-8") opens the file, not its text.
        let line = if self.line == 1 {
            line.strip_prefix(b"\xef\xbb\xbf").unwrap_or(line)
        } else {
            line
        };
        if line.is_empty() {
            return Ok(Item::Skipped);
        }
        if self.form == Form::Undecided && line.contains(&b'\r') {
            return Err(self.error(CR_ONLY.into()));
        }
        if line[0] == b'#' {
            if self.form != Form::Undecided {
                return Ok(Item::Skipped);
            }
            return self.parse_metadata(&line[1..]).map(|()| Item::Metadata);
        }
        if self.form == Form::Undecided {
            if line.starts_with(b"host_ms") {
                let header = core::str::from_utf8(line).unwrap_or("");
                let columns: Vec<&str> = header.split(',').map(str::trim).collect();
                let status = match columns.join(",") {
                    h if h == HEADER => false,
                    h if h == HEADER_WITH_STATUS => true,
                    _ => {
                        return Err(self.error(alloc::format!(
                            "the header must be `{HEADER}` (or `{HEADER_WITH_STATUS}`), found `{}`",
                            shortened(&header.escape_default().to_string())
                        )))
                    }
                };
                self.form = Form::Header { status };
                return Ok(Item::Header);
            }
            self.form = Form::Bare;
        }
        if self.form == Form::Bare {
            // A raw capture holds what the dongle sends: its counter lines
            // are not packets, and v2 lines are read (and checked) whole.
            if line.starts_with(crate::report::PREFIX) {
                return Ok(Item::Skipped);
            }
            if line.starts_with(b"v2,") {
                return Ok(match crate::line::parse_line(line) {
                    Ok(packet) => Item::Row(Row {
                        host_ms: None,
                        packet,
                    }),
                    Err(reason) => Item::Malformed(reason),
                });
            }
        }
        let mut fields = [&[][..]; STATUS_COLUMNS];
        let mut storage = [0u8; crate::decoder::MAX_LINE_BYTES];
        let count = match split_csv(&mut self.csv, line, &mut storage, &mut fields) {
            Some(count) => count,
            None => return Ok(Item::Malformed(Malformed::TooLong)),
        };
        let row = match self.form {
            Form::Header { status } => {
                let status = match count {
                    COLUMNS => None,
                    STATUS_COLUMNS if status => match parse_status(&fields[COLUMNS..]) {
                        Ok(s) => Some(s),
                        Err(reason) => return Ok(Item::Malformed(reason)),
                    },
                    _ => return Ok(Item::Malformed(Malformed::FieldCount)),
                };
                match (
                    parse_host_ms(fields[0]),
                    parse_v1_fields(&fields[1..COLUMNS]),
                ) {
                    (Ok(host_ms), Ok(packet)) => Row {
                        host_ms,
                        packet: Packet { status, ..packet },
                    },
                    (Err(reason), _) | (_, Err(reason)) => return Ok(Item::Malformed(reason)),
                }
            }
            _ => match parse_v1_fields(&fields[..count.min(V1_FIELDS)]) {
                Ok(packet) if count == V1_FIELDS => Row {
                    host_ms: None,
                    packet,
                },
                Ok(_) => return Ok(Item::Malformed(Malformed::FieldCount)),
                Err(reason) => return Ok(Item::Malformed(reason)),
            },
        };
        Ok(Item::Row(row))
    }

    fn parse_metadata(&mut self, text: &[u8]) -> Result<(), RecordingError> {
        let text = core::str::from_utf8(text)
            .map_err(|_| self.error("a metadata line is not UTF-8 text".into()))?;
        let Some((key, value)) = text.split_once('=') else {
            // A `#` line without `=` is a comment.
            return Ok(());
        };
        let (key, value) = (key.trim(), value.trim());
        self.metadata
            .validate(key, value)
            .map_err(|message| self.error(message))?;
        self.metadata.entries.push((key.into(), value.into()));
        Ok(())
    }

    /// A line longer than a reader keeps, given as its first bytes: a
    /// metadata line cannot be read (its value would be cut), a data row
    /// is malformed, a comment is skipped.
    pub fn parse_cut_line(&mut self, start: &[u8]) -> Result<Item, RecordingError> {
        self.line += 1;
        if self.form == Form::Undecided && start.contains(&b'\r') {
            return Err(self.error(CR_ONLY.into()));
        }
        match start.first() {
            Some(b'#') if self.form == Form::Undecided => Err(self.error(alloc::format!(
                "a metadata line longer than {} KiB: not read",
                MAX_FILE_LINE_BYTES / 1024
            ))),
            Some(b'#') => Ok(Item::Skipped),
            _ => Ok(Item::Malformed(Malformed::TooLong)),
        }
    }

    fn error(&self, message: String) -> RecordingError {
        RecordingError {
            line: self.line,
            message,
        }
    }
}

/// The status columns: `seq`, `battery_pct` (empty: unknown), `flags`.
fn parse_status(fields: &[&[u8]]) -> Result<crate::Status, Malformed> {
    fn number<T: core::str::FromStr>(field: &[u8]) -> Result<T, Malformed> {
        core::str::from_utf8(field)
            .ok()
            .and_then(|s| s.parse().ok())
            .ok_or(Malformed::NotANumber)
    }
    let battery_percent = match fields[1] {
        [] => None,
        field => Some(number::<u8>(field).and_then(|b| {
            if b <= 100 {
                Ok(b)
            } else {
                Err(Malformed::OutOfRange)
            }
        })?),
    };
    Ok(crate::Status {
        sequence: number(fields[0])?,
        battery_percent,
        flags: number(fields[2])?,
    })
}

fn parse_host_ms(field: &[u8]) -> Result<Option<f64>, Malformed> {
    if field.is_empty() {
        return Ok(None);
    }
    core::str::from_utf8(field)
        .ok()
        .and_then(|s| s.parse::<f64>().ok())
        .filter(|v| v.is_finite())
        .map(Some)
        .ok_or(Malformed::NotANumber)
}

/// Splits one CSV row into at most `fields.len()` fields (more counts as
/// one extra, so the caller sees a wrong field count); `None` if too long.
fn split_csv<'a>(
    reader: &mut csv_core::Reader,
    line: &[u8],
    storage: &'a mut [u8],
    fields: &mut [&'a [u8]],
) -> Option<usize> {
    let mut ends = [0usize; STATUS_COLUMNS + 1];
    let (mut input, mut written, mut count) = (line, 0, 0);
    loop {
        // Field ends are cumulative over the calls for one record.
        let (result, read, wrote, ended) =
            reader.read_record(input, &mut storage[written..], &mut ends[count..]);
        input = &input[read..];
        written += wrote;
        count += ended;
        match result {
            csv_core::ReadRecordResult::InputEmpty => continue,
            csv_core::ReadRecordResult::OutputFull => {
                reader.reset();
                return None;
            }
            csv_core::ReadRecordResult::OutputEndsFull => {
                reader.reset();
                return Some(fields.len() + 1);
            }
            csv_core::ReadRecordResult::Record | csv_core::ReadRecordResult::End => break,
        }
    }
    let storage: &'a [u8] = storage;
    let mut start = 0;
    for (slot, &end) in fields.iter_mut().zip(&ends[..count]) {
        *slot = &storage[start..end];
        start = end;
    }
    Some(count)
}
