//! The stored records. Each is one IndexedDB value (serde), so every field
//! added later must have a serde default: old records must still read.
//!
//! Times: `*_epoch_ms` are wall-clock milliseconds since 1970 (identifying,
//! kept on the device); `*_s` inside a trial are seconds since its start.

pub use crate::rom::{DeviationRange, DeviationReading, RadialUlnar, RangeOfMotion};
pub use crate::side::{Side, WristSide};
use crate::trial_protocol::TrialProtocol;
use jointlab_fusion::Role;
use jointlab_protocol::recording::key;
use jointlab_protocol::SensorId;
use serde::{Deserialize, Serialize};
use std::fmt;

/// The longest study code, characters.
pub const MAX_CODE_CHARS: usize = 40;
/// A study offers at least this many trial types (the thesis's terminal had 10).
pub const MIN_TRIAL_TYPES: usize = 10;

/// A research study: its trial types and their default sensor roles.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Study {
    /// Assigned by the store.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub id: Option<u32>,
    pub name: String,
    pub trial_types: Vec<TrialType>,
}

impl Study {
    /// The study every new database starts with: ten trial types from the
    /// thesis's clinical protocol, hand sensor 11 and forearm 12.
    pub fn default_study() -> Study {
        let names = [
            "Active range of motion",
            "Passive range of motion",
            "Shaking task",
            "Flexion-extension repetitions",
            "Reach and grasp",
            "Drinking from a cup",
            "Writing",
            "Box and blocks",
            "Rest, hand on the table",
            "Free activity",
        ];
        Study {
            id: None,
            name: "Default study".into(),
            trial_types: names
                .iter()
                .map(|n| TrialType {
                    name: (*n).into(),
                    hand: Some("11".into()),
                    forearm: Some("12".into()),
                    protocol: if *n == "Flexion-extension repetitions" {
                        TrialProtocol {
                            instruction: "Bend the wrist down as far as you can, hold 2 s, \
                                          then up as far as you can, hold 2 s, back to neutral."
                                .into(),
                            countdown_s: 3,
                            stop_after_repetitions: Some(3),
                            stop_after_s: Some(120),
                        }
                    } else {
                        TrialProtocol::default()
                    },
                })
                .collect(),
        }
    }

    /// Trial type names must be present and distinct.
    pub fn validate(&self) -> Result<(), String> {
        if self.name.trim().is_empty() {
            return Err("the study needs a name".into());
        }
        for (k, t) in self.trial_types.iter().enumerate() {
            if t.name.trim().is_empty() {
                return Err(format!("trial type {} has no name", k + 1));
            }
            if self.trial_types[..k].iter().any(|o| o.name == t.name) {
                return Err(format!("trial type {:?} is listed twice", t.name));
            }
            t.protocol
                .validate()
                .map_err(|e| format!("trial type {:?}: {e}", t.name))?;
            for (role, id) in [(Role::Hand, &t.hand), (Role::Forearm, &t.forearm)] {
                if let Some(id) = id {
                    if jointlab_protocol::SensorId::parse(id.as_bytes()).is_none() {
                        return Err(format!(
                            "trial type {:?}: the {role} sensor {id:?} is not a two-digit id such as 11",
                            t.name
                        ));
                    }
                }
            }
        }
        Ok(())
    }
}

/// A kind of trial, with the sensor roles it usually uses.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TrialType {
    pub name: String,
    /// Default hand sensor id (two digits), if any.
    #[serde(default)]
    pub hand: Option<String>,
    /// Default forearm sensor id (two digits), if any.
    #[serde(default)]
    pub forearm: Option<String>,
    /// How a trial of this type is run: instruction, countdown, auto-stop.
    #[serde(default)]
    pub protocol: TrialProtocol,
}

/// A patient. Only `code` is required; the rest is identifying, stays on
/// this device, is shown only on request and leaves only when the user opts in.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Patient {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub id: Option<u32>,
    /// Added in schema 2 (filled in by the migration for older records).
    #[serde(default)]
    pub study_id: Option<u32>,
    /// The study code or pseudonym (what exports carry).
    pub code: String,
    #[serde(default)]
    pub name: Option<String>,
    /// `YYYY-MM-DD`.
    #[serde(default)]
    pub birth_date: Option<String>,
    #[serde(default)]
    pub side: Option<Side>,
    #[serde(default)]
    pub notes: String,
    #[serde(default)]
    pub created_epoch_ms: f64,
}

