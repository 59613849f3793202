//! Decode throughput, native: `cargo bench -p jointlab-protocol --bench decode`.
//! Goal: at least 200 MB/s through the streaming line decoder.

#[cfg(not(target_arch = "wasm32"))]
mod common;

#[cfg(not(target_arch = "wasm32"))]
mod native {
    use super::common;
    use criterion::{black_box, Criterion, Throughput};
    use jointlab_protocol::recording::Recording;

    pub fn run() {
        let stream = common::ten_minute_two_sensor_stream();
        let mut c = Criterion::default().configure_from_args();
        let mut group = c.benchmark_group("decode_10min_two_sensors");
        group.throughput(Throughput::Bytes(stream.len() as u64));
        group.bench_function("line_decoder_4k_chunks", |b| {
            b.iter(|| black_box(common::decode_in_chunks(&stream)))
        });
        let csv = {
            let text = String::from_utf8(stream.clone()).unwrap();
            let mut out = String::from(jointlab_protocol::recording::HEADER);
            out.push('\n');
            for (k, line) in text.lines().enumerate() {
                out.push_str(&format!("{:.1},{line}\n", k as f64 * 5.0));
            }
            out
        };
        group.throughput(Throughput::Bytes(csv.len() as u64));
        group.bench_function("recording_csv_parse", |b| {
            b.iter(|| {
                black_box(
                    Recording::parse(black_box(csv.as_bytes()))
                        .unwrap()
                        .rows
                        .len(),
                )
            })
        });
        group.finish();
        c.final_summary();
    }
}

fn main() {
    #[cfg(not(target_arch = "wasm32"))]
    native::run();
}
