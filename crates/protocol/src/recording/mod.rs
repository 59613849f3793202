//! The Recording CSV (`docs/formats.md`): a trial's raw data on disk.
//!
//! ```text
//! # key=value           optional metadata lines, any number, first
//! host_ms,sensor,timestamp,ax,ay,az,gx,gy,gz,mx,my,mz
//! 181751.8,11,21283,68,213,16283,-103,-120,42,123,-28,194
//! ```
//!
//! Also valid: a file of bare v1 lines as the thesis software saved them
//! (no header, no host times). The first line that is neither metadata nor
//! the header decides: the file is then in the bare form.
//!
//! Data rows that are not well formed are counted and skipped, like a bad
//! line from the dongle; what is fatal is a file that says one thing and
//! means another: a metadata value that does not parse, a header with other
//! columns. `#` lines after the data are comments and are skipped.
//!
//! Rows are split by `csv-core`, so a spreadsheet's quoted numbers (`"11"`)
//! read as the numbers they are.

pub mod key;

use crate::line::{format_v1, parse_v1_fields, V1_FIELDS};
use crate::malformed::Malformed;
use crate::packet::{Packet, Scale, SensorId};
use alloc::string::{String, ToString};
use alloc::vec::Vec;
use core::fmt;

/// The header line of the header form.
pub const HEADER: &str = "host_ms,sensor,timestamp,ax,ay,az,gx,gy,gz,mx,my,mz";
/// The header of a recording that keeps what v2 lines say of the sensor:
/// [`HEADER`] and three more columns, `seq` (the packet counter, 0 to
/// 65535), `battery_pct` (0 to 100, empty when the sensor cannot tell) and
/// `flags` (the status bits in decimal, [`crate::Status`]). A row of a v1
/// line has the first 12 columns only.
pub const HEADER_WITH_STATUS: &str =
    "host_ms,sensor,timestamp,ax,ay,az,gx,gy,gz,mx,my,mz,seq,battery_pct,flags";
const COLUMNS: usize = V1_FIELDS + 1;
/// Columns of a row with the status columns.
const STATUS_COLUMNS: usize = COLUMNS + 3;

/// The `# key=value` lines, in file order, with the keys JointLab understands
/// parsed out. Unknown keys are kept (and written back) untouched.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Metadata {
    /// Every entry, in order (known keys included).
    pub entries: Vec<(String, String)>,
}

impl Metadata {
    /// The value of `key`, if present (the last one wins).
    pub fn get(&self, key: &str) -> Option<&str> {
        self.entries
            .iter()
            .rev()
            .find(|(k, _)| k == key)
            .map(|(_, v)| v.as_str())
    }

    /// Sets `key`, replacing an earlier value in place, or appending.
    pub fn set(&mut self, key: &str, value: impl ToString) {
        let value = value.to_string();
        match self.entries.iter_mut().find(|(k, _)| k == key) {
            Some(entry) => entry.1 = value,
            None => self.entries.push((key.to_string(), value)),
        }
    }

    /// The scales, from `acc_lsb_per_g`, `gyro_lsb_per_dps`, `mag_ut_per_lsb`
    /// (thesis defaults where absent). Validated when the file is read.
    pub fn scale(&self) -> Scale {
        let read = |key, default| self.get(key).and_then(parse_positive).unwrap_or(default);
        Scale {
            acc_lsb_per_g: read(key::ACC_LSB_PER_G, Scale::THESIS.acc_lsb_per_g),
            gyro_lsb_per_dps: read(key::GYRO_LSB_PER_DPS, Scale::THESIS.gyro_lsb_per_dps),
            mag_ut_per_lsb: read(key::MAG_UT_PER_LSB, Scale::THESIS.mag_ut_per_lsb),
        }
    }

    /// The hand sensor's id (`hand=11`), if given.
    pub fn hand(&self) -> Option<SensorId> {
        self.get(key::HAND).and_then(parse_id)
    }

    /// The forearm sensor's id (`forearm=12`), if given.
    pub fn forearm(&self) -> Option<SensorId> {
        self.get(key::FOREARM).and_then(parse_id)
    }

