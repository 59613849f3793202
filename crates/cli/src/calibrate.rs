//! `jointlab calibrate table|zero|six-face|axes RECORDING [--sensor ID] [--table-offset DEG] [--any-mounting]`:
//! the app's guided calibrations on a recording file, printed with the
//! metadata line that applies them to other recordings; and the joint's
//! axes fitted to a recording's motion (whether the motion showed them).

use crate::angles::parse_id;
use crate::input::read_recording;
use anyhow::{anyhow, Result};
use jointlab_fusion::wrist::{self, AxisParams, AxisSearch};
use jointlab_fusion::{Roles, TwoSensorInput};
use jointlab_protocol::recording::key;
use jointlab_protocol::SensorId;
use jointlab_study::{guided, CalibrationKind};
use std::path::PathBuf;

#[derive(Clone, Copy, clap::ValueEnum)]
pub enum Kind {
    /// Both sensors flat on a table: the thesis's E_table.
    Table,
    /// The wrist at a defined zero position (after the table offset).
    Zero,
    /// One sensor on each of its six faces: accelerometer offsets and scales, gyroscope bias.
    SixFace,
    /// The joint's axes in the sensors' frames, from a few seconds of varied motion.
    Axes,
}

#[derive(clap::Args)]
pub struct Args {
    kind: Kind,
    /// A Recording CSV of the calibration.
    recording: PathBuf,
    /// Six-face: the sensor turned (default: the hand sensor).
    #[arg(long, value_parser = parse_id)]
    sensor: Option<SensorId>,
    /// Zero: the pair's table offset, deg, at most 180 either way (default:
    /// the file's `table_offset_deg`, else 0).
    #[arg(long, value_parser = parse_offset, allow_hyphen_values = true)]
    table_offset: Option<f64>,
    /// Axes: the sensors may be strapped on in any orientation (search every direction).
    #[arg(long)]
    any_mounting: bool,
}

pub fn run(args: &Args) -> Result<()> {
    let recording = read_recording(&args.recording)?;
    let shown = args.recording.display();
    let pair = || Roles::resolve(&recording, None, None).map_err(|e| anyhow!("{shown}: {e}"));
    match args.kind {
        Kind::SixFace => {
            let sensor = match args.sensor {
                Some(id) => id,
                None => pair().map(|r| r.hand).or_else(|_| {
                    recording
                        .sensor_ids()
                        .first()
                        .copied()
                        .ok_or_else(|| anyhow!("{shown}: no sensor data"))
                })?,
            };
            let input = TwoSensorInput::from_recording(
                &recording,
                Roles {
                    hand: sensor,
                    forearm: sensor,
                },
            );
            let c = guided::six_face(&input.hand).map_err(|e| anyhow!("{shown}: {e}"))?;
            println!(
                "sensor {sensor}: accelerometer offsets {:?} g, scales {:?}, gyroscope bias {:?} deg/s",
                c.accel_offset_g, c.accel_scale, c.gyro_bias_dps
            );
            println!(
                "# {}={}",
                jointlab_study::process::sensor_key(sensor),
                jointlab_study::process::format_sensor(&c)
            );
        }
        Kind::Axes => {
            let roles = pair()?;
            let (input, _) = jointlab_study::process::calibrated_input(&recording, roles)
                .map_err(|e| anyhow!("{shown}: {e}"))?;
            let search = if args.any_mounting {
                AxisSearch::Any
            } else {
                AxisSearch::Nominal
            };
            let fit = wrist::fit_axes(&input, search)
                .ok_or_else(|| anyhow!("{shown}: no samples to fit"))?;
            let m = &fit.mounting;
            // Then where each segment's long axis sits at zero flexion and
            // deviation: for an unknown mounting, the motion's middle
            // (`axes::centred`); else the nominal frame turned onto the axes.
            let lines = [
                ("flexion axis", "forearm", roles.forearm, m.flexion_axis()),
                ("deviation axis", "hand", roles.hand, m.deviation_axis()),
                (
                    "zero pose: segment axis",
                    "forearm",
                    roles.forearm,
                    m.forearm_segment_axis(),
                ),
                (
                    "zero pose: segment axis",
                    "hand",
                    roles.hand,
                    m.hand_segment_axis(),
                ),
            ];
            for (what, segment, id, v) in lines {
                println!(
                    "{what} in the {segment} sensor {id} (x, y, z): {:.4}, {:.4}, {:.4}",
                    v.x, v.y, v.z
                );
            }
            println!(
                "fit: {} samples, residual {:.2} deg, excitation {:.3}",
                fit.samples, fit.residual_deg, fit.excitation
            );
            match fit.problem(&AxisParams::default()) {
                None => println!("identified"),
                Some(problem) => println!("not identified: {problem}"),
            }
        }
        Kind::Table | Kind::Zero => {
            let roles = pair()?;
            let (input, from_file) = jointlab_study::process::calibrated_input(&recording, roles)
                .map_err(|e| anyhow!("{shown}: {e}"))?;
            let kind = match args.kind {
                Kind::Zero => CalibrationKind::Zero,
                _ => CalibrationKind::Table,
            };
            let table = args.table_offset.unwrap_or(from_file.table_offset_deg);
            let offset = guided::pair_offset(kind, &input, table, from_file.flexion_reversed)
                .map_err(|e| anyhow!("{shown}: {e}"))?;
            let key = if matches!(args.kind, Kind::Table) {
                key::TABLE_OFFSET_DEG
            } else {
                key::ZERO_OFFSET_DEG
            };
            println!(
                "hand {} / forearm {}: {offset:.4} deg",
                roles.hand, roles.forearm
            );
            println!("# {key}={offset:.4}");
        }
    }
    Ok(())
}

/// An offset in degrees: a finite number of at most 180 either way.
fn parse_offset(text: &str) -> Result<f64, String> {
    match text.trim().parse::<f64>() {
        Ok(v) if v.is_finite() && v.abs() <= jointlab_study::process::MAX_OFFSET_DEG => Ok(v),
        _ => Err(format!("{text:?} is not an angle of at most 180 degrees")),
    }
}
