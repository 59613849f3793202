//! # jointlab-fusion
//!
//! Turns two sensors' raw readings into the wrist's flexion/extension and
//! deviation angles, as `docs/formats.md` defines them. Pure: no I/O,
//! no clocks; `no_std` with `alloc` and `libm`.
//!
//! | module | owns |
//! | --- | --- |
//! | [`input`] | a recording's two sensor streams, converted to units, roles assigned, clocks aligned |
//! | [`output`] | the angle series every method produces |
//! | [`thesis`] | the thesis's chapter 5 algorithm, one step per file (`--method thesis`) |
//! | [`vqf`] | VQF, a per-sensor 6-axis orientation estimator, checked against the reference |
//! | [`wrist`] | the best method: VQF per sensor, the wrist's 2-DoF constraint, quality flags; offline and streaming (`--method best`) |
//! | [`angles`] | the contract's flexion/deviation decomposition and unwrapping |
//! | [`calibration`] | the guided calibrations: six-face (per sensor), table and zero offsets (per pair) |
//! | [`method`] | the method names the command line and the app offer |
#![no_std]
#![forbid(unsafe_code)]
extern crate alloc;

pub mod angles;
pub mod calibration;
pub mod input;
pub mod method;
pub mod output;
pub mod thesis;
pub mod vqf;
pub mod wrist;

pub use input::{Role, Roles, SensorSeries, TwoSensorInput};
pub use method::{Calibration, Method, RunOptions};
pub use output::{AngleSample, AngleSeries, Caveat, Caveats, Quality};
