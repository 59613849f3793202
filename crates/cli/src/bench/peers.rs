//! The open peers, run side by side with our methods: the VQF reference
//! per sensor, alone and with the qmt toolbox's heading correction and
//! joint-axis estimation. They live in Python (`bench/peers/peers.py`,
//! installed by `scripts/setup.sh` into `.venv-peers`); this module hands
//! them a trial in SI units on the hand's time base, and turns what they
//! estimate back into flexion the same way our methods do.

use anyhow::{bail, Context, Result};
use glam::DQuat;
use jointlab_fusion::angles::{decompose, Unwrapper};
use jointlab_fusion::vqf::STANDARD_GRAVITY_M_S2;
use jointlab_fusion::{AngleSample, TwoSensorInput};
use std::fmt::Write as _;
use std::path::Path;
use std::process::Command;

/// One peer's angles on one trial.
pub struct PeerRun {
    pub name: String,
    pub samples: Vec<AngleSample>,
    /// The peer cannot tell the sign or the zero (an estimated axis): score offset-free, best sign.
    pub sign_free: bool,
}

/// Runs `script` with `python` on `input`.
pub fn run(python: &Path, script: &Path, input: &TwoSensorInput) -> Result<Vec<PeerRun>> {
    let dir = std::env::temp_dir().join(format!("jointlab-peers-{}", std::process::id()));
    std::fs::create_dir_all(&dir)?;
    let (in_path, out_path) = (dir.join("in.csv"), dir.join("out.csv"));
    std::fs::write(&in_path, si_table(input))?;
    let status = Command::new(python)
        .arg(script)
        .arg(&in_path)
        .arg(&out_path)
        .status()
        .with_context(|| {
            format!(
                "cannot run {} (scripts/setup.sh installs it)",
                python.display()
            )
        })?;
    if !status.success() {
        bail!(
            "{} {} failed ({status})",
            python.display(),
            script.display()
        );
    }
    let text = std::fs::read_to_string(&out_path)?;
    std::fs::remove_dir_all(&dir).ok();
    parse(&text)
}

/// The hand's samples and the forearm's, interpolated onto the hand's
/// aligned times: `time_s`, then gyroscope rad/s and accelerometer m/s^2.
fn si_table(input: &TwoSensorInput) -> String {
    let mut out = String::from("time_s,hgx,hgy,hgz,hax,hay,haz,fgx,fgy,fgz,fax,fay,faz\n");
    let f = &input.forearm;
    let mut next = 0;
    for (k, time_s) in input.hand_time_s().enumerate() {
        let t = input.hand.aligned_ms(k);
        while next < f.len() && f.aligned_ms(next) < t {
            next += 1;
        }
        let (a, b, w) = match next {
            0 => (0, 0, 0.0),
            n if n == f.len() => (n - 1, n - 1, 0.0),
            n => {
                let span = f.aligned_ms(n) - f.aligned_ms(n - 1);
                let w = if span > 0.0 {
                    (t - f.aligned_ms(n - 1)) / span
                } else {
                    1.0
                };
                (n - 1, n, w)
            }
        };
        let lerp = |x: [f64; 3], y: [f64; 3]| -> [f64; 3] {
            std::array::from_fn(|i| x[i] + (y[i] - x[i]) * w)
        };
        let hg = input.hand.gyro_dps(k).map(f64::to_radians);
        let ha = input.hand.accel_g(k).map(|v| v * STANDARD_GRAVITY_M_S2);
        let fg = lerp(f.gyro_dps(a), f.gyro_dps(b)).map(f64::to_radians);
        let fa = lerp(f.accel_g(a), f.accel_g(b)).map(|v| v * STANDARD_GRAVITY_M_S2);
        let _ = write!(out, "{time_s:.6}");
        for v in hg.iter().chain(&ha).chain(&fg).chain(&fa) {
            let _ = write!(out, ",{v:.12e}");
        }
        out.push('\n');
    }
    out
}

/// The harness's output: quaternion pairs per peer (`PEER:forearm_w`, ...,
/// `PEER:hand_z`) and angle columns (`PEER:axis_angle_deg`).
fn parse(text: &str) -> Result<Vec<PeerRun>> {
    let mut lines = text.lines();
    let header: Vec<&str> = lines
        .next()
        .context("empty peer output")?
        .split(',')
        .collect();
    let rows: Vec<Vec<f64>> = lines
        .map(|l| {
            l.split(',')
                .map(|v| v.parse::<f64>())
                .collect::<Result<Vec<_>, _>>()
        })
        .collect::<Result<_, _>>()
        .context("peer output: not numbers")?;
    let column = |name: &str| header.iter().position(|h| *h == name);
    let mut runs = Vec::new();
    let mut names: Vec<&str> = header
        .iter()
        .filter_map(|h| h.split_once(':').map(|(p, _)| p))
        .collect();
    names.dedup();
    for name in names {
        if let Some(angle) = column(&format!("{name}:axis_angle_deg")) {
            runs.push(PeerRun {
                name: name.to_owned(),
                samples: rows
                    .iter()
                    .map(|r| AngleSample {
                        time_s: r[0],
                        flexion_deg: r[angle],
                        deviation_deg: 0.0,
                    })
                    .collect(),
                sign_free: true,
            });
            continue;
        }
        let at = |part: &str| -> Result<[usize; 4]> {
            let mut idx = [0; 4];
            for (i, c) in ["w", "x", "y", "z"].iter().enumerate() {
                idx[i] = column(&format!("{name}:{part}_{c}"))
                    .with_context(|| format!("{name}: no {part}_{c}"))?;
            }
            Ok(idx)
        };
        let (fi, hi) = (at("forearm")?, at("hand")?);
        let quat = |r: &[f64], i: [usize; 4]| {
            DQuat::from_xyzw(r[i[1]], r[i[2]], r[i[3]], r[i[0]]).normalize()
        };
        let mut unwrap = Unwrapper::default();
        runs.push(PeerRun {
            name: name.to_owned(),
            samples: rows
                .iter()
                .map(|r| {
                    let angles = decompose(quat(r, fi).inverse() * quat(r, hi));
                    AngleSample {
                        time_s: r[0],
                        flexion_deg: unwrap.unwrap(angles.flexion_deg),
                        deviation_deg: angles.deviation_deg,
                    }
                })
                .collect(),
            sign_free: false,
        });
    }
    Ok(runs)
}