    /// Checks the known keys; the error says which key and why.
    fn validate(&self, key: &str, value: &str) -> Result<(), String> {
        match key {
            key::ACC_LSB_PER_G | key::GYRO_LSB_PER_DPS | key::MAG_UT_PER_LSB => {
                let (low, high) = plausible_scale(key);
                match parse_positive(value) {
                    Some(v) if (low..=high).contains(&v) => Ok(()),
                    Some(_) => Err(alloc::format!(
                        "{key}={:?} is outside {low:e} to {high:e}: no sensor has that scale",
                        shortened(value)
                    )),
                    None => Err(alloc::format!(
                        "{key}={:?} is not a positive number",
                        shortened(value)
                    )),
                }
            }
            key::HAND | key::FOREARM => parse_id(value).map(|_| ()).ok_or_else(|| {
                alloc::format!("{key}={:?} is not a two-digit sensor id", shortened(value))
            }),
            _ => Ok(()),
        }
    }
}

/// The range a scale key's value may take: wide enough for any 8- to
/// 24-bit sensor at any full scale, narrow enough that a typo or a
/// hostile file cannot turn every sample into noise or infinity.
fn plausible_scale(key: &str) -> (f64, f64) {
    match key {
        key::ACC_LSB_PER_G => (1.0, 1e7),
        key::GYRO_LSB_PER_DPS => (1e-2, 1e6),
        _ => (1e-5, 1e3),
    }
}

/// The most characters of its input a message quotes.
pub const QUOTED_CHARS: usize = 200;

/// At most [`QUOTED_CHARS`] characters of `text`, with "…" where it was
/// cut: what a message quotes of its input.
pub fn shortened(text: &str) -> String {
    let mut chars = text.chars();
    let mut out: String = chars.by_ref().take(QUOTED_CHARS).collect();
    if chars.next().is_some() {
        out.push('…');
    }
    out
}

fn parse_positive(value: &str) -> Option<f64> {
    value
        .trim()
        .parse::<f64>()
        .ok()
        .filter(|v| v.is_finite() && *v > 0.0)
}

fn parse_id(value: &str) -> Option<SensorId> {
    SensorId::parse(value.trim().as_bytes())
}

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

/// Writes a recording: metadata, header, rows. Reading what it wrote gives
/// back the same metadata and rows, and writing those again the same bytes.
pub struct RecordingWriter<W: fmt::Write> {
    out: W,
    /// Whether rows carry the status columns ([`HEADER_WITH_STATUS`]).
    status_columns: bool,
}

impl<W: fmt::Write> RecordingWriter<W> {
    /// Writes the metadata lines and [`HEADER`]: rows keep the v1
    /// columns only (a packet's [`Status`](crate::Status) is not written).
    pub fn new(out: W, metadata: &Metadata) -> Result<Self, fmt::Error> {
        Self::with_header(out, metadata, false)
    }

    /// Writes the metadata lines and the header, [`HEADER_WITH_STATUS`]
    /// when `status_columns` (a row then keeps what its v2 line said).
    pub fn with_header(
        mut out: W,
        metadata: &Metadata,
        status_columns: bool,
    ) -> Result<Self, fmt::Error> {
        for (key, value) in &metadata.entries {
            writeln!(out, "# {key}={value}")?;
        }
        writeln!(
            out,
            "{}",
            if status_columns {
                HEADER_WITH_STATUS
            } else {
                HEADER
            }
        )?;
        Ok(Self {
            out,
            status_columns,
        })
    }

    /// Writes rows only, to append to a recording already begun (the app
    /// stores a trial as chunks of rows; metadata and header come at
    /// export, [`HEADER_WITH_STATUS`] when a row has the status columns:
    /// see [`has_status_columns`]).
    pub fn rows_only(out: W) -> Self {
        Self {
            out,
            status_columns: true,
        }
    }

