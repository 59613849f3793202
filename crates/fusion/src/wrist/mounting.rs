//! How each sensor sits on its segment: the rotation from the joint's frame
//! (y along the flexion axis in the forearm, z along the deviation axis in
//! the hand, x along the segment as the contract mounts the sensors) to the
//! sensor's frame. Identity is the contract's nominal mounting.

use glam::{DQuat, DVec3};

/// The axes' largest turn from the contract's that leaves the zero known,
/// deg: about the spread of the axis fit on a well-placed free wrist
/// (0.1 to 0.5 deg on the simulator, 1 to 3 deg on real shafts).
pub const ZERO_KNOWN_WITHIN_DEG: f64 = 3.0;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Mounting {
    /// The hand's joint frame to the hand sensor's frame.
    pub hand: DQuat,
    /// The forearm's joint frame to the forearm sensor's frame.
    pub forearm: DQuat,
}

impl Default for Mounting {
    fn default() -> Self {
        Self::NOMINAL
    }
}

impl Mounting {
    pub const NOMINAL: Mounting = Mounting {
        hand: DQuat::IDENTITY,
        forearm: DQuat::IDENTITY,
    };

    /// From the joint's axes in the sensors' frames: the flexion axis in
    /// the forearm sensor's, the deviation axis in the hand sensor's. Each
    /// frame is the nominal one turned by the smallest rotation that lays
    /// its axis on the estimate; how far each is turned about that axis
    /// (the zero of the angle measured about it) no motion can show.
    pub fn from_axes(flexion_axis_in_forearm: DVec3, deviation_axis_in_hand: DVec3) -> Self {
        Self {
            forearm: DQuat::from_rotation_arc(DVec3::Y, flexion_axis_in_forearm.normalize()),
            hand: DQuat::from_rotation_arc(DVec3::Z, deviation_axis_in_hand.normalize()),
        }
    }

    /// How far the axes lie from the contract's, deg: the larger of the
    /// flexion axis's turn in the forearm sensor and the deviation axis's
    /// in the hand sensor (a turn about an axis does not count: no
    /// motion shows it).
    pub fn turned_from_nominal_deg(&self) -> f64 {
        let turn = |axis: DVec3, nominal: DVec3| axis.angle_between(nominal).to_degrees();
        turn(self.flexion_axis(), DVec3::Y).max(turn(self.deviation_axis(), DVec3::Z))
    }

    /// Whether the zero of the angles is known: the axes lie within
    /// `ZERO_KNOWN_WITHIN_DEG` of the contract's. Sensors the motion
    /// shows turned further are taken to be turned about the axes as much,
    /// which no motion shows and which offsets the angles by as much.
    pub fn zero_known(&self) -> bool {
        self.turned_from_nominal_deg() <= ZERO_KNOWN_WITHIN_DEG
    }

    /// The flexion axis in the forearm sensor's frame.
    pub fn flexion_axis(&self) -> DVec3 {
        self.forearm * DVec3::Y
    }

    /// The deviation axis in the hand sensor's frame.
    pub fn deviation_axis(&self) -> DVec3 {
        self.hand * DVec3::Z
    }

    /// The forearm's long axis (towards the elbow) in the forearm sensor's
    /// frame: with the hand's, where the angles read zero.
    pub fn forearm_segment_axis(&self) -> DVec3 {
        self.forearm * DVec3::X
    }

    /// The hand's long axis (towards the wrist) in the hand sensor's frame.
    pub fn hand_segment_axis(&self) -> DVec3 {
        self.hand * DVec3::X
    }
}
