//! # mpu9150
//!
//! A driver for the InvenSense MPU-9150 as the thesis's sensor uses it: the
//! MPU-6050 accelerometer and gyroscope die, and the AK8975 magnetometer
//! reached through the I2C bypass. Generic over embedded-hal 1.0's [`I2c`]
//! and [`DelayNs`], `no_std`, no allocation.
//!
//! The sensor reads all three at every 100 Hz tick: [`Mpu9150::read_motion`]
//! (one 14-byte burst: accelerometer, temperature, gyroscope), then
//! [`Mpu9150::read_magnetometer`] for the measurement started at the previous
//! tick (the AK8975 needs up to 7.3 ms) and [`Mpu9150::start_magnetometer`]
//! for the next one.
#![no_std]

use embedded_hal::delay::DelayNs;
use embedded_hal::i2c::I2c;

/// The MPU's address with AD0 low (the thesis's board); `0x69` with AD0 high.
pub const ADDRESS: u8 = 0x68;
/// The AK8975's address behind the bypass.
pub const MAG_ADDRESS: u8 = 0x0C;

mod reg {
    pub const SMPLRT_DIV: u8 = 0x19;
    pub const CONFIG: u8 = 0x1A;
    pub const GYRO_CONFIG: u8 = 0x1B;
    pub const ACCEL_CONFIG: u8 = 0x1C;
    pub const INT_PIN_CFG: u8 = 0x37;
    pub const ACCEL_XOUT_H: u8 = 0x3B;
    pub const PWR_MGMT_1: u8 = 0x6B;
    pub const WHO_AM_I: u8 = 0x75;
    pub const WHO_AM_I_VALUE: u8 = 0x68;
    /// INT_PIN_CFG: the host reaches the AK8975 directly.
    pub const I2C_BYPASS_EN: u8 = 1 << 1;
    /// PWR_MGMT_1: out of sleep, clocked from the X gyro's PLL (more stable than the oscillator).
    pub const CLOCK_PLL_X: u8 = 0x01;
    pub const DEVICE_RESET: u8 = 1 << 7;

    pub const MAG_WIA: u8 = 0x00;
    pub const MAG_WIA_VALUE: u8 = 0x48;
    pub const MAG_ST1: u8 = 0x02;
    pub const MAG_CNTL: u8 = 0x0A;
    pub const MAG_SINGLE: u8 = 0x01;
    pub const MAG_ST1_DRDY: u8 = 1 << 0;
    pub const MAG_ST2_DERR: u8 = 1 << 2;
    pub const MAG_ST2_HOFL: u8 = 1 << 3;
}

/// Accelerometer full scale.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum AccelRange {
    G2 = 0,
    G4 = 1,
    G8 = 2,
    G16 = 3,
}

impl AccelRange {
    /// Counts per g (16384 at ±2 g).
    pub fn lsb_per_g(self) -> f32 {
        16384.0 / (1 << self as u8) as f32
    }
}

/// Gyroscope full scale.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum GyroRange {
    Dps250 = 0,
    Dps500 = 1,
    Dps1000 = 2,
    Dps2000 = 3,
}

impl GyroRange {
    /// Counts per deg/s (131 at ±250 deg/s).
    pub fn lsb_per_dps(self) -> f32 {
        131.0 / (1 << self as u8) as f32
    }
}

/// The settings the sensor firmware uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Config {
    pub accel_range: AccelRange,
    pub gyro_range: GyroRange,
    /// `DLPF_CFG`, 0..=6: 3 is 44 Hz for the accelerometer and 42 Hz for the gyroscope.
    pub dlpf: u8,
    /// Output rate = 1 kHz / (1 + divider) with the DLPF on: 9 gives 100 Hz.
    pub sample_rate_divider: u8,
}

impl Default for Config {
    /// The thesis's choice: the smallest ranges, 100 Hz.
    fn default() -> Self {
        Self {
            accel_range: AccelRange::G2,
            gyro_range: GyroRange::Dps250,
            dlpf: 3,
            sample_rate_divider: 9,
        }
    }
}

/// What went wrong.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Error<E> {
    /// The I2C bus failed (no acknowledge, arbitration lost, ...).
    Bus(E),
    /// `WHO_AM_I` read something other than 0x68: not an MPU-9150/6050, or a bad wire.
    WrongIdentity(u8),
    /// The AK8975 answered with another `WIA`.
    MagnetometerIdentity(u8),
    /// The magnetometer's measurement is not ready yet.
    MagnetometerNotReady,
    /// The magnetometer overflowed or reported a data error: discard the reading.
    MagnetometerOverflow,
    /// A setting out of range (the DLPF has settings 0 to 6).
    InvalidConfig,
}

/// One burst read.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Motion {
    pub accel: [i16; 3],
    /// Raw temperature: deg C = raw / 340 + 35.
    pub temperature: i16,
    pub gyro: [i16; 3],
}

