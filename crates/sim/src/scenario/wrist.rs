//! A human wrist: locked at an angle while the arm waves, free activity
//! like a cerebral palsy assessment (with the sensors aligned, misplaced
//! or strapped on any way), and a long session with rests.

use super::{
    any_orientation, boxed, flexion, forearm_pose, sensors, typical_sensors, wrist_mounts, Setup,
    STILL_START_S,
};
use crate::imu::ImuModel;
use crate::motion::{BodyPoses, Pose, Trajectory, Wobble};
use crate::rng::SimRng;
use crate::truth::{compose, JointAngles};
use glam::{DQuat, DVec3};

pub(super) fn fixed_angle(seed: u64, angle_deg: f64) -> Setup {
    // Five wide up-and-down waves of the whole arm, about 3 s each.
    let mut pitch = Trajectory::starting_at(0.0).hold(STILL_START_S);
    for _ in 0..5 {
        pitch = pitch.move_in(-40.0, 1.4).move_in(35.0, 1.6);
    }
    pitch = pitch.move_in(0.0, 1.0).hold(2.0);
    let duration = pitch.duration_s();
    let mut rng = SimRng::new(seed, 2);
    let sway = Wobble {
        terms: vec![
            (8.0, 0.23, rng.uniform(0.0, 6.3)),
            (5.0, 0.41, rng.uniform(0.0, 6.3)),
        ],
    };
    let relative = flexion(angle_deg);
    let motion = boxed(duration, move |t| {
        let p = pitch.at(t);
        let moving = (t - STILL_START_S).clamp(0.0, 1.0);
        let elbow = DVec3::new(0.3, 0.0, 1.0 + 0.05 * (p / 40.0));
        let forearm = forearm_pose(
            moving * sway.at(t),
            p,
            moving * sway.at(t + 7.0) * 0.5,
            elbow,
        );
        BodyPoses {
            forearm,
            hand: Pose {
                rotation: forearm.rotation * relative,
                position_m: forearm.position_m,
            },
        }
    });
    let (hand, forearm) = wrist_mounts();
    Setup {
        name: "fixed-angle",
        motion,
        sensors: typical_sensors(seed, hand, forearm),
        garbage_at_connect: true,
    }
}

#[derive(Clone, Copy)]
pub(super) struct FreeWrist {
    misplaced: bool,
    /// Any orientation at all (overrides `misplaced`).
    unknown_mounting: bool,
    poor: bool,
    moving_start: bool,
}

impl FreeWrist {
    pub(super) const ALIGNED: FreeWrist = FreeWrist {
        misplaced: false,
        unknown_mounting: false,
        poor: false,
        moving_start: false,
    };
    pub(super) const MISPLACED: FreeWrist = FreeWrist {
        misplaced: true,
        unknown_mounting: false,
        poor: false,
        moving_start: false,
    };
    pub(super) const POOR_MOVING: FreeWrist = FreeWrist {
        misplaced: true,
        unknown_mounting: false,
        poor: true,
        moving_start: true,
    };
    pub(super) const UNKNOWN_MOUNTING: FreeWrist = FreeWrist {
        misplaced: false,
        unknown_mounting: true,
        poor: false,
        moving_start: false,
    };
}

/// A mounting error of `max_deg` at most, about a random axis.
fn misplacement(rng: &mut SimRng, max_deg: f64) -> DQuat {
    let axis = DVec3::new(rng.normal(), rng.normal(), rng.normal()).normalize();
    DQuat::from_axis_angle(axis, rng.uniform(0.6 * max_deg, max_deg).to_radians())
}