    pub fn write_row(&mut self, row: &Row) -> fmt::Result {
        if let Some(host_ms) = row.host_ms {
            // Shortest text that reads back to the same f64; exponent form
            // only where plain digits would run long (the line is bounded).
            let magnitude = host_ms.abs();
            if magnitude == 0.0 || (1e-6..1e16).contains(&magnitude) {
                write!(self.out, "{host_ms}")?;
            } else {
                write!(self.out, "{host_ms:e}")?;
            }
        }
        self.out.write_char(',')?;
        format_v1(&row.packet, &mut self.out)?;
        if let Some(status) = row.packet.status.filter(|_| self.status_columns) {
            write!(self.out, ",{},", status.sequence)?;
            if let Some(battery) = status.battery_percent {
                write!(self.out, "{battery}")?;
            }
            write!(self.out, ",{}", status.flags)?;
        }
        self.out.write_char('\n')
    }

    pub fn into_inner(self) -> W {
        self.out
    }
}

/// Whether rows written by [`RecordingWriter::rows_only`] include one with
/// the status columns (its recording then needs [`HEADER_WITH_STATUS`]).
pub fn has_status_columns(rows_text: &str) -> bool {
    rows_text
        .lines()
        .any(|l| l.bytes().filter(|&b| b == b',').count() == STATUS_COLUMNS - 1)
}

/// A whole recording in memory.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Recording {
    pub metadata: Metadata,
    pub rows: Vec<Row>,
    /// Whether the file had the header line (else: bare thesis lines).
    pub has_header: bool,
    /// Rejected rows by reason.
    pub malformed: crate::MalformedCounts,
    /// The first rejected rows (at most [`Recording::MALFORMED_LINES_KEPT`]), 1-based line and reason.
    pub malformed_lines: Vec<(u64, Malformed)>,
}

impl Recording {
    pub const MALFORMED_LINES_KEPT: usize = 20;

    /// Parses a recording held in memory (lines split on `\n`).
    pub fn parse(bytes: &[u8]) -> Result<Self, RecordingError> {
        let mut builder = RecordingBuilder::default();
        let body = bytes.strip_suffix(b"\n").unwrap_or(bytes);
        if !bytes.is_empty() {
            for line in body.split(|&b| b == b'\n') {
                builder.line(line)?;
            }
        }
        Ok(builder.finish())
    }

    /// The recording as CSV text in the header form, with the status
    /// columns when a row has a status.
    pub fn to_csv(&self) -> String {
        let status = self.rows.iter().any(|r| r.packet.status.is_some());
        let mut writer = RecordingWriter::with_header(String::new(), &self.metadata, status)
            .expect("writing to a String cannot fail");
        for row in &self.rows {
            writer
                .write_row(row)
                .expect("writing to a String cannot fail");
        }
        writer.into_inner()
    }

    /// What is mainly wrong with the rejected rows: the most frequent
    /// reason, and the line of its first row when it is among those kept.
    pub fn main_problem(&self) -> Option<(Malformed, Option<u64>)> {
        let (reason, _) = *self.malformed.by_count().first()?;
        let line = self
            .malformed_lines
            .iter()
            .find(|(_, r)| *r == reason)
            .map(|(line, _)| *line);
        Some((reason, line))
    }

    /// The distinct sensor ids, in ascending order.
    pub fn sensor_ids(&self) -> Vec<SensorId> {
        let mut ids: Vec<SensorId> = self.rows.iter().map(|r| r.packet.id).collect();
        ids.sort_unstable();
        ids.dedup();
        ids
    }
}

/// The longest line a file reader keeps, bytes: a data row is under 100,
/// a metadata line at most a trial's notes. A longer line is read past,
/// not kept ([`RecordingBuilder::cut_line`]).
pub const MAX_FILE_LINE_BYTES: usize = 64 * 1024;

/// What a file whose lines end in a carriage return alone is told.
const CR_ONLY: &str = "the lines end with a carriage return alone (an old Mac format): save the file with LF or CRLF line ends";

/// Collects a [`Recording`] line by line (shared by the in-memory and file readers).
#[derive(Default)]
pub struct RecordingBuilder {
    parser: RecordingParser,
    recording: Recording,
}

impl RecordingBuilder {
    pub fn line(&mut self, line: &[u8]) -> Result<(), RecordingError> {
        let item = self.parser.parse_line(line)?;
        self.take(item);
        Ok(())
    }

