//! One axis alone: flexion and extension with the sensors strapped on any
//! way, deviation alone, a flexion axis along gravity, and a fast pendulum
//! at 90 Hz.

use super::{
    any_orientation, at, boxed, flexion, forearm_pose, typical_sensors, wrist_mounts, Setup,
    STILL_START_S,
};
use crate::motion::{BodyPoses, Pose, Wobble};
use crate::rng::SimRng;
use glam::{DQuat, DVec3};

/// One of the wrist's axes alone, as a clinician's first tests: the
/// `joint` rotation of sums of sinusoids up to 60 deg times `scale`, the
/// whole arm moving about elbow and shoulder.
fn one_axis_only(
    rng: &mut SimRng,
    joint: fn(f64) -> DQuat,
    scale: f64,
) -> impl Fn(f64) -> BodyPoses + Send + Sync + 'static {
    let mut phase = || rng.uniform(0.0, std::f64::consts::TAU);
    let flex = Wobble {
        terms: vec![
            (40.0 * scale, 0.29, phase()),
            (15.0 * scale, 0.61, phase()),
            (5.0 * scale, 1.3, phase()),
        ],
    };
    let pitch = Wobble {
        terms: vec![(25.0, 0.09, phase()), (10.0, 0.23, phase())],
    };
    let yaw = Wobble {
        terms: vec![(30.0, 0.07, phase()), (10.0, 0.17, phase())],
    };
    let pron = Wobble {
        terms: vec![(35.0, 0.11, phase())],
    };
    move |t| {
        let on = crate::motion::smooth_step((t - STILL_START_S) / 2.0);
        let forearm = forearm_pose(
            on * yaw.at(t),
            on * pitch.at(t) - 10.0 * on,
            on * pron.at(t),
            DVec3::new(0.3, 0.0, 1.0),
        );
        BodyPoses {
            forearm,
            hand: Pose {
                rotation: forearm.rotation * joint(on * flex.at(t)),
                position_m: forearm.position_m,
            },
        }
    }
}

/// Radial and ulnar deviation, deg: the hand about its own z.
fn deviation(deg: f64) -> DQuat {
    DQuat::from_rotation_z(deg.to_radians())
}

pub(super) fn hinge_any_mounting(seed: u64) -> Setup {
    let duration = 90.0;
    let mut rng = SimRng::new(seed, 2);
    let poses = one_axis_only(&mut rng, flexion, 1.0);
    let (mut hand, mut forearm) = wrist_mounts();
    hand.rotation = any_orientation(&mut rng);
    forearm.rotation = any_orientation(&mut rng);
    Setup {
        name: "hinge-any-mounting",
        motion: boxed(duration, poses),
        sensors: typical_sensors(seed, hand, forearm),
        garbage_at_connect: true,
    }
}

/// Radial and ulnar deviation alone (up to 30 deg), the sensors placed as
/// the contract says: a hinge about the contract's deviation axis.
pub(super) fn deviation_only(seed: u64) -> Setup {
    let duration = 60.0;
    let mut rng = SimRng::new(seed, 2);
    let poses = one_axis_only(&mut rng, deviation, 0.5);
    let (hand, forearm) = wrist_mounts();
    Setup {
        name: "deviation-only",
        motion: boxed(duration, poses),
        sensors: typical_sensors(seed, hand, forearm),
        garbage_at_connect: true,
    }
}

pub(super) fn hinge_vertical(seed: u64) -> Setup {
    let duration = 120.0;
    let mut rng = SimRng::new(seed, 2);
    let mut phase = || rng.uniform(0.0, std::f64::consts::TAU);
    let flex = Wobble {
        terms: vec![(35.0, 0.23, phase()), (15.0, 0.47, phase())],
    };
    // Thumb up: the forearm turned a quarter turn about its long axis, so
    // its flexion axis (y) points up; it rests on the table.
    let forearm = Pose {
        rotation: DQuat::from_rotation_x(std::f64::consts::FRAC_PI_2),
        position_m: DVec3::new(0.3, 0.0, 0.8),
    };
    let motion = boxed(duration, move |t| {
        let on = crate::motion::smooth_step((t - STILL_START_S) / 2.0);
        BodyPoses {
            forearm,
            hand: Pose {
                rotation: forearm.rotation * flexion(on * flex.at(t)),
                position_m: forearm.position_m,
            },
        }
    });
    let (hand, forearm_mount) = wrist_mounts();
    Setup {
        name: "hinge-vertical",
        motion,
        sensors: typical_sensors(seed, hand, forearm_mount),
        garbage_at_connect: true,
    }
}

pub(super) fn pendulum_90hz(seed: u64) -> Setup {
    let duration = 60.0;
    let mut rng = SimRng::new(seed, 2);
    // A swing at about 1 Hz whose amplitude waxes and wanes between 10 and
    // 60 deg over 15 s: near 370 deg/s at its widest.
    let swing_phase = rng.uniform(0.0, std::f64::consts::TAU);
    let angle = move |t: f64| {
        let since = (t - STILL_START_S).max(0.0);
        let amplitude = 35.0 - 25.0 * (std::f64::consts::TAU * since / 15.0).cos();
        amplitude
            * (std::f64::consts::TAU * 0.98 * since + swing_phase).sin()
            * crate::motion::smooth_step(since / 0.5)
    };
    // The pivot's frame is tilted and turned slowly, as a lab's rig stands.
    let frame = DQuat::from_rotation_z(0.4) * DQuat::from_rotation_x(0.2);
    let motion = boxed(duration, move |t| BodyPoses {
        forearm: Pose {
            rotation: frame,
            position_m: DVec3::new(0.0, 0.0, 1.0),
        },
        hand: Pose {
            rotation: frame * flexion(angle(t)),
            position_m: DVec3::new(0.0, 0.0, 1.0),
        },
    });
    let (mut hand, mut forearm) = (
        at(DVec3::new(0.25, 0.0, 0.0)),
        at(DVec3::new(-0.05, 0.0, 0.02)),
    );
    hand.rotation = any_orientation(&mut rng);
    forearm.rotation = any_orientation(&mut rng);
    let mut sensors = typical_sensors(seed, hand, forearm);
    for s in &mut sensors {
        s.clock.period_ms = 1000.0 / 90.0;
        // A ±500 deg/s range: the swing's peaks do not clip.
        s.imu.scale.gyro_lsb_per_dps = 65.5;
    }
    Setup {
        name: "pendulum-90hz",
        motion,
        sensors,
        garbage_at_connect: true,
    }
}
