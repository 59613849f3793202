//! embedded-hal 1.0 adapters over shared models: a test keeps one handle
//! to look inside, the code under test gets the bus.

use crate::mpu9150::Mpu9150Model;
use crate::nrf24::Nrf24Model;
use core::convert::Infallible;
use embedded_hal::delay::DelayNs;
use embedded_hal::digital::{self, OutputPin};
use embedded_hal::i2c::{self, NoAcknowledgeSource, Operation};
use embedded_hal::spi::{self, SpiDevice};
use std::cell::RefCell;
use std::rc::Rc;

/// The I2C bus with the MPU-9150 (and its AK8975) on it.
#[derive(Clone, Default)]
pub struct MpuBus(pub Rc<RefCell<Mpu9150Model>>);

impl i2c::ErrorType for MpuBus {
    type Error = i2c::ErrorKind;
}

impl i2c::I2c for MpuBus {
    fn transaction(
        &mut self,
        address: u8,
        operations: &mut [Operation<'_>],
    ) -> Result<(), Self::Error> {
        let mut chip = self.0.borrow_mut();
        let mut previous_was_read = None;
        for operation in operations {
            let is_read = matches!(operation, Operation::Read(_));
            if previous_was_read != Some(is_read) {
                if !chip.acknowledges(address) {
                    return Err(i2c::ErrorKind::NoAcknowledge(NoAcknowledgeSource::Address));
                }
                chip.start(address, is_read);
            }
            match operation {
                Operation::Write(bytes) => bytes.iter().for_each(|&b| chip.write(address, b)),
                Operation::Read(buffer) => buffer.iter_mut().for_each(|b| *b = chip.read(address)),
            }
            previous_was_read = Some(is_read);
        }
        Ok(())
    }
}

/// The SPI device with the nRF24L01+ behind its CSN.
#[derive(Clone, Default)]
pub struct RadioSpi(pub Rc<RefCell<Nrf24Model>>);

impl spi::ErrorType for RadioSpi {
    type Error = spi::ErrorKind;
}

impl SpiDevice for RadioSpi {
    fn transaction(
        &mut self,
        operations: &mut [spi::Operation<'_, u8>],
    ) -> Result<(), Self::Error> {
        let mut chip = self.0.borrow_mut();
        let mut next = chip.select();
        let mut exchange = |out: u8| {
            let got = next;
            next = chip.clock(out);
            got
        };
        for operation in operations.iter_mut() {
            match operation {
                spi::Operation::Read(buffer) => buffer.iter_mut().for_each(|b| *b = exchange(0)),
                spi::Operation::Write(bytes) => bytes.iter().for_each(|&b| {
                    exchange(b);
                }),
                spi::Operation::Transfer(read, write) => {
                    for k in 0..read.len().max(write.len()) {
                        let got = exchange(write.get(k).copied().unwrap_or(0));
                        if let Some(slot) = read.get_mut(k) {
                            *slot = got;
                        }
                    }
                }
                spi::Operation::TransferInPlace(buffer) => {
                    buffer.iter_mut().for_each(|b| *b = exchange(*b))
                }
                spi::Operation::DelayNs(_) => {}
            }
        }
        chip.deselect();
        Ok(())
    }
}

/// The nRF24L01+'s CE pin.
#[derive(Clone, Default)]
pub struct RadioCe(pub Rc<RefCell<Nrf24Model>>);

impl digital::ErrorType for RadioCe {
    type Error = Infallible;
}

impl OutputPin for RadioCe {
    fn set_low(&mut self) -> Result<(), Infallible> {
        self.0.borrow_mut().set_ce(false);
        Ok(())
    }

    fn set_high(&mut self) -> Result<(), Infallible> {
        self.0.borrow_mut().set_ce(true);
        Ok(())
    }
}

/// Delays that only add up the time asked for (host tests need no waiting).
#[derive(Clone, Copy, Debug, Default)]
pub struct CountingDelay {
    pub total_ns: u64,
}

impl DelayNs for CountingDelay {
    fn delay_ns(&mut self, ns: u32) {
        self.total_ns += u64::from(ns);
    }
}
