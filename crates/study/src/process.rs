//! A trial's angles: its recording through a fusion method, with the roles
//! the trial records (or the contract's rule when it records none).

use crate::model::{RangeOfMotion, Trial};
use jointlab_fusion::{AngleSeries, Method, Roles, TwoSensorInput};
use jointlab_protocol::recording::Recording;
use jointlab_protocol::SensorId;

/// The roles of a trial: its own `hand`/`forearm`, else the recording's
/// metadata, else the lower of exactly two ids is the hand.
pub fn roles(trial: &Trial, recording: &Recording) -> Result<Roles, String> {
    let id = |text: &Option<String>| text.as_deref().and_then(|t| SensorId::parse(t.as_bytes()));
    Roles::resolve(recording, id(&trial.hand), id(&trial.forearm)).map_err(|e| e.to_string())
}

/// The flexion and deviation of a trial by `method`.
pub fn angles(trial: &Trial, recording: &Recording, method: Method) -> Result<AngleSeries, String> {
    let roles = roles(trial, recording)?;
    let input = TwoSensorInput::from_recording(recording, roles);
    Ok(method.run(&input))
}

/// The range of motion by the default (`best`) method, when the trial has a pair.
pub fn range_of_motion(trial: &Trial, recording: &Recording) -> Option<RangeOfMotion> {
    let series = angles(trial, recording, Method::Best).ok()?;
    RangeOfMotion::of(&series, Method::Best.name())
}
