//! Property tests: round trips, and chunk-split invariance of the decoder.
#![cfg(not(target_arch = "wasm32"))]

use jointlab_protocol::radio::RadioPacket;
use jointlab_protocol::recording::{Metadata, Recording, Row};
use jointlab_protocol::{
    format_v1, format_v2, parse_line, Decoded, LineDecoder, Packet, SensorId, Status,
};
use proptest::prelude::*;

fn sensor_id() -> impl Strategy<Value = SensorId> {
    (0u8..=99).prop_map(|n| SensorId::from_number(n).unwrap())
}

fn status() -> impl Strategy<Value = Status> {
    (any::<u16>(), proptest::option::of(0u8..=100), any::<u8>()).prop_map(
        |(sequence, battery_percent, flags)| Status {
            sequence,
            battery_percent,
            flags,
        },
    )
}

fn packet(with_status: bool) -> impl Strategy<Value = Packet> {
    (
        sensor_id(),
        any::<i16>(),
        any::<[i16; 3]>(),
        any::<[i16; 3]>(),
        any::<[i16; 3]>(),
        status(),
    )
        .prop_map(move |(id, timestamp_ms, accel, gyro, mag, status)| Packet {
            id,
            timestamp_ms,
            accel,
            gyro,
            mag,
            status: with_status.then_some(status),
        })
}

/// A stream of valid v1 and v2 lines mixed with arbitrary garbage.
fn stream() -> impl Strategy<Value = Vec<u8>> {
    let piece = prop_oneof![
        4 => packet(false).prop_map(|p| { let mut s = String::new(); format_v1(&p, &mut s).unwrap(); s.push_str("\r\n"); s.into_bytes() }),
        2 => packet(true).prop_map(|p| { let mut s = String::new(); format_v2(&p, &mut s).unwrap(); s.push('\n'); s.into_bytes() }),
        1 => proptest::collection::vec(any::<u8>(), 0..300),
    ];
    proptest::collection::vec(piece, 0..40).prop_map(|pieces| pieces.concat())
}

fn decode_in_chunks(bytes: &[u8], cuts: &[usize]) -> Vec<Decoded> {
    let mut decoder = LineDecoder::new();
    let mut out = Vec::new();
    let mut start = 0;
    let mut cuts: Vec<usize> = cuts.iter().map(|&c| c % (bytes.len() + 1)).collect();
    cuts.sort_unstable();
    for cut in cuts {
        decoder.feed(&bytes[start..cut], |d| out.push(d));
        start = cut;
    }
    decoder.feed(&bytes[start..], |d| out.push(d));
    decoder.finish(|d| out.push(d));
    out
}

proptest! {
    #[test]
    fn any_split_of_the_same_bytes_gives_the_same_lines(bytes in stream(), cuts in proptest::collection::vec(any::<usize>(), 0..30)) {
        let whole = decode_in_chunks(&bytes, &[]);
        let split = decode_in_chunks(&bytes, &cuts);
        prop_assert_eq!(whole, split);
    }

    #[test]
    fn valid_lines_all_come_out(packets in proptest::collection::vec(packet(false), 1..50)) {
        let mut text = String::new();
        for p in &packets {
            format_v1(p, &mut text).unwrap();
            text.push('\n');
        }
        let decoded: Vec<Packet> = decode_in_chunks(text.as_bytes(), &[7, 100, 1000])
            .into_iter()
            .filter_map(|d| match d { Decoded::Packet(p) => Some(p), Decoded::Malformed(_) | Decoded::Report(_) => None })
            .collect();
        prop_assert_eq!(decoded, packets);
    }

    #[test]
    fn v1_and_v2_lines_round_trip(p1 in packet(false), p2 in packet(true)) {
        let mut v1 = String::new();
        format_v1(&p1, &mut v1).unwrap();
        prop_assert_eq!(parse_line(v1.as_bytes()), Ok(p1));
        let mut v2 = String::new();
        format_v2(&p2, &mut v2).unwrap();
        prop_assert_eq!(parse_line(v2.as_bytes()), Ok(p2));
    }

    #[test]
    fn radio_packets_round_trip(p in packet(true)) {
        let radio = RadioPacket::from_packet(&p).unwrap();
        prop_assert_eq!(RadioPacket::decode(radio.as_bytes()), Ok(p));
    }

    #[test]
    fn recordings_round_trip_exactly(
        packets in proptest::collection::vec(packet(false), 0..40),
        hosts in proptest::collection::vec(proptest::option::of(prop_oneof![-1e9f64..1e9, any::<f64>().prop_filter("finite", |v| v.is_finite())]), 40),
        extra in proptest::collection::vec(("[a-z_]{1,12}", "[ -~]{0,20}"), 0..4),
    ) {
        let mut metadata = Metadata::default();
        for (key, value) in extra {
            if !matches!(key.as_str(), "acc_lsb_per_g" | "gyro_lsb_per_dps" | "mag_ut_per_lsb" | "hand" | "forearm") {
                metadata.set(&key, value.trim());
            }
        }
        metadata.set("hand", "11");
        let rows: Vec<Row> = packets.into_iter().zip(hosts).map(|(packet, host_ms)| Row { host_ms, packet }).collect();
        let recording = Recording { metadata, rows, has_header: true, ..Recording::default() };
        let text = recording.to_csv();
        let read = Recording::parse(text.as_bytes()).unwrap();
        prop_assert_eq!(&read.rows, &recording.rows);
        prop_assert_eq!(&read.metadata, &recording.metadata);
        prop_assert_eq!(read.to_csv(), text);
    }

    #[test]
    fn the_recording_reader_never_panics(bytes in proptest::collection::vec(any::<u8>(), 0..2000)) {
        let _ = Recording::parse(&bytes);
    }
}
