//! End-to-end checks of the simulator's output: determinism, truth, and
//! stream statistics that agree with what was injected.

use jointlab_protocol::summary::sensor_stats;
use jointlab_protocol::ClockFit;
use jointlab_sim::scenario::{Scenario, PRECISE_ANGLES_DEG};
use jointlab_sim::{Simulator, SCENARIOS};

fn run(name: &str, seed: u64) -> jointlab_sim::Output {
    Simulator::new(Scenario::by_name(name).expect("scenario exists"), seed).run_to_end()
}

#[test]
fn the_same_seed_gives_identical_bytes() {
    let a = run("pan-tilt-125ms", 42);
    let b = run("pan-tilt-125ms", 42);
    let c = run("pan-tilt-125ms", 43);
    assert_eq!(a.recording_csv, b.recording_csv);
    assert_eq!(a.truth_csv, b.truth_csv);
    assert_ne!(a.recording_csv, c.recording_csv);
}

#[test]
fn stream_statistics_report_exactly_the_injected_loss() {
    for name in ["pan-tilt-250ms", "free-wrist"] {
        let out = run(name, 7);
        let stats = sensor_stats(&out.recording);
        assert_eq!(stats.len(), out.link_counts.len());
        for (id, injected) in &out.link_counts {
            let measured_for = stats
                .iter()
                .find(|(sid, _)| sid == id)
                .map(|(_, s)| s)
                .unwrap();
            assert_eq!(measured_for.lost, injected.lost, "{name} sensor {id}: lost");
            assert_eq!(
                measured_for.bursts, injected.bursts,
                "{name} sensor {id}: bursts"
            );
            assert_eq!(
                measured_for.duplicates, injected.duplicates,
                "{name} sensor {id}: duplicates"
            );
            assert_eq!(
                measured_for.packets + measured_for.lost,
                injected.sent + injected.duplicates,
                "{name} {id}"
            );
        }
        // The garbage at connect and the corrupted lines are malformed rows.
        let corrupted: u64 = out.link_counts.iter().map(|(_, c)| c.corrupted).sum();
        assert_eq!(out.recording.malformed.total(), 1 + corrupted, "{name}");
    }
}

#[test]
fn truth_flexion_matches_the_commanded_rig_angles() {
    let out = run("precise", 1);
    let peak = out
        .truth
        .iter()
        .map(|t| t.flexion_deg)
        .fold(f64::MIN, f64::max);
    assert!((peak - PRECISE_ANGLES_DEG[2]).abs() < 1e-6, "{peak}");
    // Plateaus: the truth sits at each set angle for seconds at a time.
    for angle in PRECISE_ANGLES_DEG {
        let at_angle = out
            .truth
            .iter()
            .filter(|t| (t.flexion_deg - angle).abs() < 1e-6)
            .count();
        assert!(at_angle > 5 * 400, "{angle}: {at_angle} samples");
    }
    // The butterfly's relative motion reaches 240 deg, unwrapped.
    let butterfly = run("butterfly-slow", 1);
    let peak = butterfly
        .truth
        .iter()
        .map(|t| t.flexion_deg)
        .fold(f64::MIN, f64::max);
    assert!((peak - 240.0).abs() < 1e-6, "{peak}");
}

#[test]
fn clock_drift_is_as_configured() {
    let sim = Simulator::new(Scenario::by_name("precise").unwrap(), 5);
    let clocks = sim.clocks();
    let out = sim.run_to_end();
    for (id, clock) in clocks {
        let mut tracker = jointlab_protocol::StreamTracker::new();
        let pairs: Vec<(f64, f64)> = out
            .rows_of(id)
            .map(|r| {
                (
                    tracker.push(r.packet.timestamp_ms, None, r.host_ms).time_ms as f64,
                    r.host_ms.unwrap(),
                )
            })
            .collect();
        let fit = ClockFit::fit(pairs).unwrap();
        // The sensor counts fast by d: host = sensor / (1 + d).
        let expected = 1.0 / (1.0 + clock.drift_ppm * 1e-6) - 1.0;
        assert!(
            (fit.drift - expected).abs() < 2e-6,
            "{id}: {} vs {expected}",
            fit.drift
        );
    }
}

#[test]
fn a_still_sensor_reads_one_g_in_counts() {
    let out = run("table-calibration", 3);
    let rows: Vec<_> = out.recording.rows.iter().collect();
    let mean_norm: f64 = rows
        .iter()
        .map(|r| {
            r.packet
                .accel
                .iter()
                .map(|&c| f64::from(c).powi(2))
                .sum::<f64>()
                .sqrt()
        })
        .sum::<f64>()
        / rows.len() as f64;
    // Within the typical unit's scale and offset errors (a few per cent).
    assert!((mean_norm / 16384.0 - 1.0).abs() < 0.06, "{mean_norm}");
}

#[test]
fn every_scenario_has_a_name_and_a_description() {
    assert!(SCENARIOS.len() >= 14);
    for s in SCENARIOS {
        assert!(!s.description.is_empty());
        assert_eq!(Scenario::by_name(s.name).map(|x| x.name), Some(s.name));
    }
}
