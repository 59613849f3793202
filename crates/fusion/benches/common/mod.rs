//! What the wrist benches measure, native and in the browser alike: a
//! 10-minute two-sensor recording (the simulator's session, first 10
//! minutes), the offline form on it, and the streaming form fed every
//! sample in arrival order.

use jointlab_fusion::wrist::{self, WristParams, WristStream};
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

/// Every sample of both sensors through the streaming form, hand and
/// forearm alternating as they arrive, as on both units' first trial (each
/// gyroscope's scale learnt as it goes); returns the outputs' count.
pub fn streaming(input: &TwoSensorInput, times_s: &[f64]) -> usize {
    let mut stream = WristStream::new(WristParams::default(), wrist::gyro_clip_dps(&input.scale))
        .learning_unseen_scales();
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
