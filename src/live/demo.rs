//! The built-in simulated sensors: the simulator's free-wrist scenario in
//! real time. Its bytes go through the same [`super::LiveSession::feed`] as
//! a dongle's, so the demo exercises the real decoder path.

use jointlab_sim::{Scenario, Simulator};

/// The scenario the demo streams.
pub const DEMO_SCENARIO: &str = "free-wrist";

/// A real-time demo source.
pub struct DemoSource {
    sim: Simulator,
    /// Host ms at which the simulation's time zero was.
    started_ms: f64,
    seed: u64,
}

impl DemoSource {
    /// Starts at host time `now_ms`.
    pub fn start(now_ms: f64, seed: u64) -> Self {
        let scenario = Scenario::by_name(DEMO_SCENARIO).expect("the demo scenario exists");
        Self {
            sim: Simulator::new(scenario, seed),
            started_ms: now_ms,
            seed,
        }
    }

    /// The bytes that reached the host by `now_ms`; the scenario restarts when it ends.
    pub fn pump(&mut self, now_ms: f64) -> Vec<u8> {
        let mut bytes = Vec::new();
        let elapsed_s = (now_ms - self.started_ms) / 1000.0;
        self.sim
            .run_until(elapsed_s, |line| bytes.extend_from_slice(&line.bytes));
        if self.sim.finished() {
            *self = Self::start(now_ms, self.seed + 1);
        }
        bytes
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pumps_about_real_time_worth_of_lines() {
        let mut demo = DemoSource::start(1000.0, 1);
        assert!(demo.pump(1000.0).is_empty());
        let second = demo.pump(2000.0);
        let lines = second.iter().filter(|&&b| b == b'\n').count();
        // Two sensors at 100 Hz for a second, less loss and serial latency.
        assert!((150..=205).contains(&lines), "{lines}");
    }
}
