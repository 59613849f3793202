//! The watchdog as a last resort: if the main loop ever stops feeding it
//! (a fault no timeout caught, a panic), the chip resets and starts over
//! instead of hanging.

use crate::pac::{CPU, WDT};

const WDCE: u8 = 1 << 4;
const WDE: u8 = 1 << 3;
/// WDP2 | WDP0: about 0.5 s, longer than the IMU's 110 ms restart.
const HALF_SECOND: u8 = 0b101;

pub struct Watchdog {
    wdt: WDT,
}

impl Watchdog {
    /// Clears the reset flag (else the watchdog stays on after its own
    /// reset) and starts a 0.5 s reset timeout.
    pub fn start(wdt: WDT, cpu: &CPU) -> Self {
        cpu.mcusr()
            .modify(|r, w| unsafe { w.bits(r.bits() & !(1 << 3)) }); // WDRF
        avr_device::interrupt::free(|_| {
            avr_device::asm::wdr();
            // The timed sequence: the second write within four cycles.
            wdt.wdtcsr().write(|w| unsafe { w.bits(WDCE | WDE) });
            wdt.wdtcsr().write(|w| unsafe { w.bits(WDE | HALF_SECOND) });
        });
        Self { wdt }
    }

    /// Restarts the timeout.
    pub fn feed(&mut self) {
        let _ = &self.wdt;
        avr_device::asm::wdr();
    }
}

/// Stops here until the watchdog resets the chip (a panic's way out).
pub fn wait_for_reset() -> ! {
    loop {
        avr_device::asm::nop();
    }
}
