//! # app
//!
//! The firmware's behaviour, free of registers: the binaries in `../avr`
//! only build the board's peripherals and call in here.
//!
//! | module | job |
//! | --- | --- |
//! | [`sensor`] | each tick: read the IMU, stamp, number and send the v2 radio packet; recover from IMU and radio faults |
//! | [`dongle`] | receive, check the CRC, print the v2 (or thesis v1) line; count what was corrupted or dropped |
//! | [`schedule`] | the 100 Hz tick on a wrapping millisecond clock |
//! | [`battery`] | the battery divider's ADC reading as a percentage |
//!
//! The packet and line formats are `jointlab-protocol`'s (its `no_std`,
//! allocation-free subset): shared with the app and the command line, not
//! copied.
#![no_std]

pub mod battery;
pub mod dongle;
pub mod schedule;
pub mod sensor;
