//! The I2C (TWI) master, 400 kHz, implementing [`embedded_hal::i2c::I2c`].
//!
//! Every step waits a bounded time for TWINT; a device that holds the bus
//! or never answers gives [`TwiError::Timeout`] and the peripheral is reset,
//! so the sensor can flag the sample and try again on the next tick.

use crate::pac::TWI;
use embedded_hal::i2c::{self, ErrorKind, NoAcknowledgeSource, Operation, SevenBitAddress};

// TWCR bits.
const TWINT: u8 = 1 << 7;
const TWEA: u8 = 1 << 6;
const TWSTA: u8 = 1 << 5;
const TWSTO: u8 = 1 << 4;
const TWEN: u8 = 1 << 2;

// TWSR status codes (prescaler bits masked off).
const START: u8 = 0x08;
const REPEATED_START: u8 = 0x10;
const WRITE_ADDRESS_ACK: u8 = 0x18;
const WRITE_DATA_ACK: u8 = 0x28;
const READ_ADDRESS_ACK: u8 = 0x40;
const READ_DATA_ACK: u8 = 0x50;
const READ_DATA_NACK: u8 = 0x58;
const WRITE_ADDRESS_NACK: u8 = 0x20;
const WRITE_DATA_NACK: u8 = 0x30;
const READ_ADDRESS_NACK: u8 = 0x48;
const ARBITRATION_LOST: u8 = 0x38;

/// Polls of TWINT before giving up: far more than one byte takes at
/// 400 kHz (22.5 µs), far less than the 10 ms between samples.
const MAX_POLLS: u16 = 2_000;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TwiError {
    /// No acknowledge: nothing at that address, or the byte was refused.
    NoAcknowledge(NoAcknowledgeSource),
    ArbitrationLost,
    /// TWINT never came: a stuck bus or a missing pull-up.
    Timeout,
    /// Any other status code.
    Bus(u8),
}

impl i2c::Error for TwiError {
    fn kind(&self) -> ErrorKind {
        match *self {
            TwiError::NoAcknowledge(source) => ErrorKind::NoAcknowledge(source),
            TwiError::ArbitrationLost => ErrorKind::ArbitrationLoss,
            TwiError::Timeout | TwiError::Bus(_) => ErrorKind::Bus,
        }
    }
}

pub struct Twi {
    twi: TWI,
}

impl Twi {
    /// 400 kHz for a CPU clock of `clock_hz`: TWBR = (clock / 400k - 16) / 2,
    /// prescaler 1. The pins need pull-ups (the MPU-9150 breakout has them).
    pub fn new(twi: TWI, clock_hz: u32) -> Self {
        twi.twsr().write(|w| unsafe { w.bits(0) });
        let twbr = ((clock_hz / 400_000).saturating_sub(16) / 2) as u8;
        twi.twbr().write(|w| unsafe { w.bits(twbr) });
        twi.twcr().write(|w| unsafe { w.bits(TWEN) });
        Self { twi }
    }

    fn status(&self) -> u8 {
        self.twi.twsr().read().bits() & 0xF8
    }

    /// Starts the action `bits` and waits for it to finish.
    fn act(&mut self, bits: u8) -> Result<u8, TwiError> {
        self.twi
            .twcr()
            .write(|w| unsafe { w.bits(bits | TWINT | TWEN) });
        for _ in 0..MAX_POLLS {
            if self.twi.twcr().read().bits() & TWINT != 0 {
                return Ok(self.status());
            }
        }
        Err(TwiError::Timeout)
    }

    fn start(&mut self, address: u8, read: bool) -> Result<(), TwiError> {
        match self.act(TWSTA)? {
            START | REPEATED_START => {}
            ARBITRATION_LOST => return Err(TwiError::ArbitrationLost),
            other => return Err(TwiError::Bus(other)),
        }
        self.twi
            .twdr()
            .write(|w| unsafe { w.bits(address << 1 | u8::from(read)) });
        match self.act(0)? {
            WRITE_ADDRESS_ACK | READ_ADDRESS_ACK => Ok(()),
            WRITE_ADDRESS_NACK | READ_ADDRESS_NACK => {
                Err(TwiError::NoAcknowledge(NoAcknowledgeSource::Address))
            }
            ARBITRATION_LOST => Err(TwiError::ArbitrationLost),
            other => Err(TwiError::Bus(other)),
        }
    }

    fn write_bytes(&mut self, bytes: &[u8]) -> Result<(), TwiError> {
        for &byte in bytes {
            self.twi.twdr().write(|w| unsafe { w.bits(byte) });
            match self.act(0)? {
                WRITE_DATA_ACK => {}
                WRITE_DATA_NACK => return Err(TwiError::NoAcknowledge(NoAcknowledgeSource::Data)),
                other => return Err(TwiError::Bus(other)),
            }
        }
        Ok(())
    }

    /// Reads into `buffer`, acknowledging every byte but the last when
    /// `last_of_transaction` (the master's NACK ends the device's sending).
    fn read_bytes(&mut self, buffer: &mut [u8], last_of_transaction: bool) -> Result<(), TwiError> {
        let n = buffer.len();
        for (k, slot) in buffer.iter_mut().enumerate() {
            let nack = last_of_transaction && k + 1 == n;
            let expected = if nack { READ_DATA_NACK } else { READ_DATA_ACK };
            let status = self.act(if nack { 0 } else { TWEA })?;
            if status != expected {
                return Err(TwiError::Bus(status));
            }
            *slot = self.twi.twdr().read().bits();
        }
        Ok(())
    }

    fn stop(&mut self) {
        self.twi
            .twcr()
            .write(|w| unsafe { w.bits(TWINT | TWEN | TWSTO) });
        // The stop condition clears TWSTO when sent; bounded like the rest.
        for _ in 0..MAX_POLLS {
            if self.twi.twcr().read().bits() & TWSTO == 0 {
                return;
            }
        }
        self.reset();
    }

    /// Turns the peripheral off and on: releases a bus left mid-transfer.
    fn reset(&mut self) {
        self.twi.twcr().write(|w| unsafe { w.bits(0) });
        self.twi.twcr().write(|w| unsafe { w.bits(TWEN) });
    }
}

impl i2c::ErrorType for Twi {
    type Error = TwiError;
}

impl i2c::I2c<SevenBitAddress> for Twi {
    /// A start before the first operation and a repeated start at each
    /// change of direction (adjacent operations of one kind are merged, as
    /// embedded-hal specifies), then one stop.
    fn transaction(
        &mut self,
        address: u8,
        operations: &mut [Operation<'_>],
    ) -> Result<(), TwiError> {
        let mut result = Ok(());
        let mut previous_was_read = None;
        let count = operations.len();
        for k in 0..count {
            let is_read = matches!(operations[k], Operation::Read(_));
            if previous_was_read != Some(is_read) {
                result = self.start(address, is_read);
                if result.is_err() {
                    break;
                }
            }
            let next_is_read = operations
                .get(k + 1)
                .map(|op| matches!(op, Operation::Read(_)));
            result = match &mut operations[k] {
                Operation::Write(bytes) => self.write_bytes(bytes),
                Operation::Read(buffer) => self.read_bytes(buffer, next_is_read != Some(true)),
            };
            if result.is_err() {
                break;
            }
            previous_was_read = Some(is_read);
        }
        match result {
            Err(TwiError::Timeout) => self.reset(),
            _ => self.stop(),
        }
        result
    }
}
