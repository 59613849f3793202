//! The backup file: `gzip(JSON lines)`, optionally inside an [`Envelope`].
//!
//! Line 1 is the [`Header`]; then one line per record, each trial followed
//! by its chunks; the last line is `{"end":{"records":N}}`, so a file cut
//! short is told from a complete one.

use crate::{CalibrationRecord, Chunk, Patient, Study, Trial, UnitRecord};
use flate2::read::GzDecoder;
use flate2::write::GzEncoder;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::fmt;
use std::io::{BufRead, BufReader, Read, Write as _};

/// The header's `format`: what says a file is a JointLab backup.
pub const FORMAT: &str = "jointlab-backup";
/// The newest version of the format this code writes and reads.
pub const VERSION: u32 = 1;

/// A line longer than this is not part of a backup (a chunk's line is some
/// kilobytes; a trial's record with its markers, some hundred).
const MAX_LINE_BYTES: usize = 64 << 20;
/// Decompressed bytes read at most: a gzip bomb is refused, naming the cap.
const MAX_TOTAL_BYTES: u64 = 4 << 30;

/// The first line of a backup.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Header {
    pub format: String,
    pub version: u32,
    /// The database schema the records come from (`src/store/schema.rs`).
    pub schema: u32,
    pub created_epoch_ms: f64,
    /// The app's version that wrote it.
    pub app: String,
}

/// One of this device's settings (a `localStorage` entry of the app's).
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Setting {
    pub key: String,
    pub value: String,
}

/// Everything a store holds; a trial's chunks by the trial's key.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Contents {
    pub studies: Vec<Study>,
    pub patients: Vec<Patient>,
    pub trials: Vec<Trial>,
    pub chunks: BTreeMap<u32, Vec<Chunk>>,
    pub calibrations: Vec<CalibrationRecord>,
    pub units: Vec<UnitRecord>,
    pub settings: Vec<Setting>,
}

impl Contents {
    /// Records counted as the end line counts them (chunks included).
    pub fn records(&self) -> u64 {
        (self.studies.len()
            + self.patients.len()
            + self.trials.len()
            + self.chunks.values().map(Vec::len).sum::<usize>()
            + self.calibrations.len()
            + self.units.len()
            + self.settings.len()) as u64
    }
}

/// One line after the header.
#[derive(Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
enum Line {
    Study(Study),
    Patient(Patient),
    Trial(Box<Trial>),
    Chunk(Chunk),
    Calibration(CalibrationRecord),
    Unit(Box<UnitRecord>),
    Setting(Setting),
    End { records: u64 },
}

/// Why a file cannot be restored, in words; `line` is 1-based, in the
/// decompressed text.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct BackupError {
    pub line: Option<u64>,
    pub message: String,
}

impl BackupError {
    fn at(line: u64, message: impl Into<String>) -> Self {
        BackupError {
            line: Some(line),
            message: message.into(),
        }
    }

    fn whole(message: impl Into<String>) -> Self {
        BackupError {
            line: None,
            message: message.into(),
        }
    }
}

impl fmt::Display for BackupError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.line {
            Some(line) => write!(f, "line {line}: {}", self.message),
            None => f.write_str(&self.message),
        }
    }
}

impl std::error::Error for BackupError {}

/// Writes a backup record by record, compressing as it goes (the
/// plaintext is never held whole).
struct BackupWriter {
    gz: GzEncoder<Vec<u8>>,
    records: u64,
}

impl BackupWriter {
    fn new(header: &Header) -> Self {
        let mut writer = BackupWriter {
            gz: GzEncoder::new(Vec::new(), flate2::Compression::fast()),
            records: 0,
        };
        writer.line(header);
        writer
    }

    fn line<T: Serialize>(&mut self, value: &T) {
        // Writing JSON of these types into a Vec cannot fail.
        let _ = serde_json::to_writer(&mut self.gz, value);
        let _ = self.gz.write_all(b"\n");
    }

    fn record(&mut self, line: &Line) {
        self.line(line);
        self.records += 1;
    }

    fn study(&mut self, study: &Study) {
        self.record(&Line::Study(study.clone()));
    }

    fn patient(&mut self, patient: &Patient) {
        self.record(&Line::Patient(patient.clone()));
    }

    /// A trial; its chunks follow with [`BackupWriter::chunk`].
    fn trial(&mut self, trial: &Trial) {
        self.record(&Line::Trial(Box::new(trial.clone())));
    }

