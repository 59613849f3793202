//! Reading a whole file: bounded lines, chunks as the browser hands them,
//! and the recording they build.

use super::parse::{Item, RecordingError, RecordingParser, Row, MAX_FILE_LINE_BYTES};
use super::Recording;
use alloc::vec::Vec;
#[cfg(feature = "std")]
use core::fmt;

/// Collects a [`Recording`] line by line (shared by the in-memory and file readers).
#[derive(Default)]
pub struct RecordingBuilder {
    parser: RecordingParser,
    recording: Recording,
}

impl RecordingBuilder {
    pub fn line(&mut self, line: &[u8]) -> Result<(), RecordingError> {
        let item = self.parser.parse_line(line)?;
        if let Some(row) = self.take(item) {
            self.recording.rows.push(row);
        }
        Ok(())
    }

    /// A line longer than [`MAX_FILE_LINE_BYTES`], given as its first bytes.
    pub fn cut_line(&mut self, start: &[u8]) -> Result<(), RecordingError> {
        let item = self.parser.parse_cut_line(start)?;
        self.take(item);
        Ok(())
    }

    /// A line whose row, if it is one, goes to the caller instead of the recording.
    #[cfg(feature = "std")]
    fn line_row(&mut self, line: &[u8]) -> Result<Option<Row>, RecordingError> {
        let item = self.parser.parse_line(line)?;
        Ok(self.take(item))
    }

    /// Counts a malformed row; gives a row back.
    fn take(&mut self, item: Item) -> Option<Row> {
        match item {
            Item::Row(row) => return Some(row),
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
        None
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
pub fn read(input: impl std::io::BufRead) -> Result<Recording, ReadError> {
    let mut rows = Vec::new();
    let recording = read_rows(input, &mut |row| rows.push(row))?;
    Ok(Recording { rows, ..recording })
}

/// Reads a recording from any buffered reader as [`read`] does, but hands
/// each row to `row` as it is read instead of keeping it: the recording
/// returned has no rows, and the memory held is one line's.
#[cfg(feature = "std")]
pub fn read_rows(
    mut input: impl std::io::BufRead,
    row: &mut impl FnMut(Row),
) -> Result<Recording, ReadError> {
    let mut builder = RecordingBuilder::default();
    let mut line = Vec::with_capacity(128);
    while let Some(cut) = read_bounded_line(&mut input, &mut line, MAX_FILE_LINE_BYTES)? {
        if cut {
            builder.cut_line(&line)?;
        } else if let Some(r) = builder.line_row(&line)? {
            row(r);
        }
    }
    Ok(builder.finish())
}

/// Reads one line into `line`, its newline left out, keeping at most `max`
/// bytes of it and reading past the rest. `None` at the end of the input,
/// else whether the line was cut.
#[cfg(feature = "std")]
pub(super) fn read_bounded_line(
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
