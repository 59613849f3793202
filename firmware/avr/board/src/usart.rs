//! USART0 as a transmitter: the dongle's lines to the USB-serial bridge.

use crate::pac::USART0;

/// USART0, 8N1, transmit only.
pub struct Usart0 {
    usart: USART0,
}

impl Usart0 {
    /// Sets `baud` for a CPU clock of `clock_hz`, in double-speed mode
    /// (U2X0: UBRR = clock / (8 baud) - 1, rounded). U2X0 is set before
    /// UBRR0: the order simavr (and the datasheet's examples) expect.
    /// 16 MHz gives 115200 within 2.1 % and 500000 exactly.
    pub fn new(usart: USART0, clock_hz: u32, baud: u32) -> Self {
        let ubrr = ((clock_hz + 4 * baud) / (8 * baud) - 1) as u16;
        usart.ucsr0a().write(|w| unsafe { w.bits(1 << 1) }); // U2X0
        usart.ubrr0().write(|w| unsafe { w.bits(ubrr) });
        usart.ucsr0c().write(|w| unsafe { w.bits(0b11 << 1) }); // 8 data bits, no parity, 1 stop
        usart.ucsr0b().write(|w| unsafe { w.bits(1 << 3) }); // TXEN0
        Self { usart }
    }

    /// Waits for room in the transmit buffer (at most one byte time), then sends.
    pub fn write_byte(&mut self, byte: u8) {
        while self.usart.ucsr0a().read().bits() & (1 << 5) == 0 {} // UDRE0
        self.usart.udr0().write(|w| unsafe { w.bits(byte) });
    }
}

impl core::fmt::Write for Usart0 {
    fn write_str(&mut self, s: &str) -> core::fmt::Result {
        s.bytes().for_each(|b| self.write_byte(b));
        Ok(())
    }
}
