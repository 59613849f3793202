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
use crate::motion::{BodyPoses, Motion, Pose, Trajectory};
use crate::rng::SimRng;
use glam::{DQuat, DVec3};
use jointlab_protocol::SensorId;

mod calibration;
mod hinge;
mod rigs;
mod wrist;

pub use calibration::six_faces;
use calibration::{six_face, table_calibration};
use hinge::{deviation_only, hinge_any_mounting, hinge_vertical, pendulum_90hz};
pub use rigs::PRECISE_ANGLES_DEG;
use rigs::{butterfly, pan_tilt, precise, steppers_synchronized};
use wrist::{fixed_angle, free_wrist, session_60min, FreeWrist};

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
    Scenario { name: "deviation-only", description: "radial and ulnar deviation alone (up to 30 deg), the arm moving too, sensors placed as the contract says", build: deviation_only },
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

/// A uniformly random orientation (a normalised 4-D Gaussian).
fn any_orientation(rng: &mut SimRng) -> DQuat {
    DQuat::from_xyzw(rng.normal(), rng.normal(), rng.normal(), rng.normal()).normalize()
}
