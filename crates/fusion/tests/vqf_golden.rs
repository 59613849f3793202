//! The Rust VQF against the reference implementation (PyPI `vqf` 2.1.2, its
//! C++ core in double precision), sample by sample: `tests/golden/*.csv.gz`
//! hold the inputs and the reference's quaternion, bias, bias uncertainty and
//! rest flag. Regenerate with `scripts/bench.sh peers`.

use flate2::read::GzDecoder;
use glam::{DQuat, DVec3};
use jointlab_fusion::vqf::{Vqf, VqfParams};
use std::collections::BTreeMap;
use std::io::Read;

struct Row {
    gyr: DVec3,
    acc: DVec3,
    quat: DQuat,
    bias: DVec3,
    bias_sigma: f64,
    rest: bool,
}

fn load(name: &str) -> (VqfParams, BTreeMap<String, Vec<Row>>) {
    let path = format!("{}/tests/golden/{name}", env!("CARGO_MANIFEST_DIR"));
    let mut text = String::new();
    GzDecoder::new(std::fs::File::open(&path).unwrap())
        .read_to_string(&mut text)
        .unwrap();
    let mut params = VqfParams::default();
    let mut sensors: BTreeMap<String, Vec<Row>> = BTreeMap::new();
    for line in text.lines() {
        if let Some(setting) = line.strip_prefix("# ") {
            let (key, value) = setting.split_once('=').unwrap();
            let value: f64 = value.parse().unwrap();
            match key {
                "biasClip" => params.bias_clip_dps = value,
                "tauAcc" => params.tau_acc_s = value,
                other => panic!("{name}: no mapping for the reference parameter {other}"),
            }
            continue;
        }
        if line.starts_with("sensor") {
            continue;
        }
        let f: Vec<&str> = line.split(',').collect();
        let v = |i: usize| f[i].parse::<f64>().unwrap();
        sensors.entry(f[0].to_string()).or_default().push(Row {
            gyr: DVec3::new(v(1), v(2), v(3)),
            acc: DVec3::new(v(4), v(5), v(6)),
            quat: DQuat::from_xyzw(v(8), v(9), v(10), v(7)),
            bias: DVec3::new(v(11), v(12), v(13)),
            bias_sigma: v(14),
            rest: f[15] == "1",
        });
    }
    (params, sensors)
}

fn check(name: &str) {
    let (params, sensors) = load(name);
    assert_eq!(sensors.len(), 2, "{name}: two sensors");
    let mut rests = 0;
    for (sensor, rows) in &sensors {
        assert!(rows.len() >= 1000);
        let mut vqf = Vqf::new(params, 0.01);
        let mut worst_angle = 0.0f64;
        let mut worst_bias = 0.0f64;
        for (k, row) in rows.iter().enumerate() {
            vqf.update(row.gyr, row.acc);
            // Component distance, sign-free (acos near 1 cannot resolve below 1e-8).
            let q = vqf.quat_6d();
            let angle = (q - row.quat).length().min((q + row.quat).length());
            let (bias, sigma) = vqf.bias_estimate();
            worst_angle = worst_angle.max(angle);
            worst_bias = worst_bias.max((bias - row.bias).abs().max_element());
            assert!(
                angle < 1e-10,
                "{name} sensor {sensor} sample {k}: {angle:e} from the reference"
            );
            assert!(
                (sigma - row.bias_sigma).abs() < 1e-12,
                "{name} {sensor} {k}: sigma {sigma} vs {}",
                row.bias_sigma
            );
            assert_eq!(vqf.rest_detected(), row.rest, "{name} {sensor} {k}: rest");
            rests += usize::from(row.rest);
        }
        assert!(
            worst_bias < 1e-12,
            "{name} {sensor}: bias off by {worst_bias:e} rad/s"
        );
        eprintln!("{name} sensor {sensor}: quaternion within {worst_angle:e}, bias within {worst_bias:e} rad/s");
    }
    assert!(rests > 0, "{name}: the vectors should exercise rest too");
}

#[test]
fn matches_the_reference_on_a_real_recording() {
    check("vqf-song-pitch.csv.gz");
}

#[test]
fn matches_the_reference_at_rest_and_in_motion_on_a_rig_recording() {
    check("vqf-pan-tilt.csv.gz");
}

#[test]
fn a_saved_state_restores_the_same_future() {
    let (params, sensors) = load("vqf-pan-tilt.csv.gz");
    let rows = &sensors["11"];
    let mut a = Vqf::new(params, 0.01);
    for row in &rows[..700] {
        a.update(row.gyr, row.acc);
    }
    let saved = *a.state();
    let mut b = Vqf::new(params, 0.01);
    b.set_state(saved);
    for row in &rows[700..] {
        a.update(row.gyr, row.acc);
        b.update(row.gyr, row.acc);
    }
    assert_eq!(a.quat_6d(), b.quat_6d());
}
