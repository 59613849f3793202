//! The guided calibrations' rules, once for the Calibrate page and the
//! command line: what each measures from a still capture, against what,
//! and the record that keeps it.
//!
//! - **six-face**: one sensor on each of its faces: its accelerometer's
//!   offsets and scales and its gyroscope's bias.
//! - **table**: both sensors flat on a table: the thesis's `E_table`,
//!   the flexion the method reads there.
//! - **zero**: the wrist at the clinician's zero: the flexion read there
//!   after the pair's table offset.
//!
//! Table and zero are measured on an input with the sensors' six-face
//! corrections already applied (as every trial is), in the sign the user
//! set for flexion: the methods subtract the offsets after the sign.

use crate::model::{CalibrationKind, CalibrationRecord};
use crate::process::{format_sensor, parse_sensor};
use jointlab_fusion::calibration::{self, SensorCalibration};
use jointlab_fusion::{Calibration, Method, SensorSeries, TwoSensorInput};
use jointlab_protocol::SensorId;

/// The six-face calibration of a still-by-face capture of one sensor.
pub fn six_face(series: &SensorSeries) -> Result<SensorCalibration, String> {
    calibration::six_face(series).map_err(|e| e.to_string())
}

/// The offset, deg, a still capture of the pair gives for `kind` (table
/// or zero): the flexion the best method reads, the table offset first
/// taken off for zero, in the flexion sign `flexion_reversed` sets.
pub fn pair_offset(
    kind: CalibrationKind,
    input: &TwoSensorInput,
    table_offset_deg: f64,
    flexion_reversed: Option<bool>,
) -> Result<f64, String> {
    let table_offset_deg = match kind {
        CalibrationKind::Zero => table_offset_deg,
        CalibrationKind::Table => 0.0,
        CalibrationKind::SixFace => {
            return Err("a six-face calibration is one sensor's, not an offset of the pair".into())
        }
    };
    let base = Calibration {
        table_offset_deg,
        zero_offset_deg: 0.0,
        flexion_reversed,
    };
    calibration::still_offset(input, Method::Best, &base).map_err(|e| e.to_string())
}

/// Applies the stored six-face calibrations of the input's two sensors
/// (`hand`, `forearm`) to it, as trials apply them.
pub fn apply_six_face(
    records: &[CalibrationRecord],
    input: &mut TwoSensorInput,
    hand: SensorId,
    forearm: SensorId,
) -> Result<(), String> {
    for (id, series) in [(hand, &mut input.hand), (forearm, &mut input.forearm)] {
        if let Some(c) = records
            .iter()
            .find(|r| r.kind == CalibrationKind::SixFace && r.sensor == id)
            .and_then(|r| r.sensor_calibration.as_deref())
        {
            parse_sensor(c)?.apply(series);
        }
    }
    Ok(())
}

/// The stored record of a sensor's six-face calibration.
pub fn sensor_record(
    sensor: SensorId,
    c: &SensorCalibration,
    measured_epoch_ms: f64,
) -> CalibrationRecord {
    let kind = CalibrationKind::SixFace;
    CalibrationRecord {
        key: CalibrationRecord::key_for(kind, sensor, None),
        kind,
        sensor,
        forearm: None,
        offset_deg: None,
        sensor_calibration: Some(format_sensor(c)),
        measured_epoch_ms,
    }
}

/// The stored record of a pair's table or zero offset.
pub fn pair_record(
    kind: CalibrationKind,
    hand: SensorId,
    forearm: SensorId,
    offset_deg: f64,
    measured_epoch_ms: f64,
) -> CalibrationRecord {
    CalibrationRecord {
        key: CalibrationRecord::key_for(kind, hand, Some(forearm)),
        kind,
        sensor: hand,
        forearm: Some(forearm),
        offset_deg: Some(offset_deg),
        sensor_calibration: None,
        measured_epoch_ms,
    }
}

/// The pair's stored table offset, deg (0 when none is stored).
pub fn stored_table_offset(
    records: &[CalibrationRecord],
    hand: SensorId,
    forearm: SensorId,
) -> f64 {
    records
        .iter()
        .find(|r| {
            r.kind == CalibrationKind::Table && r.sensor == hand && r.forearm == Some(forearm)
        })
        .and_then(|r| r.offset_deg)
        .unwrap_or(0.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use jointlab_fusion::Roles;
    use jointlab_sim::{Scenario, Simulator};

    fn id(number: u8) -> SensorId {
        SensorId::from_number(number).unwrap()
    }

    #[test]
    fn zero_is_measured_after_the_table_offset_and_both_in_the_users_sign() {
        let out = Simulator::new(Scenario::by_name("table-calibration").unwrap(), 2).run_to_end();
        let roles = Roles::resolve(&out.recording, None, None).unwrap();
        let input = TwoSensorInput::from_recording(&out.recording, roles);
        let table = pair_offset(CalibrationKind::Table, &input, 99.0, None).unwrap();
        assert!(table.abs() > 0.05, "the units' table offset: {table}");
        // The table is measured against nothing, whatever table offset is passed.
        assert_eq!(
            table,
            pair_offset(CalibrationKind::Table, &input, 0.0, None).unwrap()
        );
        let zero = pair_offset(CalibrationKind::Zero, &input, table, None).unwrap();
        assert!(
            zero.abs() < 1e-9,
            "after its own table offset the pose reads 0: {zero}"
        );
        let reversed = pair_offset(CalibrationKind::Table, &input, 0.0, Some(true)).unwrap();
        assert!(
            (reversed + table).abs() < 1e-9,
            "{reversed} against {table}"
        );
        assert!(pair_offset(CalibrationKind::SixFace, &input, 0.0, None).is_err());
        let record = pair_record(CalibrationKind::Table, id(11), id(12), table, 1.0);
        assert_eq!(record.key, "table:11-12");
        assert_eq!(stored_table_offset(&[record], id(11), id(12)), table);
    }
}
