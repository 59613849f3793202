//! The project's best method (`--method best`): per sensor, VQF with its
//! gyroscope peaks rebuilt where they clipped and a faster inclination
//! correction where the accelerometer deserves it (`sensor`); for the
//! pair, the relative heading from the wrist's 2-DoF constraint
//! (`heading`); the contract's flexion and deviation, flexion unwrapped;
//! and per sample, its quality. Quaternions throughout: no plane
//! projections, so no cross-talk from deviation or pronation, no ±180 deg
//! limit, no still start and no table calibration needed.
//!
//! | file | owns |
//! | --- | --- |
//! | `params` | the settings, all in seconds, degrees or g |
//! | `declip` | rebuilding a gyroscope's clipped peaks |
//! | `selfcal` | each unit's accelerometer and gyroscope errors, fitted from the trial's own motion |
//! | `sensor` | one sensor's orientation and flags |
//! | `heading` | the relative heading from the 2-DoF constraint |
//! | `mounting` | how each sensor sits on its segment (nominal: as the contract mounts them) |
//! | `combine` | a pair of sensor estimates to the output sample |
//! | `axes` | the joint's axes from the motion itself (automatic axis calibration) |
//! | `hinge` | a one-axis joint: its axis in each sensor from the gyroscopes and the axis's tilt, the heading from the axis, the angle about it |
//! | `hinge_mounting` | what a hinge's axes say against the contract's mounting: their signs, and the caveats they leave (both forms) |
//! | `refit` | the joint's axes (`axes`) refitted as a live stream goes |
//! | `search` | the axes from every direction, for a mounting not known at all, in steps a live stream can spread |
//! | `stream` | the causal form (the live view's) |
//! | `live_search` | the search from every direction, causal, for a stream whose mounting is not known at all |
//! | `watch` | the joint model a live stream follows, chosen as the motion shows it |
//! | `offline` | the whole-trial form: forward and backward passes blended; the joint model (hinge, two-axis wrist, any mounting) chosen from the data |

mod axes;
mod carry;
mod combine;
mod declip;
mod heading;
mod hinge;
mod hinge_mounting;
mod lever;
mod live_search;
mod mounting;
mod offline;
mod params;
mod refit;
mod search;
mod selfcal;
mod sensor;
mod stream;
mod watch;

pub use axes::{AxisEstimate, AxisParams};
pub use lever::LeverParams;
pub use mounting::Mounting;
pub use offline::{unit_evidence, AxisSearch};
pub use params::WristParams;
pub use selfcal::{SelfCalibration, UnitEvidence};
pub use sensor::{track_series, SensorEstimate};
pub use stream::WristStream;
pub use watch::JointModel;

pub use crate::output::WristSample;

pub(crate) use offline::{run, run_streaming};

use crate::input::TwoSensorInput;
use jointlab_protocol::Scale;

/// The gyroscope rate at which a sample counts as clipped, deg/s: a hair
/// under the full scale of the 16-bit counts.
pub fn gyro_clip_dps(scale: &Scale) -> f64 {
    32767.0 / scale.gyro_lsb_per_dps * 0.999
}

/// The joint's axes fitted to a whole trial's motion (`jointlab calibrate
/// axes`), from where `search` says: the offline form's own fit, or, where
/// its angles follow the hinge model and fit none, the universal joint's
/// fitted all the same; `None` when not searched or the trial is empty.
pub fn fit_axes(input: &TwoSensorInput, search: AxisSearch) -> Option<AxisEstimate> {
    let params = WristParams::default();
    run(input, &params, search, &Default::default())
        .1
        .or_else(|| offline::universal_axes(input, &params, search))
}