    /// A line longer than [`MAX_FILE_LINE_BYTES`], given as its first bytes.
    pub fn cut_line(&mut self, start: &[u8]) -> Result<(), RecordingError> {
        let item = self.parser.parse_cut_line(start)?;
        self.take(item);
        Ok(())
    }

    fn take(&mut self, item: Item) {
        match item {
            Item::Row(row) => self.recording.rows.push(row),
            Item::Malformed(reason) => {
                self.recording.malformed.add(reason);
                if self.recording.malformed_lines.len() < Recording::MALFORMED_LINES_KEPT {
                    self.recording
                        .malformed_lines
                        .push((self.parser.line_number(), reason));
                }
            }
            Item::Metadata | Item::Header | Item::Skipped => {}
        }
    }

    pub fn finish(mut self) -> Recording {
        self.recording.metadata = self.parser.metadata().clone();
        self.recording.has_header = self.parser.has_header();
        self.recording
    }
}

/// Builds a recording from a file given in pieces of any size, as a
/// browser reads a file in slices: lines run across pieces, and a line
/// longer than [`MAX_FILE_LINE_BYTES`] is read past as the file reader
/// reads past it ([`RecordingBuilder::cut_line`]). It holds one line of
/// the file at a time, besides the recording.
#[derive(Default)]
pub struct ChunkedReader {
    builder: RecordingBuilder,
    line: Vec<u8>,
    cut: bool,
    lines: u64,
    first_not_text: Option<u64>,
}

impl ChunkedReader {
    /// Takes the file's next piece.
    pub fn feed(&mut self, mut piece: &[u8]) -> Result<(), RecordingError> {
        while let Some(end) = piece.iter().position(|&b| b == b'\n') {
            self.keep(&piece[..end]);
            piece = &piece[end + 1..];
            self.end_line()?;
        }
        self.keep(piece);
        Ok(())
    }

    /// The first line (1-based) so far that is not UTF-8 text, if one is.
    pub fn first_line_not_text(&self) -> Option<u64> {
        self.first_not_text
    }

    /// Reads the file's last line if it has no newline: the file has ended.
    pub fn end(&mut self) -> Result<(), RecordingError> {
        if !self.line.is_empty() || self.cut {
            self.end_line()?;
        }
        Ok(())
    }

    /// Ends the file (a last line without its newline is a line).
    pub fn finish(mut self) -> Result<Recording, RecordingError> {
        self.end()?;
        Ok(self.builder.finish())
    }

    fn keep(&mut self, part: &[u8]) {
        let room = MAX_FILE_LINE_BYTES.saturating_sub(self.line.len());
        self.cut |= part.len() > room;
        self.line.extend_from_slice(&part[..part.len().min(room)]);
    }

    fn end_line(&mut self) -> Result<(), RecordingError> {
        self.lines += 1;
        // A cut line may end inside a character: only whole lines are judged.
        if self.first_not_text.is_none() && !self.cut && core::str::from_utf8(&self.line).is_err() {
            self.first_not_text = Some(self.lines);
        }
        let result = if self.cut {
            self.builder.cut_line(&self.line)
        } else {
            self.builder.line(&self.line)
        };
        self.line.clear();
        self.cut = false;
        result
    }
}

/// Reads a recording from any buffered reader (a file, standard input).
#[cfg(feature = "std")]
pub fn read(mut input: impl std::io::BufRead) -> Result<Recording, ReadError> {
    let mut builder = RecordingBuilder::default();
    let mut line = Vec::with_capacity(128);
    while let Some(cut) = read_bounded_line(&mut input, &mut line, MAX_FILE_LINE_BYTES)? {
        if cut {
            builder.cut_line(&line)?;
        } else {
            builder.line(&line)?;
        }
    }
    Ok(builder.finish())
}