/// Why a patient record cannot be saved.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct InvalidPatient(pub String);

impl fmt::Display for InvalidPatient {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl Patient {
    /// A patient with only a code (trimmed).
    pub fn with_code(code: &str) -> Patient {
        Patient {
            id: None,
            study_id: None,
            code: code.trim().into(),
            name: None,
            birth_date: None,
            side: None,
            notes: String::new(),
            created_epoch_ms: 0.0,
        }
    }

    /// The code is required, short and printable; the birth date, when
    /// given, is a real `YYYY-MM-DD` date. `others` are the study's other
    /// patients: codes are unique (case-insensitive).
    pub fn validate(&self, others: &[Patient]) -> Result<(), InvalidPatient> {
        let code = self.code.trim();
        if code.is_empty() {
            return Err(InvalidPatient(
                "a study code or pseudonym is required".into(),
            ));
        }
        if code.chars().count() > MAX_CODE_CHARS {
            return Err(InvalidPatient(format!(
                "the study code is longer than {MAX_CODE_CHARS} characters"
            )));
        }
        if code.chars().any(char::is_control) {
            return Err(InvalidPatient(
                "the study code contains a control character".into(),
            ));
        }
        if others
            .iter()
            .any(|o| o.id != self.id && o.code.trim().eq_ignore_ascii_case(code))
        {
            return Err(InvalidPatient(format!(
                "a patient with the code {code:?} already exists"
            )));
        }
        if let Some(date) = self.birth_date.as_deref().filter(|d| !d.is_empty()) {
            if !is_iso_date(date) {
                return Err(InvalidPatient(format!(
                    "the date of birth {date:?} is not a date like 2015-04-30"
                )));
            }
        }
        Ok(())
    }
}

/// `YYYY-MM-DD`, month 1-12, day within the month (leap years included).
pub fn is_iso_date(text: &str) -> bool {
    let parts: Vec<&str> = text.split('-').collect();
    let [y, m, d] = parts.as_slice() else {
        return false;
    };
    if y.len() != 4 || m.len() != 2 || d.len() != 2 {
        return false;
    }
    let (Ok(y), Ok(m), Ok(d)) = (y.parse::<u32>(), m.parse::<u32>(), d.parse::<u32>()) else {
        return false;
    };
    let leap = (y % 4 == 0 && y % 100 != 0) || y % 400 == 0;
    let days = match m {
        1 | 3 | 5 | 7 | 8 | 10 | 12 => 31,
        4 | 6 | 9 | 11 => 30,
        2 if leap => 29,
        2 => 28,
        _ => return false,
    };
    (1900..=2200).contains(&y) && (1..=days).contains(&d)
}

/// Where a trial stands.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum TrialStatus {
    /// Being recorded now (by this tab or another).
    Recording,
    /// Stopped with `stop`.
    Complete,
    /// The recording ended without `stop` (a crash, a closed tab, an
    /// unplug): what arrived is kept; it can be resumed or closed.
    Interrupted,
    /// Made from a file.
    Imported,
}

impl TrialStatus {
    pub fn label(self) -> &'static str {
        match self {
            TrialStatus::Recording => "recording",
            TrialStatus::Complete => "complete",
            TrialStatus::Interrupted => "interrupted",
            TrialStatus::Imported => "imported",
        }
    }
}

/// What a marker marks.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum MarkerKind {
    /// The start of a repetition.
    Repetition,
    /// A free-text event.
    Event,
    /// The thesis's tap on the sensor that marks the start.
    Tap,
}

impl MarkerKind {
    pub fn label(self) -> &'static str {
        match self {
            MarkerKind::Repetition => "repetition",
            MarkerKind::Event => "event",
            MarkerKind::Tap => "tap",
        }
    }
}

/// A marker placed during recording.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Marker {
    /// Seconds since the trial started.
    pub at_s: f64,
    pub kind: MarkerKind,
    #[serde(default)]
    pub text: String,
}

impl Marker {
    /// What a reader sees beside the marker's line: an event's own text,
    /// else its kind ("repetition", "tap", "event").
    pub fn label(&self) -> String {
        let text = one_line(&self.text);
        let text = text.trim();
        if text.is_empty() {
            self.kind.label().to_string()
        } else {
            text.to_string()
        }
    }

