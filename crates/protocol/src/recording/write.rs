//! Writing a recording: metadata, header and rows.

use super::metadata::Metadata;
use super::parse::Row;
use super::{HEADER, HEADER_WITH_STATUS, STATUS_COLUMNS};
use crate::line::format_v1;
use core::fmt;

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
