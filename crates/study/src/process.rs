//! A trial's angles: its recording through a fusion method, with the roles
//! the trial records (or the contract's rule when it records none) and the
//! calibrations its metadata carries.
//!
//! Calibration metadata (written when a trial is recorded after a guided
//! calibration, read back by the app and by `jointlab angles`):
//! `table_offset_deg`, `zero_offset_deg`, and per sensor
//! `calibration_<id>=ax;ay;az offsets (g);ax;ay;az scales;gx;gy;gz biases (deg/s)`.

use crate::model::{RangeOfMotion, Trial};
use jointlab_fusion::calibration::SensorCalibration;
use jointlab_fusion::{AngleSeries, Calibration, Method, Roles, TwoSensorInput};
use jointlab_protocol::recording::{Metadata, Recording};
use jointlab_protocol::SensorId;

/// The metadata key of a sensor's six-face calibration.
pub fn sensor_key(id: SensorId) -> String {
    format!("calibration_{id}")
}

/// A sensor calibration as its metadata value (nine numbers, `;`-separated).
pub fn format_sensor(c: &SensorCalibration) -> String {
    let v: Vec<String> = c
        .accel_offset_g
        .iter()
        .chain(&c.accel_scale)
        .chain(&c.gyro_bias_dps)
        .map(|x| format!("{x:.6}"))
        .collect();
    v.join(";")
}

/// Reads a metadata value written by [`format_sensor`].
pub fn parse_sensor(text: &str) -> Result<SensorCalibration, String> {
    let v: Vec<f64> = text
        .split(';')
        .map(|x| {
            x.trim()
                .parse::<f64>()
                .map_err(|_| format!("{x:?} is not a number"))
        })
        .collect::<Result<_, _>>()?;
    let [ox, oy, oz, sx, sy, sz, gx, gy, gz] = v.as_slice() else {
        return Err(format!(
            "a sensor calibration has 9 numbers, found {}",
            v.len()
        ));
    };
    if [sx, sy, sz].iter().any(|s| !(0.5..=1.5).contains(*s)) {
        return Err("an accelerometer scale outside 0.5..1.5".into());
    }
    Ok(SensorCalibration {
        accel_offset_g: [*ox, *oy, *oz],
        accel_scale: [*sx, *sy, *sz],
        gyro_bias_dps: [*gx, *gy, *gz],
    })
}

/// The pair offsets in a recording's metadata (0 where absent).
pub fn pair_calibration(metadata: &Metadata) -> Result<Calibration, String> {
    let number = |key: &str| -> Result<f64, String> {
        metadata.get(key).map_or(Ok(0.0), |v| {
            v.trim()
                .parse()
                .map_err(|_| format!("metadata {key}={v:?} is not a number of degrees"))
        })
    };
    Ok(Calibration {
        table_offset_deg: number("table_offset_deg")?,
        zero_offset_deg: number("zero_offset_deg")?,
    })
}

/// The method's input with the sensors' own calibrations applied, and the
/// pair's offsets to run it with.
pub fn calibrated_input(
    recording: &Recording,
    roles: Roles,
) -> Result<(TwoSensorInput, Calibration), String> {
    let mut input = TwoSensorInput::from_recording(recording, roles);
    for (id, series) in [
        (roles.hand, &mut input.hand),
        (roles.forearm, &mut input.forearm),
    ] {
        if let Some(text) = recording.metadata.get(&sensor_key(id)) {
            parse_sensor(text)
                .map_err(|e| format!("metadata {}: {e}", sensor_key(id)))?
                .apply(series);
        }
    }
    Ok((input, pair_calibration(&recording.metadata)?))
}

/// The roles of a trial: its own `hand`/`forearm`, else the recording's
/// metadata, else the lower of exactly two ids is the hand.
pub fn roles(trial: &Trial, recording: &Recording) -> Result<Roles, String> {
    let id = |text: &Option<String>| text.as_deref().and_then(|t| SensorId::parse(t.as_bytes()));
    Roles::resolve(recording, id(&trial.hand), id(&trial.forearm)).map_err(|e| e.to_string())
}

/// The flexion and deviation of a trial by `method`, calibrations applied.
pub fn angles(trial: &Trial, recording: &Recording, method: Method) -> Result<AngleSeries, String> {
    let roles = roles(trial, recording)?;
    let (input, calibration) = calibrated_input(recording, roles)?;
    Ok(method.run_calibrated(&input, &calibration))
}

/// The range of motion by the default (`best`) method, when the trial has a pair.
pub fn range_of_motion(trial: &Trial, recording: &Recording) -> Option<RangeOfMotion> {
    let series = angles(trial, recording, Method::Best).ok()?;
    RangeOfMotion::of(&series, Method::Best.name())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_sensor_calibration_round_trips_and_bad_ones_are_named() {
        let c = SensorCalibration {
            accel_offset_g: [0.01, -0.02, 0.003],
            accel_scale: [0.99, 1.01, 1.0],
            gyro_bias_dps: [1.5, -0.25, 0.0],
        };
        assert_eq!(parse_sensor(&format_sensor(&c)).unwrap(), c);
        assert!(parse_sensor("1;2;3").unwrap_err().contains("9 numbers"));
        assert!(parse_sensor("0;0;0;1;1;9;0;0;0")
            .unwrap_err()
            .contains("scale"));
        let mut m = Metadata::default();
        m.set("table_offset_deg", "1.5");
        assert_eq!(pair_calibration(&m).unwrap().table_offset_deg, 1.5);
        m.set("zero_offset_deg", "x");
        assert!(pair_calibration(&m)
            .unwrap_err()
            .contains("zero_offset_deg"));
    }
}
