//! The dongle's poll against a register-level nRF24L01+ model.

use app::dongle::{Dongle, LineFormat, Polled};
use device_models::fixtures::packet;
use device_models::hal::{CountingDelay, RadioCe, RadioSpi};
use device_models::nrf24::Nrf24Model;
use jointlab_protocol::radio::RadioPacket;
use jointlab_protocol::report::DongleReport;
use std::cell::RefCell;
use std::rc::Rc;

const ADDRESS: [u8; 5] = *b"JLab1";
/// Any timestamp does; a negative one checks the sign survives the radio.
const TIMESTAMP_MS: i16 = -12_345;

fn dongle(format: LineFormat) -> (Rc<RefCell<Nrf24Model>>, Dongle<RadioSpi, RadioCe>) {
    let radio = Rc::new(RefCell::new(Nrf24Model::default()));
    let mut d = Dongle::new(
        RadioSpi(radio.clone()),
        RadioCe(radio.clone()),
        nrf24::RadioConfig::default(),
        format,
    );
    assert!(d.start(&mut CountingDelay::default()));
    (radio, d)
}

fn air(radio: &Rc<RefCell<Nrf24Model>>, payload: &[u8]) {
    assert!(
        radio.borrow_mut().air_receive(ADDRESS, payload),
        "the dongle is not listening"
    );
}

#[test]
fn prints_the_v2_line_with_the_packets_crc() {
    let (radio, mut d) = dongle(LineFormat::V2);
    let radio_packet = RadioPacket::from_packet(&packet(11, 513, TIMESTAMP_MS)).unwrap();
    air(&radio, radio_packet.as_bytes());
    let mut out = String::new();
    assert_eq!(
        d.poll(&mut out, &mut CountingDelay::default()),
        Polled::Packet(packet(11, 513, TIMESTAMP_MS))
    );
    assert_eq!(
        out,
        format!(
            "v2,11,513,-12345,68,213,16283,-103,-120,42,123,-28,194,87,0,{:04X}\r\n",
            radio_packet.crc()
        )
    );
    assert_eq!(
        d.poll(&mut out, &mut CountingDelay::default()),
        Polled::Idle
    );
}

#[test]
fn prints_the_thesis_v1_line_when_so_configured() {
    let (radio, mut d) = dongle(LineFormat::V1);
    air(
        &radio,
        RadioPacket::from_packet(&packet(12, 0, TIMESTAMP_MS))
            .unwrap()
            .as_bytes(),
    );
    let mut out = String::new();
    d.poll(&mut out, &mut CountingDelay::default());
    d.report(&mut out);
    assert_eq!(out, "12,-12345,68,213,16283,-103,-120,42,123,-28,194\r\n");
}

#[test]
fn counts_corrupted_and_dropped_packets_and_reports_them() {
    let (radio, mut d) = dongle(LineFormat::V2);
    let mut out = String::new();
    let mut delay = CountingDelay::default();
    for sequence in [65_534u16, 65_535, 1, 2] {
        // 0 never arrives: one dropped across the wrap.
        air(
            &radio,
            RadioPacket::from_packet(&packet(11, sequence, TIMESTAMP_MS))
                .unwrap()
                .as_bytes(),
        );
        d.poll(&mut out, &mut delay);
    }
    let mut damaged = *RadioPacket::from_packet(&packet(12, 7, TIMESTAMP_MS))
        .unwrap()
        .as_bytes();
    damaged[10] ^= 0x40;
    air(&radio, &damaged);
    assert_eq!(d.poll(&mut out, &mut delay), Polled::Corrupted);
    // A second sensor starts its own count; a late duplicate drops nothing.
    for sequence in [100u16, 104, 103] {
        air(
            &radio,
            RadioPacket::from_packet(&packet(12, sequence, TIMESTAMP_MS))
                .unwrap()
                .as_bytes(),
        );
        d.poll(&mut out, &mut delay);
    }
    let expected = DongleReport {
        received: 7,
        corrupted: 1,
        dropped: 4,
    };
    assert_eq!(d.counters(), expected);
    out.clear();
    d.report(&mut out);
    assert_eq!(out, "dongle,received=7,corrupted=1,dropped=4\r\n");
    assert_eq!(out.lines().filter(|l| l.starts_with("v2,")).count(), 0);
}
