//! Decode throughput in headless Chromium:
//! `cargo bench -p jointlab-protocol --target wasm32-unknown-unknown --bench decode_wasm`.
//! Same input as the native `decode` bench.

#[cfg(target_arch = "wasm32")]
mod common;

#[cfg(target_arch = "wasm32")]
mod browser {
    use super::common;
    use std::hint::black_box;
    use wasm_bindgen_test::{wasm_bindgen_bench, wasm_bindgen_test_configure, Criterion};

    wasm_bindgen_test_configure!(run_in_browser);

    #[wasm_bindgen_bench]
    fn decode_10min_two_sensors(c: &mut Criterion) {
        let stream = common::ten_minute_two_sensor_stream();
        eprintln!("input: {} bytes", stream.len());
        c.bench_function("line_decoder_4k_chunks", |b| {
            b.iter(|| black_box(common::decode_in_chunks(&stream)))
        });
    }
}
