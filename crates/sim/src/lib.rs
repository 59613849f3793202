//! # jointlab-sim
//!
//! A deterministic simulator of two MPU-9150 sensors on a wrist (or on one
//! of the thesis's validation rigs), their radio link and the dongle's
//! serial output, with the ground truth of every scenario. It is what the
//! app's demo mode streams, what the fusion benchmarks measure, and how a new
//! user tries JointLab without hardware.
//!
//! The pipeline, one module per stage:
//!
//! | module | stage |
//! | --- | --- |
//! | [`motion`] | two rigid bodies (forearm and hand, or a rig's two arms) posed over time |
//! | [`kinematics`] | each sensor's specific force and angular rate in its own frame, at 1 kHz |
//! | [`imu`] | the MPU-9150 error model: noise, offsets, scale, cross-axis, drift, DLPF, clipping, counts |
//! | [`clock`] | each sensor's own clock: origin, drift, tick jitter, 16-bit wrap |
//! | [`link`] | radio loss (random and bursts), duplicates, corruption, USB chunking, host times |
//! | [`scenario`] | the named, seeded scenarios: thesis rigs, free wrist activity, calibrations |
//! | [`simulator`] | runs a scenario; streams dongle bytes in real time or writes whole files |
//! | [`truth`] | the contract's flexion/deviation decomposition of the true relative rotation |
//!
//! Everything is deterministic from a seed: the same seed gives the same bytes.

pub mod clock;
pub mod imu;
pub mod kinematics;
pub mod link;
pub mod motion;
mod rng;
pub mod scenario;
pub mod simulator;
pub mod truth;
pub mod turn;

pub use scenario::{Scenario, SCENARIOS};
pub use simulator::{Output, Simulator};