    /// `m:ss.s label`, for lists and reports.
    pub fn describe(&self) -> String {
        let at = self.at_s.max(0.0);
        format!(
            "{}:{:04.1} {}",
            (at / 60.0).floor() as u64,
            at % 60.0,
            self.label()
        )
    }
}

/// A stretch with no data at all (an unplug, a crash before a resume).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Gap {
    /// Seconds since the trial started, where the data stopped.
    pub at_s: f64,
    pub length_s: f64,
}

/// A trial: its description and running counts. Its rows live in
/// [`Chunk`]s, so that updating the counts never rewrites the data.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Trial {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub id: Option<u32>,
    pub patient_id: u32,
    pub trial_type: String,
    pub status: TrialStatus,
    /// Wall clock at the start (identifying: exports carry it only on opt-in).
    pub started_epoch_ms: f64,
    /// Wall clock at the last stored chunk: how a tab tells that the tab
    /// recording a trial has gone.
    #[serde(default)]
    pub updated_epoch_ms: f64,
    /// Seconds from the start to the last stored row.
    #[serde(default)]
    pub duration_s: f64,
    /// Well-formed rows stored.
    #[serde(default)]
    pub samples: u64,
    /// Packets missing between the stored rows, all sensors, from their timestamps.
    #[serde(default)]
    pub lost: u64,
    /// Lines that were not well formed while recording (counted, not stored).
    #[serde(default)]
    pub malformed: u64,
    /// Chunks stored (the next chunk's `seq`).
    #[serde(default)]
    pub chunks: u32,
    /// The wrist measured: defaults from the patient's affected side, can
    /// be changed before recording and edited afterwards.
    #[serde(default)]
    pub side: Option<WristSide>,
    /// The roles' sensors (stored as their two digits, `"11"`).
    #[serde(default)]
    pub hand: Option<SensorId>,
    #[serde(default)]
    pub forearm: Option<SensorId>,
    #[serde(default)]
    pub markers: Vec<Marker>,
    #[serde(default)]
    pub gaps: Vec<Gap>,
    #[serde(default)]
    pub notes: String,
    /// Where the data came from: `serial`, `demo` or `file NAME`.
    #[serde(default)]
    pub source: String,
    /// Metadata lines of an imported file (unknown keys kept).
    #[serde(default)]
    pub metadata: Vec<(String, String)>,
    /// Filled in when the trial is closed or imported.
    #[serde(default)]
    pub rom: Option<RangeOfMotion>,
    /// True when the trial was ever interrupted (it stays true after a resume or close).
    #[serde(default)]
    pub was_interrupted: bool,
}

impl Trial {
    /// The notes on one line, trimmed, as the exports print them; `None`
    /// when there are none.
    pub fn notes_line(&self) -> Option<String> {
        let notes = one_line(&self.notes);
        let notes = notes.trim();
        (!notes.is_empty()).then(|| notes.to_string())
    }

    /// A new trial of `patient_id`, started at `started_epoch_ms`, with no
    /// data yet; `source` is `serial`, `demo` or `file NAME`.
    pub fn new(
        patient_id: u32,
        trial_type: &str,
        status: TrialStatus,
        started_epoch_ms: f64,
        source: &str,
    ) -> Trial {
        Trial {
            id: None,
            patient_id,
            trial_type: trial_type.into(),
            status,
            started_epoch_ms,
            updated_epoch_ms: started_epoch_ms,
            duration_s: 0.0,
            samples: 0,
            lost: 0,
            malformed: 0,
            chunks: 0,
            side: None,
            hand: None,
            forearm: None,
            markers: Vec::new(),
            gaps: Vec::new(),
            notes: String::new(),
            source: source.into(),
            metadata: Vec::new(),
            rom: None,
            was_interrupted: false,
        }
    }

    /// Packets lost as a percentage of those sent.
    pub fn loss_percent(&self) -> f64 {
        let sent = self.samples + self.lost;
        if sent == 0 {
            0.0
        } else {
            100.0 * self.lost as f64 / sent as f64
        }
    }
}

/// One stretch of a trial's rows (about a second), in Recording CSV row
/// form without the header: appended, never rewritten.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Chunk {
    pub trial_id: u32,
    /// 0, 1, 2, ... in order.
    pub seq: u32,
    /// Rows in `text`.
    pub rows: u32,
    pub text: String,
}

