//! The thesis method on a 10-minute two-sensor recording (the simulator's
//! session, first 10 minutes): `cargo bench -p jointlab-fusion --bench thesis`.

use criterion::{black_box, Criterion};
use jointlab_fusion::thesis::{self, ThesisParams};
use jointlab_fusion::{Roles, TwoSensorInput};
use jointlab_sim::{Scenario, Simulator};

fn main() {
    let out = Simulator::new(Scenario::by_name("session-60min").unwrap(), 1).run_to(600.0);
    let roles = Roles::resolve(&out.recording, None, None).unwrap();
    let mut c = Criterion::default().configure_from_args().sample_size(20);
    c.bench_function("prepare_input_10min", |b| {
        b.iter(|| {
            black_box(TwoSensorInput::from_recording(
                black_box(&out.recording),
                roles,
            ))
        })
    });
    let input = TwoSensorInput::from_recording(&out.recording, roles);
    c.bench_function("thesis_run_10min", |b| {
        b.iter(|| black_box(thesis::run(black_box(&input), &ThesisParams::default())))
    });
    c.final_summary();
}
