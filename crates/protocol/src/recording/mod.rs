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
//!
//! | file | owns |
//! | --- | --- |
//! | [`key`] | the metadata keys `docs/formats.md` names |
//! | `metadata.rs` | the `# key=value` lines, checked, and quoting input in messages |
//! | `parse.rs` | one line at a time: rows, their columns, the fatal errors |
//! | `read.rs` | whole files: bounded lines, the browser's chunks, the recording they build |
//! | `write.rs` | writing metadata, header and rows |

pub mod key;
mod metadata;
mod parse;
mod read;
mod write;

pub use metadata::{shortened, Metadata, QUOTED_CHARS};
pub use parse::{Item, RecordingError, RecordingParser, Row, MAX_FILE_LINE_BYTES};
#[cfg(feature = "std")]
pub use read::{read, read_rows, ReadError};
pub use read::{ChunkedReader, RecordingBuilder};
pub use write::{has_status_columns, RecordingWriter};

use crate::line::V1_FIELDS;
use crate::malformed::Malformed;
use crate::packet::SensorId;
use alloc::string::String;
use alloc::vec::Vec;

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

#[cfg(test)]
mod tests {
    use super::read::read_bounded_line;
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

    #[cfg(feature = "std")]
    #[test]
    fn rows_read_in_a_stream_are_the_rows_read_whole() {
        let text = format!(
            "{EXAMPLE}12,7,1,2\nnot a row\n{}",
            EXAMPLE.lines().last().unwrap()
        );
        let whole = Recording::parse(text.as_bytes()).unwrap();
        let mut rows = Vec::new();
        let head = read_rows(text.as_bytes(), &mut |row| rows.push(row)).unwrap();
        assert!(!whole.rows.is_empty() && whole.malformed.total() == 2);
        assert_eq!(rows, whole.rows);
        assert_eq!(Recording { rows, ..head }, whole);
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
