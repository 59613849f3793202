//! # simtests
//!
//! The firmware's ELF files, exactly as built for the ATmega328P, run in
//! simavr (through `avr-tester`), wired to the register-level chip models
//! of `device-models`:
//!
//! - [`MpuOnTwi`]: the MPU-9150 and AK8975 answer the TWI as the chips do;
//! - [`nrf24_on_spi`]: an avr-tester component that plays the nRF24L01+ on
//!   the SPI pins, CSN (PB2) and CE (PB1);
//! - [`Board`]: a simulated board with its radio, and the air between boards.
//!
//! Build the ELF files first (`scripts/test.sh` does):
//! `cd firmware/avr && cargo build --release`.

use avr_tester::{avr_rt, AvrTester, Reader, TwiPacket, TwiSlave, Writer};
use device_models::mpu9150::Mpu9150Model;
use device_models::nrf24::Nrf24Model;
use std::cell::RefCell;
use std::path::PathBuf;
use std::rc::Rc;

/// The sensor board's clock, Hz.
pub const SENSOR_CLOCK_HZ: u32 = 8_000_000;
/// The Uno's clock, Hz.
pub const DONGLE_CLOCK_HZ: u32 = 16_000_000;
/// The kit's radio address (nrf24's default).
pub const RADIO_ADDRESS: [u8; 5] = *b"JLab1";

/// Where `cargo build --release` in `firmware/avr` puts a binary, or the
/// folder in `FIRMWARE_ELF_DIR` (to test other builds).
pub fn elf(name: &str) -> PathBuf {
    let folder = std::env::var_os("FIRMWARE_ELF_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| {
            PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../avr/target/avr-none/release")
        });
    let path = folder.join(format!("{name}.elf"));
    assert!(
        path.exists(),
        "{} is missing: build the firmware first (cd firmware/avr && cargo build --release)",
        path.display()
    );
    path
}

/// The MPU-9150 (and its AK8975) on the TWI. simavr hands over each
/// condition and byte; addresses arrive as the 8-bit address byte.
pub struct MpuOnTwi(pub Rc<RefCell<Mpu9150Model>>);

impl TwiSlave for MpuOnTwi {
    fn recv(&mut self, packet: TwiPacket) -> Option<TwiPacket> {
        let address = packet.addr >> 1;
        let mut chip = self.0.borrow_mut();
        if !chip.acknowledges(address) {
            return None; // no acknowledge: the master sees a NACK
        }
        if packet.is_start() {
            chip.start(address, packet.addr & 1 == 1);
            return Some(packet.respond_ack());
        }
        if packet.is_stop() {
            return None;
        }
        if packet.is_write() {
            chip.write(address, packet.data);
            return Some(packet.respond_ack());
        }
        if packet.is_read() {
            return Some(packet.respond_data(chip.read(address)));
        }
        None
    }
}

/// An avr-tester component: the nRF24L01+ on SPI0 with CSN on PB2 and CE
/// on PB1.
///
/// simavr's SPI answers each byte the AVR clocks out with the next byte
/// queued, so the model's answer for byte `k + 1` is queued as soon as
/// byte `k` is seen (the model's [`Nrf24Model::clock`] gives exactly that),
/// and STATUS is queued when CSN falls. A transaction's last answer stays
/// queued and becomes the next transaction's first byte, which no driver
/// reads (it is STATUS, which the drivers read with a register command).
pub async fn nrf24_on_spi(chip: Rc<RefCell<Nrf24Model>>) {
    let avr = avr_rt();
    let mut selected = false;
    let mut queued = 0usize;
    let mut ce = false;
    loop {
        let mut spi = avr.spi0();
        while let Some(byte) = spi.try_read_byte() {
            queued = queued.saturating_sub(1);
            if selected {
                let answer = chip.borrow_mut().clock(byte);
                spi.write_byte(answer);
                queued += 1;
            }
        }
        let csn_low = avr.pins().pb2().is_low();
        if csn_low && !selected {
            selected = true;
            let status = chip.borrow_mut().select();
            if queued == 0 {
                spi.write_byte(status);
                queued = 1;
            }
        } else if !csn_low && selected {
            selected = false;
            chip.borrow_mut().deselect();
        }
        let ce_now = avr.pins().pb1().is_high();
        if ce_now != ce {
            ce = ce_now;
            chip.borrow_mut().set_ce(ce);
        }
        avr.run().await;
    }
}

/// One simulated board with the chips around it.
pub struct Board {
    pub avr: AvrTester,
    pub radio: Rc<RefCell<Nrf24Model>>,
    pub imu: Rc<RefCell<Mpu9150Model>>,
    /// Simulated time run so far, ms.
    pub now_ms: u64,
}

impl Board {
    /// The sensor's ELF at 8 MHz, with an MPU-9150 on its TWI.
    pub fn sensor() -> Self {
        let avr = AvrTester::atmega328p()
            .with_clock(SENSOR_CLOCK_HZ)
            .load(elf("sensor"));
        let mut board = Self::around(avr);
        let imu = board.imu.clone();
        board.avr.twi0().attach_slave(MpuOnTwi(imu));
        board
    }

    /// The dongle's ELF at 16 MHz; `v1_jumper` ties PD7 to ground first.
    pub fn dongle(v1_jumper: bool) -> Self {
        let avr = AvrTester::atmega328p()
            .with_clock(DONGLE_CLOCK_HZ)
            .load(elf("dongle"));
        let mut board = Self::around(avr);
        if v1_jumper {
            // A wire to ground: driven low on every step, whatever the
            // firmware does to its pull-up.
            board.avr.components().add(async {
                loop {
                    avr_rt().pins().pd7().set_low();
                    avr_rt().run().await;
                }
            });
        }
        board
    }

    fn around(mut avr: AvrTester) -> Self {
        let radio = Rc::new(RefCell::new(Nrf24Model::default()));
        avr.components().add(nrf24_on_spi(radio.clone()));
        Self {
            avr,
            radio,
            imu: Rc::new(RefCell::new(Mpu9150Model::default())),
            now_ms: 0,
        }
    }

    pub fn run_ms(&mut self, ms: u64) {
        self.avr.run_for_ms(ms);
        self.now_ms += ms;
    }

    /// Everything the UART sent since the last call.
    pub fn serial_text(&mut self) -> String {
        self.avr.uart0().read::<String>()
    }
}
