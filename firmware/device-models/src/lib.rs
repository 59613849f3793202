//! # device-models
//!
//! The chips around the ATmega328P, modelled at the register level in
//! plain Rust, so the same model serves two kinds of test:
//!
//! - the host tests of `app`, through the [`hal`] adapters (embedded-hal
//!   1.0 `I2c`, `SpiDevice`, `OutputPin`);
//! - the simulator runs in `simtests`, where avr-tester feeds the model the
//!   bytes the unmodified firmware clocks out of its TWI and SPI pins.
//!
//! | module | chip |
//! | --- | --- |
//! | [`mpu9150`] | MPU-9150: the motion registers and the AK8975 behind the bypass |
//! | [`nrf24`] | nRF24L01+: registers, commands, the TX and RX FIFOs and the air |
//! | [`hal`] | embedded-hal adapters over shared models |
//! | [`fixtures`] | what the tests send through the models: a sensor's packet |
//!
//! Both models record what the firmware did to them (register writes,
//! payloads sent), which is what the tests assert.

pub mod fixtures;
pub mod hal;
pub mod mpu9150;
pub mod nrf24;
