//! A recording as if its sensors had been strapped on another way: every
//! reading's three axes (accelerometer, gyroscope, magnetometer) turned by
//! a fixed rotation per sensor and rounded back to counts. It makes, from
//! one real recording, the recordings of other labs' mountings: a method
//! that finds the joint from the data reads them as it reads the original
//! (offset-free, sign aside).

use glam::{DQuat, DVec3};
use jointlab_protocol::recording::Recording;
use jointlab_protocol::SensorId;

/// Four pairs of rotations ([hand, forearm], quaternions `[w, x, y, z]`),
/// drawn at random once and kept.
// Random draws' components, not pi/4 and its kin.
#[allow(clippy::approx_constant)]
pub const TURNS: [[[f64; 4]; 2]; 4] = [
    [
        [0.2142, 0.5094, 0.2049, -0.8079],
        [0.7059, 0.3480, -0.4187, 0.4531],
    ],
    [
        [0.0745, -0.2060, -0.1628, -0.9620],
        [0.7853, 0.4992, -0.1420, 0.3376],
    ],
    [
        [0.6100, -0.7639, 0.1250, -0.1697],
        [-0.2161, -0.1030, -0.9646, -0.1108],
    ],
    [
        [-0.3408, -0.0914, 0.8699, 0.3446],
        [-0.9315, -0.0030, -0.3538, 0.0843],
    ],
];

/// `recording` with the readings of `sensors[0]` (the hand) turned by
/// `turn[0]` and of `sensors[1]` (the forearm) by `turn[1]` (normalised);
/// other sensors' rows as they are.
pub fn turned(recording: &Recording, sensors: [SensorId; 2], turn: [[f64; 4]; 2]) -> Recording {
    let rotations = turn.map(|[w, x, y, z]| DQuat::from_xyzw(x, y, z, w).normalize());
    let mut out = recording.clone();
    for row in &mut out.rows {
        let Some(k) = sensors.iter().position(|&id| id == row.packet.id) else {
            continue;
        };
        let p = &mut row.packet;
        for v in [&mut p.accel, &mut p.gyro, &mut p.mag] {
            *v = counts(
                rotations[k] * DVec3::new(f64::from(v[0]), f64::from(v[1]), f64::from(v[2])),
            );
        }
    }
    out
}

/// Rounded back to counts (clipped to the 16-bit range).
fn counts(v: DVec3) -> [i16; 3] {
    v.to_array()
        .map(|c| c.round().clamp(f64::from(i16::MIN), f64::from(i16::MAX)) as i16)
}

#[cfg(test)]
mod tests {
    use super::*;
    use jointlab_protocol::recording::read;

    #[test]
    fn a_turn_rotates_each_sensors_readings_by_its_own_rotation() {
        let text = "# hand=11\n# forearm=12\nhost_ms,sensor,timestamp,ax,ay,az,gx,gy,gz,mx,my,mz\n\
                    0,11,0,100,0,0,0,200,0,0,0,300\n0.5,12,0,100,0,0,0,200,0,0,0,300\n";
        let recording = read(text.as_bytes()).unwrap();
        let half = std::f64::consts::FRAC_1_SQRT_2;
        // The hand a quarter turn about z (x to y), the forearm kept.
        let ids = [recording.rows[0].packet.id, recording.rows[1].packet.id];
        let out = turned(
            &recording,
            ids,
            [[half, 0.0, 0.0, half], [1.0, 0.0, 0.0, 0.0]],
        );
        let hand = &out.rows[0].packet;
        assert_eq!(
            (hand.accel, hand.gyro, hand.mag),
            ([0, 100, 0], [-200, 0, 0], [0, 0, 300])
        );
        assert_eq!(out.rows[1].packet, recording.rows[1].packet);
    }
}
