//! Each sensor's unit history: a finished trial adds what its recording
//! shows of each unit of its pair (its accelerometer's offsets and scale,
//! its gyroscope's scale) to what the unit's earlier trials showed. The
//! live view then corrects the sensor by all of it from its first sample
//! ([`jointlab_fusion::wrist::UnitEvidence`]).

use crate::model::{Trial, UnitRecord};
use crate::process;
use jointlab_fusion::wrist::{self, UnitEvidence, WristParams};
use jointlab_fusion::{Roles, TwoSensorInput};
use jointlab_protocol::recording::Recording;
use jointlab_protocol::SensorId;

/// What the trial's recording shows of each unit of its pair.
pub fn evidence_of(
    trial: &Trial,
    recording: &Recording,
) -> Result<[(SensorId, UnitEvidence); 2], String> {
    Ok(evidence_of_pair(
        recording,
        process::roles(trial, recording)?,
    ))
}

/// What a recording shows of each unit of the pair `roles` (its raw
/// readings: a six-face calibration in its metadata is not applied).
pub fn evidence_of_pair(recording: &Recording, roles: Roles) -> [(SensorId, UnitEvidence); 2] {
    evidence_of_input(&TwoSensorInput::from_recording(recording, roles), roles)
}

/// The same from the pair's series.
pub fn evidence_of_input(input: &TwoSensorInput, roles: Roles) -> [(SensorId, UnitEvidence); 2] {
    let [hand, forearm] = wrist::unit_evidence(input, &WristParams::default());
    [(roles.hand, hand), (roles.forearm, forearm)]
}

/// The records a trial's evidence changes: each sensor's stored record
/// with it added, or a new record for a sensor seen for the first time.
pub fn with_trial(
    records: &[UnitRecord],
    found: [(SensorId, UnitEvidence); 2],
    now_epoch_ms: f64,
) -> Vec<UnitRecord> {
    found
        .into_iter()
        .map(|(sensor, evidence)| {
            let mut record = records
                .iter()
                .find(|r| r.sensor == sensor)
                .cloned()
                .unwrap_or_else(|| UnitRecord {
                    sensor,
                    evidence: UnitEvidence::default(),
                    updated_epoch_ms: now_epoch_ms,
                });
            record.evidence.merge(&evidence);
            record.updated_epoch_ms = now_epoch_ms;
            record
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use jointlab_sim::{Scenario, Simulator};

    fn recording(scenario: &str) -> Recording {
        Simulator::new(Scenario::by_name(scenario).unwrap(), 1)
            .run_to_end()
            .recording
    }

    #[test]
    fn each_trial_adds_to_its_sensors_records() {
        let trial = Trial::new(1, "Rig", crate::TrialStatus::Complete, 0.0, "demo");
        let first = evidence_of(&trial, &recording("precise")).unwrap();
        let ids: Vec<String> = first.iter().map(|(id, _)| id.to_string()).collect();
        assert_eq!(ids, ["11", "12"]);
        let records = with_trial(&[], first, 1.0);
        assert_eq!(records.len(), 2);
        assert!(records.iter().all(|r| r.evidence.trials == 1));

        let second = evidence_of(&trial, &recording("butterfly-slow")).unwrap();
        let updated = with_trial(&records, second, 2.0);
        assert!(updated
            .iter()
            .all(|r| r.evidence.trials == 2 && r.updated_epoch_ms == 2.0));
        // What the records say survives a round trip through serde (JSON
        // here, to the last digit or so; the store keeps the numbers as
        // they are).
        let text = serde_json::to_string(&updated[0]).unwrap();
        // The sensor is stored as its two digits, as records always were.
        assert!(text.contains(r#""sensor":"11""#), "{text}");
        let back: UnitRecord = serde_json::from_str(&text).unwrap();
        assert_eq!(
            (back.sensor.to_string(), back.evidence.trials),
            ("11".into(), 2)
        );
        let (a, b) = (
            back.evidence.calibration(),
            updated[0].evidence.calibration(),
        );
        assert!((a.accel.offset_g - b.accel.offset_g).length() < 1e-12);
        assert!((a.gyro_scale - b.gyro_scale).length() < 1e-12);
        assert!(
            a.accel.offset_g.length() > 0.0,
            "the fit found something: {a:?}"
        );
        // A record stored before the gyroscope's evidence kept how it
        // moves with the accelerometer's correction reads all the same.
        let mut older: serde_json::Value = serde_json::from_str(&text).unwrap();
        let removed = older["evidence"]["gyro_scale"]
            .as_object_mut()
            .unwrap()
            .remove("by_tilt");
        assert!(removed.is_some(), "{text}");
        let old: UnitRecord = serde_json::from_value(older).unwrap();
        assert_eq!(old.evidence.trials, 2);
        assert!(old.evidence.calibration().accel.offset_g.length() > 0.0);
    }
}
