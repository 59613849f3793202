//! One sample as a sensor measured it, in raw counts, and the scales that
//! turn counts into physical units.

use core::fmt;

/// A sensor's id as the dongle prints it: two decimal digits, the batch
/// digit then the sensor digit (`11`, `12` = batch 1, sensors 1 and 2).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct SensorId {
    /// Batch digit, 0..=9: keeps two kits in one room apart.
    pub batch: u8,
    /// Sensor digit within the batch, 0..=9.
    pub sensor: u8,
}

impl SensorId {
    /// The id from its two-digit number (`11` is batch 1, sensor 1);
    /// `None` above 99.
    pub const fn from_number(number: u8) -> Option<Self> {
        if number > 99 {
            return None;
        }
        Some(Self {
            batch: number / 10,
            sensor: number % 10,
        })
    }

    /// The two-digit number, 0..=99.
    pub const fn number(self) -> u8 {
        self.batch * 10 + self.sensor
    }

    /// Parses exactly two ASCII digits, as the dongle prints them.
    pub fn parse(text: &[u8]) -> Option<Self> {
        match text {
            [b @ b'0'..=b'9', s @ b'0'..=b'9'] => Some(Self {
                batch: b - b'0',
                sensor: s - b'0',
            }),
            _ => None,
        }
    }
}

impl fmt::Display for SensorId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}{}", self.batch, self.sensor)
    }
}

/// As its two digits, `"11"`: the form the app's records have always stored.
#[cfg(feature = "serde")]
impl serde::Serialize for SensorId {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.collect_str(self)
    }
}

#[cfg(feature = "serde")]
impl<'de> serde::Deserialize<'de> for SensorId {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct TwoDigits;
        impl serde::de::Visitor<'_> for TwoDigits {
            type Value = SensorId;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("a two-digit sensor id such as \"11\"")
            }
            fn visit_str<E: serde::de::Error>(self, text: &str) -> Result<SensorId, E> {
                SensorId::parse(text.as_bytes())
                    .ok_or_else(|| E::invalid_value(serde::de::Unexpected::Str(text), &self))
            }
        }
        deserializer.deserialize_str(TwoDigits)
    }
}

/// The battery byte of a v2 line or radio packet when the firmware cannot
/// measure its battery.
pub const BATTERY_UNKNOWN: u8 = 255;

/// Extra fields that only the project's own v2 firmware sends.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct Status {
    /// The sensor's packet counter, wrapping at 65536: makes loss exact.
    pub sequence: u16,
    /// Battery charge in percent, `None` when the sensor cannot tell.
    pub battery_percent: Option<u8>,
    /// Fault and saturation flags, see [`Status::IMU_ERROR`] and friends.
    pub flags: u8,
}

impl Status {
    /// The IMU did not answer this tick; the values repeat the last good read.
    pub const IMU_ERROR: u8 = 1 << 0;
    /// At least one gyroscope axis read its range limit.
    pub const GYRO_SATURATED: u8 = 1 << 1;
    /// At least one accelerometer axis read its range limit.
    pub const ACCEL_SATURATED: u8 = 1 << 2;
}

/// One sample from one sensor, exactly as received: raw counts, and the
/// sensor's own 16-bit millisecond counter (it wraps every 65.536 s).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Packet {
    pub id: SensorId,
    /// The sensor's millisecond counter as a signed 16-bit value.
    pub timestamp_ms: i16,
    /// Accelerometer, raw counts, x y z.
    pub accel: [i16; 3],
    /// Gyroscope, raw counts, x y z.
    pub gyro: [i16; 3],
    /// Magnetometer, raw counts, x y z (recorded; the angle methods do not need it).
    pub mag: [i16; 3],
    /// Present only on v2 lines.
    pub status: Option<Status>,
}

impl Packet {
    /// A packet from its values in the order the lines carry them:
    /// timestamp, accelerometer x y z, gyroscope x y z, magnetometer x y z.
    pub fn from_fields(id: SensorId, fields: [i16; 10], status: Option<Status>) -> Self {
        let [timestamp_ms, ax, ay, az, gx, gy, gz, mx, my, mz] = fields;
        Self {
            id,
            timestamp_ms,
            accel: [ax, ay, az],
            gyro: [gx, gy, gz],
            mag: [mx, my, mz],
            status,
        }
    }
}

/// Counts per physical unit. Defaults are the MPU-9150 at its smallest
/// ranges, as the thesis used it (±2 g, ±250 deg/s).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Scale {
    /// Accelerometer counts per g (standard gravity).
    pub acc_lsb_per_g: f64,
    /// Gyroscope counts per deg/s.
    pub gyro_lsb_per_dps: f64,
    /// Magnetometer microtesla per count.
    pub mag_ut_per_lsb: f64,
}

impl Scale {
    /// The thesis's scales: 16384 counts/g, 131 counts/(deg/s), 0.3 uT/count.
    pub const THESIS: Scale = Scale {
        acc_lsb_per_g: 16384.0,
        gyro_lsb_per_dps: 131.0,
        mag_ut_per_lsb: 0.3,
    };

    /// Acceleration in g.
    pub fn accel_g(&self, counts: [i16; 3]) -> [f64; 3] {
        counts.map(|c| f64::from(c) / self.acc_lsb_per_g)
    }

    /// Angular rate in deg/s.
    pub fn gyro_dps(&self, counts: [i16; 3]) -> [f64; 3] {
        counts.map(|c| f64::from(c) / self.gyro_lsb_per_dps)
    }

    /// Magnetic field in uT.
    pub fn mag_ut(&self, counts: [i16; 3]) -> [f64; 3] {
        counts.map(|c| f64::from(c) * self.mag_ut_per_lsb)
    }
}

impl Default for Scale {
    fn default() -> Self {
        Self::THESIS
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sensor_id_digits_and_number_agree() {
        let id = SensorId::parse(b"12").unwrap();
        assert_eq!((id.batch, id.sensor, id.number()), (1, 2, 12));
        assert_eq!(SensorId::from_number(12), Some(id));
        assert_eq!(SensorId::from_number(100), None);
        assert_eq!(
            alloc::format!("{}", SensorId::from_number(7).unwrap()),
            "07"
        );
        assert_eq!(SensorId::parse(b"1"), None);
        assert_eq!(SensorId::parse(b"1a"), None);
        assert_eq!(SensorId::parse(b"123"), None);
    }

    #[test]
    fn thesis_scale_converts_counts() {
        let s = Scale::THESIS;
        assert_eq!(s.accel_g([16384, -8192, 0]), [1.0, -0.5, 0.0]);
        assert_eq!(s.gyro_dps([131, -262, 0]), [1.0, -2.0, 0.0]);
        assert!((s.mag_ut([10, 0, 0])[0] - 3.0).abs() < 1e-12);
    }
}