/// Which guided calibration a record holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum CalibrationKind {
    /// One sensor turned through its six faces: accelerometer offsets and scales, gyroscope bias.
    SixFace,
    /// Both sensors flat on a table: the thesis's `E_table`.
    Table,
    /// The wrist at the clinician's zero position: `E_placement`.
    Zero,
}

impl CalibrationKind {
    pub fn label(self) -> &'static str {
        match self {
            CalibrationKind::SixFace => "six-face",
            CalibrationKind::Table => "table",
            CalibrationKind::Zero => "zero position",
        }
    }
}

/// A stored calibration: per sensor (six-face) or per hand-forearm pair
/// (table, zero). The latest of each key replaces the one before.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CalibrationRecord {
    /// `six-face:11`, `table:11-12`, `zero:11-12`.
    pub key: String,
    pub kind: CalibrationKind,
    /// The sensor (six-face) or the hand sensor (pair).
    pub sensor: SensorId,
    /// The forearm sensor of a pair.
    #[serde(default)]
    pub forearm: Option<SensorId>,
    /// Table and zero: the offset, deg.
    #[serde(default)]
    pub offset_deg: Option<f64>,
    /// Six-face: the metadata value of [`crate::process::format_sensor`].
    #[serde(default)]
    pub sensor_calibration: Option<String>,
    pub measured_epoch_ms: f64,
}

impl CalibrationRecord {
    pub fn key_for(kind: CalibrationKind, sensor: SensorId, forearm: Option<SensorId>) -> String {
        match (kind, forearm) {
            (CalibrationKind::SixFace, _) | (_, None) => format!("{}:{sensor}", kind.label()),
            (_, Some(f)) => format!("{}:{sensor}-{f}", kind.label()),
        }
    }

    /// The metadata entries that apply `records` to a trial of `hand` and `forearm`.
    /// The pair's saved table and zero offsets, deg (0 where none is saved):
    /// what a trial of the pair applies, and so the live view too.
    pub fn offsets_for(
        records: &[CalibrationRecord],
        hand: SensorId,
        forearm: SensorId,
    ) -> (f64, f64) {
        let mut table = 0.0;
        let mut zero = 0.0;
        for (key, value) in Self::metadata_for(records, hand, forearm) {
            let v: f64 = value.parse().unwrap_or(0.0);
            match key.as_str() {
                key::TABLE_OFFSET_DEG => table = v,
                key::ZERO_OFFSET_DEG => zero = v,
                _ => {}
            }
        }
        (table, zero)
    }