/// The driver.
pub struct Mpu9150<I2C> {
    i2c: I2C,
    address: u8,
}

impl<I2C: I2c> Mpu9150<I2C> {
    pub fn new(i2c: I2C, address: u8) -> Self {
        Self { i2c, address }
    }

    /// Gives the bus back.
    pub fn release(self) -> I2C {
        self.i2c
    }

    /// Checks the identity, resets, wakes the device and applies `config`,
    /// then opens the bypass and checks the magnetometer's identity.
    pub fn init(
        &mut self,
        config: &Config,
        delay: &mut impl DelayNs,
    ) -> Result<(), Error<I2C::Error>> {
        if config.dlpf > 6 {
            return Err(Error::InvalidConfig);
        }
        self.identity()?;
        self.write_register(reg::PWR_MGMT_1, reg::DEVICE_RESET)?;
        delay.delay_ms(100);
        self.write_register(reg::PWR_MGMT_1, reg::CLOCK_PLL_X)?;
        delay.delay_ms(10);
        self.write_register(reg::SMPLRT_DIV, config.sample_rate_divider)?;
        self.write_register(reg::CONFIG, config.dlpf)?;
        self.write_register(reg::GYRO_CONFIG, (config.gyro_range as u8) << 3)?;
        self.write_register(reg::ACCEL_CONFIG, (config.accel_range as u8) << 3)?;
        self.write_register(reg::INT_PIN_CFG, reg::I2C_BYPASS_EN)?;
        let wia = self.read_mag_register(reg::MAG_WIA)?;
        if wia != reg::MAG_WIA_VALUE {
            return Err(Error::MagnetometerIdentity(wia));
        }
        Ok(())
    }

    /// Reads `WHO_AM_I`: a cheap check that the chip is there and answers
    /// (the sensor probes a failed IMU with it before a full set-up).
    pub fn identity(&mut self) -> Result<(), Error<I2C::Error>> {
        let id = self.read_register(reg::WHO_AM_I)?;
        if id != reg::WHO_AM_I_VALUE {
            return Err(Error::WrongIdentity(id));
        }
        Ok(())
    }

    /// Accelerometer, temperature and gyroscope in one burst (consistent: one sample).
    pub fn read_motion(&mut self) -> Result<Motion, Error<I2C::Error>> {
        let mut b = [0u8; 14];
        self.i2c
            .write_read(self.address, &[reg::ACCEL_XOUT_H], &mut b)
            .map_err(Error::Bus)?;
        let word = |i: usize| i16::from_be_bytes([b[i], b[i + 1]]);
        Ok(Motion {
            accel: [word(0), word(2), word(4)],
            temperature: word(6),
            gyro: [word(8), word(10), word(12)],
        })
    }

    /// Starts one magnetometer measurement (ready within 7.3 ms).
    pub fn start_magnetometer(&mut self) -> Result<(), Error<I2C::Error>> {
        self.i2c
            .write(MAG_ADDRESS, &[reg::MAG_CNTL, reg::MAG_SINGLE])
            .map_err(Error::Bus)
    }

    /// Reads the measurement started before (ST1, the six data bytes, ST2 in one burst).
    pub fn read_magnetometer(&mut self) -> Result<[i16; 3], Error<I2C::Error>> {
        let mut b = [0u8; 8];
        self.i2c
            .write_read(MAG_ADDRESS, &[reg::MAG_ST1], &mut b)
            .map_err(Error::Bus)?;
        if b[0] & reg::MAG_ST1_DRDY == 0 {
            return Err(Error::MagnetometerNotReady);
        }
        if b[7] & (reg::MAG_ST2_DERR | reg::MAG_ST2_HOFL) != 0 {
            return Err(Error::MagnetometerOverflow);
        }
        // The AK8975 is little-endian, unlike the MPU.
        let word = |i: usize| i16::from_le_bytes([b[i], b[i + 1]]);
        Ok([word(1), word(3), word(5)])
    }

    fn read_register(&mut self, register: u8) -> Result<u8, Error<I2C::Error>> {
        let mut value = [0u8];
        self.i2c
            .write_read(self.address, &[register], &mut value)
            .map_err(Error::Bus)?;
        Ok(value[0])
    }

    fn read_mag_register(&mut self, register: u8) -> Result<u8, Error<I2C::Error>> {
        let mut value = [0u8];
        self.i2c
            .write_read(MAG_ADDRESS, &[register], &mut value)
            .map_err(Error::Bus)?;
        Ok(value[0])
    }

    fn write_register(&mut self, register: u8, value: u8) -> Result<(), Error<I2C::Error>> {
        self.i2c
            .write(self.address, &[register, value])
            .map_err(Error::Bus)
    }
}

