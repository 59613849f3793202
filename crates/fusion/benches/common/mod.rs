//! What the wrist benches measure, native and in the browser alike: a
//! 10-minute two-sensor recording (the simulator's session, first 10
//! minutes), the offline form on it, and the streaming form fed every
//! sample in arrival order, as a unit's first trial and as a later one.

use jointlab_fusion::wrist::{self, SelfCalibration, WristParams, WristStream};
use jointlab_fusion::{AngleSeries, Method, Roles, RunOptions, TwoSensorInput};
use jointlab_sim::{Scenario, Simulator};

pub fn ten_minute_input() -> TwoSensorInput {
    let out = Simulator::new(Scenario::by_name("session-60min").unwrap(), 1).run_to(600.0);
    let roles = Roles::resolve(&out.recording, None, None).unwrap();
    TwoSensorInput::from_recording(&out.recording, roles)
}

pub fn offline(input: &TwoSensorInput) -> AngleSeries {
    Method::Best.run(input, &RunOptions::default())
}

/// A calibration from a unit's history that has shown its gyroscope's
/// scale on every axis (here, none to correct): the streaming form then
/// learns no scale and fits each accelerometer's lever arm instead. The
/// session's own evidence would not do: it does not show both units'
/// scales well enough to apply, so one tracker would learn its scale.
pub fn history_knowing_scales() -> [SelfCalibration; 2] {
    [SelfCalibration {
        gyro_scale_seen: glam::BVec3::TRUE,
        ..SelfCalibration::default()
    }; 2]
}

/// Every sample of both sensors through the streaming form, hand and
/// forearm alternating as they arrive, each unit corrected by `history`
/// (none: both units' first trial) and each gyroscope's scale learnt as it
/// goes where the history has not shown it, as the app runs it; returns
/// the outputs' count.
pub fn streaming(
    input: &TwoSensorInput,
    times_s: &[f64],
    history: Option<[SelfCalibration; 2]>,
) -> usize {
    let mut stream = WristStream::new(WristParams::default(), wrist::gyro_clip_dps(&input.scale));
    if let Some(calibrations) = history {
        stream = stream.with_calibrations(calibrations);
    }
    let mut stream = stream.learning_unseen_scales();
    let mut outputs = 0;
    let mut count = |_| outputs += 1;
    for (k, &time_s) in times_s.iter().enumerate() {
        stream.push_hand(input.hand.stream_sample(k), time_s, &mut count);
        if k < input.forearm.len() {
            stream.push_forearm(input.forearm.stream_sample(k), &mut count);
        }
    }
    for k in times_s.len()..input.forearm.len() {
        stream.push_forearm(input.forearm.stream_sample(k), &mut count);
    }
    stream.flush(&mut count);
    outputs
}

/// Samples of both sensors.
pub fn samples(input: &TwoSensorInput) -> usize {
    input.hand.len() + input.forearm.len()
}
