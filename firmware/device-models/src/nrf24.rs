//! The nRF24L01+ on SPI, byte by byte, the way the chip sees its pins.
//!
//! A transaction is [`Nrf24Model::select`] (CSN falls; the chip shifts out
//! STATUS with the command byte), then [`Nrf24Model::clock`] per byte (the
//! answer is the byte shifted out with the *next* one), then
//! [`Nrf24Model::deselect`] (CSN rises; writes take effect). CE and the air
//! are [`Nrf24Model::set_ce`], [`Nrf24Model::air_receive`] and
//! [`Nrf24Model::sent`].

use std::collections::VecDeque;

const R_REGISTER: u8 = 0x00;
const W_REGISTER: u8 = 0x20;
const R_RX_PAYLOAD: u8 = 0x61;
const W_TX_PAYLOAD: u8 = 0xA0;
const FLUSH_TX: u8 = 0xE1;
const FLUSH_RX: u8 = 0xE2;
const NOP: u8 = 0xFF;

pub const CONFIG: u8 = 0x00;
pub const STATUS: u8 = 0x07;
pub const FIFO_STATUS: u8 = 0x17;
const RX_ADDR_P0: u8 = 0x0A;
const TX_ADDR: u8 = 0x10;
const RX_PW_P0: u8 = 0x11;

const PWR_UP: u8 = 1 << 1;
const PRIM_RX: u8 = 1 << 0;
const RX_DR: u8 = 1 << 6;
const TX_DS: u8 = 1 << 5;
const MAX_RT: u8 = 1 << 4;
const FIFO_DEPTH: usize = 3;

#[derive(Clone, Debug)]
pub struct Nrf24Model {
    registers: [u8; 0x20],
    rx_address_p0: [u8; 5],
    tx_address: [u8; 5],
    ce: bool,
    tx_fifo: VecDeque<Vec<u8>>,
    rx_fifo: VecDeque<Vec<u8>>,
    /// The transaction in progress: the bytes in so far.
    command: Vec<u8>,
    /// The bytes being shifted out of an R_RX_PAYLOAD.
    reading: VecDeque<u8>,
    selected: bool,
    /// Whether a receiver acknowledges what is sent (false: out of range).
    pub receiver_in_range: bool,
    /// False: the module is unplugged (MISO reads 0, nothing is taken).
    pub connected: bool,
    /// Every payload that went on the air, in order.
    pub sent: Vec<Vec<u8>>,
    /// Every register write, in order: (register, bytes).
    pub writes: Vec<(u8, Vec<u8>)>,
    /// Payloads that arrived with the RX FIFO full, lost as on the chip.
    pub rx_overflows: u32,
}

impl Default for Nrf24Model {
    fn default() -> Self {
        let mut registers = [0u8; 0x20];
        registers[usize::from(CONFIG)] = 0x08;
        registers[usize::from(STATUS)] = 0x0E;
        registers[usize::from(FIFO_STATUS)] = 0x11;
        Self {
            registers,
            rx_address_p0: [0xE7; 5],
            tx_address: [0xE7; 5],
            ce: false,
            tx_fifo: VecDeque::new(),
            rx_fifo: VecDeque::new(),
            command: Vec::new(),
            reading: VecDeque::new(),
            selected: false,
            receiver_in_range: true,
            connected: true,
            sent: Vec::new(),
            writes: Vec::new(),
            rx_overflows: 0,
        }
    }
}

impl Nrf24Model {
    pub fn register(&self, register: u8) -> u8 {
        match register {
            FIFO_STATUS => self.fifo_status(),
            _ => self.registers[usize::from(register & 0x1F)],
        }
    }

    pub fn tx_address(&self) -> [u8; 5] {
        self.tx_address
    }

    pub fn rx_address_p0(&self) -> [u8; 5] {
        self.rx_address_p0
    }

    fn status(&self) -> u8 {
        // RX_P_NO: pipe 0 when a payload waits, 0b111 when the FIFO is empty.
        let pipe = if self.rx_fifo.is_empty() {
            0b111 << 1
        } else {
            0
        };
        let tx_full = u8::from(self.tx_fifo.len() >= FIFO_DEPTH);
        (self.registers[usize::from(STATUS)] & 0x70) | pipe | tx_full
    }

    fn fifo_status(&self) -> u8 {
        let tx_empty = u8::from(self.tx_fifo.is_empty()) << 4;
        let tx_full = u8::from(self.tx_fifo.len() >= FIFO_DEPTH) << 5;
        let rx_full = u8::from(self.rx_fifo.len() >= FIFO_DEPTH) << 1;
        let rx_empty = u8::from(self.rx_fifo.is_empty());
        tx_full | tx_empty | rx_full | rx_empty
    }

    /// CSN falls. Returns the byte shifted out with the first byte: STATUS.
    pub fn select(&mut self) -> u8 {
        if !self.connected {
            return 0;
        }
        self.selected = true;
        self.command.clear();
        self.reading.clear();
        self.status()
    }

