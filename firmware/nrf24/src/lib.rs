//! # nrf24
//!
//! A driver for the Nordic nRF24L01+ as the sensors and the dongle use it:
//! one pipe, fixed-length payloads (the protocol crate's 28-byte v2 radio
//! packet), 2 Mbps, auto-acknowledge with retries. Generic over
//! embedded-hal 1.0's [`SpiDevice`] (which owns chip select), an
//! [`OutputPin`] for CE and [`DelayNs`]; `no_std`, no allocation.
#![no_std]

use embedded_hal::delay::DelayNs;
use embedded_hal::digital::OutputPin;
use embedded_hal::spi::SpiDevice;

mod cmd {
    pub const R_REGISTER: u8 = 0x00;
    pub const W_REGISTER: u8 = 0x20;
    pub const R_RX_PAYLOAD: u8 = 0x61;
    pub const W_TX_PAYLOAD: u8 = 0xA0;
    pub const FLUSH_TX: u8 = 0xE1;
    pub const FLUSH_RX: u8 = 0xE2;
}

/// Register addresses and bits (datasheet section 9).
pub mod reg {
    pub const CONFIG: u8 = 0x00;
    pub const EN_AA: u8 = 0x01;
    pub const EN_RXADDR: u8 = 0x02;
    pub const SETUP_AW: u8 = 0x03;
    pub const SETUP_RETR: u8 = 0x04;
    pub const RF_CH: u8 = 0x05;
    pub const RF_SETUP: u8 = 0x06;
    pub const STATUS: u8 = 0x07;
    pub const RX_ADDR_P0: u8 = 0x0A;
    pub const TX_ADDR: u8 = 0x10;
    pub const RX_PW_P0: u8 = 0x11;
    pub const FIFO_STATUS: u8 = 0x17;

    pub const CONFIG_EN_CRC: u8 = 1 << 3;
    pub const CONFIG_CRCO: u8 = 1 << 2;
    pub const CONFIG_PWR_UP: u8 = 1 << 1;
    pub const CONFIG_PRIM_RX: u8 = 1 << 0;
    pub const STATUS_RX_DR: u8 = 1 << 6;
    pub const STATUS_TX_DS: u8 = 1 << 5;
    pub const STATUS_MAX_RT: u8 = 1 << 4;
    pub const FIFO_RX_EMPTY: u8 = 1 << 0;
    pub const RF_DR_HIGH_2MBPS: u8 = 1 << 3;
    pub const RF_PWR_0DBM: u8 = 0b11 << 1;
}

/// The largest payload the chip carries.
pub const MAX_PAYLOAD: usize = 32;

/// Radio settings shared by a kit's sensors and dongle.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct RadioConfig {
    /// 2400 + channel MHz, 0..=125.
    pub channel: u8,
    /// The 5-byte pipe address (least significant byte first on the wire).
    pub address: [u8; 5],
    /// Fixed payload length, 1..=32.
    pub payload_len: u8,
    /// Retransmit delay in 250 µs steps minus one (0..=15) and count (0..=15).
    pub retry_delay: u8,
    pub retry_count: u8,
}

impl Default for RadioConfig {
    fn default() -> Self {
        Self {
            channel: 76,
            address: *b"JLab1",
            payload_len: 28,
            retry_delay: 1,
            retry_count: 3,
        }
    }
}

/// What went wrong.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Error<S, P> {
    Spi(S),
    Pin(P),
    /// The receiver never acknowledged, after every retry; the TX FIFO was flushed.
    NoAck,
    /// The chip did not report the end of a transmission in time (not powered? not wired?).
    Timeout,
    /// A setting out of range.
    InvalidConfig,
}

/// The driver.
pub struct Nrf24<SPI, CE> {
    spi: SPI,
    ce: CE,
    payload_len: u8,
}

impl<SPI: SpiDevice, CE: OutputPin> Nrf24<SPI, CE> {
    pub fn new(spi: SPI, ce: CE) -> Self {
        Self {
            spi,
            ce,
            payload_len: 28,
        }
    }

    /// Configures channel, rate, power, address, payload length and
    /// retries, powers up, and flushes both FIFOs. Leaves CE low (standby).
    pub fn configure(
        &mut self,
        config: &RadioConfig,
        delay: &mut impl DelayNs,
    ) -> Result<(), Error<SPI::Error, CE::Error>> {
        if config.channel > 125
            || config.payload_len == 0
            || usize::from(config.payload_len) > MAX_PAYLOAD
            || config.retry_delay > 15
            || config.retry_count > 15
        {
            return Err(Error::InvalidConfig);
        }
        self.ce.set_low().map_err(Error::Pin)?;
        self.payload_len = config.payload_len;
        self.write_register(reg::EN_AA, 0x01)?;
        self.write_register(reg::EN_RXADDR, 0x01)?;
        self.write_register(reg::SETUP_AW, 0b11)?; // 5-byte addresses
        self.write_register(
            reg::SETUP_RETR,
            config.retry_delay << 4 | config.retry_count,
        )?;
        self.write_register(reg::RF_CH, config.channel)?;
        self.write_register(reg::RF_SETUP, reg::RF_DR_HIGH_2MBPS | reg::RF_PWR_0DBM)?;
        self.write_address(reg::RX_ADDR_P0, &config.address)?;
        self.write_address(reg::TX_ADDR, &config.address)?;
        self.write_register(reg::RX_PW_P0, config.payload_len)?;
        self.write_register(
            reg::CONFIG,
            reg::CONFIG_EN_CRC | reg::CONFIG_CRCO | reg::CONFIG_PWR_UP,
        )?;
        delay.delay_us(1500); // power-down to standby: 1.5 ms
        self.command(cmd::FLUSH_TX)?;
        self.command(cmd::FLUSH_RX)?;
        self.clear_interrupts()?;
        Ok(())
    }

