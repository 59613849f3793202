//! One dongle line, without its line ending, parsed into a [`Packet`].
//!
//! - **v1** (the thesis's receiver): `SS,T,AX,AY,AZ,GX,GY,GZ,MX,MY,MZ`,
//!   11 fields, all signed 16-bit decimals but the two-digit id.
//! - **v2** (the project's firmware): `v2,SS,SEQ,T,AX,AY,AZ,GX,GY,GZ,MX,MY,MZ,BAT,FLAGS,CRC`,
//!   16 fields. `SEQ` is 0..=65535, `BAT` a percentage 0..=100 or 255 for
//!   unknown, `FLAGS` 0..=255 ([`Status`] bits), `CRC` four hex digits: the
//!   CRC-16 of the binary radio packet these fields encode ([`crate::radio`]),
//!   so a line damaged anywhere between the sensor and the host is caught.
//!
//! Numbers are plain decimals: an optional `-`, then 1 to 6 digits. `-0` is
//! zero; a leading `+`, spaces, or a decimal point are not numbers.

use crate::malformed::Malformed;
use crate::packet::{Packet, SensorId, Status};
use crate::radio::RadioPacket;

/// The v1 field count.
pub const V1_FIELDS: usize = 11;
/// The v2 field count, the `v2` tag included.
pub const V2_FIELDS: usize = 16;
pub use crate::packet::BATTERY_UNKNOWN;

/// Parses one line (no `\n`; a single trailing `\r` is allowed).
pub fn parse_line(line: &[u8]) -> Result<Packet, Malformed> {
    let line = line.strip_suffix(b"\r").unwrap_or(line);
    if let Some(packet) = fast_v1(line) {
        return Ok(packet);
    }
    classify(line)
}

/// One pass over a well-formed v1 line (the common case on the wire);
/// `None` for anything else, which [`classify`] then parses field by field
/// to name the reason.
fn fast_v1(line: &[u8]) -> Option<Packet> {
    let (id, rest) = match line {
        [b @ b'0'..=b'9', s @ b'0'..=b'9', b',', rest @ ..] => (
            SensorId {
                batch: b - b'0',
                sensor: s - b'0',
            },
            rest,
        ),
        _ => return None,
    };
    let mut values = [0i16; V1_FIELDS - 1];
    let mut bytes = rest.iter();
    for (index, slot) in values.iter_mut().enumerate() {
        let mut negative = false;
        let mut magnitude: i32 = 0;
        let mut digits = 0;
        loop {
            match bytes.next() {
                Some(&d @ b'0'..=b'9') if digits < 6 => {
                    magnitude = magnitude * 10 + i32::from(d - b'0');
                    digits += 1;
                }
                Some(b'-') if digits == 0 && !negative => negative = true,
                Some(b',') if digits > 0 && index < V1_FIELDS - 2 => break,
                None if digits > 0 && index == V1_FIELDS - 2 => break,
                _ => return None,
            }
        }
        let value = if negative { -magnitude } else { magnitude };
        *slot = i16::try_from(value).ok()?;
    }
    Some(Packet::from_fields(id, values, None))
}

/// Printable ASCII only (space to `~`): no binary noise, NUL or control bytes.
fn is_printable(bytes: &[u8]) -> bool {
    bytes.iter().all(|b| (0x20..0x7f).contains(b))
}

/// The general parser: v2 lines, and the exact reason a line is malformed.
fn classify(line: &[u8]) -> Result<Packet, Malformed> {
    if !is_printable(line) {
        return Err(Malformed::NonAscii);
    }
    let mut fields: [&[u8]; V2_FIELDS] = [&[]; V2_FIELDS];
    let mut count = 0;
    for field in line.split(|&b| b == b',') {
        if count == V2_FIELDS {
            return Err(Malformed::FieldCount);
        }
        fields[count] = field;
        count += 1;
    }
    match (count, fields[0]) {
        (V1_FIELDS, _) => parse_v1(&fields[..V1_FIELDS]),
        (V2_FIELDS, b"v2") => parse_v2(&fields),
        _ => Err(Malformed::FieldCount),
    }
}

/// The packet from the 11 v1 fields, already split (the Recording CSV reader
/// splits its rows with a CSV parser and hands the v1 part here).
pub fn parse_v1_fields(fields: &[&[u8]]) -> Result<Packet, Malformed> {
    if fields.len() != V1_FIELDS {
        return Err(Malformed::FieldCount);
    }
    if !fields.iter().all(|f| is_printable(f)) {
        return Err(Malformed::NonAscii);
    }
    parse_v1(fields)
}

fn parse_v1(fields: &[&[u8]]) -> Result<Packet, Malformed> {
    let id = SensorId::parse(fields[0]).ok_or(Malformed::BadId)?;
    Ok(Packet::from_fields(
        id,
        parse_i16_fields(&fields[1..])?,
        None,
    ))
}

