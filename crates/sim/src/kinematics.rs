//! What a sensor rigidly mounted on a body feels: its specific force (the
//! accelerometer's quantity: linear acceleration minus gravity, so a still
//! sensor reads 1 g upwards) and its angular rate, both in its own frame.
//!
//! Both come from the body's pose by central differences at a small step,
//! so the lever-arm terms (centripetal and tangential acceleration of a
//! sensor away from the rotation axis) are included exactly as physics
//! has them, whatever the motion.

use crate::motion::{Motion, Pose};
use glam::{DQuat, DVec3};

/// Standard gravity, m/s^2.
pub const G: f64 = 9.806_65;

/// How a sensor sits on its body.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Mount {
    /// The sensor's position in body coordinates, metres.
    pub offset_m: DVec3,
    /// Sensor frame to body frame (identity = the contract's nominal mounting).
    pub rotation: DQuat,
}

/// Which body a sensor is on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Body {
    Forearm,
    Hand,
}

/// The true inputs of one sensor at one instant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Felt {
    /// Specific force in the sensor frame, in g.
    pub specific_force_g: DVec3,
    /// Angular rate in the sensor frame, deg/s.
    pub rate_dps: DVec3,
    /// Sensor frame to world frame.
    pub orientation: DQuat,
}

/// Half-step of the central differences, seconds.
const H_S: f64 = 5e-4;

fn sensor_pose(motion: &dyn Motion, body: Body, mount: &Mount, t_s: f64) -> Pose {
    let poses = motion.poses(t_s);
    let pose = match body {
        Body::Forearm => poses.forearm,
        Body::Hand => poses.hand,
    };
    Pose {
        rotation: pose.rotation * mount.rotation,
        position_m: pose.point(mount.offset_m),
    }
}

/// What the sensor feels at `t_s`.
pub fn felt(motion: &dyn Motion, body: Body, mount: &Mount, t_s: f64) -> Felt {
    let before = sensor_pose(motion, body, mount, t_s - H_S);
    let now = sensor_pose(motion, body, mount, t_s);
    let after = sensor_pose(motion, body, mount, t_s + H_S);
    let accel_world = (after.position_m - 2.0 * now.position_m + before.position_m) / (H_S * H_S);
    let specific_world = accel_world + DVec3::new(0.0, 0.0, G);
    // Body-frame rate: the rotation from `before` to `after`, seen in the sensor frame.
    let delta = before.rotation.inverse() * after.rotation;
    let (axis, angle) = delta.to_axis_angle();
    let angle = if angle > std::f64::consts::PI {
        angle - std::f64::consts::TAU
    } else {
        angle
    };
    Felt {
        specific_force_g: now.rotation.inverse() * specific_world / G,
        rate_dps: axis * angle.to_degrees() / (2.0 * H_S),
        orientation: now.rotation,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::motion::BodyPoses;

    struct Spin {
        rate_dps: f64,
        axis: DVec3,
        start: DQuat,
    }

    impl Motion for Spin {
        fn poses(&self, t_s: f64) -> BodyPoses {
            let rotation =
                DQuat::from_axis_angle(self.axis, (self.rate_dps * t_s).to_radians()) * self.start;
            let pose = Pose {
                rotation,
                position_m: DVec3::ZERO,
            };
            BodyPoses {
                forearm: pose,
                hand: pose,
            }
        }
        fn duration_s(&self) -> f64 {
            10.0
        }
    }

    const CENTRE: Mount = Mount {
        offset_m: DVec3::ZERO,
        rotation: DQuat::IDENTITY,
    };

    #[test]
    fn a_still_sensor_reads_one_g_whatever_its_orientation() {
        for start in [
            DQuat::IDENTITY,
            DQuat::from_rotation_x(1.0),
            DQuat::from_euler(glam::EulerRot::ZYX, 0.3, -1.2, 2.0),
        ] {
            let still = Spin {
                rate_dps: 0.0,
                axis: DVec3::Z,
                start,
            };
            let f = felt(&still, Body::Hand, &CENTRE, 1.0);
            assert!((f.specific_force_g.length() - 1.0).abs() < 1e-9);
            // And it points up in the world.
            assert!((start * f.specific_force_g - DVec3::Z).length() < 1e-9);
            assert!(f.rate_dps.length() < 1e-9);
        }
    }

    #[test]
    fn a_pure_rotation_reads_the_commanded_rate() {
        let spin = Spin {
            rate_dps: 90.0,
            axis: DVec3::Y,
            start: DQuat::from_rotation_z(0.7),
        };
        let f = felt(&spin, Body::Hand, &CENTRE, 2.0);
        // The world y axis in the sensor frame, times 90 deg/s.
        let expected = DQuat::from_rotation_z(0.7).inverse() * DVec3::Y * 90.0;
        assert!((f.rate_dps - expected).length() < 1e-6, "{}", f.rate_dps);
    }

    #[test]
    fn a_sensor_on_a_rotating_arm_reads_the_centripetal_term() {
        // 360 deg/s about the vertical axis, sensor 0.1 m out along x.
        let spin = Spin {
            rate_dps: 360.0,
            axis: DVec3::Z,
            start: DQuat::IDENTITY,
        };
        let arm = Mount {
            offset_m: DVec3::new(0.1, 0.0, 0.0),
            rotation: DQuat::IDENTITY,
        };
        let f = felt(&spin, Body::Hand, &arm, 0.3);
        let omega = std::f64::consts::TAU;
        let centripetal_g = omega * omega * 0.1 / G;
        // Towards the axis: -x in the sensor frame; gravity still on z.
        assert!(
            (f.specific_force_g.x + centripetal_g).abs() < 1e-5,
            "{}",
            f.specific_force_g
        );
        assert!((f.specific_force_g.z - 1.0).abs() < 1e-9);
    }
}