/// Reads one line into `line`, its newline left out, keeping at most `max`
/// bytes of it and reading past the rest. `None` at the end of the input,
/// else whether the line was cut.
#[cfg(feature = "std")]
fn read_bounded_line(
    input: &mut impl std::io::BufRead,
    line: &mut Vec<u8>,
    max: usize,
) -> std::io::Result<Option<bool>> {
    line.clear();
    let (mut cut, mut any) = (false, false);
    loop {
        let buffer = match input.fill_buf() {
            Ok(buffer) => buffer,
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => continue,
            Err(e) => return Err(e),
        };
        if buffer.is_empty() {
            return Ok(any.then_some(cut));
        }
        any = true;
        let end = buffer.iter().position(|&b| b == b'\n');
        let part = &buffer[..end.unwrap_or(buffer.len())];
        let room = max.saturating_sub(line.len());
        cut |= part.len() > room;
        line.extend_from_slice(&part[..part.len().min(room)]);
        let used = end.map_or(buffer.len(), |i| i + 1);
        input.consume(used);
        if end.is_some() {
            return Ok(Some(cut));
        }
    }
}

/// Reading a recording file failed.
#[cfg(feature = "std")]
#[derive(Debug)]
pub enum ReadError {
    Io(std::io::Error),
    Format(RecordingError),
}

#[cfg(feature = "std")]
impl fmt::Display for ReadError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ReadError::Io(e) => write!(f, "{e}"),
            ReadError::Format(e) => write!(f, "{e}"),
        }
    }
}

#[cfg(feature = "std")]
impl std::error::Error for ReadError {}

#[cfg(feature = "std")]
impl From<std::io::Error> for ReadError {
    fn from(e: std::io::Error) -> Self {
        ReadError::Io(e)
    }
}

