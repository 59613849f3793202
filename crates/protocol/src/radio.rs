//! The binary v2 radio packet of the project's own firmware: 28 bytes, well
//! inside the nRF24L01+'s 32-byte payload.
//!
//! | bytes | field |
//! | --- | --- |
//! | 0 | magic [`MAGIC`] (`0xA2`: format v2) |
//! | 1 | sensor id, 0..=99 |
//! | 2..4 | sequence number, u16 little-endian, wraps |
//! | 4..6 | timestamp, ms, i16 little-endian, wraps |
//! | 6..24 | accel x y z, gyro x y z, mag x y z: nine i16 little-endian |
//! | 24 | battery percent 0..=100, 255 = unknown |
//! | 25 | flags ([`Status`] bits) |
//! | 26..28 | CRC-16/CCITT-FALSE of bytes 0..26, little-endian |
//!
//! The dongle checks the CRC and passes it on in its v2 text line, so the
//! host can check the same CRC again after the USB hop.

use crate::packet::{Packet, SensorId, Status, BATTERY_UNKNOWN};
use crc::{Crc, CRC_16_IBM_3740};

/// On the ATmega328P, constant tables live in its 2 KB of RAM, so the
/// firmware computes the CRC bit by bit; elsewhere a 512-byte table is cheap.
#[cfg(target_arch = "avr")]
type CrcTable = crc::NoTable;
#[cfg(not(target_arch = "avr"))]
type CrcTable = crc::Table<1>;

/// First byte of every v2 radio packet.
pub const MAGIC: u8 = 0xA2;
/// Encoded size in bytes.
pub const LEN: usize = 28;

/// CRC-16/CCITT-FALSE (poly 0x1021, init 0xFFFF): cheap on an 8-bit MCU.
const CRC16: Crc<u16, CrcTable> = Crc::<u16, CrcTable>::new(&CRC_16_IBM_3740);

/// Why bytes are not a v2 radio packet.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RadioError {
    WrongLength,
    BadMagic,
    BadId,
    BadChecksum,
}

/// An encoded v2 radio packet.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct RadioPacket {
    bytes: [u8; LEN],
}

impl RadioPacket {
    /// Encodes a packet; `None` if it has no [`Status`] or its battery is over 100 %.
    pub fn from_packet(packet: &Packet) -> Option<Self> {
        let status = packet.status?;
        let battery = match status.battery_percent {
            None => BATTERY_UNKNOWN,
            Some(p @ 0..=100) => p,
            Some(_) => return None,
        };
        let mut bytes = [0u8; LEN];
        bytes[0] = MAGIC;
        bytes[1] = packet.id.number();
        bytes[2..4].copy_from_slice(&status.sequence.to_le_bytes());
        bytes[4..6].copy_from_slice(&packet.timestamp_ms.to_le_bytes());
        let values = packet.accel.iter().chain(&packet.gyro).chain(&packet.mag);
        for (chunk, value) in bytes[6..24].chunks_exact_mut(2).zip(values) {
            chunk.copy_from_slice(&value.to_le_bytes());
        }
        bytes[24] = battery;
        bytes[25] = status.flags;
        let crc = CRC16.checksum(&bytes[..26]);
        bytes[26..28].copy_from_slice(&crc.to_le_bytes());
        Some(Self { bytes })
    }

    /// Checks length, magic, id and CRC, then decodes.
    pub fn decode(bytes: &[u8]) -> Result<Packet, RadioError> {
        let bytes: &[u8; LEN] = bytes.try_into().map_err(|_| RadioError::WrongLength)?;
        if bytes[0] != MAGIC {
            return Err(RadioError::BadMagic);
        }
        let crc = u16::from_le_bytes([bytes[26], bytes[27]]);
        if CRC16.checksum(&bytes[..26]) != crc {
            return Err(RadioError::BadChecksum);
        }
        let id = SensorId::from_number(bytes[1]).ok_or(RadioError::BadId)?;
        let word = |i: usize| i16::from_le_bytes([bytes[i], bytes[i + 1]]);
        // Timestamp (bytes 4..6), then the nine values: the lines' field order.
        let fields: [i16; 10] = core::array::from_fn(|k| word(4 + 2 * k));
        let status = Status {
            sequence: u16::from_le_bytes([bytes[2], bytes[3]]),
            battery_percent: (bytes[24] <= 100).then_some(bytes[24]),
            flags: bytes[25],
        };
        Ok(Packet::from_fields(id, fields, Some(status)))
    }

    pub fn as_bytes(&self) -> &[u8; LEN] {
        &self.bytes
    }

    /// The CRC carried in bytes 26..28.
    pub fn crc(&self) -> u16 {
        u16::from_le_bytes([self.bytes[26], self.bytes[27]])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Packet {
        Packet {
            id: SensorId::from_number(12).unwrap(),
            timestamp_ms: -2,
            accel: [1, 2, 3],
            gyro: [-4, -5, -6],
            mag: [i16::MIN, 0, i16::MAX],
            status: Some(Status {
                sequence: 513,
                battery_percent: None,
                flags: Status::IMU_ERROR,
            }),
        }
    }

    #[test]
    fn layout_is_as_documented() {
        let radio = RadioPacket::from_packet(&sample()).unwrap();
        let b = radio.as_bytes();
        assert_eq!(b[0], 0xA2);
        assert_eq!(b[1], 12);
        assert_eq!(&b[2..4], &[1, 2]); // 513 little-endian
        assert_eq!(&b[4..6], &[0xFE, 0xFF]); // -2
        assert_eq!(&b[6..8], &[1, 0]);
        assert_eq!(b[24], 255);
        assert_eq!(b[25], 1);
        // CRC-16/CCITT-FALSE check value of "123456789" is 0x29B1.
        assert_eq!(CRC16.checksum(b"123456789"), 0x29B1);
    }

    #[test]
    fn decode_inverts_encode_and_rejects_damage() {
        let radio = RadioPacket::from_packet(&sample()).unwrap();
        assert_eq!(RadioPacket::decode(radio.as_bytes()), Ok(sample()));
        for i in 0..LEN {
            let mut damaged = *radio.as_bytes();
            damaged[i] ^= 0x10;
            assert!(RadioPacket::decode(&damaged).is_err(), "byte {i} flipped");
        }
        assert_eq!(RadioPacket::decode(&[0; 5]), Err(RadioError::WrongLength));
    }
}