    fn chunk(&mut self, chunk: Chunk) {
        self.record(&Line::Chunk(chunk));
    }

    fn calibration(&mut self, record: &CalibrationRecord) {
        self.record(&Line::Calibration(record.clone()));
    }

    fn unit(&mut self, record: &UnitRecord) {
        self.record(&Line::Unit(Box::new(record.clone())));
    }

    fn setting(&mut self, setting: &Setting) {
        self.record(&Line::Setting(setting.clone()));
    }

    /// The end line, and the file's bytes (gzip).
    fn finish(mut self) -> Vec<u8> {
        let records = self.records;
        self.line(&Line::End { records });
        // Finishing a gzip stream into a Vec cannot fail.
        self.gz.finish().unwrap_or_default()
    }
}

/// The whole of `contents` as a backup's bytes (gzip): its studies,
/// patients, each trial followed by its chunks, calibrations, units and
/// settings, in that order.
pub fn write(header: &Header, contents: &Contents) -> Vec<u8> {
    let mut writer = BackupWriter::new(header);
    contents.studies.iter().for_each(|s| writer.study(s));
    contents.patients.iter().for_each(|p| writer.patient(p));
    for trial in &contents.trials {
        writer.trial(trial);
        let chunks = trial.id.and_then(|id| contents.chunks.get(&id));
        chunks
            .into_iter()
            .flatten()
            .for_each(|c| writer.chunk(c.clone()));
    }
    contents
        .calibrations
        .iter()
        .for_each(|c| writer.calibration(c));
    contents.units.iter().for_each(|u| writer.unit(u));
    contents.settings.iter().for_each(|s| writer.setting(s));
    writer.finish()
}

/// Reads a backup's bytes (gzip, already out of any [`Envelope`]): the
/// header and every record, or the first reason it cannot be restored.
pub fn read(bytes: &[u8]) -> Result<(Header, Contents), BackupError> {
    if !crate::file_kind::is_gzip(bytes) {
        return Err(not_a_backup());
    }
    let mut reader = BufReader::new(GzDecoder::new(bytes).take(MAX_TOTAL_BYTES + 1)).take(u64::MAX);
    let mut buffer = Vec::new();
    let mut number = 0u64;
    let mut next_line = |buffer: &mut Vec<u8>| -> Result<bool, BackupError> {
        buffer.clear();
        number += 1;
        let read = (&mut reader)
            .take(MAX_LINE_BYTES as u64 + 1)
            .read_until(b'\n', buffer)
            .map_err(|_| cut_short(number))?;
        if buffer.len() > MAX_LINE_BYTES {
            return Err(BackupError::at(
                number,
                "a line longer than 64 MiB: not a backup",
            ));
        }
        Ok(read > 0)
    };
    if !next_line(&mut buffer)? {
        return Err(not_a_backup());
    }
    let header: Header = serde_json::from_slice(&buffer).map_err(|_| not_a_backup())?;
    if header.format != FORMAT {
        return Err(not_a_backup());
    }
    if header.version > VERSION {
        return Err(BackupError::whole(format!(
            "this backup was made by a newer JointLab (backup format {}; this app reads up to {VERSION}): open it with the newer version",
            header.version
        )));
    }
    let mut contents = Contents::default();
    let mut line_number = 1u64;
    let mut last_trial: Option<u32> = None;
    let mut total = 0u64;
    loop {
        line_number += 1;
        if !next_line(&mut buffer)? {
            return Err(cut_short(line_number));
        }
        total += buffer.len() as u64;
        if total > MAX_TOTAL_BYTES {
            return Err(BackupError::whole(
                "the backup inflates past 4 GiB, more than a backup holds",
            ));
        }
        let line: Line = serde_json::from_slice(&buffer).map_err(|e| {
            if buffer.last() == Some(&b'\n') {
                BackupError::at(line_number, format!("not a backup record ({e})"))
            } else {
                cut_short(line_number)
            }
        })?;
        match line {
            Line::Study(s) => contents.studies.push(s),
            Line::Patient(p) => contents.patients.push(p),
            Line::Trial(t) => {
                last_trial = t.id;
                contents.trials.push(*t);
            }
            Line::Chunk(c) => {
                if last_trial != Some(c.trial_id) {
                    return Err(BackupError::at(
                        line_number,
                        "a chunk that does not follow its trial",
                    ));
                }
                contents.chunks.entry(c.trial_id).or_default().push(c);
            }
            Line::Calibration(c) => contents.calibrations.push(c),
            Line::Unit(u) => contents.units.push(*u),
            Line::Setting(s) => contents.settings.push(s),
            Line::End { records } => {
                if records != contents.records() {
                    return Err(BackupError::at(
                        line_number,
                        format!(
                            "the backup says it holds {records} records but {} were read",
                            contents.records()
                        ),
                    ));
                }
                // The gzip trailer (its checksum) is read too: a copy cut
                // anywhere is told.
                buffer.clear();
                match reader.read_to_end(&mut buffer) {
                    Ok(0) => return Ok((header, contents)),
                    Ok(_) => {
                        return Err(BackupError::at(line_number + 1, "text after the end line"))
                    }
                    Err(_) => return Err(cut_short(line_number + 1)),
                }
            }
        }
    }
}

