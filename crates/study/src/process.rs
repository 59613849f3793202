//! A trial's angles: its recording through a fusion method, with the roles
//! the trial records (or the contract's rule when it records none) and the
//! calibrations its metadata carries.
//!
//! Calibration metadata (written when a trial is recorded after a guided
//! calibration, read back by the app and by `jointlab angles`):
//! `table_offset_deg`, `zero_offset_deg`, and per sensor
//! `calibration_<id>=ax;ay;az offsets (g);ax;ay;az scales;gx;gy;gz biases (deg/s)`.

use crate::model::{RangeOfMotion, Trial, WristSide};
use jointlab_fusion::calibration::SensorCalibration;
use jointlab_fusion::input::InputBuilder;
use jointlab_fusion::{AngleSeries, Calibration, Method, Roles, RunOptions, TwoSensorInput};
use jointlab_protocol::recording::{key, shortened, Metadata, Recording};
use jointlab_protocol::{SensorId, StreamStats};

/// The metadata key of a sensor's six-face calibration.
pub fn sensor_key(id: SensorId) -> String {
    format!("{}{id}", key::CALIBRATION_PREFIX)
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
        .map(|x| match x.trim().parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(v),
            _ => Err(format!("{:?} is not a finite number", shortened(x))),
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
    // Beyond these no unit is miscalibrated: the file is broken.
    if [ox, oy, oz].iter().any(|o| o.abs() > 0.5) {
        return Err("an accelerometer offset beyond 0.5 g".into());
    }
    if [gx, gy, gz].iter().any(|b| b.abs() > 50.0) {
        return Err("a gyroscope bias beyond 50 deg/s".into());
    }
    Ok(SensorCalibration {
        accel_offset_g: [*ox, *oy, *oz],
        accel_scale: [*sx, *sy, *sz],
        gyro_bias_dps: [*gx, *gy, *gz],
    })
}

/// The largest table or zero offset taken, deg: beyond it the value is
/// not an offset of a wrist but a broken file.
pub const MAX_OFFSET_DEG: f64 = 180.0;

/// The pair offsets in a recording's metadata (0 where absent); a value
/// that is not a finite angle of at most [`MAX_OFFSET_DEG`] is refused.
pub fn pair_calibration(metadata: &Metadata) -> Result<Calibration, String> {
    let number = |key: &str| -> Result<f64, String> {
        metadata.get(key).map_or(Ok(0.0), |v| {
            let shown = shortened(v);
            match v.trim().parse::<f64>() {
                Ok(x) if x.is_finite() && x.abs() <= MAX_OFFSET_DEG => Ok(x),
                Ok(_) => Err(format!(
                    "metadata {key}={shown:?} is not an angle of at most {MAX_OFFSET_DEG} degrees"
                )),
                Err(_) => Err(format!(
                    "metadata {key}={shown:?} is not a number of degrees"
                )),
            }
        })
    };
    Ok(Calibration {
        table_offset_deg: number(key::TABLE_OFFSET_DEG)?,
        zero_offset_deg: number(key::ZERO_OFFSET_DEG)?,
        flexion_reversed: flexion_sign(metadata)?,
    })
}

/// The `flexion_sign=` metadata as [`Calibration::flexion_reversed`];
/// any value but `+1`, `1` or `-1` is refused, with the key.
pub fn flexion_sign(metadata: &Metadata) -> Result<Option<bool>, String> {
    metadata
        .get(key::FLEXION_SIGN)
        .map_or(Ok(None), |v| match v.trim() {
            "+1" | "1" => Ok(Some(false)),
            "-1" => Ok(Some(true)),
            _ => Err(format!(
                "metadata {}={:?} is not +1 or -1 (which way flexion runs)",
                key::FLEXION_SIGN,
                shortened(v)
            )),
        })
}

/// The metadata value of a flexion sign.
pub fn flexion_sign_value(reversed: bool) -> &'static str {
    if reversed {
        "-1"
    } else {
        "+1"
    }
}

/// The wrist a recording measured (its `side=` metadata), `None` where
/// it does not say; any other value is refused, with the key.
pub fn wrist_side(metadata: &Metadata) -> Result<Option<WristSide>, String> {
    metadata.get(key::SIDE).map_or(Ok(None), |v| {
        WristSide::from_label(v.trim().to_ascii_lowercase().as_str())
            .map(Some)
            .ok_or_else(|| {
                format!(
                    "metadata {}={:?} is not left or right (the wrist measured)",
                    key::SIDE,
                    shortened(v)
                )
            })
    })
}

/// Every calibration a recording's metadata carries, checked as
/// processing will read them: the pair's offsets, each `calibration_ID`
/// and the selection. The error names the key.
pub fn check_calibrations(metadata: &Metadata) -> Result<(), String> {
    pair_calibration(metadata)?;
    crate::selection::Selection::of(metadata)?;
    for (key, value) in &metadata.entries {
        if key.starts_with(key::CALIBRATION_PREFIX) {
            parse_sensor(value).map_err(|e| format!("metadata {key}: {e}"))?;
        }
    }
    Ok(())
}

