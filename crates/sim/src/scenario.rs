//! The named scenarios, each deterministic from a seed, each with its ground
//! truth. Replicas of the thesis's chapter 6 rigs, then human wrist motion
//! like a cerebral palsy assessment, calibrations, and a long session.
//!
//! Sensor ids follow the thesis: `11` is the hand (sensor 1), `12` the
//! forearm (sensor 2); on a rig, "hand" is the moving arm and "forearm" the
//! static or second one.

use crate::clock::ClockModel;
use crate::imu::ImuModel;
use crate::kinematics::{Body, Mount};
use crate::link::LinkModel;
use crate::motion::{BodyPoses, Motion, Pose, Trajectory, Wobble};
use crate::rng::SimRng;
use crate::truth::{compose, JointAngles};
use glam::{DQuat, DVec3};
use jointlab_protocol::SensorId;

/// One sensor of a scenario.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SensorSetup {
    pub id: SensorId,
    pub body: Body,
    pub mount: Mount,
    pub imu: ImuModel,
    pub clock: ClockModel,
    pub link: LinkModel,
}

/// Everything a simulation needs; sensors are hand first, then forearm.
pub struct Setup {
    pub name: &'static str,
    pub motion: Box<dyn Motion>,
    pub sensors: Vec<SensorSetup>,
    /// Start the stream mid-line, as when the host opens the port.
    pub garbage_at_connect: bool,
}

/// A named scenario.
pub struct Scenario {
    pub name: &'static str,
    pub description: &'static str,
    pub build: fn(u64) -> Setup,
}

impl Scenario {
    pub fn by_name(name: &str) -> Option<&'static Scenario> {
        SCENARIOS.iter().find(|s| s.name == name)
    }
}

/// Every scenario, in the order `jointlab simulate --list` prints them.
pub static SCENARIOS: &[Scenario] = &[
    Scenario { name: "pan-tilt-250ms", description: "thesis 6.3: pan-tilt unit, 30 deg steps 90..-30 at 90 deg/s, 250 ms pauses, random deviation; forearm sensor static", build: |seed| pan_tilt(seed, 0.25) },
    Scenario { name: "pan-tilt-125ms", description: "thesis 6.3: as pan-tilt-250ms with 125 ms pauses", build: |seed| pan_tilt(seed, 0.125) },
    Scenario { name: "butterfly-slow", description: "thesis 6.4: two steppers in opposite directions, steps of 15..120 deg each (30..240 deg relative), 30 deg/s", build: |seed| butterfly(seed, 30.0) },
    Scenario { name: "butterfly-fast", description: "thesis 6.4: as butterfly-slow at 180 deg/s", build: |seed| butterfly(seed, 180.0) },
    Scenario { name: "steppers-synchronized", description: "thesis 6.2: the two steppers turning together (steps of 15..120 deg at 30 deg/s), so the relative angle stays zero", build: steppers_synchronized },
    Scenario { name: "precise", description: "thesis 6.5: stepper arm to 29.98, 60.00 and 94.84 deg, five repetitions each, 5 s holds; forearm sensor static", build: precise },
    Scenario { name: "fixed-angle-30", description: "thesis 6.6: wrist locked at 30 deg, the arm waved up and down five times", build: |seed| fixed_angle(seed, 30.0) },
    Scenario { name: "fixed-angle-60", description: "thesis 6.6: wrist locked at 60 deg", build: |seed| fixed_angle(seed, 60.0) },
    Scenario { name: "fixed-angle-90", description: "thesis 6.6: wrist locked at 90 deg", build: |seed| fixed_angle(seed, 90.0) },
    Scenario { name: "free-wrist", description: "free activity like a cerebral palsy assessment: flexion/extension, deviation, pronation/supination, elbow and shoulder motion, fast shaking; aligned sensors, still start", build: |seed| free_wrist(seed, FreeWrist::ALIGNED) },
    Scenario { name: "free-wrist-misplaced", description: "free-wrist with both sensors misplaced by up to 15 deg", build: |seed| free_wrist(seed, FreeWrist::MISPLACED) },
    Scenario { name: "free-wrist-poor-moving", description: "free-wrist with poor units, misplaced sensors, and no still start", build: |seed| free_wrist(seed, FreeWrist::POOR_MOVING) },
    Scenario { name: "free-wrist-unknown-mounting", description: "free-wrist with each sensor strapped on in any orientation (for the automatic axis calibration)", build: |seed| free_wrist(seed, FreeWrist::UNKNOWN_MOUNTING) },
    Scenario { name: "hinge-any-mounting", description: "flexion and extension alone (a hinge), the arm moving too, each sensor strapped on in any orientation: the hinge model, its sign unknown", build: hinge_any_mounting },
    Scenario { name: "hinge-vertical", description: "forearm thumb-up on a table, the wrist flexing in the horizontal plane: the flexion axis along gravity, where no heading is seen", build: hinge_vertical },
    Scenario { name: "pendulum-90hz", description: "a pendulum-like fast hinge (swings up to 370 deg/s), sampled at 90 Hz, sensors strapped on in any orientation", build: pendulum_90hz },
    Scenario { name: "table-calibration", description: "both sensors flat on a table for 20 s: the thesis's E_table for the units of this seed", build: table_calibration },
    Scenario { name: "six-face", description: "the hand sensor placed on each of its six faces for 6 s; forearm sensor static", build: six_face },
    Scenario { name: "session-60min", description: "a 60-minute session of moderate wrist activity with rests, typical units", build: session_60min },
];