    /// Sends one payload and waits for its acknowledgement.
    pub fn send(
        &mut self,
        payload: &[u8],
        delay: &mut impl DelayNs,
    ) -> Result<(), Error<SPI::Error, CE::Error>> {
        if payload.len() != usize::from(self.payload_len) {
            return Err(Error::InvalidConfig);
        }
        self.write_register(
            reg::CONFIG,
            reg::CONFIG_EN_CRC | reg::CONFIG_CRCO | reg::CONFIG_PWR_UP,
        )?;
        let mut frame = [0u8; MAX_PAYLOAD + 1];
        frame[0] = cmd::W_TX_PAYLOAD;
        frame[1..=payload.len()].copy_from_slice(payload);
        self.spi
            .write(&frame[..=payload.len()])
            .map_err(Error::Spi)?;
        // A CE pulse of at least 10 µs starts the transmission.
        self.ce.set_high().map_err(Error::Pin)?;
        delay.delay_us(15);
        self.ce.set_low().map_err(Error::Pin)?;
        // 2 Mbps, 28 bytes and up to 3 retries take well under 2 ms.
        for _ in 0..40 {
            let status = self.status()?;
            if status & reg::STATUS_TX_DS != 0 {
                self.write_register(reg::STATUS, reg::STATUS_TX_DS)?;
                return Ok(());
            }
            if status & reg::STATUS_MAX_RT != 0 {
                self.write_register(reg::STATUS, reg::STATUS_MAX_RT)?;
                self.command(cmd::FLUSH_TX)?;
                return Err(Error::NoAck);
            }
            delay.delay_us(50);
        }
        self.command(cmd::FLUSH_TX)?;
        Err(Error::Timeout)
    }

    /// Switches to receiving (the dongle): PRIM_RX, then CE high.
    pub fn start_listening(&mut self) -> Result<(), Error<SPI::Error, CE::Error>> {
        self.write_register(
            reg::CONFIG,
            reg::CONFIG_EN_CRC | reg::CONFIG_CRCO | reg::CONFIG_PWR_UP | reg::CONFIG_PRIM_RX,
        )?;
        self.clear_interrupts()?;
        self.ce.set_high().map_err(Error::Pin)
    }

    /// The next received payload, if the RX FIFO holds one.
    pub fn receive(
        &mut self,
        buffer: &mut [u8; MAX_PAYLOAD],
    ) -> Result<Option<usize>, Error<SPI::Error, CE::Error>> {
        if self.read_register(reg::FIFO_STATUS)? & reg::FIFO_RX_EMPTY != 0 {
            return Ok(None);
        }
        let len = usize::from(self.payload_len);
        let mut frame = [0u8; MAX_PAYLOAD + 1];
        frame[0] = cmd::R_RX_PAYLOAD;
        self.spi
            .transfer_in_place(&mut frame[..=len])
            .map_err(Error::Spi)?;
        buffer[..len].copy_from_slice(&frame[1..=len]);
        self.write_register(reg::STATUS, reg::STATUS_RX_DR)?;
        Ok(Some(len))
    }

    /// The STATUS register (clocked out with a NOP-like register read).
    pub fn status(&mut self) -> Result<u8, Error<SPI::Error, CE::Error>> {
        self.read_register(reg::STATUS)
    }

    pub fn read_register(&mut self, register: u8) -> Result<u8, Error<SPI::Error, CE::Error>> {
        let mut frame = [cmd::R_REGISTER | register, 0];
        self.spi.transfer_in_place(&mut frame).map_err(Error::Spi)?;
        Ok(frame[1])
    }

    fn write_register(
        &mut self,
        register: u8,
        value: u8,
    ) -> Result<(), Error<SPI::Error, CE::Error>> {
        self.spi
            .write(&[cmd::W_REGISTER | register, value])
            .map_err(Error::Spi)
    }

    fn write_address(
        &mut self,
        register: u8,
        address: &[u8; 5],
    ) -> Result<(), Error<SPI::Error, CE::Error>> {
        let mut frame = [0u8; 6];
        frame[0] = cmd::W_REGISTER | register;
        frame[1..].copy_from_slice(address);
        self.spi.write(&frame).map_err(Error::Spi)
    }

    fn command(&mut self, command: u8) -> Result<(), Error<SPI::Error, CE::Error>> {
        self.spi.write(&[command]).map_err(Error::Spi)
    }