#[cfg(feature = "std")]
impl From<RecordingError> for ReadError {
    fn from(e: RecordingError) -> Self {
        ReadError::Format(e)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const EXAMPLE: &str = "# acc_lsb_per_g=8192\n# hand=12\n# forearm=11\n# rig=bench 3\n\
        host_ms,sensor,timestamp,ax,ay,az,gx,gy,gz,mx,my,mz\n\
        181751.8,11,21283,68,213,16283,-103,-120,42,123,-28,194\n\
        ,12,-5,0,0,8192,0,0,0,0,0,0\n";

    #[test]
    fn reads_metadata_header_and_rows() {
        let rec = Recording::parse(EXAMPLE.as_bytes()).unwrap();
        assert!(rec.has_header);
        assert_eq!(rec.metadata.scale().acc_lsb_per_g, 8192.0);
        assert_eq!(rec.metadata.scale().gyro_lsb_per_dps, 131.0);
        assert_eq!(rec.metadata.hand(), SensorId::from_number(12));
        assert_eq!(rec.metadata.forearm(), SensorId::from_number(11));
        assert_eq!(rec.metadata.get("rig"), Some("bench 3"));
        assert_eq!(rec.rows.len(), 2);
        assert_eq!(rec.rows[0].host_ms, Some(181751.8));
        assert_eq!(rec.rows[1].host_ms, None);
        assert_eq!(rec.rows[1].packet.timestamp_ms, -5);
    }

    #[test]
    fn writes_back_exactly_what_it_read() {
        let rec = Recording::parse(EXAMPLE.as_bytes()).unwrap();
        assert_eq!(rec.to_csv(), EXAMPLE);
    }

    #[test]
    fn bare_thesis_lines_are_a_recording_and_noise_is_counted() {
        let text = "3,42,123,-28,194\r\n11,0,1,2,3,4,5,6,7,8,9\r\n12,0,1,2,3,4,5,6,7,8,9\r\n";
        let rec = Recording::parse(text.as_bytes()).unwrap();
        assert!(!rec.has_header);
        assert_eq!(rec.rows.len(), 2);
        assert_eq!(rec.malformed.get(Malformed::FieldCount), 1);
        assert_eq!(rec.malformed_lines, [(1, Malformed::FieldCount)]);
        assert_eq!(rec.sensor_ids().len(), 2);
    }

    #[test]
    fn a_raw_capture_reads_v2_lines_and_v1_mixed_and_skips_the_dongles_counters() {
        use crate::packet::{Packet, Status};
        let v2 = |sensor: u8, sequence: u16, timestamp_ms: i16| {
            let mut line = String::new();
            crate::line::format_v2(
                &Packet {
                    id: SensorId::from_number(sensor).unwrap(),
                    timestamp_ms,
                    accel: [1, 2, 3],
                    gyro: [4, 5, 6],
                    mag: [7, 8, 9],
                    status: Some(Status {
                        sequence,
                        battery_percent: Some(80),
                        flags: 0,
                    }),
                },
                &mut line,
            )
            .unwrap();
            line
        };
        let first = v2(11, 7, 100);
        let corrupted = v2(12, 7, 100).replace(",7,8,9,", ",7,8,0,");
        let text = format!(
            "{first}\r\ndongle,received=1,corrupted=0,dropped=0\r\n12,100,1,2,3,4,5,6,7,8,9\r\n{}\r\n{corrupted}\r\n",
            v2(11, 8, 110)
        );
        let rec = Recording::parse(text.as_bytes()).unwrap();
        assert!(!rec.has_header);
        assert_eq!(rec.rows.len(), 3, "two v2 lines and one v1");
        assert_eq!(rec.rows[0].packet.status.map(|s| s.sequence), Some(7));
        assert_eq!(rec.rows[1].packet.status, None, "the v1 line");
        assert_eq!(rec.rows[2].packet.timestamp_ms, 110);
        assert_eq!(
            rec.malformed.total(),
            1,
            "the dongle's counters are not malformed"
        );
        assert_eq!(rec.malformed_lines, [(5, Malformed::BadChecksum)]);
    }

    #[test]
    fn a_file_read_in_pieces_of_any_size_reads_as_read_whole() {
        let text = format!(
            "\u{feff}# patient=CP-01\n{HEADER}\n10,11,1,2,3,4,5,6,7,8,9,10\r\n20,11,2,2,3,4,5,6,7,8,9,10\n30,11,x\n{}\n40,11,3,2,3,4,5,6,7,8,9,10",
            "9".repeat(MAX_FILE_LINE_BYTES + 5)
        );
        let whole = read(text.as_bytes()).unwrap();
        assert_eq!(whole.rows.len(), 3);
        for size in [1, 7, 64, MAX_FILE_LINE_BYTES + 1, text.len()] {
            let mut reader = ChunkedReader::default();
            for piece in text.as_bytes().chunks(size) {
                reader.feed(piece).unwrap();
            }
            assert_eq!(reader.first_line_not_text(), None);
            assert_eq!(reader.finish().unwrap(), whole, "pieces of {size} bytes");
        }
        let mut binary = ChunkedReader::default();
        binary
            .feed(b"11,0,1,2,3,4,5,6,7,8,9\n\xff\xfe\x00\n")
            .unwrap();
        assert_eq!(binary.first_line_not_text(), Some(2));
    }

    #[test]
    fn a_byte_order_mark_opens_the_file_and_nowhere_else() {
        let text = format!("\u{feff}# patient=CP-01\n{HEADER}\n10,11,1,2,3,4,5,6,7,8,9,10\n");
        let rec = Recording::parse(text.as_bytes()).unwrap();
        assert_eq!(rec.metadata.get("patient"), Some("CP-01"));
        assert_eq!(rec.rows.len(), 1);
        let text = format!("\u{feff}{HEADER}\n10,11,1,2,3,4,5,6,7,8,9,10\n");
        assert_eq!(Recording::parse(text.as_bytes()).unwrap().rows.len(), 1);
    }

    #[test]
    fn scales_no_sensor_has_are_refused_with_their_key() {
        for line in [
            "# gyro_lsb_per_dps=1e-308\n",
            "# acc_lsb_per_g=1e308\n",
            "# gyro_lsb_per_dps=NaN\n",
            "# acc_lsb_per_g=inf\n",
        ] {
            let err = Recording::parse(line.as_bytes()).unwrap_err();
            assert!(err.message.contains("_lsb_per_"), "{line}: {}", err.message);
        }
        assert!(Recording::parse(b"# gyro_lsb_per_dps=16.4\n# acc_lsb_per_g=2048\n").is_ok());
    }

    #[test]
    fn quoted_numbers_from_a_spreadsheet_read_as_numbers() {
        let text = format!("{HEADER}\n\"10.5\",\"11\",1,2,3,4,5,6,7,8,9,10\n");
        let rec = Recording::parse(text.as_bytes()).unwrap();
        assert_eq!(rec.rows[0].host_ms, Some(10.5));
        assert_eq!(rec.rows[0].packet.id.number(), 11);
    }

    #[test]
    fn bad_rows_are_counted_with_their_line() {
        let text = format!("# a=b\n{HEADER}\n1,11,1,2,3\nx,11,1,2,3,4,5,6,7,8,9,10\n1,11,1,2,3,4,5,6,7,8,9,99999\n");
        let rec = Recording::parse(text.as_bytes()).unwrap();
        assert!(rec.rows.is_empty());
        assert_eq!(
            rec.malformed_lines,
            [
                (3, Malformed::FieldCount),
                (4, Malformed::NotANumber),
                (5, Malformed::OutOfRange)
            ]
        );
    }

    #[test]
    fn fatal_errors_name_the_line() {
        let err = Recording::parse(b"# hand=1\n").unwrap_err();
        assert_eq!(err.line, 1);
        assert!(err.message.contains("hand"), "{}", err.message);
        let err = Recording::parse(b"# x=1\nhost_ms,sensor,time\n").unwrap_err();
        assert_eq!(err.line, 2);
        assert!(err.to_string().starts_with("line 2: the header must be"));
        let err = Recording::parse(b"# gyro_lsb_per_dps=-3\n").unwrap_err();
        assert!(err.message.contains("gyro_lsb_per_dps"));
    }

    #[test]
    fn comments_after_data_and_blank_lines_are_skipped() {
        let text = format!("{HEADER}\n\n1,11,1,2,3,4,5,6,7,8,9,10\n# note\n");
        let rec = Recording::parse(text.as_bytes()).unwrap();
        assert_eq!(rec.rows.len(), 1);
        assert_eq!(rec.malformed.total(), 0);
    }

    /// The file reader, as `jointlab` uses it.
    fn read_text(text: &[u8]) -> Result<Recording, RecordingError> {
        match read(std::io::BufReader::with_capacity(4096, text)) {
            Ok(rec) => Ok(rec),
            Err(ReadError::Format(e)) => Err(e),
            Err(ReadError::Io(e)) => panic!("{e}"),
        }
    }

    #[test]
    fn a_huge_data_row_is_read_past_and_counted_not_kept() {
        let row = "10,11,1,2,3,4,5,6,7,8,9,10\n";
        let huge = "7".repeat(3 * MAX_FILE_LINE_BYTES);
        let text = format!("{HEADER}\n{row}{huge}\n{row}");
        let rec = read_text(text.as_bytes()).unwrap();
        assert_eq!(rec.rows.len(), 2, "the rows either side are read");
        assert_eq!(rec.malformed.get(Malformed::TooLong), 1);
        assert_eq!(rec.malformed_lines, vec![(3, Malformed::TooLong)]);
        // Of the huge line, only the first MAX_FILE_LINE_BYTES are held.
        let mut input = std::io::BufReader::with_capacity(4096, text.as_bytes());
        let mut line = Vec::new();
        let cuts: Vec<(bool, usize)> = core::iter::from_fn(|| {
            read_bounded_line(&mut input, &mut line, MAX_FILE_LINE_BYTES)
                .unwrap()
                .map(|cut| (cut, line.len()))
        })
        .collect();
        assert_eq!(
            cuts,
            vec![
                (false, HEADER.len()),
                (false, row.len() - 1),
                (true, MAX_FILE_LINE_BYTES),
                (false, row.len() - 1)
            ]
        );
        assert!(
            line.capacity() < 2 * MAX_FILE_LINE_BYTES,
            "{} bytes held",
            line.capacity()
        );
    }

    #[test]
    fn a_metadata_line_too_long_to_keep_is_an_error_naming_its_line() {
        let text = format!(
            "# a=b\n# notes={}\n{HEADER}\n",
            "x".repeat(MAX_FILE_LINE_BYTES)
        );
        let err = read_text(text.as_bytes()).unwrap_err();
        assert_eq!(err.line, 2);
        assert!(err.message.contains("longer than 64 KiB"), "{err}");
        // Under the limit it is kept whole.
        let notes = "x".repeat(MAX_FILE_LINE_BYTES - 10);
        let text = format!("# notes={notes}\n{HEADER}\n10,11,1,2,3,4,5,6,7,8,9,10\n");
        assert_eq!(
            read_text(text.as_bytes()).unwrap().metadata.get("notes"),
            Some(notes.as_str())
        );
    }

    #[test]
    fn carriage_return_line_ends_are_named_not_quoted() {
        let rows = "10,11,1,2,3,4,5,6,7,8,9,10\r".repeat(50_000);
        let text = format!("# hand=11\r{HEADER}\r{rows}");
        for err in [
            read_text(text.as_bytes()).unwrap_err(),
            Recording::parse(text.as_bytes()).unwrap_err(),
        ] {
            assert_eq!(err.line, 1);
            assert!(err.message.contains("carriage return alone"), "{err}");
            assert!(
                err.to_string().len() < 300,
                "{} bytes",
                err.to_string().len()
            );
        }
    }

    #[test]
    fn a_message_quotes_at_most_200_characters_of_its_input() {
        let long = "y".repeat(10_000);
        let header = format!("host_ms,{long}\n");
        let hand = format!("# hand={long}\n{HEADER}\n");
        let scale = format!("# acc_lsb_per_g={long}\n{HEADER}\n");
        for text in [header, hand, scale] {
            let err = read_text(text.as_bytes()).unwrap_err();
            let shown = err.to_string();
            assert!(shown.contains('…'), "{shown}");
            assert!(
                shown.chars().filter(|&c| c == 'y').count() <= QUOTED_CHARS,
                "{shown}"
            );
            assert_eq!(err, Recording::parse(text.as_bytes()).unwrap_err());
        }
    }

    #[test]
    fn the_status_columns_keep_what_v2_lines_said_and_v1_rows_stay_valid() {
        use crate::Status;
        let text = format!(
            "# hand=11\n{HEADER_WITH_STATUS}\n\
             10,11,1,2,3,4,5,6,7,8,9,10,65535,87,1\n\
             20,12,2,2,3,4,5,6,7,8,9,10\n\
             30,11,3,2,3,4,5,6,7,8,9,10,0,,6\n\
             40,11,4,2,3,4,5,6,7,8,9,10,7,101,0\n\
             50,11,5,2,3,4,5,6,7,8,9,10,x,1,0\n\
             60,11,6,2,3,4,5,6,7,8,9,10,1,1\n"
        );
        let r = Recording::parse(text.as_bytes()).unwrap();
        let status: Vec<Option<Status>> = r.rows.iter().map(|r| r.packet.status).collect();
        assert_eq!(
            status,
            [
                Some(Status {
                    sequence: 65535,
                    battery_percent: Some(87),
                    flags: Status::IMU_ERROR
                }),
                None,
                Some(Status {
                    sequence: 0,
                    battery_percent: None,
                    flags: Status::GYRO_SATURATED | Status::ACCEL_SATURATED
                }),
            ]
        );
        assert_eq!(
            r.malformed.get(Malformed::OutOfRange),
            1,
            "a battery over 100 %"
        );
        assert_eq!(r.malformed.get(Malformed::NotANumber), 1);
        assert_eq!(r.malformed.get(Malformed::FieldCount), 1);
        // Written back: the same bytes for what was read.
        let again = Recording::parse(r.to_csv().as_bytes()).unwrap();
        assert_eq!(again.rows, r.rows);
        assert!(r.to_csv().contains(HEADER_WITH_STATUS));
        let mut rows = RecordingWriter::rows_only(String::new());
        r.rows.iter().for_each(|row| rows.write_row(row).unwrap());
        assert!(has_status_columns(&rows.into_inner()));
        // Under the v1 header, the status columns are a wrong field count,
        // and a writer of that header leaves a status out.
        let v1 = format!("{HEADER}\n10,11,1,2,3,4,5,6,7,8,9,10,65535,87,1\n");
        assert_eq!(
            Recording::parse(v1.as_bytes())
                .unwrap()
                .malformed
                .get(Malformed::FieldCount),
            1
        );
        let mut w = RecordingWriter::new(String::new(), &Metadata::default()).unwrap();
        w.write_row(&r.rows[0]).unwrap();
        assert!(!has_status_columns(&w.into_inner()));
    }
}
