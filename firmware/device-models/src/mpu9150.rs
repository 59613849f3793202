//! The MPU-9150 on I2C: the MPU-6050 part at 0x68 and the AK8975
//! magnetometer at 0x0C, which answers only once the MPU's I2C bypass is on.

/// The MPU's 7-bit address (AD0 low).
pub const MPU_ADDRESS: u8 = 0x68;
/// The AK8975's 7-bit address.
pub const MAG_ADDRESS: u8 = 0x0C;

const WHO_AM_I: u8 = 0x75;
const PWR_MGMT_1: u8 = 0x6B;
const INT_PIN_CFG: u8 = 0x37;
const ACCEL_XOUT_H: u8 = 0x3B;
const BYPASS_EN: u8 = 1 << 1;
const DEVICE_RESET: u8 = 1 << 7;
/// PWR_MGMT_1 after power-up and after a reset: asleep.
const PWR_MGMT_1_RESET: u8 = 0x40;

const MAG_WIA: u8 = 0x00;
const MAG_ST1: u8 = 0x02;
const MAG_ST2: u8 = 0x09;
const MAG_CNTL: u8 = 0x0A;

/// One sample the model will report, in raw counts.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Sample {
    pub accel: [i16; 3],
    pub temperature: i16,
    pub gyro: [i16; 3],
    pub mag: [i16; 3],
}

/// The chip. Register pointer semantics as the datasheet gives them: the
/// first byte of a write sets the pointer, later bytes write and advance
/// it; reads start at the pointer and advance it.
#[derive(Clone, Debug)]
pub struct Mpu9150Model {
    registers: [u8; 128],
    pointer: u8,
    mag_registers: [u8; 16],
    mag_pointer: u8,
    /// The next written byte is a register address (the first after a start).
    first_byte: bool,
    /// When false, nothing acknowledges its address: a broken wire, a dead chip.
    pub answering: bool,
    /// Every register write to the MPU, in order: (register, value).
    pub writes: Vec<(u8, u8)>,
    /// Every write to the AK8975: (register, value).
    pub mag_writes: Vec<(u8, u8)>,
    /// Burst reads of the motion registers, counted.
    pub motion_reads: u32,
    sample: Sample,
}

impl Default for Mpu9150Model {
    fn default() -> Self {
        let mut registers = [0u8; 128];
        registers[usize::from(WHO_AM_I)] = 0x68;
        registers[usize::from(PWR_MGMT_1)] = PWR_MGMT_1_RESET;
        let mut mag_registers = [0u8; 16];
        mag_registers[usize::from(MAG_WIA)] = 0x48;
        Self {
            registers,
            pointer: 0,
            mag_registers,
            mag_pointer: 0,
            first_byte: false,
            answering: true,
            writes: Vec::new(),
            mag_writes: Vec::new(),
            motion_reads: 0,
            sample: Sample::default(),
        }
    }
}

impl Mpu9150Model {
    /// What the next reads report (the data registers, big-endian on the MPU).
    pub fn set_sample(&mut self, sample: Sample) {
        self.sample = sample;
        let mut at = usize::from(ACCEL_XOUT_H);
        let words = sample
            .accel
            .iter()
            .chain([&sample.temperature])
            .chain(&sample.gyro);
        for word in words {
            self.registers[at..at + 2].copy_from_slice(&word.to_be_bytes());
            at += 2;
        }
    }

    pub fn register(&self, register: u8) -> u8 {
        self.registers[usize::from(register & 0x7F)]
    }

    /// Whether a 7-bit address acknowledges now.
    pub fn acknowledges(&self, address: u8) -> bool {
        self.answering
            && (address == MPU_ADDRESS
                || (address == MAG_ADDRESS && self.register(INT_PIN_CFG) & BYPASS_EN != 0))
    }

    /// A start (or repeated start) addressed to this chip, before its bytes.
    pub fn start(&mut self, address: u8, read: bool) {
        if read && address == MPU_ADDRESS && self.pointer == ACCEL_XOUT_H {
            self.motion_reads += 1;
        }
        self.first_byte = !read;
    }

    /// One byte written to `address` (after [`Self::start`]).
    pub fn write(&mut self, address: u8, byte: u8) {
        let first = core::mem::replace(&mut self.first_byte, false);
        if address == MAG_ADDRESS {
            if first {
                self.mag_pointer = byte & 0x0F;
            } else {
                self.write_mag(self.mag_pointer, byte);
                self.mag_pointer = (self.mag_pointer + 1) & 0x0F;
            }
        } else if first {
            self.pointer = byte & 0x7F;
        } else {
            self.write_register(self.pointer, byte);
            self.pointer = (self.pointer + 1) & 0x7F;
        }
    }

    /// The next byte read from `address`.
    pub fn read(&mut self, address: u8) -> u8 {
        if address == MAG_ADDRESS {
            let at = self.mag_pointer;
            let value = self.mag_registers[usize::from(at)];
            if at == MAG_ST2 {
                // Reading ST2 ends the measurement, as on the chip.
                self.mag_registers[usize::from(MAG_ST1)] = 0;
            }
            self.mag_pointer = (at + 1) & 0x0F;
            value
        } else {
            let value = self.register(self.pointer);
            self.pointer = (self.pointer + 1) & 0x7F;
            value
        }
    }

    fn write_register(&mut self, register: u8, value: u8) {
        self.writes.push((register, value));
        if register == PWR_MGMT_1 && value & DEVICE_RESET != 0 {
            let sample = self.sample;
            let answering = self.answering;
            let writes = core::mem::take(&mut self.writes);
            let (mag_writes, motion_reads) =
                (core::mem::take(&mut self.mag_writes), self.motion_reads);
            *self = Self {
                answering,
                writes,
                mag_writes,
                motion_reads,
                ..Self::default()
            };
            self.set_sample(sample);
            return;
        }
        if register != WHO_AM_I {
            self.registers[usize::from(register)] = value;
        }
    }

    fn write_mag(&mut self, register: u8, value: u8) {
        self.mag_writes.push((register, value));
        if register == MAG_CNTL && value == 0x01 {
            // A single measurement, ready at once here (7.3 ms on the chip):
            // ST1 DRDY, the data little-endian, ST2 clear.
            self.mag_registers[usize::from(MAG_ST1)] = 1;
            for (k, word) in self.sample.mag.iter().enumerate() {
                let at = 3 + 2 * k;
                self.mag_registers[at..at + 2].copy_from_slice(&word.to_le_bytes());
            }
            self.mag_registers[usize::from(MAG_ST2)] = 0;
        } else {
            self.mag_registers[usize::from(register & 0x0F)] = value;
        }
    }
}
