//! The sensor's ELF in simavr at 8 MHz, against the MPU-9150 model on TWI
//! and the nRF24L01+ model on SPI.

use device_models::mpu9150::Sample;
use jointlab_protocol::packet::Status;
use jointlab_protocol::radio::RadioPacket;
use simtests::Board;

/// Runs `ms` in 1 ms steps; returns each new payload with the ms it went out.
fn run_collecting(board: &mut Board, ms: u64) -> Vec<(u64, Vec<u8>)> {
    let mut seen = board.radio.borrow().sent.len();
    let mut out = Vec::new();
    for _ in 0..ms {
        board.run_ms(1);
        let radio = board.radio.borrow();
        for payload in &radio.sent[seen..] {
            out.push((board.now_ms, payload.clone()));
        }
        seen = radio.sent.len();
    }
    out
}

fn sample() -> Sample {
    Sample {
        accel: [68, 213, 16_283],
        temperature: -1_200,
        gyro: [-103, -120, 42],
        mag: [123, -28, 194],
    }
}

#[test]
fn initialises_the_imu_then_sends_a_packet_every_10_ms() {
    let mut board = Board::sensor();
    board.imu.borrow_mut().set_sample(sample());
    board.run_ms(300); // reset and set-up take about 110 ms
    let writes = board.imu.borrow().writes.clone();
    assert_eq!(
        writes,
        [
            (0x6B, 0x80),
            (0x6B, 0x01),
            (0x19, 9),
            (0x1A, 3),
            (0x1B, 0x00),
            (0x1C, 0x00),
            (0x37, 0x02)
        ],
        "the thesis's set-up: reset, PLL clock, 100 Hz, DLPF 3, ±250 deg/s, ±2 g, bypass"
    );
    assert_eq!(board.imu.borrow().mag_writes.first(), Some(&(0x0A, 0x01)));
    let radio = board.radio.borrow().clone();
    assert_eq!(
        (
            radio.register(0x05),
            radio.register(0x06),
            radio.register(0x11)
        ),
        (76, 0x0E, 28)
    );
    assert_eq!(&radio.tx_address(), b"JLab1");

    let sent = run_collecting(&mut board, 500);
    assert!(
        (49..=51).contains(&sent.len()),
        "{} packets in 500 ms",
        sent.len()
    );
    let packets: Vec<_> = sent
        .iter()
        .map(|(_, b)| RadioPacket::decode(b).expect("CRC"))
        .collect();
    for pair in sent.windows(2) {
        let gap = pair[1].0 - pair[0].0;
        assert!((9..=11).contains(&gap), "{gap} ms between packets");
    }
    for (k, pair) in packets.windows(2).enumerate() {
        assert_eq!(
            pair[1].timestamp_ms.wrapping_sub(pair[0].timestamp_ms),
            10,
            "timestamps at {k}"
        );
        let (a, b) = (pair[0].status.unwrap(), pair[1].status.unwrap());
        assert_eq!(b.sequence, a.sequence.wrapping_add(1));
    }
    let p = packets.last().unwrap();
    assert_eq!(p.id.number(), 11);
    assert_eq!(
        (p.accel, p.gyro, p.mag),
        (sample().accel, sample().gyro, sample().mag)
    );
    assert_eq!(p.status.unwrap().flags, 0);
}

#[test]
fn reports_the_battery_from_its_divider() {
    let mut board = Board::sensor();
    // 1.875 V at ADC0 against the 3.3 V supply reads 581 counts: 3.748 V at
    // the cell, 49 % of the way from 3.3 V (empty) to 4.2 V (full).
    board.avr.pins().adc0().set_mv(1_875);
    board.run_ms(300);
    let sent = run_collecting(&mut board, 50);
    let battery = RadioPacket::decode(&sent.last().unwrap().1)
        .unwrap()
        .status
        .unwrap()
        .battery_percent;
    assert_eq!(battery, Some(49));
}

#[test]
fn keeps_sending_flagged_packets_while_the_imu_is_silent_and_recovers() {
    let mut board = Board::sensor();
    board.imu.borrow_mut().set_sample(sample());
    board.run_ms(300);
    board.imu.borrow_mut().answering = false;
    let silent = run_collecting(&mut board, 500);
    assert!(
        (49..=51).contains(&silent.len()),
        "{} packets while silent",
        silent.len()
    );
    for (_, bytes) in &silent[1..] {
        let p = RadioPacket::decode(bytes).unwrap();
        assert_ne!(p.status.unwrap().flags & Status::IMU_ERROR, 0);
        assert_eq!(p.accel, sample().accel, "the last good values repeat");
    }
    board.imu.borrow_mut().answering = true;
    let moved = Sample {
        accel: [1, 2, 3],
        ..sample()
    };
    board.imu.borrow_mut().set_sample(moved);
    let answered_at_ms = board.now_ms;
    let after = run_collecting(&mut board, 1_500);
    let first_good = after
        .iter()
        .map(|(t, b)| (t, RadioPacket::decode(b).unwrap()))
        .find(|(_, p)| p.status.unwrap().flags & Status::IMU_ERROR == 0)
        .expect("the IMU was never restarted");
    assert_eq!(first_good.1.accel, [1, 2, 3]);
    let recovered_ms = first_good.0 - answered_at_ms;
    assert!(
        recovered_ms <= 1_200,
        "recovered {recovered_ms} ms after it answered"
    );
    // A restart re-applies the whole set-up.
    let writes = board.imu.borrow().writes.clone();
    assert_eq!(writes.iter().filter(|w| **w == (0x19, 9)).count(), 2);
    // The sequence never skipped: the host sees no loss, only flagged samples.
    let all: Vec<u16> = silent
        .iter()
        .chain(&after)
        .map(|(_, b)| RadioPacket::decode(b).unwrap().status.unwrap().sequence)
        .collect();
    assert!(all.windows(2).all(|w| w[1] == w[0].wrapping_add(1)));
}
