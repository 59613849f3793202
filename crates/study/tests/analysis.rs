//! Repetitions, range of motion and quality flags on simulated trials with
//! known truth.

use jointlab_fusion::{AngleSample, AngleSeries, Method, Roles, RunOptions, TwoSensorInput};
use jointlab_sim::{Scenario, Simulator};
use jointlab_study::analysis::report::{ReportParams, TrialReport};
use jointlab_study::analysis::{repetitions, FlagKind};
use jointlab_study::model::RangeOfMotion;

struct Case {
    input: TwoSensorInput,
    truth: AngleSeries,
}

fn case(name: &str, seed: u64) -> Case {
    let out = Simulator::new(Scenario::by_name(name).unwrap(), seed).run_to_end();
    let roles = Roles::resolve(&out.recording, None, None).unwrap();
    let truth = AngleSeries {
        samples: out
            .truth
            .iter()
            .map(|t| AngleSample {
                time_s: t.time_s,
                flexion_deg: t.flexion_deg,
                deviation_deg: t.deviation_deg,
            })
            .collect(),
        ..Default::default()
    };
    Case {
        input: TwoSensorInput::from_recording(&out.recording, roles),
        truth,
    }
}

#[test]
fn repetitions_and_range_match_the_truth() {
    // The rigs: the best method is within a few degrees there (docs/analysis.md).
    for name in ["butterfly-slow", "pan-tilt-250ms"] {
        let c = case(name, 1);
        let series = Method::Best.run(&c.input, &RunOptions::default());
        let params = ReportParams::default();
        let report = TrialReport::new(None, &c.input, &series, Method::Best, &params);
        let truth_reps = repetitions::detect(&c.truth, &params.repetitions);
        let truth_rom = RangeOfMotion::of(&c.truth, "truth").unwrap();
        let rom = report.rom.clone().unwrap();
        let tolerance = 5.0;
        assert!(
            (rom.max_flexion_deg - truth_rom.max_flexion_deg).abs() < tolerance,
            "{name}: {rom:?} vs {truth_rom:?}"
        );
        assert!(
            (rom.range_deg - truth_rom.range_deg).abs() < tolerance,
            "{name}: {rom:?} vs {truth_rom:?}"
        );
        println!(
            "{name}: {} repetitions, ROM {:.1} (truth {:.1})",
            truth_reps.len(),
            rom.range_deg,
            truth_rom.range_deg
        );
        assert!(
            truth_reps.len() >= 3,
            "{name}: the scenario repeats: {}",
            truth_reps.len()
        );
        assert_eq!(
            report.repetitions.len(),
            truth_reps.len(),
            "{name}: repetitions found"
        );
        for (found, truth) in report.repetitions.iter().zip(&truth_reps) {
            // On a plateau the peak's instant is anywhere along it: the
            // found peak must be where the truth is at its peak.
            let truth_there = c
                .truth
                .samples
                .iter()
                .min_by(|a, b| {
                    (a.time_s - found.peak_s)
                        .abs()
                        .total_cmp(&(b.time_s - found.peak_s).abs())
                })
                .unwrap()
                .flexion_deg;
            assert!(
                (truth_there - truth.peak_deg).abs() < 1.0,
                "{name}: {found:?} vs {truth:?}: the truth reads {truth_there:.2} there"
            );
            assert!(
                (found.peak_deg - truth.peak_deg).abs() < 5.0,
                "{name}: {found:?} vs {truth:?}"
            );
        }
    }
}

#[test]
fn free_wrist_range_of_motion_within_two_degrees() {
    let c = case("free-wrist", 1);
    let series = Method::Best.run(&c.input, &RunOptions::default());
    let rom = RangeOfMotion::of(&series, "best").unwrap();
    let truth = RangeOfMotion::of(&c.truth, "truth").unwrap();
    for (got, want) in [
        (rom.max_flexion_deg, truth.max_flexion_deg),
        (rom.max_extension_deg, truth.max_extension_deg),
        (rom.range_deg, truth.range_deg),
    ] {
        assert!((got - want).abs() < 2.0, "{rom:?} vs {truth:?}");
    }
}