/// The method's input with the sensors' own calibrations applied, and the
/// pair's offsets to run it with.
pub fn calibrated_input(
    recording: &Recording,
    roles: Roles,
) -> Result<(TwoSensorInput, Calibration), String> {
    let mut builder = InputBuilder::default();
    recording.rows.iter().for_each(|row| builder.push(row));
    calibrated_input_of(builder, &recording.metadata, roles)
}

/// The same from a recording's rows read in a stream ([`InputBuilder`])
/// and its metadata.
pub fn calibrated_input_of(
    builder: InputBuilder,
    metadata: &Metadata,
    roles: Roles,
) -> Result<(TwoSensorInput, Calibration), String> {
    timed_in_order(&builder.stats(), roles)?;
    let mut input = builder.into_input(metadata.scale(), roles);
    for (id, series) in [
        (roles.hand, &mut input.hand),
        (roles.forearm, &mut input.forearm),
    ] {
        if let Some(text) = metadata.get(&sensor_key(id)) {
            parse_sensor(text)
                .map_err(|e| format!("metadata {}: {e}", sensor_key(id)))?
                .apply(series);
        }
    }
    Ok((input, pair_calibration(metadata)?))
}

/// Refuses a recording whose hand or forearm timestamps mostly step
/// backwards or repeat (see `StreamStats::mostly_out_of_order`): its
/// samples cannot be put on a time axis, and angles from them would look
/// like a measurement.
fn timed_in_order(stats: &[(SensorId, StreamStats)], roles: Roles) -> Result<(), String> {
    for &(id, stats) in stats {
        if (id == roles.hand || id == roles.forearm) && stats.mostly_out_of_order() {
            let intervals = stats.packets.saturating_sub(1);
            return Err(format!(
                "sensor {id}: {} of its {intervals} timestamp steps go backwards and {} repeat; \
                 the rows are not in time order or the timestamp column is not the sensor's \
                 counter, so the samples cannot be timed",
                stats.backwards, stats.duplicates
            ));
        }
    }
    Ok(())
}

/// The roles of a trial: its own `hand`/`forearm`, else the recording's
/// metadata, else the lower of exactly two ids is the hand.
pub fn roles(trial: &Trial, recording: &Recording) -> Result<Roles, String> {
    Roles::resolve(recording, trial.hand, trial.forearm).map_err(|e| e.to_string())
}

/// The flexion and deviation of a trial by `method`, calibrations applied.
pub fn angles(trial: &Trial, recording: &Recording, method: Method) -> Result<AngleSeries, String> {
    let roles = roles(trial, recording)?;
    let (input, calibration) = calibrated_input(recording, roles)?;
    let options = RunOptions {
        calibration,
        ..RunOptions::default()
    };
    Ok(method.run(&input, &options))
}

/// The angles of the part of the trial that counts: computed over the
/// whole trial, then cut to its selection (see [`crate::selection`]).
pub fn counted_angles(
    trial: &Trial,
    recording: &Recording,
    method: Method,
) -> Result<AngleSeries, String> {
    crate::selection::counted(angles(trial, recording, method)?, &recording.metadata)
}

/// The range of motion of the part that counts by the default (`best`)
/// method, with the method's caveats and the trial's quality flags, when
/// the trial has a pair.
pub fn range_of_motion(trial: &Trial, recording: &Recording) -> Option<RangeOfMotion> {
    let roles = roles(trial, recording).ok()?;
    let (input, calibration) = calibrated_input(recording, roles).ok()?;
    let options = RunOptions {
        calibration,
        ..RunOptions::default()
    };
    let whole = Method::Best.run(&input, &options);
    let counted = crate::selection::counted(whole.clone(), &recording.metadata).ok()?;
    let mut rom = RangeOfMotion::of(&counted, Method::Best.name())?;
    rom.flags = crate::analysis::quality::flags(Some(trial), &input, &whole)
        .into_iter()
        .map(|f| f.text)
        .collect();
    Some(rom)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn offsets_and_sensor_calibrations_that_are_no_angle_are_refused() {
        for value in ["NaN", "inf", "-inf", "1e308", "400"] {
            let mut m = Metadata::default();
            m.set("zero_offset_deg", value);
            assert!(pair_calibration(&m).is_err(), "zero_offset_deg={value}");
            let mut m = Metadata::default();
            m.set("table_offset_deg", value);
            assert!(pair_calibration(&m).is_err(), "table_offset_deg={value}");
            let mut m = Metadata::default();
            m.set(key::FLEXION_SIGN, value);
            assert!(pair_calibration(&m).is_err(), "flexion_sign={value}");
        }
        let mut m = Metadata::default();
        m.set("zero_offset_deg", "-12.5");
        assert_eq!(pair_calibration(&m).unwrap().zero_offset_deg, -12.5);
        assert!(parse_sensor("NaN;0;0;1;1;1;0;0;0").is_err());
        assert!(parse_sensor("0;0;0;1;1;1;0;0;1e308").is_err());
        assert!(parse_sensor("2;0;0;1;1;1;0;0;0").is_err());
        assert!(parse_sensor("0.01;0;0;1;1;1;0.5;0;0").is_ok());
    }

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
