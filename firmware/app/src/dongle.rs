//! The dongle: every payload the radio hands over is checked (magic, id,
//! CRC) and printed as one line; the counters go out once a second as the
//! protocol's report line.
//!
//! Two line formats: v2 (the default: sequence, battery, flags and the
//! CRC, which the host checks again after the USB hop) and the thesis's v1,
//! for the original terminal software. In v1 mode no report line is
//! printed, because v1-only software would count it as noise.

use core::fmt::Write;
use embedded_hal::delay::DelayNs;
use embedded_hal::digital::OutputPin;
use embedded_hal::spi::SpiDevice;
use jointlab_protocol::line::{format_v1, format_v2};
use jointlab_protocol::packet::{Packet, SensorId};
use jointlab_protocol::radio::RadioPacket;
use jointlab_protocol::report::DongleReport;
use nrf24::{Nrf24, RadioConfig, MAX_PAYLOAD};

/// Which line the dongle prints.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LineFormat {
    /// `SS,T,AX..MZ`: what the thesis's dongle printed.
    V1,
    /// `v2,SS,SEQ,T,AX..MZ,BAT,FLAGS,CRC`.
    V2,
}

/// How many sensors' sequence numbers are followed at once (a kit has
/// two; the table makes room for four kits).
pub const TRACKED_SENSORS: usize = 8;

/// The expected next sequence number of each sensor heard.
#[derive(Clone, Copy, Debug, Default)]
struct Sequences {
    slots: [Option<(SensorId, u16)>; TRACKED_SENSORS],
    /// Where the next unknown sensor goes when the table is full.
    evict: usize,
}

impl Sequences {
    /// Notes `sequence` from `id`; returns how many packets were skipped
    /// before it. An older or repeated number (a late duplicate) skips none.
    fn arrived(&mut self, id: SensorId, sequence: u16) -> u32 {
        let next = sequence.wrapping_add(1);
        if let Some(slot) = self
            .slots
            .iter_mut()
            .flatten()
            .find(|(known, _)| *known == id)
        {
            let gap = sequence.wrapping_sub(slot.1);
            if gap >= 0x8000 {
                return 0;
            }
            slot.1 = next;
            return u32::from(gap);
        }
        let free = self.slots.iter().position(Option::is_none);
        let at = free.unwrap_or_else(|| {
            let at = self.evict;
            self.evict = (self.evict + 1) % TRACKED_SENSORS;
            at
        });
        self.slots[at] = Some((id, next));
        0
    }
}

/// What one poll did.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Polled {
    /// Nothing waiting.
    Idle,
    /// A good packet, printed.
    Packet(Packet),
    /// A payload that failed its checks, counted.
    Corrupted,
    /// The radio failed and was set up again.
    RadioRestarted,
}

pub struct Dongle<SPI, CE> {
    radio: Nrf24<SPI, CE>,
    config: RadioConfig,
    format: LineFormat,
    counters: DongleReport,
    sequences: Sequences,
}

impl<SPI: SpiDevice, CE: OutputPin> Dongle<SPI, CE> {
    pub fn new(spi: SPI, ce: CE, config: RadioConfig, format: LineFormat) -> Self {
        Self {
            radio: Nrf24::new(spi, ce),
            config,
            format,
            counters: DongleReport::default(),
            sequences: Sequences::default(),
        }
    }

    /// Configures the radio and starts listening; `false` if the chip failed.
    pub fn start(&mut self, delay: &mut impl DelayNs) -> bool {
        self.radio.configure(&self.config, delay).is_ok() && self.radio.start_listening().is_ok()
    }

    pub fn counters(&self) -> DongleReport {
        self.counters
    }

    /// Takes at most one payload from the radio and prints its line to `out`.
    pub fn poll(&mut self, out: &mut impl Write, delay: &mut impl DelayNs) -> Polled {
        let mut payload = [0u8; MAX_PAYLOAD];
        let len = match self.radio.receive(&mut payload) {
            Ok(None) => return Polled::Idle,
            Ok(Some(len)) => len,
            Err(_) => {
                self.start(delay);
                return Polled::RadioRestarted;
            }
        };
        match RadioPacket::decode(&payload[..len]) {
            Ok(packet) => {
                self.counters.received = self.counters.received.wrapping_add(1);
                if let Some(status) = packet.status {
                    let skipped = self.sequences.arrived(packet.id, status.sequence);
                    self.counters.dropped = self.counters.dropped.wrapping_add(skipped);
                }
                let _ = match self.format {
                    LineFormat::V1 => format_v1(&packet, out),
                    LineFormat::V2 => format_v2(&packet, out),
                };
                let _ = out.write_str("\r\n");
                Polled::Packet(packet)
            }
            Err(_) => {
                self.counters.corrupted = self.counters.corrupted.wrapping_add(1);
                Polled::Corrupted
            }
        }
    }

    /// Prints the counter line (v2 mode only).
    pub fn report(&self, out: &mut impl Write) {
        if self.format == LineFormat::V2 {
            let _ = self.counters.format(out);
            let _ = out.write_str("\r\n");
        }
    }
}
