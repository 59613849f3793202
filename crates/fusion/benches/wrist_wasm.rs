//! The wrist method's speed in headless Chromium (wasm):
//! `cargo bench -p jointlab-fusion --target wasm32-unknown-unknown --bench wrist_wasm`.
//! Same input and the same three measurements as the native `wrist` bench.

#[cfg(target_arch = "wasm32")]
mod common;

#[cfg(target_arch = "wasm32")]
mod browser {
    use super::common;
    use std::hint::black_box;
    use wasm_bindgen_test::{wasm_bindgen_bench, wasm_bindgen_test_configure, Criterion};

    wasm_bindgen_test_configure!(run_in_browser);

    #[wasm_bindgen_bench]
    fn wrist_10min_two_sensors(c: &mut Criterion) {
        let input = common::ten_minute_input();
        let times: Vec<f64> = input.hand_time_s().collect();
        eprintln!("input: {} samples of both sensors", common::samples(&input));
        c.bench_function("wrist_offline_10min", |b| {
            b.iter(|| black_box(common::offline(black_box(&input))))
        });
        c.bench_function("wrist_streaming_10min_every_sample", |b| {
            b.iter(|| black_box(common::streaming(black_box(&input), &times, None)))
        });
        let history = common::history_knowing_scales();
        c.bench_function("wrist_streaming_10min_every_sample_with_history", |b| {
            b.iter(|| black_box(common::streaming(black_box(&input), &times, Some(history))))
        });
    }
}
