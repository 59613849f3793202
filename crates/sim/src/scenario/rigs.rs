//! Replicas of the thesis's chapter 6 rigs: the pan-tilt unit, the two
//! steppers (together and in opposite directions), the precise test.

use super::{at, boxed, flexion, random_trajectory, still, typical_sensors, Setup, STILL_START_S};
use crate::motion::{BodyPoses, Pose, Trajectory};
use crate::rng::SimRng;
use glam::{DQuat, DVec3};

pub(super) fn pan_tilt(seed: u64, pause_s: f64) -> Setup {
    let mut tilt = Trajectory::starting_at(0.0).hold(STILL_START_S);
    for _ in 0..3 {
        for target in [90.0, 60.0, 30.0, 0.0, -30.0] {
            tilt = tilt.move_to(target, 90.0).hold(pause_s);
        }
    }
    tilt = tilt.move_to(0.0, 90.0).hold(2.0);
    let duration = tilt.duration_s();
    let mut rng = SimRng::new(seed, 2);
    let pan = random_trajectory(&mut rng, duration, 15.0, 60.0);
    // The pan servo rides on the tilt arm, so flexion is the tilt exactly
    // (R = Ry(-tilt) Rz(pan), the contract's order).
    let motion = boxed(duration, move |t| BodyPoses {
        forearm: still(DVec3::new(0.15, 0.0, 0.0)),
        hand: Pose {
            rotation: flexion(tilt.at(t)) * DQuat::from_rotation_z(pan.at(t).to_radians()),
            position_m: DVec3::ZERO,
        },
    });
    Setup {
        name: if pause_s > 0.2 {
            "pan-tilt-250ms"
        } else {
            "pan-tilt-125ms"
        },
        motion,
        sensors: typical_sensors(seed, at(DVec3::new(0.0, 0.0, 0.03)), at(DVec3::ZERO)),
        garbage_at_connect: true,
    }
}

/// The two-stepper rig: the hand sensor's arm turns by `angle(t)`, the
/// forearm sensor's by `direction * angle(t)` (-1: opposite, the butterfly;
/// +1: together, the thesis's section 6.2 check that the difference stays 0).
fn two_steppers(seed: u64, name: &'static str, speed_dps: f64, direction: f64) -> Setup {
    let right = stepper_steps(speed_dps);
    let duration = right.duration_s() + 1.0;
    // At zero both arms hang down with each sensor's x axis up, so a sensor's
    // own x-z angle starts at 0 and stays inside ±180 deg up to the 120 deg
    // steps (the thesis's figure 6.12 range). Sensors 10 cm out along each arm.
    let motion = boxed(duration, move |t| {
        let angle = right.at(t);
        BodyPoses {
            hand: Pose {
                rotation: flexion(angle + 90.0),
                position_m: DVec3::new(0.0, 0.1, 0.3),
            },
            forearm: Pose {
                rotation: flexion(direction * angle + 90.0),
                position_m: DVec3::new(0.0, -0.1, 0.3),
            },
        }
    });
    let arm = at(DVec3::new(-0.1, 0.0, 0.0));
    Setup {
        name,
        motion,
        sensors: typical_sensors(seed, arm, arm),
        garbage_at_connect: true,
    }
}

/// Steps of 15 to 120 deg, each out and back, after the still start.
fn stepper_steps(speed_dps: f64) -> Trajectory {
    let mut t = Trajectory::starting_at(0.0).hold(STILL_START_S);
    for step in 1..=8 {
        t = t
            .move_to(15.0 * f64::from(step), speed_dps)
            .hold(0.5)
            .move_to(0.0, speed_dps)
            .hold(1.0);
    }
    t
}

pub(super) fn steppers_synchronized(seed: u64) -> Setup {
    two_steppers(seed, "steppers-synchronized", 30.0, 1.0)
}

pub(super) fn butterfly(seed: u64, speed_dps: f64) -> Setup {
    let name = if speed_dps > 100.0 {
        "butterfly-fast"
    } else {
        "butterfly-slow"
    };
    two_steppers(seed, name, speed_dps, -1.0)
}

/// The precise test's set angles (thesis table 6.5).
pub const PRECISE_ANGLES_DEG: [f64; 3] = [29.98, 60.00, 94.84];

pub(super) fn precise(seed: u64) -> Setup {
    let mut arm = Trajectory::starting_at(0.0).hold(STILL_START_S);
    for angle in PRECISE_ANGLES_DEG {
        for _ in 0..5 {
            arm = arm
                .move_to(angle, 30.0)
                .hold(5.0)
                .move_to(0.0, 30.0)
                .hold(5.0);
        }
    }
    let duration = arm.duration_s();
    let motion = boxed(duration, move |t| BodyPoses {
        hand: Pose {
            rotation: flexion(arm.at(t)),
            position_m: DVec3::new(0.0, 0.0, 0.2),
        },
        forearm: still(DVec3::new(0.3, 0.0, 0.0)),
    });
    Setup {
        name: "precise",
        motion,
        sensors: typical_sensors(seed, at(DVec3::new(-0.142, 0.0, 0.0)), at(DVec3::ZERO)),
        garbage_at_connect: true,
    }
}