    fn clear_interrupts(&mut self) -> Result<(), Error<SPI::Error, CE::Error>> {
        self.write_register(
            reg::STATUS,
            reg::STATUS_RX_DR | reg::STATUS_TX_DS | reg::STATUS_MAX_RT,
        )
    }
}

#[cfg(test)]
mod tests {
    extern crate std;
    use super::*;
    use embedded_hal_mock::eh1::delay::NoopDelay;
    use embedded_hal_mock::eh1::digital::{Mock as Pin, State, Transaction as PinT};
    use embedded_hal_mock::eh1::spi::{Mock as Spi, Transaction as T};
    use std::vec;
    use std::vec::Vec;

    fn write(bytes: &[u8]) -> Vec<T<u8>> {
        vec![
            T::transaction_start(),
            T::write_vec(bytes.to_vec()),
            T::transaction_end(),
        ]
    }

    fn read(register: u8, value: u8) -> Vec<T<u8>> {
        vec![
            T::transaction_start(),
            T::transfer_in_place(vec![register, 0], vec![0x0E, value]),
            T::transaction_end(),
        ]
    }

    fn configure_sequence() -> Vec<T<u8>> {
        [
            write(&[0x21, 0x01]),
            write(&[0x22, 0x01]),
            write(&[0x23, 0x03]),
            write(&[0x24, 0x13]),
            write(&[0x25, 76]),
            write(&[0x26, 0x0E]),
            write(&[0x2A, b'J', b'L', b'a', b'b', b'1']),
            write(&[0x30, b'J', b'L', b'a', b'b', b'1']),
            write(&[0x31, 28]),
            write(&[0x20, 0x0E]),
            write(&[0xE1]),
            write(&[0xE2]),
            write(&[0x27, 0x70]),
        ]
        .concat()
    }

    #[test]
    fn configure_sets_channel_rate_address_and_payload() {
        let mut spi = Spi::new(&configure_sequence());
        let mut ce = Pin::new(&[PinT::set(State::Low)]);
        Nrf24::new(&mut spi, &mut ce)
            .configure(&RadioConfig::default(), &mut NoopDelay)
            .unwrap();
        spi.done();
        ce.done();
    }

    #[test]
    fn send_pulses_ce_and_clears_tx_ds_on_acknowledge() {
        let payload = [7u8; 28];
        let mut frame = vec![0xA0];
        frame.extend_from_slice(&payload);
        let expected = [
            write(&[0x20, 0x0E]),
            write(&frame),
            read(0x07, 0x0E),
            read(0x07, 0x2E),
            write(&[0x27, 0x20]),
        ]
        .concat();
        let mut spi = Spi::new(&expected);
        let mut ce = Pin::new(&[PinT::set(State::High), PinT::set(State::Low)]);
        Nrf24::new(&mut spi, &mut ce)
            .send(&payload, &mut NoopDelay)
            .unwrap();
        spi.done();
        ce.done();
    }

    #[test]
    fn no_acknowledge_flushes_the_tx_fifo() {
        let payload = [1u8; 28];
        let mut frame = vec![0xA0];
        frame.extend_from_slice(&payload);
        let expected = [
            write(&[0x20, 0x0E]),
            write(&frame),
            read(0x07, 0x1E),
            write(&[0x27, 0x10]),
            write(&[0xE1]),
        ]
        .concat();
        let mut spi = Spi::new(&expected);
        let mut ce = Pin::new(&[PinT::set(State::High), PinT::set(State::Low)]);
        assert_eq!(
            Nrf24::new(&mut spi, &mut ce).send(&payload, &mut NoopDelay),
            Err(Error::NoAck)
        );
        spi.done();
        ce.done();
    }

    #[test]
    fn receive_reads_a_payload_when_the_fifo_has_one() {
        let mut answer = vec![0x40];
        answer.extend((0..28).map(|i| i as u8));
        let mut request = vec![0x61];
        request.extend([0u8; 28]);
        let expected = [
            read(0x17, 0x11), // RX empty
            read(0x17, 0x10), // one payload
            vec![
                T::transaction_start(),
                T::transfer_in_place(request, answer),
                T::transaction_end(),
            ],
            write(&[0x27, 0x40]),
        ]
        .concat();
        let mut spi = Spi::new(&expected);
        let mut ce = Pin::new(&[]);
        let mut radio = Nrf24::new(&mut spi, &mut ce);
        let mut buffer = [0u8; MAX_PAYLOAD];
        assert_eq!(radio.receive(&mut buffer), Ok(None));
        assert_eq!(radio.receive(&mut buffer), Ok(Some(28)));
        assert_eq!(buffer[27], 27);
        spi.done();
        ce.done();
    }

    #[test]
    fn out_of_range_settings_are_refused() {
        let mut spi = Spi::new(&[]);
        let mut ce = Pin::new(&[]);
        let config = RadioConfig {
            channel: 126,
            ..RadioConfig::default()
        };
        assert_eq!(
            Nrf24::new(&mut spi, &mut ce).configure(&config, &mut NoopDelay),
            Err(Error::InvalidConfig)
        );
        spi.done();
        ce.done();
    }
}
