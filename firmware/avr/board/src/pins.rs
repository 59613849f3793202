//! The few single pins the boards use, by port and bit.

use crate::pac::{PORTB, PORTD};
use core::convert::Infallible;
use embedded_hal::digital::{ErrorType, InputPin, OutputPin};

/// An output on port B, bit `BIT` (PB1 is the nRF24L01+'s CE).
pub struct PortBOutput<const BIT: u8>(());

impl<const BIT: u8> PortBOutput<BIT> {
    /// Makes the pin an output, driven low.
    pub fn new(port: &PORTB) -> Self {
        port.portb()
            .modify(|r, w| unsafe { w.bits(r.bits() & !(1 << BIT)) });
        port.ddrb()
            .modify(|r, w| unsafe { w.bits(r.bits() | 1 << BIT) });
        Self(())
    }

    fn port() -> &'static crate::pac::portb::RegisterBlock {
        // SAFETY: only this pin's bit is changed, in a critical section
        // (nothing else touches port B from an interrupt).
        unsafe { &*PORTB::ptr() }
    }
}

impl<const BIT: u8> ErrorType for PortBOutput<BIT> {
    type Error = Infallible;
}

impl<const BIT: u8> OutputPin for PortBOutput<BIT> {
    fn set_low(&mut self) -> Result<(), Infallible> {
        avr_device::interrupt::free(|_| {
            Self::port()
                .portb()
                .modify(|r, w| unsafe { w.bits(r.bits() & !(1 << BIT)) })
        });
        Ok(())
    }

    fn set_high(&mut self) -> Result<(), Infallible> {
        avr_device::interrupt::free(|_| {
            Self::port()
                .portb()
                .modify(|r, w| unsafe { w.bits(r.bits() | 1 << BIT) })
        });
        Ok(())
    }
}

/// An input on port D, bit `BIT`, with the internal pull-up: reads high
/// unless a jumper ties it to ground (PD7 selects the dongle's v1 lines).
pub struct PortDJumper<const BIT: u8>(());

impl<const BIT: u8> PortDJumper<BIT> {
    pub fn new(port: &PORTD) -> Self {
        port.ddrd()
            .modify(|r, w| unsafe { w.bits(r.bits() & !(1 << BIT)) });
        port.portd()
            .modify(|r, w| unsafe { w.bits(r.bits() | 1 << BIT) });
        Self(())
    }
}

impl<const BIT: u8> ErrorType for PortDJumper<BIT> {
    type Error = Infallible;
}

impl<const BIT: u8> InputPin for PortDJumper<BIT> {
    fn is_high(&mut self) -> Result<bool, Infallible> {
        // SAFETY: a read of the input register has no side effect.
        let pins = unsafe { &*PORTD::ptr() }.pind().read().bits();
        Ok(pins & (1 << BIT) != 0)
    }

    fn is_low(&mut self) -> Result<bool, Infallible> {
        self.is_high().map(|high| !high)
    }
}