    /// One byte in; returns the byte the chip shifts out with the next one.
    pub fn clock(&mut self, byte: u8) -> u8 {
        if !self.connected {
            return 0;
        }
        if !self.selected {
            return 0xFF;
        }
        self.command.push(byte);
        let command = self.command[0];
        let index = self.command.len(); // of the next byte
        if index == 1 && command == R_RX_PAYLOAD {
            self.reading = self.rx_fifo.front().cloned().unwrap_or_default().into();
        }
        match command {
            c if c & 0xE0 == R_REGISTER && c != NOP => {
                let register = c & 0x1F;
                match register {
                    RX_ADDR_P0 => self.rx_address_p0.get(index - 1).copied().unwrap_or(0),
                    TX_ADDR => self.tx_address.get(index - 1).copied().unwrap_or(0),
                    _ => self.register(register),
                }
            }
            R_RX_PAYLOAD => self.reading.pop_front().unwrap_or(0),
            _ => 0,
        }
    }

    /// CSN rises: the command takes effect.
    pub fn deselect(&mut self) {
        if !self.connected {
            return;
        }
        self.selected = false;
        let bytes = core::mem::take(&mut self.command);
        let Some((&command, data)) = bytes.split_first() else {
            return;
        };
        match command {
            c if c & 0xE0 == W_REGISTER && !data.is_empty() => {
                let register = c & 0x1F;
                self.writes.push((register, data.to_vec()));
                match register {
                    RX_ADDR_P0 => self.copy_address(data, true),
                    TX_ADDR => self.copy_address(data, false),
                    // Writing 1 clears an interrupt flag.
                    STATUS => self.registers[usize::from(STATUS)] &= !(data[0] & 0x70),
                    FIFO_STATUS => {}
                    _ => self.registers[usize::from(register)] = data[0],
                }
            }
            W_TX_PAYLOAD if self.tx_fifo.len() < FIFO_DEPTH => {
                self.tx_fifo.push_back(data.to_vec());
            }
            R_RX_PAYLOAD if data.len() >= self.payload_len() => {
                self.rx_fifo.pop_front();
                if self.rx_fifo.is_empty() {
                    self.registers[usize::from(STATUS)] &= !RX_DR;
                }
            }
            FLUSH_TX => self.tx_fifo.clear(),
            FLUSH_RX => self.rx_fifo.clear(),
            _ => {}
        }
        self.transmit_if_due();
    }

    fn copy_address(&mut self, data: &[u8], rx: bool) {
        let target = if rx {
            &mut self.rx_address_p0
        } else {
            &mut self.tx_address
        };
        for (slot, byte) in target.iter_mut().zip(data) {
            *slot = *byte;
        }
    }

    fn payload_len(&self) -> usize {
        usize::from(self.registers[usize::from(RX_PW_P0)])
    }

    fn powered(&self) -> bool {
        self.registers[usize::from(CONFIG)] & PWR_UP != 0
    }

    fn primary_rx(&self) -> bool {
        self.registers[usize::from(CONFIG)] & PRIM_RX != 0
    }

    /// CE, the chip-enable pin.
    pub fn set_ce(&mut self, high: bool) {
        if !self.connected {
            return;
        }
        self.ce = high;
        self.transmit_if_due();
    }

    /// In TX mode with CE high, each payload in the TX FIFO goes on the
    /// air and is acknowledged at once (TX_DS), or, with no receiver in
    /// range, fails after the retries (MAX_RT; the payload stays queued).
    fn transmit_if_due(&mut self) {
        if !(self.ce && self.powered() && !self.primary_rx()) {
            return;
        }
        while let Some(payload) = self.tx_fifo.front() {
            if self.registers[usize::from(STATUS)] & MAX_RT != 0 {
                return; // stalled until MAX_RT is cleared
            }
            if !self.receiver_in_range {
                self.registers[usize::from(STATUS)] |= MAX_RT;
                return;
            }
            self.sent.push(payload.clone());
            self.tx_fifo.pop_front();
            self.registers[usize::from(STATUS)] |= TX_DS;
        }
    }

    /// A payload arrives from the air. Taken only while listening (PRIM_RX,
    /// powered, CE high) and addressed to pipe 0; returns whether it was.
    pub fn air_receive(&mut self, address: [u8; 5], payload: &[u8]) -> bool {
        if !(self.ce && self.powered() && self.primary_rx()) || address != self.rx_address_p0 {
            return false;
        }
        if payload.len() != self.payload_len() {
            return false;
        }
        if self.rx_fifo.len() >= FIFO_DEPTH {
            self.rx_overflows += 1;
            return false;
        }
        self.rx_fifo.push_back(payload.to_vec());
        self.registers[usize::from(STATUS)] |= RX_DR;
        true
    }

    /// Plugs the module back in: it powers up with its reset values, as a
    /// real one does.
    pub fn reconnect(&mut self) {
        let sent = core::mem::take(&mut self.sent);
        let writes = core::mem::take(&mut self.writes);
        *self = Self {
            sent,
            writes,
            ..Self::default()
        };
    }

    /// Payloads waiting in the RX FIFO.
    pub fn rx_waiting(&self) -> usize {
        self.rx_fifo.len()
    }
}
