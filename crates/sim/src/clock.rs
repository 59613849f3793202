//! A sensor's own clock and sampling ticks.
//!
//! The firmware samples every `period_ms` of its own clock, give or take a
//! scheduling jitter around the tick (so intervals read 9 to 11 ms at 100 Hz,
//! and the jitter does not accumulate). Its clock runs fast or slow by
//! `drift_ppm` against true time, and its millisecond counter starts at an
//! arbitrary origin and wraps at 16 bits.

use crate::rng::SimRng;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ClockModel {
    /// Nominal sample period on the sensor's clock, ms.
    pub period_ms: f64,
    /// Half-width of the uniform tick jitter, ms (0.5 gives 9-11 ms intervals at 10 ms).
    pub jitter_ms: f64,
    /// Rate error against true time, parts per million (+ = runs fast).
    pub drift_ppm: f64,
    /// The counter value at power-on, ms.
    pub origin_ms: f64,
    /// True time of power-on, seconds (sensors are switched on at different moments).
    pub start_s: f64,
}

impl ClockModel {
    /// A 100 Hz sensor with a random origin, start and drift within ±`max_drift_ppm`.
    pub fn random(rng: &mut SimRng, max_drift_ppm: f64) -> Self {
        Self {
            period_ms: 10.0,
            jitter_ms: 0.5,
            drift_ppm: rng.uniform(-max_drift_ppm, max_drift_ppm),
            origin_ms: rng.uniform(0.0, 65_536.0).floor(),
            start_s: rng.uniform(0.0, 0.01),
        }
    }
}

/// One sampling instant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tick {
    /// True time, seconds.
    pub true_s: f64,
    /// The sensor's counter at that instant, ms, unwrapped (a whole number).
    pub counter_ms: i64,
}

impl Tick {
    /// The counter as the packet carries it: 16 bits, wrapped.
    pub fn timestamp(&self) -> i16 {
        self.counter_ms as u16 as i16
    }
}

/// Generates a sensor's ticks in order.
#[derive(Clone, Debug)]
pub struct SensorClock {
    model: ClockModel,
    rng: SimRng,
    index: u64,
}

impl SensorClock {
    pub fn new(model: ClockModel, rng: SimRng) -> Self {
        Self {
            model,
            rng,
            index: 0,
        }
    }

    pub fn model(&self) -> &ClockModel {
        &self.model
    }

    /// The next tick.
    pub fn next_tick(&mut self) -> Tick {
        let m = &self.model;
        let jitter = self.rng.uniform(-m.jitter_ms, m.jitter_ms);
        // Ticks start one period after power-on, so the jitter never goes before it.
        let own_ms = (self.index + 1) as f64 * m.period_ms + jitter;
        self.index += 1;
        Tick {
            true_s: m.start_s + own_ms / 1000.0 / (1.0 + m.drift_ppm * 1e-6),
            counter_ms: (m.origin_ms + own_ms).floor() as i64,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn intervals_are_9_to_11_ms_and_drift_is_as_configured() {
        let model = ClockModel {
            period_ms: 10.0,
            jitter_ms: 0.5,
            drift_ppm: 100.0,
            origin_ms: 65_000.0,
            start_s: 0.0,
        };
        let mut clock = SensorClock::new(model, SimRng::new(3, 3));
        let ticks: Vec<Tick> = (0..360_000).map(|_| clock.next_tick()).collect();
        for w in ticks.windows(2) {
            let interval = w[1].counter_ms - w[0].counter_ms;
            assert!((9..=11).contains(&interval), "{interval}");
        }
        // Over an hour of true time the counter gains 100 ppm = 0.36 s.
        let first = ticks[0];
        let last = ticks[ticks.len() - 1];
        let counted_s = (last.counter_ms - first.counter_ms) as f64 / 1000.0;
        let true_s = last.true_s - first.true_s;
        let measured_ppm = (counted_s / true_s - 1.0) * 1e6;
        assert!((measured_ppm - 100.0).abs() < 1.0, "{measured_ppm}");
        // The 16-bit counter wraps.
        assert_eq!(
            ticks[100].timestamp(),
            (ticks[100].counter_ms as u16) as i16
        );
    }
}
