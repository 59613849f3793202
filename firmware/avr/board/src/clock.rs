//! The millisecond clock: Timer0 in CTC mode interrupts every 1 ms and
//! counts. The sensor's packets carry this counter as their timestamp (a
//! wrapping 16-bit value, as the thesis's firmware did with `millis()`).

use crate::pac::TC0;
use avr_device::interrupt::{self, Mutex};
use core::cell::Cell;

static MILLIS: Mutex<Cell<u16>> = Mutex::new(Cell::new(0));

/// The running clock; holding it proves Timer0 is set up.
pub struct Clock {
    _timer: TC0,
}

impl Clock {
    /// Starts Timer0 at 1 kHz for a CPU clock of `clock_hz` (8 or 16 MHz:
    /// prescaler 64, compare at clock / 64 / 1000 - 1) and enables interrupts.
    pub fn start(timer: TC0, clock_hz: u32) -> Self {
        let top = (clock_hz / 64 / 1000 - 1) as u8;
        timer.tccr0a().write(|w| unsafe { w.bits(1 << 1) }); // WGM01: CTC
        timer.ocr0a().write(|w| unsafe { w.bits(top) });
        timer.tccr0b().write(|w| unsafe { w.bits(0b011) }); // clk / 64
        timer.timsk0().write(|w| unsafe { w.bits(1 << 1) }); // OCIE0A
                                                             // SAFETY: the only interrupt handler is below and shares state
                                                             // through a critical-section Mutex.
        unsafe { interrupt::enable() };
        Self { _timer: timer }
    }

    /// Milliseconds since start, wrapping every 65.536 s.
    pub fn now_ms(&self) -> u16 {
        interrupt::free(|cs| MILLIS.borrow(cs).get())
    }
}

#[avr_device::interrupt(atmega328p)]
fn TIMER0_COMPA() {
    interrupt::free(|cs| {
        let millis = MILLIS.borrow(cs);
        millis.set(millis.get().wrapping_add(1));
    });
}
