//! The dongle's firmware: builds the board and hands it to `app::dongle`.
//! Wiring and flashing: ../../README.md.
#![no_std]
#![no_main]

use app::dongle::{Dongle, LineFormat};
use board::{
    clock::Clock, delay::Delay, pins::PortBOutput, pins::PortDJumper, spi::SpiDevice,
    usart::Usart0, watchdog::Watchdog,
};
use embedded_hal::delay::DelayNs;
use embedded_hal::digital::InputPin;

/// The Uno's crystal.
const CLOCK_HZ: u32 = 16_000_000;
/// v2 lines are longer: two sensors at 100 Hz need more than 115200 baud.
const V2_BAUD: u32 = 500_000;
/// The thesis's terminal ran at 115200.
const V1_BAUD: u32 = 115_200;
/// How often the counter line goes out (v2 only).
const REPORT_EVERY_MS: u16 = 1_000;
/// Between attempts to set up a radio that failed.
const RADIO_RETRY_MS: u32 = 100;

#[avr_device::entry]
fn main() -> ! {
    let Some(dp) = board::Peripherals::take() else {
        board::watchdog::wait_for_reset()
    };
    let mut watchdog = Watchdog::start(dp.WDT, &dp.CPU);
    let mut delay = Delay::new(CLOCK_HZ);
    // A jumper from D7 to ground selects the thesis's v1 lines.
    let mut jumper = PortDJumper::<7>::new(&dp.PORTD);
    delay.delay_us(10); // let the pull-up settle
    let format = match jumper.is_low() {
        Ok(true) => LineFormat::V1,
        _ => LineFormat::V2,
    };
    let baud = if format == LineFormat::V1 {
        V1_BAUD
    } else {
        V2_BAUD
    };
    let mut serial = Usart0::new(dp.USART0, CLOCK_HZ, baud);
    let ce = PortBOutput::<1>::new(&dp.PORTB);
    let spi = SpiDevice::new(dp.SPI, &dp.PORTB, delay);
    let clock = Clock::start(dp.TC0, CLOCK_HZ);

    let mut dongle = Dongle::new(spi, ce, nrf24::RadioConfig::default(), format);
    while !dongle.start(&mut delay) {
        watchdog.feed();
        delay.delay_ms(RADIO_RETRY_MS);
    }
    let mut last_report_ms = clock.now_ms();
    loop {
        watchdog.feed();
        dongle.poll(&mut serial, &mut delay);
        let now_ms = clock.now_ms();
        if now_ms.wrapping_sub(last_report_ms) >= REPORT_EVERY_MS {
            last_report_ms = last_report_ms.wrapping_add(REPORT_EVERY_MS);
            dongle.report(&mut serial);
        }
    }
}

#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    board::watchdog::wait_for_reset()
}
