//! One 10-bit ADC conversion, against AVcc: the battery's divided voltage.

use crate::pac::ADC;

pub struct Adc {
    adc: ADC,
}

impl Adc {
    /// Enables the ADC with a prescaler that keeps its clock at 50-200 kHz
    /// (128: 62.5 kHz at 8 MHz, 125 kHz at 16 MHz).
    pub fn new(adc: ADC) -> Self {
        adc.adcsra().write(|w| unsafe { w.bits(1 << 7 | 0b111) }); // ADEN, clk/128
        Self { adc }
    }

    /// Converts `channel` (0..=7) against AVcc: 0..=1023. A conversion takes
    /// 13 ADC clocks (about 0.2 ms); the wait is bounded all the same.
    pub fn read(&mut self, channel: u8) -> Option<u16> {
        self.adc
            .admux()
            .write(|w| unsafe { w.bits(1 << 6 | (channel & 0x07)) }); // REFS0: AVcc
        self.adc
            .adcsra()
            .modify(|r, w| unsafe { w.bits(r.bits() | 1 << 6) }); // ADSC
        for _ in 0..10_000u16 {
            if self.adc.adcsra().read().bits() & (1 << 6) == 0 {
                return Some(self.adc.adc().read().bits());
            }
        }
        None
    }
}
