//! `jointlab angles` on the real recordings of `../shared/data/real`
//! (another lab's robot hinge with the sensors strapped on in unknown
//! orientations; a stepper shaft along gravity), scored against their gold
//! standard.

mod common;

use common::{jointlab, temp_dir};
use flate2::read::MultiGzDecoder;
use jointlab_fusion::AngleSample;
use jointlab_score::{score, score_either_sign, TruthSample};
use jointlab_sim::turn::TURNS;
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
    angles_of(
        &real(&format!("{name}.rec.csv.gz")),
        &format!("{name}-{method}"),
        method,
    )
}

/// The same for the recording at `recording` (`tag` names the output's
/// folder).
fn angles_of(
    recording: &std::path::Path,
    tag: &str,
    method: &str,
) -> (Vec<AngleSample>, Vec<f64>, String) {
    angles_with(recording, tag, method, &[])
}

/// The same with `extra` arguments.
fn angles_with(
    recording: &std::path::Path,
    tag: &str,
    method: &str,
    extra: &[&str],
) -> (Vec<AngleSample>, Vec<f64>, String) {
    let dir = temp_dir(&format!("real-{tag}"));
    let out_path = dir.join("angles.csv");
    let mut args = vec![
        "angles",
        recording.to_str().unwrap(),
        "--method",
        method,
        "-o",
        out_path.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    let out = jointlab(&args);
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
/// 1 deg (sign and offset aside; the best open peer reads 0.52 and 0.48,
/// the target is 0.6). Its axis lies along both sensors' z, where
/// the contract's placement puts deviation, so the angle may be either
/// movement, and no sample is held better than low.
#[test]
fn a_robot_hinge_in_unknown_orientations_is_measured_and_its_sign_flagged() {
    for name in ["openaxes-circle-150", "openaxes-triangle-200"] {
        let (samples, confidence, stderr) = angles(name);
        assert!(
            stderr.contains("hinge only: deviation not measured")
                && stderr.contains("flexion or deviation: cannot tell")
                && stderr.contains("sign unknown"),
            "{name}: {stderr}"
        );
        assert!(confidence.iter().all(|c| *c < 0.5), "{name}");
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

/// `name` read with `history` (other recordings of the same two units,
/// copied into a folder of their own) as the units' history.
fn angles_with_history(
    name: &str,
    method: &str,
    history: &[&str],
) -> (Vec<AngleSample>, Vec<f64>, String) {
    let dir = temp_dir(&format!("real-history-of-{name}-{method}"));
    for other in history {
        let file = format!("{other}.rec.csv.gz");
        std::fs::copy(real(&file), dir.join(&file)).unwrap();
    }
    let (samples, confidence, stderr) = angles_with(
        &real(&format!("{name}.rec.csv.gz")),
        &format!("{name}-{method}-history"),
        method,
        &["--history", dir.to_str().unwrap()],
    );
    assert!(
        stderr.contains(&format!("sensor 11 from {} recording(s)", history.len())),
        "{stderr}"
    );
    (samples, confidence, stderr)
}

/// The stepper shaft at medium speed, read with the slow trial of the same
/// two units (the same axes) as their history: the slow trial shows the
/// shaft sensor's gyroscope reading 2 % low along the shaft, which the
/// medium trial, never slow enough for a gentle block, cannot show itself.
/// Both forms then read within the target for this file (0.9 times
/// the best peer's 1.59 deg: 1.43); alone they read 1.56 and 1.64.
#[test]
fn the_units_history_corrects_a_gyroscope_scale_the_trial_cannot_show() {
    let name = "song-pitch_medium";
    let truth = truth(name);
    for method in ["best", "best-streaming"] {
        let (samples, _, _) = angles_with_history(name, method, &["song-pitch_slow"]);
        let rmse = score(&samples, &truth, 0.0).rmse_offset_free_deg;
        assert!(rmse <= 1.43, "{method}: {rmse:.2}");
    }
}

/// The other way round: the slow trial, with the medium one as the
/// history. That history never showed the shaft sensor's gyroscope scale,
/// so the live form learns it from this trial as it does on a first trial
/// and reads as it does with no history (0.83 deg); had the history
/// stopped the learning, it would read 1.60.
#[test]
fn a_history_that_never_showed_a_gyroscope_scale_leaves_it_to_be_learnt() {
    let name = "song-pitch_slow";
    let truth = truth(name);
    let (alone, _, _) = angles_by(name, "best-streaming");
    let alone = score(&alone, &truth, 0.0).rmse_offset_free_deg;
    let (with, _, _) = angles_with_history(name, "best-streaming", &["song-pitch_medium"]);
    let with = score(&with, &truth, 0.0).rmse_offset_free_deg;
    assert!(
        with <= alone + 0.05 && with <= 1.0,
        "with the history {with:.2}, alone {alone:.2}"
    );
}

/// The real recording `name` as if each sensor had been strapped on turned
/// by `turn` (`[hand, forearm]`, [`jointlab_sim::turn`]), written where the
/// command line can read it. Its path.
fn turned(name: &str, tag: &str, turn: [[f64; 4]; 2]) -> PathBuf {
    let file = std::fs::File::open(real(&format!("{name}.rec.csv.gz"))).unwrap();
    let recording =
        jointlab_protocol::recording::read(std::io::BufReader::new(MultiGzDecoder::new(file)))
            .unwrap();
    let roles = jointlab_fusion::Roles::resolve(&recording, None, None).unwrap();
    let turned = jointlab_sim::turn::turned(&recording, [roles.hand, roles.forearm], turn);
    let path = temp_dir(&format!("turned-{name}-{tag}")).join(format!("{name}.rec.csv"));
    std::fs::write(&path, turned.to_csv()).unwrap();
    path
}

/// The robot's hinge with the sensors strapped on four other ways: the
/// live form says it is a hinge whose sign is not known, and reads it
/// within 1 deg (sign and offset aside), as the offline form does. Where
/// its first seconds pinned the hand's axis to 2 to 6 deg only, it took
/// the joint for a wrist at the contract's mounting: 4.7 to 44 deg off,
/// twice with a confidence of 1 and no word of warning.
#[test]
fn the_live_form_reads_a_robot_hinge_strapped_on_any_way() {
    let name = "openaxes-circle-150";
    let truth = truth(name);
    for (k, turns) in TURNS.iter().enumerate() {
        let recording = turned(name, &k.to_string(), *turns);
        for method in ["best", "best-streaming"] {
            let (samples, _, stderr) =
                angles_of(&recording, &format!("{name}-{k}-{method}"), method);
            assert!(
                stderr.contains("hinge only: deviation not measured")
                    && stderr.contains("sign unknown"),
                "turn {k}, {method}: {stderr}"
            );
            let rmse = score_either_sign(&samples, &truth, 0.0).rmse_offset_free_deg;
            assert!(rmse <= 1.0, "turn {k}, {method}: {rmse:.2}");
        }
    }
}

/// The real roll shaft with the hand's frame turned 22 deg from the shaft
/// and the still forearm's 74 deg (`TURNS[1]`): the hand's axis lies near
/// the contract's, the forearm's the motion cannot show. Both forms read
/// it as a hinge, within the targets (0.66 offline, 0.9 of the
/// best peer's 0.73; twice that, or 1 deg, live). Read by the two-axis
/// model at the contract's mounting, it was 1.19 offline and 1.75 live.
#[test]
fn a_shaft_near_the_contract_axis_in_the_hand_alone_is_read_as_a_hinge() {
    let name = "song-roll_slow";
    let truth = truth(name);
    let recording = turned(name, "1", TURNS[1]);
    let mut rmse = [0.0; 2];
    for (k, method) in ["best", "best-streaming"].into_iter().enumerate() {
        let (samples, _, stderr) = angles_of(&recording, &format!("{name}-1-{method}"), method);
        assert!(
            stderr.contains("hinge only: deviation not measured"),
            "{method}: {stderr}"
        );
        rmse[k] = score_either_sign(&samples, &truth, 0.0).rmse_offset_free_deg;
    }
    let [offline, live] = rmse;
    assert!(
        offline <= 0.66 && live <= (2.0 * offline).max(1.0),
        "offline {offline:.2}, live {live:.2}"
    );
}

/// `jointlab calibrate axes --any-mounting` on the robot's hinge: the
/// motion turns one axis only, so no mounting can be told from another,
/// and it says so (it failed with "no samples to fit" while the angles
/// followed the hinge model).
#[test]
fn calibrating_the_axes_on_a_hinge_says_no_mounting_can_be_told() {
    let recording = real("openaxes-circle-150.rec.csv.gz");
    let out = jointlab(&[
        "calibrate",
        "axes",
        recording.to_str().unwrap(),
        "--any-mounting",
    ]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        stdout
            .lines()
            .last()
            .is_some_and(|l| l.starts_with("not identified: ")),
        "{stdout}"
    );
}