fn parse_v2(fields: &[&[u8]; V2_FIELDS]) -> Result<Packet, Malformed> {
    let id = SensorId::parse(fields[1]).ok_or(Malformed::BadId)?;
    let sequence = parse_unsigned(fields[2], u64::from(u16::MAX))? as u16;
    let values = parse_i16_fields(&fields[3..13])?;
    let battery = parse_unsigned(fields[13], 255)? as u8;
    let flags = parse_unsigned(fields[14], 255)? as u8;
    let crc = parse_hex16(fields[15]).ok_or(Malformed::NotANumber)?;
    let battery_percent = match battery {
        0..=100 => Some(battery),
        BATTERY_UNKNOWN => None,
        _ => return Err(Malformed::OutOfRange),
    };
    let status = Status {
        sequence,
        battery_percent,
        flags,
    };
    let packet = Packet::from_fields(id, values, Some(status));
    let expected = RadioPacket::from_packet(&packet)
        .ok_or(Malformed::OutOfRange)?
        .crc();
    if crc != expected {
        return Err(Malformed::BadChecksum);
    }
    Ok(packet)
}

fn parse_i16_fields<const N: usize>(fields: &[&[u8]]) -> Result<[i16; N], Malformed> {
    let mut out = [0i16; N];
    for (slot, field) in out.iter_mut().zip(fields) {
        *slot = parse_i16(field)?;
    }
    Ok(out)
}

/// An optional `-` then 1 to 6 ASCII digits, within `i16`.
pub fn parse_i16(field: &[u8]) -> Result<i16, Malformed> {
    let (negative, digits) = match field {
        [b'-', rest @ ..] => (true, rest),
        _ => (false, field),
    };
    let magnitude = parse_digits(digits)?;
    let value = if negative {
        -(magnitude as i64)
    } else {
        magnitude as i64
    };
    i16::try_from(value).map_err(|_| Malformed::OutOfRange)
}

fn parse_unsigned(field: &[u8], max: u64) -> Result<u64, Malformed> {
    let value = parse_digits(field)?;
    if value > max {
        return Err(Malformed::OutOfRange);
    }
    Ok(value)
}

/// 1 to 6 digits; more digits are out of range for every field here.
fn parse_digits(digits: &[u8]) -> Result<u64, Malformed> {
    if digits.is_empty() || !digits.iter().all(u8::is_ascii_digit) {
        return Err(Malformed::NotANumber);
    }
    if digits.len() > 6 {
        return Err(Malformed::OutOfRange);
    }
    Ok(digits
        .iter()
        .fold(0u64, |acc, &d| acc * 10 + u64::from(d - b'0')))
}

fn parse_hex16(field: &[u8]) -> Option<u16> {
    if field.len() != 4 {
        return None;
    }
    field.iter().try_fold(0u16, |acc, &b| {
        let nibble = (b as char).to_digit(16)? as u16;
        Some(acc << 4 | nibble)
    })
}

/// Formats a packet as the v1 line (no line ending): the thesis's format.
pub fn format_v1(packet: &Packet, out: &mut impl core::fmt::Write) -> core::fmt::Result {
    let [ax, ay, az] = packet.accel;
    let [gx, gy, gz] = packet.gyro;
    let [mx, my, mz] = packet.mag;
    write!(
        out,
        "{},{},{ax},{ay},{az},{gx},{gy},{gz},{mx},{my},{mz}",
        packet.id, packet.timestamp_ms
    )
}

