//! What the tests send through the models.

use jointlab_protocol::packet::{Packet, SensorId, Status};

/// A v2 packet from sensor `id` (11 or 12) with every field set, so a test
/// sees each one come out of the dongle: a sensor lying nearly flat (about
/// 1 g on z at the thesis's 16384 counts per g), turning slowly, 87 % battery.
pub fn packet(id: u8, sequence: u16, timestamp_ms: i16) -> Packet {
    Packet {
        id: SensorId::from_number(id).expect("a sensor id is 11 or 12"),
        timestamp_ms,
        accel: [68, 213, 16_283],
        gyro: [-103, -120, 42],
        mag: [123, -28, 194],
        status: Some(Status {
            sequence,
            battery_percent: Some(87),
            flags: 0,
        }),
    }
}
