//! The sensor: every tick, one sample read, stamped, numbered and sent.
//!
//! Faults never stop the ticks. An IMU that stops answering is flagged in
//! the packet ([`Status::IMU_ERROR`], values repeating the last good read)
//! and probed once a second; when it answers again it is set up afresh. A
//! radio that fails (not an unacknowledged packet: a dead SPI or chip) is
//! configured again on the next tick. The sequence number advances on
//! every tick, so the host counts exactly what never arrived.

use embedded_hal::delay::DelayNs;
use embedded_hal::digital::OutputPin;
use embedded_hal::i2c::I2c;
use embedded_hal::spi::SpiDevice;
use jointlab_protocol::packet::{Packet, SensorId, Status};
use jointlab_protocol::radio::RadioPacket;
use mpu9150::{Motion, Mpu9150};
use nrf24::{Nrf24, RadioConfig};

/// Ticks between probes of a failed IMU: 1 s at 100 Hz.
pub const IMU_RETRY_TICKS: u8 = 100;

/// What a kit's sensor is set to.
#[derive(Clone, Copy, Debug)]
pub struct Settings {
    /// The id it reports, e.g. 11 and 12 for batch 1.
    pub id: SensorId,
    pub imu: mpu9150::Config,
    pub radio: RadioConfig,
}

/// What happened, counted since start (kept for a debugger or a test).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Counters {
    pub ticks: u32,
    pub imu_errors: u32,
    pub imu_restarts: u32,
    /// Sent, but no acknowledgement after every retry (dongle off or out of range).
    pub unacknowledged: u32,
    pub radio_errors: u32,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Health {
    Ready,
    /// Failed; try again when the count reaches zero.
    Failed {
        retry_in_ticks: u8,
    },
}

pub struct Sensor<I2C, SPI, CE> {
    imu: Mpu9150<I2C>,
    radio: Nrf24<SPI, CE>,
    settings: Settings,
    imu_health: Health,
    radio_health: Health,
    sequence: u16,
    last_motion: Motion,
    last_mag: [i16; 3],
    counters: Counters,
}

impl<I2C: I2c, SPI: SpiDevice, CE: OutputPin> Sensor<I2C, SPI, CE> {
    pub fn new(i2c: I2C, spi: SPI, ce: CE, settings: Settings) -> Self {
        Self {
            imu: Mpu9150::new(i2c, mpu9150::ADDRESS),
            radio: Nrf24::new(spi, ce),
            settings,
            imu_health: Health::Failed { retry_in_ticks: 0 },
            radio_health: Health::Failed { retry_in_ticks: 0 },
            sequence: 0,
            last_motion: Motion::default(),
            last_mag: [0; 3],
            counters: Counters::default(),
        }
    }

    /// Sets up both chips. A failure is remembered and retried by [`Self::tick`].
    pub fn start(&mut self, delay: &mut impl DelayNs) {
        self.start_imu(delay);
        self.start_radio(delay);
    }

    pub fn counters(&self) -> Counters {
        self.counters
    }

    pub fn imu_ready(&self) -> bool {
        self.imu_health == Health::Ready
    }

    /// One sample at `now_ms` (the millisecond clock) with the battery's
    /// charge: read, build, send. Returns the packet it sent (or tried to).
    pub fn tick(
        &mut self,
        now_ms: u16,
        battery_percent: Option<u8>,
        delay: &mut impl DelayNs,
    ) -> Packet {
        self.counters.ticks += 1;
        if let Health::Failed { retry_in_ticks } = &mut self.imu_health {
            if *retry_in_ticks == 0 {
                self.probe_and_restart_imu(delay);
            } else {
                *retry_in_ticks -= 1;
            }
        }
        let mut flags = 0;
        if self.imu_ready() {
            match self.read_imu() {
                Ok(()) => {}
                Err(()) => {
                    self.counters.imu_errors += 1;
                    self.imu_health = Health::Failed {
                        retry_in_ticks: IMU_RETRY_TICKS,
                    };
                }
            }
        }
        if !self.imu_ready() {
            flags |= Status::IMU_ERROR;
        }
        flags |= saturation_flags(&self.last_motion);
        let packet = Packet {
            id: self.settings.id,
            timestamp_ms: now_ms as i16,
            accel: self.last_motion.accel,
            gyro: self.last_motion.gyro,
            mag: self.last_mag,
            status: Some(Status {
                sequence: self.sequence,
                battery_percent,
                flags,
            }),
        };
        self.sequence = self.sequence.wrapping_add(1);
        self.send(&packet, delay);
        packet
    }

    fn read_imu(&mut self) -> Result<(), ()> {
        self.last_motion = self.imu.read_motion().map_err(|_| ())?;
        // The magnetometer measurement started last tick is ready (7.3 ms
        // of the 10): read it, start the next. A late or overflowed
        // reading keeps the last value; a bus error is the IMU's failure.
        match self.imu.read_magnetometer() {
            Ok(mag) => self.last_mag = mag,
            Err(mpu9150::Error::Bus(_)) => return Err(()),
            Err(_) => {}
        }
        self.imu.start_magnetometer().map_err(|_| ())
    }

    fn start_imu(&mut self, delay: &mut impl DelayNs) {
        self.imu_health = match self.imu.init(&self.settings.imu, delay) {
            Ok(()) => match self.imu.start_magnetometer() {
                Ok(()) => Health::Ready,
                Err(_) => Health::Failed {
                    retry_in_ticks: IMU_RETRY_TICKS,
                },
            },
            Err(_) => Health::Failed {
                retry_in_ticks: IMU_RETRY_TICKS,
            },
        };
    }

    /// A cheap identity read first: the full set-up (about 110 ms, with the
    /// reset) only once the chip answers again.
    fn probe_and_restart_imu(&mut self, delay: &mut impl DelayNs) {
        if self.imu.identity().is_ok() {
            self.counters.imu_restarts += 1;
            self.start_imu(delay);
        } else {
            self.imu_health = Health::Failed {
                retry_in_ticks: IMU_RETRY_TICKS,
            };
        }
    }

    fn start_radio(&mut self, delay: &mut impl DelayNs) {
        self.radio_health = match self.radio.configure(&self.settings.radio, delay) {
            Ok(()) => Health::Ready,
            Err(_) => Health::Failed { retry_in_ticks: 0 },
        };
    }

    fn send(&mut self, packet: &Packet, delay: &mut impl DelayNs) {
        if self.radio_health != Health::Ready {
            self.start_radio(delay);
            if self.radio_health != Health::Ready {
                self.counters.radio_errors += 1;
                return;
            }
        }
        let Some(radio_packet) = RadioPacket::from_packet(packet) else {
            return; // a battery over 100 %: cannot happen with battery::percent
        };
        match self.radio.send(radio_packet.as_bytes(), delay) {
            Ok(()) => {}
            Err(nrf24::Error::NoAck) => self.counters.unacknowledged += 1,
            Err(_) => {
                self.counters.radio_errors += 1;
                self.radio_health = Health::Failed { retry_in_ticks: 0 };
            }
        }
    }
}

/// A gyroscope or accelerometer axis at its range limit.
fn saturation_flags(motion: &Motion) -> u8 {
    let at_limit = |values: &[i16; 3]| values.iter().any(|&v| v == i16::MAX || v == i16::MIN);
    let mut flags = 0;
    if at_limit(&motion.gyro) {
        flags |= Status::GYRO_SATURATED;
    }
    if at_limit(&motion.accel) {
        flags |= Status::ACCEL_SATURATED;
    }
    flags
}
