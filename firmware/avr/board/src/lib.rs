//! # board
//!
//! The thin ATmega328P layer the sensor and the dongle run on: `avr-hal` is
//! not in the registry, so this is written over `avr-device`'s registers.
//! Each module owns one peripheral; where a driver needs it, the module
//! implements embedded-hal 1.0, so the drivers (`mpu9150`, `nrf24`) and the
//! application logic (`app`) stay host-testable.
//!
//! | module | peripheral | pins |
//! | --- | --- | --- |
//! | [`clock`] | Timer0, a 1 ms interrupt: the millisecond counter and the 100 Hz schedule | |
//! | [`delay`] | busy-wait delays ([`embedded_hal::delay::DelayNs`]) | |
//! | [`twi`] | the I2C master ([`embedded_hal::i2c::I2c`]), with timeouts | PC4 SDA, PC5 SCL |
//! | [`spi`] | the SPI master and one chip select ([`embedded_hal::spi::SpiDevice`]) | PB3 MOSI, PB4 MISO, PB5 SCK, PB2 CSN |
//! | [`pins`] | plain outputs and jumper inputs ([`embedded_hal::digital`]) | PB1 CE, PD7 jumper |
//! | [`usart`] | USART0, transmit only, `core::fmt::Write` | PD1 TX |
//! | [`adc`] | one 10-bit conversion against AVcc | PC0 (ADC0) |
//! | [`watchdog`] | a 0.5 s reset if the main loop stops | |
//!
//! Every wait on the hardware is bounded: a peripheral that stops answering
//! gives an error, never a hang.
#![no_std]
#![feature(abi_avr_interrupt)]

pub mod adc;
pub mod clock;
pub mod delay;
pub mod pins;
pub mod spi;
pub mod twi;
pub mod usart;
pub mod watchdog;

pub use avr_device::atmega328p as pac;
pub use avr_device::atmega328p::Peripherals;
