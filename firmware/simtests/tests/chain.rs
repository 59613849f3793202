//! End to end: the sensor's ELF and the dongle's ELF run side by side, the
//! air between their radio models; the dongle's serial text goes through
//! the protocol crate's decoder, as the app reads it.

use device_models::mpu9150::Sample;
use jointlab_protocol::decoder::{Decoded, LineDecoder};
use jointlab_protocol::radio::RadioPacket;
use simtests::{Board, RADIO_ADDRESS};

#[test]
fn every_packet_the_sensor_sends_decodes_from_the_dongles_line() {
    let mut sensor = Board::sensor();
    let mut dongle = Board::dongle(false);
    let mut decoder = LineDecoder::new();
    let mut received = Vec::new();
    let mut aired = 0;
    for ms in 0..800i16 {
        // The wrist moves: every millisecond the IMU reads something new.
        sensor.imu.borrow_mut().set_sample(Sample {
            accel: [ms, -ms, 16_000 + ms],
            temperature: 0,
            gyro: [3 * ms, -2 * ms, 7],
            mag: [ms / 2, 1, -1],
        });
        sensor.run_ms(1);
        dongle.run_ms(1);
        let sent = sensor.radio.borrow().sent.clone();
        for payload in &sent[aired..] {
            assert!(
                dongle
                    .radio
                    .borrow_mut()
                    .air_receive(RADIO_ADDRESS, payload),
                "the dongle was not listening at {ms} ms"
            );
        }
        aired = sent.len();
        decoder.feed(dongle.serial_text().as_bytes(), |d| {
            if let Decoded::Packet(p) = d {
                received.push(p);
            }
        });
    }
    dongle.run_ms(5);
    decoder.feed(dongle.serial_text().as_bytes(), |d| {
        if let Decoded::Packet(p) = d {
            received.push(p);
        }
    });
    let sent: Vec<_> = sensor
        .radio
        .borrow()
        .sent
        .iter()
        .map(|b| RadioPacket::decode(b).unwrap())
        .collect();
    assert!(sent.len() >= 45, "only {} packets sent", sent.len());
    assert_eq!(
        received, sent,
        "what the host decoded is not what the sensor sent"
    );
    assert_eq!(decoder.malformed().total(), 0);
    assert!(
        received.iter().any(|p| p.accel[0] > 300),
        "the samples should change"
    );
}
