//! The sensor's firmware: builds the board and hands it to `app::sensor`.
//! Wiring and flashing: ../../README.md.
#![no_std]
#![no_main]

use app::schedule::Schedule;
use app::sensor::{Sensor, Settings};
use board::{
    adc::Adc, clock::Clock, delay::Delay, pins::PortBOutput, spi::SpiDevice, twi::Twi,
    watchdog::Watchdog,
};
use jointlab_protocol::packet::SensorId;

/// The sensor board's clock: an 8 MHz crystal at 3.3 V, as in the thesis (chapter 4).
const CLOCK_HZ: u32 = 8_000_000;
/// 100 Hz.
const PERIOD_MS: u16 = 10;
/// The battery divider is read once a second.
const BATTERY_EVERY_TICKS: u8 = 100;
const BATTERY_ADC_CHANNEL: u8 = 0;

/// The id this sensor reports: 11 unless built with `JOINTLAB_SENSOR_ID=12`.
const SENSOR_ID: u8 = match option_env!("JOINTLAB_SENSOR_ID") {
    Some(text) => parse_id(text.as_bytes()),
    None => 11,
};

const fn parse_id(text: &[u8]) -> u8 {
    assert!(
        text.len() == 2 && text[0].is_ascii_digit() && text[1].is_ascii_digit(),
        "JOINTLAB_SENSOR_ID: two digits"
    );
    (text[0] - b'0') * 10 + (text[1] - b'0')
}

#[avr_device::entry]
fn main() -> ! {
    let Some(dp) = board::Peripherals::take() else {
        board::watchdog::wait_for_reset()
    };
    let mut watchdog = Watchdog::start(dp.WDT, &dp.CPU);
    let mut delay = Delay::new(CLOCK_HZ);
    let settings = Settings {
        id: match SensorId::from_number(SENSOR_ID) {
            Some(id) => id,
            None => board::watchdog::wait_for_reset(),
        },
        imu: mpu9150::Config::default(),
        radio: nrf24::RadioConfig::default(),
    };
    let ce = PortBOutput::<1>::new(&dp.PORTB);
    let spi = SpiDevice::new(dp.SPI, &dp.PORTB, delay);
    let twi = Twi::new(dp.TWI, CLOCK_HZ);
    let mut adc = Adc::new(dp.ADC);
    let clock = Clock::start(dp.TC0, CLOCK_HZ);

    let mut sensor = Sensor::new(twi, spi, ce, settings);
    sensor.start(&mut delay);
    let mut schedule = Schedule::new(clock.now_ms(), PERIOD_MS);
    let mut battery = None;
    let mut ticks_to_battery = 0u8;
    loop {
        watchdog.feed();
        let now_ms = clock.now_ms();
        if !schedule.due(now_ms) {
            continue;
        }
        if ticks_to_battery == 0 {
            battery = adc
                .read(BATTERY_ADC_CHANNEL)
                .and_then(app::battery::percent);
            ticks_to_battery = BATTERY_EVERY_TICKS;
        }
        ticks_to_battery -= 1;
        sensor.tick(now_ms, battery, &mut delay);
    }
}

#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    board::watchdog::wait_for_reset()
}