#[cfg(test)]
mod tests {
    extern crate std;
    use super::*;
    use embedded_hal_mock::eh1::delay::NoopDelay;
    use embedded_hal_mock::eh1::i2c::{Mock, Transaction as T};
    use std::vec;

    fn init_sequence() -> std::vec::Vec<T> {
        vec![
            T::write_read(ADDRESS, vec![0x75], vec![0x68]),
            T::write(ADDRESS, vec![0x6B, 0x80]),
            T::write(ADDRESS, vec![0x6B, 0x01]),
            T::write(ADDRESS, vec![0x19, 9]),
            T::write(ADDRESS, vec![0x1A, 3]),
            T::write(ADDRESS, vec![0x1B, 0x00]),
            T::write(ADDRESS, vec![0x1C, 0x00]),
            T::write(ADDRESS, vec![0x37, 0x02]),
            T::write_read(MAG_ADDRESS, vec![0x00], vec![0x48]),
        ]
    }

    #[test]
    fn init_writes_the_thesis_configuration() {
        let mut i2c = Mock::new(&init_sequence());
        Mpu9150::new(&mut i2c, ADDRESS)
            .init(&Config::default(), &mut NoopDelay)
            .unwrap();
        i2c.done();
    }

    #[test]
    fn ranges_go_to_bits_4_and_3() {
        let mut expected = init_sequence();
        expected[5] = T::write(ADDRESS, vec![0x1B, 0x18]);
        expected[6] = T::write(ADDRESS, vec![0x1C, 0x08]);
        let mut i2c = Mock::new(&expected);
        let config = Config {
            accel_range: AccelRange::G4,
            gyro_range: GyroRange::Dps2000,
            ..Config::default()
        };
        Mpu9150::new(&mut i2c, ADDRESS)
            .init(&config, &mut NoopDelay)
            .unwrap();
        i2c.done();
        assert_eq!(AccelRange::G4.lsb_per_g(), 8192.0);
        assert_eq!(GyroRange::Dps2000.lsb_per_dps(), 16.375);
    }

    #[test]
    fn a_wrong_identity_stops_before_any_write() {
        let mut i2c = Mock::new(&[T::write_read(ADDRESS, vec![0x75], vec![0x71])]);
        let result = Mpu9150::new(&mut i2c, ADDRESS).init(&Config::default(), &mut NoopDelay);
        assert_eq!(result, Err(Error::WrongIdentity(0x71)));
        i2c.done();
    }

    #[test]
    fn the_burst_read_is_big_endian_accel_temp_gyro() {
        let bytes = vec![
            0x40, 0x00, 0xFF, 0xFE, 0x00, 0x10, 0xF2, 0x30, 0x00, 0x83, 0xFF, 0x7D, 0x01, 0x00,
        ];
        let mut i2c = Mock::new(&[T::write_read(ADDRESS, vec![0x3B], bytes)]);
        let motion = Mpu9150::new(&mut i2c, ADDRESS).read_motion().unwrap();
        assert_eq!(motion.accel, [16384, -2, 16]);
        assert_eq!(motion.temperature, -3536); // 24.6 deg C
        assert_eq!(motion.gyro, [131, -131, 256]);
        i2c.done();
    }

    #[test]
    fn the_magnetometer_is_little_endian_and_checked() {
        let ready = vec![0x01, 0x10, 0x00, 0xF0, 0xFF, 0x00, 0x01, 0x00];
        let not_ready = vec![0x00, 0, 0, 0, 0, 0, 0, 0];
        let overflow = vec![0x01, 0, 0, 0, 0, 0, 0, 0x08];
        let mut i2c = Mock::new(&[
            T::write(MAG_ADDRESS, vec![0x0A, 0x01]),
            T::write_read(MAG_ADDRESS, vec![0x02], ready),
            T::write_read(MAG_ADDRESS, vec![0x02], not_ready),
            T::write_read(MAG_ADDRESS, vec![0x02], overflow),
        ]);
        let mut mpu = Mpu9150::new(&mut i2c, ADDRESS);
        mpu.start_magnetometer().unwrap();
        assert_eq!(mpu.read_magnetometer(), Ok([16, -16, 256]));
        assert_eq!(mpu.read_magnetometer(), Err(Error::MagnetometerNotReady));
        assert_eq!(mpu.read_magnetometer(), Err(Error::MagnetometerOverflow));
        i2c.done();
    }

    #[test]
    fn an_invalid_dlpf_is_refused_without_touching_the_bus() {
        let mut i2c = Mock::new(&[]);
        let config = Config {
            dlpf: 7,
            ..Config::default()
        };
        assert_eq!(
            Mpu9150::new(&mut i2c, ADDRESS).init(&config, &mut NoopDelay),
            Err(Error::InvalidConfig)
        );
        i2c.done();
    }
}
