//! The dongle's ELF in simavr at 16 MHz: payloads arrive through the
//! nRF24L01+ model, lines come out of the UART.

use device_models::fixtures::packet;
use jointlab_protocol::radio::RadioPacket;
use simtests::{Board, RADIO_ADDRESS};

/// Boots the dongle until its radio listens.
fn listening(v1_jumper: bool) -> Board {
    let mut board = Board::dongle(v1_jumper);
    board.run_ms(20);
    assert!(
        board.radio.borrow().register(0x00) & 0b11 == 0b11,
        "the dongle did not start listening (CONFIG {:#04x})",
        board.radio.borrow().register(0x00)
    );
    board
}

fn send(board: &mut Board, bytes: &[u8]) {
    assert!(
        board.radio.borrow_mut().air_receive(RADIO_ADDRESS, bytes),
        "not taken"
    );
}

#[test]
fn prints_the_exact_v2_line_for_each_packet() {
    let mut board = listening(false);
    let first = RadioPacket::from_packet(&packet(11, 513, -12_345)).unwrap();
    let second = RadioPacket::from_packet(&packet(12, 7, 32_767)).unwrap();
    send(&mut board, first.as_bytes());
    send(&mut board, second.as_bytes());
    board.run_ms(10);
    assert_eq!(
        board.serial_text(),
        format!(
            "v2,11,513,-12345,68,213,16283,-103,-120,42,123,-28,194,87,0,{:04X}\r\n\
             v2,12,7,32767,68,213,16283,-103,-120,42,123,-28,194,87,0,{:04X}\r\n",
            first.crc(),
            second.crc()
        )
    );
}

#[test]
fn prints_the_thesis_v1_line_with_the_jumper_and_no_report() {
    let mut board = listening(true);
    send(
        &mut board,
        RadioPacket::from_packet(&packet(11, 0, 21_283))
            .unwrap()
            .as_bytes(),
    );
    board.run_ms(1_100);
    assert_eq!(
        board.serial_text(),
        "11,21283,68,213,16283,-103,-120,42,123,-28,194\r\n"
    );
}

#[test]
fn counts_corrupted_and_dropped_packets_in_its_report_line() {
    let mut board = listening(false);
    let mut damaged = *RadioPacket::from_packet(&packet(11, 0, 0))
        .unwrap()
        .as_bytes();
    damaged[8] ^= 0x01;
    send(&mut board, &damaged);
    for sequence in [1u16, 2, 5] {
        send(
            &mut board,
            RadioPacket::from_packet(&packet(11, sequence, 0))
                .unwrap()
                .as_bytes(),
        );
        board.run_ms(5);
    }
    board.run_ms(1_000);
    let text = board.serial_text();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(
        lines.iter().filter(|l| l.starts_with("v2,11,")).count(),
        3,
        "{text}"
    );
    assert!(
        lines.contains(&"dongle,received=3,corrupted=1,dropped=2"),
        "no report with the counts in:\n{text}"
    );
}