#[test]
fn fast_shaking_is_flagged_as_saturation_and_a_clean_rig_is_not() {
    let c = case("free-wrist", 1);
    let series = Method::Best.run(&c.input, &RunOptions::default());
    let report = TrialReport::new(
        None,
        &c.input,
        &series,
        Method::Best,
        &ReportParams::default(),
    );
    let saturations: Vec<_> = report
        .flags
        .iter()
        .filter(|f| f.kind == FlagKind::Saturation)
        .collect();
    // The scenario shakes the hand hard from about 66 s: one episode, in words.
    assert_eq!(saturations.len(), 1, "{:#?}", report.flags);
    assert!(
        saturations[0].text.contains("from 1:0"),
        "{}",
        saturations[0].text
    );
    let clean = case("fixed-angle-30", 1);
    let series = Method::Best.run(&clean.input, &RunOptions::default());
    let report = TrialReport::new(
        None,
        &clean.input,
        &series,
        Method::Best,
        &ReportParams::default(),
    );
    assert!(
        !report.flags.iter().any(|f| f.kind == FlagKind::Saturation),
        "{:?}",
        report.flags
    );
}

/// A 3 s cut at 0:20 on both sensors reads "at 0:20" for each, though the
/// forearm sensor's own clock started 123 s after the hand's.
#[test]
fn each_sensors_gap_is_timed_on_the_trials_clock() {
    use jointlab_fusion::SensorSeries;
    let series = |own_start_ms: i64| {
        let mut s = SensorSeries::default();
        for k in 0..3000i64 {
            let t = k * 10;
            if (20_000..23_000).contains(&t) {
                continue;
            }
            // The common time base: the hand's host time, 5 s after the page's start.
            s.push(
                own_start_ms + t,
                5_000.0 + t as f64,
                [0.0, 0.0, 1.0],
                [0.0; 3],
            );
        }
        s
    };
    let input = TwoSensorInput {
        hand: series(0),
        forearm: series(123_000),
        scale: jointlab_protocol::Scale::THESIS,
    };
    let angles = AngleSeries {
        samples: (0..3000)
            .map(|k| AngleSample {
                time_s: k as f64 / 100.0,
                flexion_deg: 0.0,
                deviation_deg: 0.0,
            })
            .collect(),
        ..Default::default()
    };
    let flags = jointlab_study::analysis::quality::flags(None, &input, &angles);
    let gaps: Vec<&str> = flags
        .iter()
        .filter(|f| f.kind == FlagKind::Gap)
        .map(|f| f.text.as_str())
        .collect();
    assert_eq!(gaps.len(), 2, "{gaps:?}");
    for (gap, role) in gaps.iter().zip(["hand", "forearm"]) {
        assert!(gap.contains(role) && gap.contains("at 0:20"), "{gap}");
    }
}

#[test]
fn samples_flagged_as_imu_errors_are_left_out_and_said_in_words() {
    use jointlab_protocol::Status;
    let out = Simulator::new(Scenario::by_name("pan-tilt-250ms").unwrap(), 1).run_to_end();
    let mut recording = out.recording;
    let roles = Roles::resolve(&recording, None, None).unwrap();
    // Every row as a v2 line would carry it; 40 hand packets from about
    // 0:10 flagged, their values frozen at nonsense.
    let mut hand_rows = 0;
    let mut flagged = 0;
    for (k, row) in recording.rows.iter_mut().enumerate() {
        let is_hand = row.packet.id == roles.hand;
        hand_rows += usize::from(is_hand);
        let error = is_hand && (1000..1040).contains(&hand_rows);
        flagged += usize::from(error);
        row.packet.status = Some(Status {
            sequence: k as u16,
            battery_percent: Some(80),
            flags: if error { Status::IMU_ERROR } else { 0 },
        });
        if error {
            row.packet.gyro = [32_000; 3];
            row.packet.accel = [-32_000; 3];
        }
    }
    let input = TwoSensorInput::from_recording(&recording, roles);
    assert_eq!(input.hand.len() + flagged, hand_rows);
    assert_eq!(input.hand.imu_error_ms.len(), 40);
    assert!(
        input.hand.gyros().all(|g| g[0] < 1000.0),
        "no frozen value kept"
    );
    // The same as the recording without those rows.
    let mut without = recording.clone();
    without.rows.retain(|r| {
        r.packet
            .status
            .is_none_or(|s| s.flags & Status::IMU_ERROR == 0)
    });
    let series = Method::Best.run(&input, &RunOptions::default());
    assert_eq!(
        series,
        Method::Best.run(
            &TwoSensorInput::from_recording(&without, roles),
            &RunOptions::default()
        )
    );
    let flags = jointlab_study::analysis::quality::flags(None, &input, &series);
    let said: Vec<&str> = flags
        .iter()
        .filter(|f| f.kind == FlagKind::ImuError)
        .map(|f| f.text.as_str())
        .collect();
    assert_eq!(said.len(), 1, "{said:?}");
    assert!(
        said[0].starts_with("the hand sensor reported its motion sensor failing from 0:")
            && said[0]
                .contains("(40 samples, values frozen): those samples were left out of the angles"),
        "{}",
        said[0]
    );
}
