//! The thesis method on the simulator's replicas: it lands near the thesis's
//! own tables, and its known weak spots show up as the thesis describes them.
//! Seed 1 is docs/accuracy.md's draw of the two units.

use jointlab_fusion::thesis::{self, ThesisParams};
use jointlab_fusion::{Roles, TwoSensorInput};
use jointlab_score::{score, Scores, TruthSample};
use jointlab_sim::scenario::{Scenario, Setup};
use jointlab_sim::{Output, Simulator};

fn input_of(out: &Output) -> TwoSensorInput {
    let roles = Roles::resolve(&out.recording, None, None).unwrap();
    TwoSensorInput::from_recording(&out.recording, roles)
}

fn truth_of(out: &Output) -> Vec<TruthSample> {
    out.truth
        .iter()
        .map(|t| TruthSample {
            time_s: t.time_s,
            flexion_deg: t.flexion_deg,
        })
        .collect()
}

/// The thesis's E_table for these units: the mean reading on the table.
fn table_offset(seed: u64) -> f64 {
    let out = Simulator::new(Scenario::by_name("table-calibration").unwrap(), seed).run_to_end();
    let series = thesis::run(&input_of(&out), &ThesisParams::default());
    series.samples.iter().map(|s| s.flexion_deg).sum::<f64>() / series.samples.len() as f64
}

fn thesis_scores(out: &Output, seed: u64, min_plateau_s: f64) -> Scores {
    let params = ThesisParams {
        table_offset_deg: table_offset(seed),
        ..ThesisParams::default()
    };
    let series = thesis::run(&input_of(out), &params);
    assert_eq!(
        series.samples.len(),
        out.rows_of(out.recording.sensor_ids()[0]).count()
    );
    score(&series.samples, &truth_of(out), min_plateau_s)
}

fn run(name: &str, seed: u64) -> Output {
    Simulator::new(Scenario::by_name(name).unwrap(), seed).run_to_end()
}

#[test]
fn precise_test_plateaus_are_within_a_degree_like_table_6_6() {
    // Thesis: 0.67 deg at most.
    let s = thesis_scores(&run("precise", 1), 1, 2.0);
    assert!(s.plateaus.len() >= 30);
    assert!(
        s.plateau_max_error_deg() < 1.0,
        "{}",
        s.plateau_max_error_deg()
    );
}

#[test]
fn pan_tilt_plateaus_are_like_tables_6_1_and_6_2() {
    // Thesis: under 1 deg on average, 3 deg at most.
    for name in ["pan-tilt-250ms", "pan-tilt-125ms"] {
        let s = thesis_scores(&run(name, 1), 1, 0.08);
        assert!(
            s.plateau_mean_error_deg() < 1.0,
            "{name}: {}",
            s.plateau_mean_error_deg()
        );
        assert!(
            s.plateau_max_error_deg() < 3.0,
            "{name}: {}",
            s.plateau_max_error_deg()
        );
    }
}

#[test]
fn fixed_angle_average_is_within_a_degree_like_table_6_7() {
    for name in ["fixed-angle-30", "fixed-angle-90"] {
        let s = thesis_scores(&run(name, 1), 1, 5.0);
        assert!(s.plateau_mean_error_deg() < 1.0, "{name}");
        assert!(s.max_error_deg < 5.0, "{name}: worst {}", s.max_error_deg);
    }
}

#[test]
fn weak_spot_deviation_and_pronation_cross_talk() {
    // Free wrist motion with deviation and pronation: several times the
    // error of the locked wrist moved as much.
    let free = thesis_scores(&run("free-wrist", 2), 2, 0.0);
    let locked = thesis_scores(&run("fixed-angle-60", 2), 2, 0.0);
    assert!(
        free.rmse_deg > 4.0 * locked.rmse_deg,
        "free {} locked {}",
        free.rmse_deg,
        locked.rmse_deg
    );
}

#[test]
fn weak_spot_relative_motion_beyond_200_deg() {
    // The butterfly rig with arms starting horizontal: each sensor's own
    // x-z angle starts at 90 deg, so steps past 90 deg each (180 relative)
    // cross ±180 and the sign-flip rule mirrors them.
    let scenario = Scenario::by_name("butterfly-slow").unwrap();
    let setup: Setup = (scenario.build)(3);
    let horizontal = Setup {
        motion: Box::new(Rotated(setup.motion)),
        ..setup
    };
    let out = Simulator::from_setup(horizontal, 3).run_to_end();
    let s = thesis_scores(&out, 3, 0.3);
    let beyond: Vec<f64> = s
        .plateaus
        .iter()
        .filter(|p| p.set_deg > 200.0)
        .map(|p| (p.reading_deg - p.set_deg).abs())
        .collect();
    let within: Vec<f64> = s
        .plateaus
        .iter()
        .filter(|p| p.set_deg > 10.0 && p.set_deg < 150.0)
        .map(|p| (p.reading_deg - p.set_deg).abs())
        .collect();
    assert_eq!(beyond.len(), 2);
    assert!(beyond.iter().all(|&e| e > 10.0), "beyond 200: {beyond:?}");
    assert!(within.iter().all(|&e| e < 3.0), "within: {within:?}");
}

/// Turns both bodies by -90 deg about y: the butterfly arms start horizontal.
struct Rotated(Box<dyn jointlab_sim::motion::Motion>);

impl jointlab_sim::motion::Motion for Rotated {
    fn poses(&self, t_s: f64) -> jointlab_sim::motion::BodyPoses {
        let mut p = self.0.poses(t_s);
        let turn = glam::DQuat::from_rotation_y(90f64.to_radians());
        p.hand.rotation = turn * p.hand.rotation;
        p.forearm.rotation = turn * p.forearm.rotation;
        p
    }
    fn duration_s(&self) -> f64 {
        self.0.duration_s()
    }
}

#[test]
fn weak_spot_the_static_drift_needs_a_still_start() {
    // The gyroscope's true offset is 2 deg/s; the first 4 s are spent turning
    // at 30 deg/s. The drift average then reads the motion as offset.
    let offset = 2.0;
    let moving: Vec<[f64; 3]> = (0..400).map(|_| [0.0, 30.0 + offset, 0.0]).collect();
    let still: Vec<[f64; 3]> = (0..400).map(|_| [0.0, offset, 0.0]).collect();
    let params = ThesisParams::default();
    assert!((thesis::drift::static_drift(&still, &params)[1] - offset).abs() < 1e-12);
    assert!((thesis::drift::static_drift(&moving, &params)[1] - offset).abs() > 25.0);
}
