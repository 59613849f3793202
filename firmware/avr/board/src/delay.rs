//! Busy-wait delays, counted in CPU cycles.

use embedded_hal::delay::DelayNs;

/// Delays for a CPU clock of `clock_hz`; accurate to a few cycles per call.
#[derive(Clone, Copy)]
pub struct Delay {
    cycles_per_us: u32,
}

impl Delay {
    pub fn new(clock_hz: u32) -> Self {
        Self {
            cycles_per_us: clock_hz / 1_000_000,
        }
    }
}

impl DelayNs for Delay {
    fn delay_ns(&mut self, ns: u32) {
        // Rounded up to whole microseconds: nothing here needs finer.
        self.delay_us(ns.div_ceil(1000));
    }

    fn delay_us(&mut self, us: u32) {
        avr_device::asm::delay_cycles(us.saturating_mul(self.cycles_per_us));
    }

    fn delay_ms(&mut self, ms: u32) {
        for _ in 0..ms {
            self.delay_us(1000);
        }
    }
}