/// A motion from two functions of time.
struct FnMotion<F: Fn(f64) -> BodyPoses + Send + Sync> {
    poses: F,
    duration_s: f64,
}

impl<F: Fn(f64) -> BodyPoses + Send + Sync> Motion for FnMotion<F> {
    fn poses(&self, t_s: f64) -> BodyPoses {
        (self.poses)(t_s)
    }
    fn duration_s(&self) -> f64 {
        self.duration_s
    }
}

fn boxed<F: Fn(f64) -> BodyPoses + Send + Sync + 'static>(
    duration_s: f64,
    poses: F,
) -> Box<dyn Motion> {
    Box::new(FnMotion { poses, duration_s })
}

/// How long rigs and people hold still at the start, s: the thesis's
/// static-drift average needs at least 4 s (more than 3 windows of 100 samples).
pub const STILL_START_S: f64 = 5.0;

const HAND_ID: u8 = 11;
const FOREARM_ID: u8 = 12;

/// Hand and forearm sensors with the given mounts and IMU model, on a
/// typical clinic-room link (the link of a scenario can be changed on its
/// [`Setup`] before simulating).
fn sensors(seed: u64, hand: Mount, forearm: Mount, imu: ImuModel) -> Vec<SensorSetup> {
    let mut rng = SimRng::new(seed, 1);
    [
        (HAND_ID, Body::Hand, hand),
        (FOREARM_ID, Body::Forearm, forearm),
    ]
    .into_iter()
    .map(|(id, body, mount)| SensorSetup {
        id: SensorId::from_number(id).expect("two digits"),
        body,
        mount,
        imu,
        clock: ClockModel::random(&mut rng, 50.0),
        link: LinkModel::TYPICAL,
    })
    .collect()
}

/// [`sensors`] with typical units.
fn typical_sensors(seed: u64, hand: Mount, forearm: Mount) -> Vec<SensorSetup> {
    sensors(seed, hand, forearm, ImuModel::TYPICAL)
}

fn at(offset_m: DVec3) -> Mount {
    Mount {
        offset_m,
        rotation: DQuat::IDENTITY,
    }
}

fn still(position_m: DVec3) -> Pose {
    Pose {
        rotation: DQuat::IDENTITY,
        position_m,
    }
}

fn flexion(deg: f64) -> DQuat {
    DQuat::from_rotation_y(-deg.to_radians())
}

/// Random smooth deviation: a new target every 0.5 to 1.5 s, within ±`amplitude`.
fn random_trajectory(rng: &mut SimRng, duration_s: f64, amplitude: f64, rate: f64) -> Trajectory {
    let mut t = Trajectory::starting_at(0.0).hold(STILL_START_S);
    while t.duration_s() < duration_s {
        t = t
            .move_to(rng.uniform(-amplitude, amplitude), rate)
            .hold(rng.uniform(0.2, 1.0));
    }
    t
}

