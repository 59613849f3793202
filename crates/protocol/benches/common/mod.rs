//! The benchmark input, shared by the native and the browser benchmark so
//! their figures compare: 10 minutes of two sensors at 100 Hz as the dongle
//! prints them (v1 lines, `\r\n`), with plausible moving values.

/// About 6 MB: 120 000 lines.
pub fn ten_minute_two_sensor_stream() -> Vec<u8> {
    let mut out = Vec::with_capacity(7 << 20);
    let mut noise: u32 = 0x1234_5678;
    let mut next = || {
        noise ^= noise << 13;
        noise ^= noise >> 17;
        noise ^= noise << 5;
        (noise % 200) as i32 - 100
    };
    for k in 0..60_000i32 {
        for (id, phase) in [(11, 0), (12, 7)] {
            let t = (k * 10 + phase) as i16;
            let swing = ((k % 400) - 200) * 40;
            let fields = [
                i32::from(t),
                swing + next(),
                next() * 3,
                16_000 + next(),
                next() * 20,
                swing / 2 + next(),
                next(),
                120 + next(),
                -30 + next(),
                190 + next(),
            ];
            out.extend_from_slice(format!("{id}").as_bytes());
            for f in fields {
                out.extend_from_slice(format!(",{f}").as_bytes());
            }
            out.extend_from_slice(b"\r\n");
        }
    }
    out
}

/// Decodes `stream` in 4 KiB chunks, as a serial port hands it over; the
/// result depends on every packet, so nothing is optimised away.
pub fn decode_in_chunks(stream: &[u8]) -> u64 {
    use jointlab_protocol::{Decoded, LineDecoder};
    let mut decoder = LineDecoder::new();
    let mut packets = 0u64;
    for chunk in stream.chunks(4096) {
        decoder.feed(std::hint::black_box(chunk), |d| {
            if let Decoded::Packet(p) = d {
                packets += u64::from(p.accel[0] as u16 & 1);
            }
        });
    }
    packets
}