/// Formats a packet as the v2 line (no line ending). A packet without
/// [`Status`] is written with sequence 0, battery unknown and no flags.
pub fn format_v2(packet: &Packet, out: &mut impl core::fmt::Write) -> core::fmt::Result {
    let status = packet.status.unwrap_or_default();
    let radio = RadioPacket::from_packet(&Packet {
        status: Some(status),
        ..*packet
    })
    .ok_or(core::fmt::Error)?;
    let [ax, ay, az] = packet.accel;
    let [gx, gy, gz] = packet.gyro;
    let [mx, my, mz] = packet.mag;
    write!(
        out,
        "v2,{},{},{},{ax},{ay},{az},{gx},{gy},{gz},{mx},{my},{mz},{},{},{:04X}",
        packet.id,
        status.sequence,
        packet.timestamp_ms,
        status.battery_percent.unwrap_or(BATTERY_UNKNOWN),
        status.flags,
        radio.crc()
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use alloc::string::String;

    fn v1(text: &str) -> Result<Packet, Malformed> {
        parse_line(text.as_bytes())
    }

    #[test]
    fn reads_the_contract_example() {
        let p = v1("11,21283,68,213,16283,-103,-120,42,123,-28,194").unwrap();
        assert_eq!(p.id, SensorId::from_number(11).unwrap());
        assert_eq!(p.timestamp_ms, 21283);
        assert_eq!(p.accel, [68, 213, 16283]);
        assert_eq!(p.gyro, [-103, -120, 42]);
        assert_eq!(p.mag, [123, -28, 194]);
        assert_eq!(p.status, None);
    }

    #[test]
    fn accepts_crlf_and_the_i16_extremes() {
        let p = v1("12,-32768,32767,-32768,0,0,0,0,0,0,-0\r").unwrap();
        assert_eq!(p.timestamp_ms, i16::MIN);
        assert_eq!(p.accel[0], i16::MAX);
        assert_eq!(p.mag[2], 0);
    }

    #[test]
    fn rejects_each_kind_of_damage_with_its_reason() {
        use Malformed::*;
        let cases = [
            ("11,1,2,3,4,5,6,7,8,9", FieldCount),
            ("11,1,2,3,4,5,6,7,8,9,10,11", FieldCount),
            ("", FieldCount),
            ("11,1,2,3,4,5,6,7,8,9,", NotANumber),
            ("11,1,2,3,4,5,6,7,8,9,+1", NotANumber),
            ("11,1,2,3,4,5,6,7,8,9,1.5", NotANumber),
            ("11,1,2,3,4,5,6,7,8,9, 1", NotANumber),
            ("11,1,2,3,4,5,6,7,8,9,-", NotANumber),
            ("11,99999,2,3,4,5,6,7,8,9,10", OutOfRange),
            ("11,32768,2,3,4,5,6,7,8,9,10", OutOfRange),
            ("11,-32769,2,3,4,5,6,7,8,9,10", OutOfRange),
            ("11,1,2,3,4,5,6,7,8,9,10000000000000000000000", OutOfRange),
            ("1,1,2,3,4,5,6,7,8,9,10", BadId),
            ("a1,1,2,3,4,5,6,7,8,9,10", BadId),
            ("11,1,2,3,4,5,6,7,8,9,1\0", NonAscii),
            ("11,1,2,3,4,5,6,7,8,9,1\u{e9}", NonAscii),
        ];
        for (text, reason) in cases {
            assert_eq!(v1(text), Err(reason), "{text:?}");
        }
    }

    #[test]
    fn v2_round_trips_and_its_crc_catches_damage() {
        let packet = Packet {
            id: SensorId::from_number(21).unwrap(),
            timestamp_ms: -1234,
            accel: [1, -2, 16384],
            gyro: [4, 5, -6],
            mag: [7, 8, 9],
            status: Some(Status {
                sequence: 65535,
                battery_percent: Some(87),
                flags: Status::GYRO_SATURATED,
            }),
        };
        let mut text = String::new();
        format_v2(&packet, &mut text).unwrap();
        assert!(text.starts_with("v2,21,65535,-1234,"), "{text}");
        assert_eq!(parse_line(text.as_bytes()), Ok(packet));

        // One digit changed in a value: the CRC no longer matches.
        let damaged = text.replacen(",16384,", ",16385,", 1);
        assert_eq!(parse_line(damaged.as_bytes()), Err(Malformed::BadChecksum));
        let bad_battery = text.replacen(",87,", ",101,", 1);
        assert_eq!(
            parse_line(bad_battery.as_bytes()),
            Err(Malformed::OutOfRange)
        );
    }

    #[test]
    fn v2_unknown_battery_is_255() {
        let packet = Packet {
            status: Some(Status::default()),
            ..v1("11,0,0,0,0,0,0,0,0,0,0").unwrap()
        };
        let mut text = String::new();
        format_v2(&packet, &mut text).unwrap();
        assert!(text.contains(",255,0,"), "{text}");
        assert_eq!(
            parse_line(text.as_bytes())
                .unwrap()
                .status
                .unwrap()
                .battery_percent,
            None
        );
    }

    #[cfg(not(target_arch = "wasm32"))]
    proptest::proptest! {
        /// The one-pass fast path accepts exactly what the general parser
        /// accepts, with the same result.
        #[test]
        fn fast_path_agrees_with_the_general_parser(line in "[0-9]{2}(,-?[0-9]{1,6}){10}|[0-9,-]{0,70}") {
            if let Some(fast) = fast_v1(line.as_bytes()) {
                proptest::prop_assert_eq!(classify(line.as_bytes()), Ok(fast));
            } else {
                proptest::prop_assert!(classify(line.as_bytes()).is_err(), "{}", line);
            }
        }
    }

    #[test]
    fn v1_formatting_is_the_inverse_of_parsing() {
        let text = "11,21283,68,213,16283,-103,-120,42,123,-28,194";
        let mut out = String::new();
        format_v1(&v1(text).unwrap(), &mut out).unwrap();
        assert_eq!(out, text);
    }
}
