//! How each sensor sits on its segment: the rotation from the joint's frame
//! (y along the flexion axis in the forearm, z along the deviation axis in
//! the hand, x along the segment as the contract mounts the sensors) to the
//! sensor's frame. Identity is the contract's nominal mounting.

use glam::{DQuat, DVec3};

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
