//! The SPI master with one chip select, implementing
//! [`embedded_hal::spi::SpiDevice`]: the nRF24L01+ on PB2 (CSN).

use crate::pac::{PORTB, SPI};
use embedded_hal::delay::DelayNs;
use embedded_hal::spi::{self, ErrorKind, Operation};

const SS: u8 = 1 << 2; // PB2: CSN, and an output so the SPI stays master
const MOSI: u8 = 1 << 3;
const SCK: u8 = 1 << 5;
const SPIF: u8 = 1 << 7;

/// Polls of SPIF before giving up (one byte is 16 CPU cycles at clock / 2).
const MAX_POLLS: u16 = 1_000;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SpiError {
    /// SPIF never came (the peripheral was disabled or reconfigured).
    Timeout,
}

impl spi::Error for SpiError {
    fn kind(&self) -> ErrorKind {
        ErrorKind::Other
    }
}

/// The SPI, mode 0, MSB first, at clock / 2 (4 MHz on the 8 MHz sensor,
/// 8 MHz on the Uno; the nRF24L01+ takes up to 10 MHz).
pub struct SpiDevice<D> {
    spi: SPI,
    delay: D,
}

impl<D: DelayNs> SpiDevice<D> {
    /// Takes port B's SPI pins and CSN (PB2), CSN high (deselected).
    pub fn new(spi: SPI, port: &PORTB, delay: D) -> Self {
        port.portb().modify(|r, w| unsafe { w.bits(r.bits() | SS) });
        port.ddrb()
            .modify(|r, w| unsafe { w.bits(r.bits() | SS | MOSI | SCK) });
        spi.spcr().write(|w| unsafe { w.bits(1 << 6 | 1 << 4) }); // SPE, MSTR
        spi.spsr().write(|w| unsafe { w.bits(1) }); // SPI2X
        Self { spi, delay }
    }

    fn select(&mut self, selected: bool) {
        // SAFETY: only CSN's bit changes, in a critical section.
        let port = unsafe { &*PORTB::ptr() };
        avr_device::interrupt::free(|_| {
            port.portb().modify(|r, w| unsafe {
                w.bits(if selected {
                    r.bits() & !SS
                } else {
                    r.bits() | SS
                })
            })
        });
    }

    fn transfer_byte(&mut self, out: u8) -> Result<u8, SpiError> {
        self.spi.spdr().write(|w| unsafe { w.bits(out) });
        for _ in 0..MAX_POLLS {
            if self.spi.spsr().read().bits() & SPIF != 0 {
                return Ok(self.spi.spdr().read().bits());
            }
        }
        Err(SpiError::Timeout)
    }

    fn run(&mut self, operation: &mut Operation<'_, u8>) -> Result<(), SpiError> {
        match operation {
            Operation::Read(buffer) => {
                for b in buffer.iter_mut() {
                    *b = self.transfer_byte(0)?;
                }
            }
            Operation::Write(bytes) => {
                for &b in bytes.iter() {
                    self.transfer_byte(b)?;
                }
            }
            Operation::Transfer(read, write) => {
                for k in 0..read.len().max(write.len()) {
                    let got = self.transfer_byte(write.get(k).copied().unwrap_or(0))?;
                    if let Some(slot) = read.get_mut(k) {
                        *slot = got;
                    }
                }
            }
            Operation::TransferInPlace(buffer) => {
                for b in buffer.iter_mut() {
                    *b = self.transfer_byte(*b)?;
                }
            }
            Operation::DelayNs(ns) => self.delay.delay_ns(*ns),
        }
        Ok(())
    }
}

impl<D> spi::ErrorType for SpiDevice<D> {
    type Error = SpiError;
}

impl<D: DelayNs> spi::SpiDevice for SpiDevice<D> {
    /// CSN low, the operations, CSN high (also after an error).
    fn transaction(&mut self, operations: &mut [Operation<'_, u8>]) -> Result<(), SpiError> {
        self.select(true);
        let result = operations.iter_mut().try_for_each(|op| self.run(op));
        self.select(false);
        result
    }
}