    pub fn metadata_for(
        records: &[CalibrationRecord],
        hand: SensorId,
        forearm: SensorId,
    ) -> Vec<(String, String)> {
        let mut out = Vec::new();
        for r in records {
            match r.kind {
                CalibrationKind::SixFace if r.sensor == hand || r.sensor == forearm => {
                    if let Some(value) = &r.sensor_calibration {
                        out.push((
                            format!("{}{}", key::CALIBRATION_PREFIX, r.sensor),
                            value.clone(),
                        ));
                    }
                }
                CalibrationKind::Table | CalibrationKind::Zero
                    if r.sensor == hand && r.forearm == Some(forearm) =>
                {
                    let name = if r.kind == CalibrationKind::Table {
                        key::TABLE_OFFSET_DEG
                    } else {
                        key::ZERO_OFFSET_DEG
                    };
                    if let Some(offset) = r.offset_deg {
                        out.push((name.into(), format!("{offset:.4}")));
                    }
                }
                _ => {}
            }
        }
        out.sort();
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_code_is_required_and_unique() {
        assert!(Patient::with_code("  ").validate(&[]).is_err());
        let mut other = Patient::with_code("CP-01");
        other.id = Some(1);
        let err = Patient::with_code("cp-01")
            .validate(&[other.clone()])
            .unwrap_err();
        assert!(err.0.contains("already exists"), "{err}");
        let mut same = other.clone();
        same.notes = "edited".into();
        assert!(
            same.validate(&[other]).is_ok(),
            "editing keeps its own code"
        );
    }

    #[test]
    fn birth_dates_are_checked() {
        let mut p = Patient::with_code("CP-02");
        for good in ["2015-04-30", "2016-02-29"] {
            p.birth_date = Some(good.into());
            assert!(p.validate(&[]).is_ok(), "{good}");
        }
        for bad in ["2015-02-29", "2015-13-01", "30/04/2015", "2015-4-30"] {
            p.birth_date = Some(bad.into());
            assert!(p.validate(&[]).is_err(), "{bad}");
        }
    }

    #[test]
    fn the_default_study_has_ten_distinct_types() {
        let study = Study::default_study();
        assert!(study.trial_types.len() >= MIN_TRIAL_TYPES);
        study.validate().unwrap();
        let mut bad = study.clone();
        bad.trial_types[1].name = bad.trial_types[0].name.clone();
        assert!(bad.validate().is_err());
        let mut bad = study;
        bad.trial_types[0].hand = Some("1".into());
        assert!(bad.validate().unwrap_err().contains("two-digit"));
    }

    #[test]
    fn calibrations_apply_to_their_own_sensors_and_pair_only() {
        let id = |number| SensorId::from_number(number).unwrap();
        let six = |sensor: SensorId| CalibrationRecord {
            key: CalibrationRecord::key_for(CalibrationKind::SixFace, sensor, None),
            kind: CalibrationKind::SixFace,
            sensor,
            forearm: None,
            offset_deg: None,
            sensor_calibration: Some(format!("cal-{sensor}")),
            measured_epoch_ms: 0.0,
        };
        let table = CalibrationRecord {
            key: CalibrationRecord::key_for(CalibrationKind::Table, id(11), Some(id(12))),
            kind: CalibrationKind::Table,
            sensor: id(11),
            forearm: Some(id(12)),
            offset_deg: Some(-1.5),
            sensor_calibration: None,
            measured_epoch_ms: 0.0,
        };
        assert_eq!(table.key, "table:11-12");
        let records = [six(id(11)), six(id(13)), table];
        let m = CalibrationRecord::metadata_for(&records, id(11), id(12));
        assert_eq!(
            m,
            [
                ("calibration_11".to_string(), "cal-11".to_string()),
                ("table_offset_deg".into(), "-1.5000".into())
            ]
        );
        assert!(
            CalibrationRecord::metadata_for(&records, id(12), id(11))
                .iter()
                .all(|(k, _)| k != "table_offset_deg"),
            "the pair is ordered"
        );
    }

    #[test]
    fn records_without_newer_fields_still_read() {
        // A schema-1 patient had no study_id; a trial with only the required fields.
        let patient: Patient = serde_json::from_str(r#"{"code":"CP-03"}"#).unwrap();
        assert_eq!(patient.study_id, None);
        assert_eq!(patient.code, "CP-03");
    }

    #[test]
    fn sensor_ids_are_stored_as_their_two_digits_as_they_always_were() {
        let record = r#"{"key":"table:11-12","kind":"Table","sensor":"11","forearm":"12","offset_deg":-1.5,"measured_epoch_ms":0.0}"#;
        let read: CalibrationRecord = serde_json::from_str(record).unwrap();
        assert_eq!(
            (read.sensor, read.forearm),
            (
                SensorId::from_number(11).unwrap(),
                SensorId::from_number(12)
            )
        );
        let written = serde_json::to_string(&read).unwrap();
        assert!(
            written.contains(r#""sensor":"11","forearm":"12""#),
            "{written}"
        );
        let bad = record.replace(r#""sensor":"11""#, r#""sensor":"1""#);
        let error = serde_json::from_str::<CalibrationRecord>(&bad).unwrap_err();
        assert!(error.to_string().contains("two-digit sensor id"), "{error}");
    }
}

/// What a sensor's recorded trials have shown of its unit's errors (its
/// accelerometer's offsets and scale, its gyroscope's scale), pooled: the
/// live view corrects the sensor by it from the first sample, and each
/// finished trial adds to it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct UnitRecord {
    /// The sensor (the key: its two digits).
    pub sensor: SensorId,
    pub evidence: jointlab_fusion::wrist::UnitEvidence,
    pub updated_epoch_ms: f64,
}

/// Text on one line: each line break becomes a space (a metadata value, a
/// CSV comment or a workbook cell holds one line).
pub(crate) fn one_line(text: &str) -> String {
    text.split(['\r', '\n']).collect::<Vec<_>>().join(" ")
}