/// Human wrist activity: the angles as sums of sinusoids, a burst of fast
/// shaking (fast enough to saturate the ±250 deg/s gyroscope), and arm motion.
fn human_motion(
    rng: &mut SimRng,
    duration_s: f64,
    still_start_s: f64,
    intensity: f64,
) -> impl Fn(f64) -> BodyPoses + Send + Sync + 'static {
    let mut phase = || rng.uniform(0.0, std::f64::consts::TAU);
    let flex = Wobble {
        terms: vec![
            (35.0, 0.31, phase()),
            (20.0, 0.53, phase()),
            (10.0, 0.97, phase()),
            (8.0, 0.07, phase()),
        ],
    };
    let dev = Wobble {
        terms: vec![(10.0, 0.23, phase()), (5.0, 0.71, phase())],
    };
    let pron = Wobble {
        terms: vec![(45.0, 0.13, phase()), (20.0, 0.37, phase())],
    };
    let pitch = Wobble {
        terms: vec![(20.0, 0.11, phase()), (10.0, 0.29, phase())],
    };
    let yaw = Wobble {
        terms: vec![(25.0, 0.05, phase()), (10.0, 0.19, phase())],
    };
    let shoulder = Wobble {
        terms: vec![(0.08, 0.17, phase()), (0.04, 0.43, phase())],
    };
    let shake_start = 0.55 * duration_s;
    move |t| {
        // Motion fades in after the still start (or is there from t = 0).
        let on = if still_start_s > 0.0 {
            crate::motion::smooth_step((t - still_start_s) / 2.0)
        } else {
            1.0
        };
        let g = on * intensity;
        let shake_env = crate::motion::smooth_step((t - shake_start) / 0.5)
            * crate::motion::smooth_step((shake_start + 6.0 - t) / 0.5);
        let shake = 9.0 * shake_env * (std::f64::consts::TAU * 6.0 * t).sin();
        let elbow = DVec3::new(
            0.3 + g * shoulder.at(t),
            g * shoulder.at(t + 11.0),
            1.0 + g * shoulder.at(t + 23.0),
        );
        let forearm = forearm_pose(
            g * yaw.at(t),
            g * pitch.at(t) - 10.0 * on,
            g * pron.at(t),
            elbow,
        );
        let angles = JointAngles {
            flexion_deg: g * flex.at(t) + g * shake,
            deviation_deg: g * dev.at(t),
            axial_deg: 0.0,
        };
        BodyPoses {
            forearm,
            hand: Pose {
                rotation: forearm.rotation * compose(angles),
                position_m: forearm.position_m,
            },
        }
    }
}

pub(super) fn free_wrist(seed: u64, kind: FreeWrist) -> Setup {
    let duration = 120.0;
    let mut rng = SimRng::new(seed, 2);
    let still_start = if kind.moving_start {
        0.0
    } else {
        STILL_START_S
    };
    let poses = human_motion(&mut rng, duration, still_start, 1.0);
    let (mut hand, mut forearm) = wrist_mounts();
    if kind.misplaced {
        hand.rotation = misplacement(&mut rng, 15.0);
        forearm.rotation = misplacement(&mut rng, 15.0);
    }
    if kind.unknown_mounting {
        hand.rotation = any_orientation(&mut rng);
        forearm.rotation = any_orientation(&mut rng);
    }
    let imu = if kind.poor {
        ImuModel::POOR
    } else {
        ImuModel::TYPICAL
    };
    Setup {
        name: if kind.unknown_mounting {
            "free-wrist-unknown-mounting"
        } else if kind.poor {
            "free-wrist-poor-moving"
        } else if kind.misplaced {
            "free-wrist-misplaced"
        } else {
            "free-wrist"
        },
        motion: boxed(duration, poses),
        sensors: sensors(seed, hand, forearm, imu),
        garbage_at_connect: true,
    }
}

/// Session time with rests: the activity clock slows smoothly to a stop for
/// the last 20 s of every 2 minutes (the arm resting) and starts again.
fn activity_time(t_s: f64) -> f64 {
    // Integral of a smootherstep from 0 to x.
    let ramp = |x: f64| {
        let x = x.clamp(0.0, 1.0);
        x.powi(6) - 3.0 * x.powi(5) + 2.5 * x.powi(4)
    };
    let cycle = t_s.rem_euclid(120.0);
    let within = if cycle < 100.0 {
        cycle
    } else if cycle < 118.0 {
        100.0 + (cycle - 100.0).min(2.0) - 2.0 * ramp((cycle - 100.0) / 2.0)
    } else {
        101.0 + 2.0 * ramp((cycle - 118.0) / 2.0)
    };
    (t_s / 120.0).floor() * 102.0 + within
}

pub(super) fn session_60min(seed: u64) -> Setup {
    let duration = 3600.0;
    let mut rng = SimRng::new(seed, 2);
    let active = human_motion(&mut rng, duration, STILL_START_S, 0.6);
    let motion = boxed(duration, move |t| active(activity_time(t)));
    let (hand, forearm) = wrist_mounts();
    Setup {
        name: "session-60min",
        motion,
        sensors: typical_sensors(seed, hand, forearm),
        garbage_at_connect: true,
    }
}
