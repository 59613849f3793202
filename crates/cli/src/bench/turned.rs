//! The real recordings with each sensor strapped on another way: every
//! reading's three axes (accelerometer, gyroscope, magnetometer) turned by
//! a fixed rotation per sensor, drawn at random once, and rounded back to
//! counts. A method that works only in the mounting its rig used reads
//! these differently; one that finds the joint from the data reads them as
//! it reads the recordings themselves.

use glam::{DQuat, DVec3};
use jointlab_fusion::{AngleSeries, Method, Roles, RunOptions, TwoSensorInput};
use jointlab_protocol::recording::Recording;
use jointlab_score::{score_either_sign, TruthSample};

/// The rotations ([hand, forearm], quaternions `[w, x, y, z]`) each
/// recording is turned by.
// Random draws' components, not pi/4 and its kin.
#[allow(clippy::approx_constant)]
pub const TURNS: [[[f64; 4]; 2]; 4] = [
    [
        [0.2142, 0.5094, 0.2049, -0.8079],
        [0.7059, 0.3480, -0.4187, 0.4531],
    ],
    [
        [0.0745, -0.2060, -0.1628, -0.9620],
        [0.7853, 0.4992, -0.1420, 0.3376],
    ],
    [
        [0.6100, -0.7639, 0.1250, -0.1697],
        [-0.2161, -0.1030, -0.9646, -0.1108],
    ],
    [
        [-0.3408, -0.0914, 0.8699, 0.3446],
        [-0.9315, -0.0030, -0.3538, 0.0843],
    ],
];

/// `recording` with the hand's readings turned by `turn[0]` and the
/// forearm's by `turn[1]`; other sensors' rows as they are.
pub fn turned(recording: &Recording, roles: Roles, turn: [[f64; 4]; 2]) -> Recording {
    let [hand, forearm] = turn.map(|[w, x, y, z]| DQuat::from_xyzw(x, y, z, w).normalize());
    let mut out = recording.clone();
    for row in &mut out.rows {
        let q = if row.packet.id == roles.hand {
            hand
        } else if row.packet.id == roles.forearm {
            forearm
        } else {
            continue;
        };
        let p = &mut row.packet;
        for v in [&mut p.accel, &mut p.gyro, &mut p.mag] {
            *v = counts(q * DVec3::new(f64::from(v[0]), f64::from(v[1]), f64::from(v[2])));
        }
    }
    out
}

/// Rounded back to counts (clipped to the 16-bit range).
fn counts(v: DVec3) -> [i16; 3] {
    v.to_array()
        .map(|c| c.round().clamp(f64::from(i16::MIN), f64::from(i16::MAX)) as i16)
}

/// One line per recording, turn and method: the offset-free RMSE (sign
/// aside: a turned mounting leaves it unknown), where the live form first
/// gives an angle, and the caveats said.
pub fn print_table(trials: &[(&str, &Recording, &[TruthSample])]) -> anyhow::Result<()> {
    println!();
    println!("Turned: the real recordings as if each sensor had been strapped on four other ways (every reading's axes turned by a fixed rotation per sensor, drawn at random once; `crates/cli/src/bench/turned.rs`). Offset-free RMSE with the sign aside, deg, and where each form first gives an angle. A method that finds the joint from the data reads these as it reads the recordings themselves.");
    println!();
    println!("| recording, each sensor turned | turn | method | RMSE offset-free (sign aside) | first angle, s | median confidence | caveats |");
    println!("| --- | ---: | --- | ---: | ---: | ---: | --- |");
    for &(name, recording, truth) in trials {
        let roles =
            Roles::resolve(recording, None, None).map_err(|e| anyhow::anyhow!("{name}: {e}"))?;
        for (k, turn) in TURNS.iter().enumerate() {
            let input = TwoSensorInput::from_recording(&turned(recording, roles, *turn), roles);
            for method in [Method::Best, Method::BestStreaming] {
                let series = method.run(&input, &RunOptions::default());
                print_line(name, k + 1, method, &series, truth);
            }
        }
    }
    Ok(())
}

fn print_line(
    name: &str,
    turn: usize,
    method: Method,
    series: &AngleSeries,
    truth: &[TruthSample],
) {
    let shown: Vec<usize> = (0..series.samples.len())
        .filter(|&k| !series.quality.get(k).is_some_and(|q| q.identifying))
        .collect();
    let caveats: Vec<&str> = series.caveats.iter().map(|c| c.label()).collect();
    let caveats = if caveats.is_empty() {
        "-".to_owned()
    } else {
        caveats.join("; ")
    };
    if shown.is_empty() {
        println!(
            "| {name} | {turn} | {} | no angle | - | - | {caveats} |",
            method.name()
        );
        return;
    }
    let samples: Vec<_> = shown.iter().map(|&k| series.samples[k]).collect();
    let mut confidence: Vec<f64> = shown
        .iter()
        .filter_map(|&k| series.quality.get(k).map(|q| q.confidence))
        .collect();
    confidence.sort_by(f64::total_cmp);
    let median = confidence
        .get(confidence.len() / 2)
        .map_or("-".to_owned(), |c| format!("{c:.2}"));
    let rmse = score_either_sign(&samples, truth, 0.0).rmse_offset_free_deg;
    println!(
        "| {name} | {turn} | {} | {rmse:.2} | {:.1} | {median} | {caveats} |",
        method.name(),
        samples[0].time_s
    );
}

#[cfg(test)]
mod tests {
    use super::*;
    use jointlab_protocol::recording::read;

    #[test]
    fn a_turn_rotates_each_sensors_readings_by_its_own_rotation() {
        let text = "# hand=11\n# forearm=12\nhost_ms,sensor,timestamp,ax,ay,az,gx,gy,gz,mx,my,mz\n\
                    0,11,0,100,0,0,0,200,0,0,0,300\n0.5,12,0,100,0,0,0,200,0,0,0,300\n";
        let recording = read(text.as_bytes()).unwrap();
        let roles = Roles::resolve(&recording, None, None).unwrap();
        let half = std::f64::consts::FRAC_1_SQRT_2;
        // The hand a quarter turn about z (x to y), the forearm kept.
        let out = turned(
            &recording,
            roles,
            [[half, 0.0, 0.0, half], [1.0, 0.0, 0.0, 0.0]],
        );
        let hand = &out.rows[0].packet;
        assert_eq!(
            (hand.accel, hand.gyro, hand.mag),
            ([0, 100, 0], [-200, 0, 0], [0, 0, 300])
        );
        assert_eq!(out.rows[1].packet, recording.rows[1].packet);
    }
}
