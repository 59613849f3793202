//! The calibration poses: both sensors flat on a table, and the hand
//! sensor on each of its six faces.

use super::{at, boxed, still, typical_sensors, Setup};
use crate::motion::{BodyPoses, Pose};
use glam::{DQuat, DVec3};

pub(super) fn table_calibration(seed: u64) -> Setup {
    // Nominal mounts: what E_table captures is the two units' own errors
    // (accelerometer offsets, scale and cross-axis), and these are the same
    // units (same seed) as in every other scenario.
    let motion = boxed(20.0, |_| BodyPoses {
        hand: still(DVec3::ZERO),
        forearm: still(DVec3::new(0.12, 0.0, 0.0)),
    });
    Setup {
        name: "table-calibration",
        motion,
        sensors: typical_sensors(seed, at(DVec3::ZERO), at(DVec3::ZERO)),
        garbage_at_connect: true,
    }
}

/// The six faces, as rotations of the hand sensor from flat (z up).
pub fn six_faces() -> [DQuat; 6] {
    use std::f64::consts::{FRAC_PI_2, PI};
    [
        DQuat::IDENTITY,
        DQuat::from_rotation_x(PI),
        DQuat::from_rotation_y(FRAC_PI_2),
        DQuat::from_rotation_y(-FRAC_PI_2),
        DQuat::from_rotation_x(FRAC_PI_2),
        DQuat::from_rotation_x(-FRAC_PI_2),
    ]
}

pub(super) fn six_face(seed: u64) -> Setup {
    let faces = six_faces();
    let hold = 6.0;
    let turn = 2.0;
    let duration = 6.0 * (hold + turn) + 1.0;
    let motion = boxed(duration, move |t| {
        let slot = ((t / (hold + turn)).floor() as usize).min(5);
        let within = t - slot as f64 * (hold + turn);
        let rotation = if within <= hold || slot == 5 {
            faces[slot]
        } else {
            faces[slot].slerp(
                faces[slot + 1],
                crate::motion::smooth_step((within - hold) / turn),
            )
        };
        BodyPoses {
            hand: Pose {
                rotation,
                position_m: DVec3::new(0.0, 0.0, 0.05),
            },
            forearm: still(DVec3::new(0.3, 0.0, 0.0)),
        }
    });
    Setup {
        name: "six-face",
        motion,
        sensors: typical_sensors(seed, at(DVec3::ZERO), at(DVec3::ZERO)),
        garbage_at_connect: true,
    }
}
