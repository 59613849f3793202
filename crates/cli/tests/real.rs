//! `jointlab angles` on the real recordings of `../shared/data/real`
//! (another lab's robot hinge with the sensors strapped on in unknown
//! orientations; a stepper shaft along gravity), scored against their gold
//! standard.

mod common;

use common::{jointlab, temp_dir};
use flate2::read::MultiGzDecoder;
use jointlab_fusion::AngleSample;
use jointlab_score::{score, score_either_sign, TruthSample};
use std::io::Read;
use std::path::PathBuf;

fn real(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../../shared/data/real")
        .join(name)
}

/// The output's samples and confidences; the stderr text.
fn angles(name: &str) -> (Vec<AngleSample>, Vec<f64>, String) {
    angles_by(name, "best")
}

/// The same with `method`; a live form's samples without an angle
/// (identifying) left out.
fn angles_by(name: &str, method: &str) -> (Vec<AngleSample>, Vec<f64>, String) {
    let dir = temp_dir(&format!("real-{name}-{method}"));
    let out_path = dir.join("angles.csv");
    let recording = real(&format!("{name}.rec.csv.gz"));
    let out = jointlab(&[
        "angles",
        recording.to_str().unwrap(),
        "--method",
        method,
        "-o",
        out_path.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&out_path).unwrap();
    let mut samples = Vec::new();
    let mut confidence = Vec::new();
    for line in text.lines().skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        if f[1].is_empty() {
            continue;
        }
        samples.push(AngleSample {
            time_s: f[0].parse().unwrap(),
            flexion_deg: f[1].parse().unwrap(),
            deviation_deg: f[2].parse().unwrap_or(f64::NAN),
        });
        confidence.push(f[7].parse().unwrap());
    }
    (
        samples,
        confidence,
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn truth(name: &str) -> Vec<TruthSample> {
    let mut text = String::new();
    MultiGzDecoder::new(std::fs::File::open(real(&format!("{name}.truth.csv.gz"))).unwrap())
        .read_to_string(&mut text)
        .unwrap();
    text.lines()
        .skip(1)
        .map(|l| {
            let f: Vec<f64> = l.split(',').map(|x| x.parse().unwrap()).collect();
            TruthSample {
                time_s: f[0],
                flexion_deg: f[1],
            }
        })
        .collect()
}

/// The robot's hinge with the sensors in unknown orientations: found as a
/// hinge, said so with the sign unknown, no deviation written, and within
/// 1 deg (sign and offset aside; they read 0.96 and 0.71, the best open peer
/// 0.52 and 0.48, the target is 0.6). Before the hinge model,
/// `best` read 17 and 32 deg here with no word of warning.
#[test]
fn a_robot_hinge_in_unknown_orientations_is_measured_and_its_sign_flagged() {
    for name in ["openaxes-circle-150", "openaxes-triangle-200"] {
        let (samples, _, stderr) = angles(name);
        assert!(
            stderr.contains("hinge only: deviation not measured")
                && stderr.contains("sign unknown"),
            "{name}: {stderr}"
        );
        assert!(samples.iter().all(|s| s.deviation_deg.is_nan()), "{name}");
        let rmse = score_either_sign(&samples, &truth(name), 0.0).rmse_offset_free_deg;
        assert!(rmse <= 1.0, "{name}: {rmse:.2}");
    }
}

/// A shaft along gravity: the heading is not seen, and the method says so,
/// with a confidence that falls as the gyroscopes drift (median under 0.5).
#[test]
fn a_vertical_hinge_says_its_heading_is_unobservable() {
    let (_, confidence, stderr) = angles("song-yaw_medium");
    assert!(stderr.contains("heading unobservable"), "{stderr}");
    let mut sorted = confidence.clone();
    sorted.sort_by(f64::total_cmp);
    assert!(
        sorted[sorted.len() / 2] < 0.5,
        "median {}",
        sorted[sorted.len() / 2]
    );
}

/// The live form on the shaft along gravity: within the first-trial target
/// (twice the offline error, or 1 deg) and no worse than the best causal
/// peer, VQF 6D alone, which reads 2.03 deg here (`docs/accuracy.md`). With
/// what motion taught each gyroscope of its bias along the vertical before
/// the hinge was found kept, it read 3.05.
#[test]
fn the_live_form_on_a_vertical_hinge_is_no_worse_than_vqf_alone() {
    let name = "song-yaw_medium";
    let truth = truth(name);
    let (offline, _, _) = angles(name);
    let offline = score_either_sign(&offline, &truth, 0.0).rmse_offset_free_deg;
    let (live, _, stderr) = angles_by(name, "best-streaming");
    assert!(stderr.contains("heading unobservable"), "{stderr}");
    let live = score(&live, &truth, 0.0).rmse_offset_free_deg;
    assert!(
        live <= (2.0 * offline).max(1.0) && live <= 2.03,
        "live {live:.2}, offline {offline:.2}"
    );
}