fn not_a_backup() -> BackupError {
    BackupError::whole("this file is not a JointLab backup")
}

fn cut_short(line: u64) -> BackupError {
    BackupError::at(
        line,
        "the backup is cut short (an incomplete copy or download): nothing was restored from it",
    )
}

/// The envelope of an encrypted backup: a magic line, the PBKDF2
/// iterations (u32, big-endian), a 16-byte salt and a 12-byte AES-GCM
/// nonce, then the ciphertext of the gzip. The key is PBKDF2-SHA-256 of
/// the passphrase to 256 bits; AES-GCM's tag makes a wrong passphrase and
/// a damaged file both fail to open.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Envelope<'a> {
    /// Not encrypted: the gzip itself.
    Plain(&'a [u8]),
    Encrypted {
        iterations: u32,
        salt: &'a [u8; 16],
        nonce: &'a [u8; 12],
        ciphertext: &'a [u8],
    },
}

impl<'a> Envelope<'a> {
    /// The first bytes of an encrypted backup.
    pub const MAGIC: &'static [u8; 12] = b"JLBACKUP-GCM";
    /// PBKDF2 iterations of new backups (OWASP's figure for SHA-256).
    pub const ITERATIONS: u32 = 600_000;
    /// Fewer iterations than this, or more than [`Envelope::MAX_ITERATIONS`], are refused as damage.
    const MIN_ITERATIONS: u32 = 100_000;
    const MAX_ITERATIONS: u32 = 10_000_000;

    /// What `bytes` are; an encrypted file too short for its envelope is an error.
    pub fn open(bytes: &'a [u8]) -> Result<Self, BackupError> {
        let Some(rest) = bytes.strip_prefix(Self::MAGIC.as_slice()) else {
            return Ok(Envelope::Plain(bytes));
        };
        let damaged = || BackupError::whole("the encrypted backup is damaged or cut short");
        let (iterations, rest) = rest.split_first_chunk::<4>().ok_or_else(damaged)?;
        let (salt, rest) = rest.split_first_chunk::<16>().ok_or_else(damaged)?;
        let (nonce, ciphertext) = rest.split_first_chunk::<12>().ok_or_else(damaged)?;
        let iterations = u32::from_be_bytes(*iterations);
        if !(Self::MIN_ITERATIONS..=Self::MAX_ITERATIONS).contains(&iterations)
            || ciphertext.len() < 16
        {
            return Err(damaged());
        }
        Ok(Envelope::Encrypted {
            iterations,
            salt,
            nonce,
            ciphertext,
        })
    }