fn pan_tilt(seed: u64, pause_s: f64) -> Setup {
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

fn steppers_synchronized(seed: u64) -> Setup {
    two_steppers(seed, "steppers-synchronized", 30.0, 1.0)
}

fn butterfly(seed: u64, speed_dps: f64) -> Setup {
    let name = if speed_dps > 100.0 {
        "butterfly-fast"
    } else {
        "butterfly-slow"
    };
    two_steppers(seed, name, speed_dps, -1.0)
}

/// The precise test's set angles (thesis table 6.5).
pub const PRECISE_ANGLES_DEG: [f64; 3] = [29.98, 60.00, 94.84];

fn precise(seed: u64) -> Setup {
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

/// Forearm pose from its orientation angles and the elbow's position: the
/// wrist centre is 25 cm distal of the elbow (the forearm's -x).
fn forearm_pose(yaw_deg: f64, pitch_deg: f64, pronation_deg: f64, elbow_m: DVec3) -> Pose {
    let rotation = DQuat::from_rotation_z(yaw_deg.to_radians())
        * DQuat::from_rotation_y(pitch_deg.to_radians())
        * DQuat::from_rotation_x(pronation_deg.to_radians());
    Pose {
        rotation,
        position_m: elbow_m - rotation * DVec3::new(0.25, 0.0, 0.0),
    }
}

/// Where the sensors sit on a real wrist: the forearm sensor 6 cm proximal
/// of the wrist centre, the hand sensor 5 cm distal, both on the dorsal skin.
fn wrist_mounts() -> (Mount, Mount) {
    (
        at(DVec3::new(-0.05, 0.0, 0.02)),
        at(DVec3::new(0.06, 0.0, 0.03)),
    )
}

fn fixed_angle(seed: u64, angle_deg: f64) -> Setup {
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
struct FreeWrist {
    misplaced: bool,
    /// Any orientation at all (overrides `misplaced`).
    unknown_mounting: bool,
    poor: bool,
    moving_start: bool,
}

impl FreeWrist {
    const ALIGNED: FreeWrist = FreeWrist {
        misplaced: false,
        unknown_mounting: false,
        poor: false,
        moving_start: false,
    };
    const MISPLACED: FreeWrist = FreeWrist {
        misplaced: true,
        unknown_mounting: false,
        poor: false,
        moving_start: false,
    };
    const POOR_MOVING: FreeWrist = FreeWrist {
        misplaced: true,
        unknown_mounting: false,
        poor: true,
        moving_start: true,
    };
    const UNKNOWN_MOUNTING: FreeWrist = FreeWrist {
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

/// A uniformly random orientation (a normalised 4-D Gaussian).
fn any_orientation(rng: &mut SimRng) -> DQuat {
    DQuat::from_xyzw(rng.normal(), rng.normal(), rng.normal(), rng.normal()).normalize()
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

fn free_wrist(seed: u64, kind: FreeWrist) -> Setup {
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

/// Flexion and extension alone, as a clinician's first test: sums of
/// sinusoids up to 60 deg, the whole arm moving about elbow and shoulder.
fn flexion_only(rng: &mut SimRng) -> impl Fn(f64) -> BodyPoses + Send + Sync + 'static {
    let mut phase = || rng.uniform(0.0, std::f64::consts::TAU);
    let flex = Wobble {
        terms: vec![
            (40.0, 0.29, phase()),
            (15.0, 0.61, phase()),
            (5.0, 1.3, phase()),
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
                rotation: forearm.rotation * flexion(on * flex.at(t)),
                position_m: forearm.position_m,
            },
        }
    }
}

fn hinge_any_mounting(seed: u64) -> Setup {
    let duration = 90.0;
    let mut rng = SimRng::new(seed, 2);
    let poses = flexion_only(&mut rng);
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

fn hinge_vertical(seed: u64) -> Setup {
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

fn pendulum_90hz(seed: u64) -> Setup {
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

fn table_calibration(seed: u64) -> Setup {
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

fn six_face(seed: u64) -> Setup {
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

fn session_60min(seed: u64) -> Setup {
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
