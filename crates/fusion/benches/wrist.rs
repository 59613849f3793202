//! The wrist method's speed, native: `cargo bench -p jointlab-fusion --bench wrist`.
//! Targets: offline, a 10-minute two-sensor recording in under 200 ms;
//! streaming, under 5 microseconds per sample, as a unit's first trial and
//! with its history (which adds each accelerometer's lever arm fit).

mod common;

use criterion::{black_box, Criterion, Throughput};

fn main() {
    let input = common::ten_minute_input();
    let times: Vec<f64> = input.hand_time_s().collect();
    eprintln!(
        "input: {} hand and {} forearm samples",
        input.hand.len(),
        input.forearm.len()
    );
    let mut c = Criterion::default().configure_from_args().sample_size(10);
    c.bench_function("wrist_offline_10min", |b| {
        b.iter(|| black_box(common::offline(black_box(&input))))
    });
    let mut group = c.benchmark_group("wrist_streaming");
    group.throughput(Throughput::Elements(common::samples(&input) as u64));
    group.bench_function("10min_every_sample", |b| {
        b.iter(|| black_box(common::streaming(black_box(&input), &times, None)))
    });
    let history = common::history_knowing_scales();
    group.bench_function("10min_every_sample_with_history", |b| {
        b.iter(|| black_box(common::streaming(black_box(&input), &times, Some(history))))
    });
    group.finish();
    c.final_summary();
}