    /// The bytes before the ciphertext of an encrypted backup.
    pub fn sealed_prefix(iterations: u32, salt: &[u8; 16], nonce: &[u8; 12]) -> Vec<u8> {
        let mut out = Self::MAGIC.to_vec();
        out.extend_from_slice(&iterations.to_be_bytes());
        out.extend_from_slice(salt);
        out.extend_from_slice(nonce);
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::TrialStatus;

    fn header(version: u32) -> Header {
        Header {
            format: FORMAT.into(),
            version,
            schema: 4,
            created_epoch_ms: 1.0e12,
            app: "test".into(),
        }
    }

    fn contents() -> Contents {
        let patient = Patient {
            id: Some(3),
            study_id: Some(1),
            code: "P-07".into(),
            name: Some("Ada".into()),
            ..Patient::with_code("P-07")
        };
        let trial = Trial {
            id: Some(9),
            patient_id: 3,
            ..Trial::new(3, "Flexion", TrialStatus::Complete, 1.7e12, "serial")
        };
        let chunk = |seq| Chunk {
            trial_id: 9,
            seq,
            rows: 1,
            text: format!("11,{seq},1,2,3,4,5,6,7,8,9,0.0\n"),
        };
        let mut chunks = BTreeMap::new();
        chunks.insert(9, vec![chunk(0), chunk(1)]);
        Contents {
            studies: vec![Study {
                id: Some(1),
                ..Study::default_study()
            }],
            patients: vec![patient],
            trials: vec![trial],
            chunks,
            settings: vec![Setting {
                key: "jointlab.baud".into(),
                value: "500000".into(),
            }],
            ..Contents::default()
        }
    }

    #[test]
    fn a_backup_reads_back_every_record_as_written() {
        let bytes = write(&header(VERSION), &contents());
        let (h, c) = read(&bytes).unwrap();
        assert_eq!(h, header(VERSION));
        assert_eq!(c, contents());
    }

    #[test]
    fn numbers_read_back_to_the_bit() {
        let mut c = contents();
        for k in 1..2000u32 {
            let mut t = c.trials[0].clone();
            t.id = Some(100 + k);
            t.duration_s = f64::from(k) / 7.0 * 1.0e-3 + 1.0e-9 * f64::from(k).sqrt();
            c.trials.push(t);
        }
        let (_, read_back) = read(&write(&header(VERSION), &c)).unwrap();
        for (a, b) in c.trials.iter().zip(&read_back.trials) {
            assert_eq!(a.duration_s.to_bits(), b.duration_s.to_bits());
        }
    }

    #[test]
    fn a_cut_short_newer_or_foreign_file_is_refused_in_words() {
        let bytes = write(&header(VERSION), &contents());
        for cut in [bytes.len() - 9, bytes.len() / 2, 20] {
            let e = read(&bytes[..cut]).unwrap_err();
            assert!(e.message.contains("cut short"), "{cut}: {e}");
        }
        let newer = read(&write(&header(VERSION + 1), &contents())).unwrap_err();
        assert!(newer.message.contains("newer JointLab"), "{newer}");
        for foreign in [&b"time_s,flexion\n1,2\n"[..], b"PK\x03\x04zip", b""] {
            assert_eq!(read(foreign).unwrap_err(), not_a_backup());
        }
        let mut gz = GzEncoder::new(Vec::new(), flate2::Compression::fast());
        gz.write_all(b"# hand=11\ntimestamp_ms\n").unwrap();
        assert_eq!(read(&gz.finish().unwrap()).unwrap_err(), not_a_backup());
    }

    #[test]
    fn the_end_line_counts_the_records() {
        let mut c = contents();
        let bytes = write(&header(VERSION), &c);
        let (_, read_back) = read(&bytes).unwrap();
        assert_eq!(read_back.records(), 5 + 1);
        // A record dropped from the middle is found by the count.
        c.settings.clear();
        let mut w = BackupWriter::new(&header(VERSION));
        w.records = 1;
        c.studies.iter().for_each(|s| w.study(s));
        let e = read(&w.finish()).unwrap_err();
        assert!(e.message.contains("holds 2 records but 1"), "{e}");
    }

    #[test]
    fn an_envelope_round_trips_and_damage_is_named() {
        let salt = [7u8; 16];
        let nonce = [9u8; 12];
        let mut sealed = Envelope::sealed_prefix(Envelope::ITERATIONS, &salt, &nonce);
        sealed.extend_from_slice(&[1u8; 40]);
        match Envelope::open(&sealed).unwrap() {
            Envelope::Encrypted {
                iterations,
                salt: s,
                nonce: n,
                ciphertext,
            } => {
                assert_eq!((iterations, s, n), (Envelope::ITERATIONS, &salt, &nonce));
                assert_eq!(ciphertext, &[1u8; 40]);
            }
            other => panic!("{other:?}"),
        }
        assert_eq!(
            Envelope::open(b"\x1f\x8brest").unwrap(),
            Envelope::Plain(b"\x1f\x8brest")
        );
        let e = Envelope::open(&sealed[..30]).unwrap_err();
        assert!(e.message.contains("damaged"), "{e}");
        let mut few = Envelope::sealed_prefix(10, &salt, &nonce);
        few.extend_from_slice(&[1u8; 40]);
        assert!(Envelope::open(&few).is_err());
    }
}
