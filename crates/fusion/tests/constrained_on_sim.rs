//! The constrained quaternion method on the simulator: where the thesis's
//! plane projections break (fast motion, pronation and deviation), it holds.

use jointlab_fusion::evaluate::{score, Scores, TruthSample};
use jointlab_fusion::{Method, Roles, TwoSensorInput};
use jointlab_sim::{Scenario, Simulator};

fn scores(name: &str, method: Method) -> Scores {
    let out = Simulator::new(Scenario::by_name(name).unwrap(), 1).run_to_end();
    let roles = Roles::resolve(&out.recording, None, None).unwrap();
    let input = TwoSensorInput::from_recording(&out.recording, roles);
    let truth: Vec<TruthSample> = out
        .truth
        .iter()
        .map(|t| TruthSample {
            time_s: t.time_s,
            flexion_deg: t.flexion_deg,
        })
        .collect();
    let series = method.run(&input);
    assert_eq!(series.samples.len(), input.hand.len());
    score(&series.samples, &truth, 0.0)
}

#[test]
fn a_locked_wrist_waved_about_reads_its_angle() {
    let s = scores("fixed-angle-90", Method::Constrained);
    assert!(s.rmse_deg < 1.0, "{}", s.rmse_deg);
}

#[test]
fn fast_steppers_do_not_throw_it_off_as_they_do_the_thesis() {
    let constrained = scores("butterfly-fast", Method::Constrained);
    let thesis = scores("butterfly-fast", Method::Thesis);
    assert!(constrained.rmse_deg < 2.0, "{}", constrained.rmse_deg);
    assert!(
        constrained.rmse_deg * 3.0 < thesis.rmse_deg,
        "{} vs {}",
        constrained.rmse_deg,
        thesis.rmse_deg
    );
}

#[test]
fn free_wrist_motion_has_less_cross_talk_than_the_plane_projections() {
    let constrained = scores("free-wrist", Method::Constrained);
    let thesis = scores("free-wrist", Method::Thesis);
    assert!(
        constrained.rmse_deg * 2.0 < thesis.rmse_deg,
        "{} vs {}",
        constrained.rmse_deg,
        thesis.rmse_deg
    );
}
