//! Each sensor's self-calibration: its accelerometer's offsets and scale
//! errors, then its gyroscope's scale errors, fitted from the trial's own
//! gentle motion, no calibration pose needed.
//!
//! A unit's fixed errors are what is left once a filter has done its best:
//! an accelerometer 0.02 g off tilts a pose by 1.1 deg every time it comes
//! back, and a gyroscope 2 % off reads a 180 deg sweep 3.6 deg short. They
//! are fitted in that order, since the gyroscope's is judged against the
//! accelerometer.
//!
//! | file | owns |
//! | --- | --- |
//! | [`blocks`] | the samples in 0.25 s blocks: gravity where the motion is gentle, the gyroscope's turn |
//! | [`accel_fit`] | the accelerometer's offsets and symmetric scale, from the poses' magnitudes |
//! | [`gyro_fit`] | the gyroscope's scale (and mean bias and the accelerometer's lever arm), from the turns between gentle blocks |
//! | this file | [`UnitEvidence`], what a trial shows (from the gentle blocks that turn slowly: a person's fast swings carry the limb's own acceleration), pooled across a unit's trials; [`SelfCalibration`], the corrections it supports |
//!
//! Only the offline form fits all of it from the trial itself
//! ([`super::unit_evidence`]): a causal fit of the accelerometer, refitted
//! as the poses come, helps a motor's shaft within seconds but misreads a
//! person's limb (see [`Learner`]). The streaming
//! form starts from the unit's history instead, the evidence of its
//! earlier trials ([`super::WristStream::with_calibrations`]), and learns
//! the gyroscope's scale as the trial goes ([`Learner`]) along the axes
//! that history has not shown: all three on a unit's first trial.

pub mod accel_fit;
pub mod blocks;
pub mod gyro_fit;

use crate::input::SensorSeries;
use accel_fit::{AccelFit, PoseCells};
use alloc::vec::Vec;
use blocks::{Block, Blocker};
use glam::{BVec3, DVec3};
use gyro_fit::{lever_acceleration_g, Gravity, GyroFit, ScaleEvidence};

/// A gyroscope scale error is applied once its posterior standard
/// deviation is under this (else it stays at zero: a scale the motion
/// barely showed would only add the fit's noise).
const SCALE_SD_APPLIED: f64 = 0.004;

/// Passes at most of a fit that finds the lever arm ...
const MAX_LEVER_PASSES: usize = 6;
/// ... which ends once a pass moves it less than this, m.
const LEVER_SETTLED_M: f64 = 0.005;

/// The poses come from blocks turning slower than this, deg/s ...
const SLOW_RATE_DPS: f64 = 30.0;
/// ... or, for a sensor that seldom turns so slowly, slower than this
/// many times the rate of its slowest tenth of gentle blocks.
const SLOW_RATE_FACTOR: f64 = 1.5;

/// The fastest turn, deg/s, at which a gentle block's reading counts as
/// a pose. A person's limb turning at 30 to 60 deg/s swings the sensor
/// about an elbow or a shoulder and adds that swing's acceleration (the
/// 60-minute session's first 10 minutes read 0.99 deg RMSE with the poses
/// up to 60 deg/s, 0.52 with those under 30). A motor's shaft that never
/// slows (the real pitch recording sweeps at 46 deg/s) turns the sensor
/// about itself, and its blocks read gravity alone.
fn slow_rate_dps(blocks: &[Block]) -> f64 {
    let mut rates: Vec<f64> = blocks
        .iter()
        .filter(|b| b.gentle)
        .map(|b| b.rate_dps.length())
        .collect();
    if rates.is_empty() {
        return SLOW_RATE_DPS;
    }
    let tenth = rates.len() / 10;
    let (_, slowest_tenth_dps, _) = rates.select_nth_unstable_by(tenth, f64::total_cmp);
    SLOW_RATE_DPS.max(SLOW_RATE_FACTOR * *slowest_tenth_dps)
}

/// A sensor's corrections.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SelfCalibration {
    pub accel: AccelFit,
    /// Each gyroscope axis reads `1 + gyro_scale` times the true rate
    /// (zero along an axis the evidence has not shown).
    pub gyro_scale: DVec3,
    /// The axes whose scale the evidence showed well enough to apply.
    pub gyro_scale_seen: BVec3,
}

impl SelfCalibration {
    /// The corrected accelerometer reading, g.
    pub fn accel_g(&self, accel_g: [f64; 3]) -> [f64; 3] {
        self.accel.apply(DVec3::from_array(accel_g)).to_array()
    }

    /// The corrected rate, deg/s.
    pub fn gyro_dps(&self, gyro_dps: [f64; 3]) -> [f64; 3] {
        (DVec3::from_array(gyro_dps) / (DVec3::ONE + self.gyro_scale)).to_array()
    }
}

/// What a unit's trials have shown of its errors: the poses its
/// accelerometer read (each 5 deg cell once) and the normal equations of
/// its gyroscope's scale. Evidence from several trials of one unit adds
/// up ([`UnitEvidence::merge`]): each trial shows the poses its motion
/// visited, and a fit from one trial's poses is only right near them
/// (the simulated units' steppers trial fits the offsets along its
/// motion's plane and leaves the third near zero, so a fit from one rig
/// can make another rig's trial worse; pooled over all, the fit is right
/// everywhere).
#[derive(Clone, Debug, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
// A field added later reads as empty from a record stored before it.
#[cfg_attr(feature = "serde", serde(default))]
pub struct UnitEvidence {
    poses: PoseCells,
    gyro_scale: ScaleEvidence,
    /// How many trials it pools.
    pub trials: usize,
}

impl UnitEvidence {
    /// A whole series' evidence (`clip_dps`: the gyroscope's full scale),
    /// its gyroscope's bias first taken as `bias_guess_dps` (an
    /// estimator's, within a degree per second or so: a bias left in turns
    /// each block's carried direction past the consistency check,
    /// `blocks.rs`). The blocks are integrated twice: the second time with
    /// the first fit's mean bias taken off too, so the scale is fitted from
    /// small turns' errors.
    pub fn of_series(series: &SensorSeries, clip_dps: f64, bias_guess_dps: DVec3) -> Self {
        let blocks = blocks_of(series, clip_dps, bias_guess_dps);
        let first = Self::of_blocks(&blocks, LeverArm::Fitted);
        let bias_dps = bias_guess_dps + first.bias_dps;
        Self::of_blocks(&blocks_of(series, clip_dps, bias_dps), LeverArm::Fitted).evidence
    }

    /// The poses of the gentle blocks that turn slowly enough
    /// ([`slow_rate_dps`]), then the gyroscope's windows between those
    /// against the directions the poses' fit corrects; and the mean bias
    /// beyond the one the blocks were integrated with. With the lever arm
    /// fitted, all of it again, each reading less the acceleration of the
    /// lever arm found so far, until that settles.
    fn of_blocks(blocks: &[Block], lever: LeverArm) -> BlocksEvidence {
        let max_rate_dps = slow_rate_dps(blocks);
        let used: Vec<&Block> = blocks
            .iter()
            .filter(|b| b.gentle && b.rate_dps.length() < max_rate_dps)
            .collect();
        let mut lever_m = DVec3::ZERO;
        let mut fit = BlocksFit::new(&used, lever_m, lever);
        if lever == LeverArm::Fitted {
            // The poses' fit takes part of the arm's acceleration for the
            // accelerometer's own errors, so each pass finds only part of
            // what is left (on a stepper's arm 25 cm long: 21 cm, then
            // 3.4, 0.4, 0.1).
            for _ in 1..MAX_LEVER_PASSES {
                let more_m = fit.gyro.estimate().lever_m;
                lever_m += more_m;
                fit = BlocksFit::new(&used, lever_m, lever);
                if more_m.length() < LEVER_SETTLED_M {
                    break;
                }
            }
        }
        BlocksEvidence {
            evidence: Self {
                gyro_scale: fit.gyro.scale_evidence(&fit.accel.tilt_params()),
                poses: fit.poses,
                trials: 1,
            },
            bias_dps: fit.gyro.estimate().bias_dps,
        }
    }

    /// Adds another trial's evidence of the same unit.
    pub fn merge(&mut self, other: &Self) {
        self.poses.merge(&other.poses);
        self.gyro_scale.merge(&other.gyro_scale);
        self.trials += other.trials;
    }

    /// The accelerometer's fit from all the poses; the gyroscope's scale
    /// errors judged against it, and their standard deviations.
    fn estimate(&self) -> (AccelFit, (DVec3, DVec3)) {
        let accel = AccelFit::of_poses(&self.poses.poses());
        let scale = self.gyro_scale.estimate(&accel.tilt_params());
        (accel, scale)
    }

    /// The corrections all the evidence supports: the accelerometer's fit,
    /// and the scale errors seen well enough (zero on the others).
    pub fn calibration(&self) -> SelfCalibration {
        let (accel, (scale, scale_sd)) = self.estimate();
        let seen = scale_sd.cmplt(DVec3::splat(SCALE_SD_APPLIED));
        SelfCalibration {
            accel,
            gyro_scale: DVec3::select(seen, scale, DVec3::ZERO),
            gyro_scale_seen: seen,
        }
    }
}

/// A unit's evidence learnt from a trial as it streams in: the
/// gyroscope's scale error is applied once the evidence shows it well
/// enough ([`UnitEvidence::calibration`]), refitted every
/// [`Learner::REFIT_BLOCKS`] blocks from all the trial's blocks so far.
/// Only the scale: a causal fit of the accelerometer helps a rig whose
/// poses are gravity alone, but a person's first few poses carry the
/// limb's own acceleration, and a fit from them misreads the first
/// minutes of free motion (the simulated 60-minute session's first 10
/// minutes read about 2 deg against 0.55). No lever arm either
/// ([`LeverArm::Ignored`]): a trial's first blocks rarely tell an arm
/// from a scale (a shaft turning at one rate reads its arm's acceleration
/// as an offset), and fitting one slowed the learning (the real
/// `song-pitch_slow` read 1.33 deg live against 0.83).
#[derive(Clone, Debug)]
pub struct Learner {
    blocker: Blocker,
    blocks: Vec<Block>,
    next_refit: usize,
}

impl Learner {
    /// Blocks between refits (10 s).
    pub const REFIT_BLOCKS: usize = 40;

    /// `clip_dps`: the gyroscope's full scale.
    pub fn new(clip_dps: f64) -> Self {
        Self {
            blocker: Blocker::new(clip_dps),
            blocks: Vec::new(),
            next_refit: Self::REFIT_BLOCKS,
        }
    }

    /// One raw sample (own clock, s; g; deg/s), the estimator's bias now
    /// (deg/s); the gyroscope's scale error when a refit is due.
    pub fn push(
        &mut self,
        time_s: f64,
        accel_g: [f64; 3],
        gyro_dps: [f64; 3],
        bias_dps: DVec3,
    ) -> Option<DVec3> {
        let block = self.blocker.push(time_s, accel_g, gyro_dps)?;
        self.blocks.push(block);
        if self.blocks.len() < self.next_refit {
            return None;
        }
        self.next_refit += Self::REFIT_BLOCKS;
        // The bias the estimator has learnt since: the next blocks are
        // integrated with it (a new segment).
        self.blocker.set_bias_dps(bias_dps);
        let evidence = UnitEvidence::of_blocks(&self.blocks, LeverArm::Ignored).evidence;
        Some(evidence.calibration().gyro_scale)
    }
}

/// Whether a fit finds the accelerometer's lever arm too: where it sits
/// from the point its sensor turns about, whose centripetal and
/// tangential acceleration it reads on top of gravity ([`Gravity::at`]).
#[derive(Clone, Copy, Debug, PartialEq)]
enum LeverArm {
    Fitted,
    /// Taken as zero.
    Ignored,
}

/// The poses, the accelerometer's fit from them and the gyroscope's
/// windows, each reading less the acceleration of a lever arm.
struct BlocksFit {
    poses: PoseCells,
    accel: AccelFit,
    gyro: GyroFit,
}

impl BlocksFit {
    /// `lever_m`: the lever arm taken off, m (sensor frame); the gyroscope's
    /// fit finds the rest where `lever` says.
    fn new(used: &[&Block], lever_m: DVec3, lever: LeverArm) -> Self {
        let mut poses = PoseCells::default();
        for b in used {
            poses.add(
                b.accel_g - lever_acceleration_g(b, lever_m),
                b.direction_sd_rad,
            );
        }
        let accel = AccelFit::of_poses(&poses.poses());
        let mut gyro = GyroFit::with_lever_taken(lever_m);
        for b in used {
            let gravity = Gravity::at(b, &accel, lever_m);
            gyro.add(
                **b,
                match lever {
                    LeverArm::Fitted => gravity,
                    LeverArm::Ignored => gravity.lever_ignored(),
                },
            );
        }
        Self { poses, accel, gyro }
    }
}

/// A set of blocks' evidence, and the bias they still carry.
struct BlocksEvidence {
    evidence: UnitEvidence,
    /// deg/s.
    bias_dps: DVec3,
}

/// The blocks of a series integrated with `bias_dps` taken off.
fn blocks_of(series: &SensorSeries, clip_dps: f64, bias_dps: DVec3) -> Vec<Block> {
    let mut blocker = Blocker::new(clip_dps);
    blocker.set_bias_dps(bias_dps);
    (0..series.len())
        .filter_map(|k| {
            blocker.push(
                series.timestamp_ms[k] as f64 / 1000.0,
                series.accel_g(k),
                series.gyro_dps(k),
            )
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DQuat;

    const DEG: f64 = core::f64::consts::PI / 180.0;

    /// A sensor turning slowly about each of `axes` in turn, 7 s each
    /// (100 Hz, `seconds` long), from the pose `start` (sensor to world),
    /// read by a unit whose rates are `(1 + scale) true + bias_dps` and
    /// whose accelerometer is `(I + s) true + offset`.
    fn series_about(
        axes: &[DVec3],
        start: DQuat,
        scale: DVec3,
        bias_dps: DVec3,
        accel: AccelFit,
        seconds: f64,
    ) -> SensorSeries {
        let mut s = SensorSeries::default();
        let mut q = start;
        let n = (seconds * 100.0) as usize;
        for k in 0..n {
            let t = k as f64 / 100.0;
            let axis = axes[(t / 7.0) as usize % axes.len()];
            // 40 deg/s one way, then the other, each 3.5 s.
            let rate = axis * 40.0 * libm::sin(t / 7.0 * 2.0 * core::f64::consts::PI).signum();
            q = (q * DQuat::from_scaled_axis(rate * DEG * 0.01)).normalize();
            let up = q.inverse() * DVec3::Z;
            let measured = accel.distort(up);
            s.push(
                k as i64 * 10,
                k as f64 * 10.0,
                measured.to_array(),
                (rate * (DVec3::ONE + scale) + bias_dps).to_array(),
            );
        }
        s
    }

    /// The same about each of its axes, tilted so that a turn about any
    /// of them moves gravity.
    fn series(scale: DVec3, bias_dps: DVec3, accel: AccelFit, seconds: f64) -> SensorSeries {
        let tilted = DQuat::from_axis_angle(DVec3::new(1.0, 1.0, 0.0).normalize(), 50.0 * DEG);
        series_about(
            &[DVec3::X, DVec3::Y, DVec3::Z],
            tilted,
            scale,
            bias_dps,
            accel,
            seconds,
        )
    }

    /// A unit's accelerometer errors: offsets, a symmetric scale and a
    /// common gain.
    fn accel_errors() -> AccelFit {
        AccelFit {
            offset_g: DVec3::new(0.02, -0.015, 0.025),
            scale: glam::DMat3::from_cols(
                DVec3::new(0.015, 0.004, -0.003),
                DVec3::new(0.004, -0.01, 0.002),
                DVec3::new(-0.003, 0.002, 0.02),
            ),
            poses: 0,
            gain: 0.03,
        }
    }

    /// The largest angle, deg, between gravity as `fit` corrects the unit's
    /// readings and as it is, over the poses a turn about `axis` from
    /// upright visits.
    fn worst_tilt_deg(fit: &SelfCalibration, errors: &AccelFit, axis: DVec3) -> f64 {
        (0..72)
            .map(|k| {
                let up = DQuat::from_axis_angle(axis, k as f64 * 5.0 * DEG).inverse() * DVec3::Z;
                let measured = errors.distort(up);
                DVec3::from_array(fit.accel_g(measured.to_array()))
                    .angle_between(up)
                    .to_degrees()
            })
            .fold(0.0, f64::max)
    }

    #[test]
    fn trials_of_one_unit_pool_into_a_fit_right_at_every_pose_they_visited() {
        let errors = accel_errors();
        let trial = |axis: DVec3| {
            let s = series_about(
                &[axis],
                DQuat::IDENTITY,
                DVec3::ZERO,
                DVec3::ZERO,
                errors,
                90.0,
            );
            UnitEvidence::of_series(&s, 250.0, DVec3::ZERO)
        };
        let (about_x, about_y) = (trial(DVec3::X), trial(DVec3::Y));
        let mut pooled = about_x.clone();
        pooled.merge(&about_y);
        assert_eq!(pooled.trials, 2);
        let (x_alone, both) = (about_x.calibration(), pooled.calibration());
        // A turn about x alone leaves the x offset unseen (it changes the
        // magnitudes there only at second order): tilted off its plane.
        let (own, other) = (
            worst_tilt_deg(&x_alone, &errors, DVec3::X),
            worst_tilt_deg(&x_alone, &errors, DVec3::Y),
        );
        let pooled_at = |axis| worst_tilt_deg(&both, &errors, axis);
        assert!(
            pooled_at(DVec3::X) < own,
            "{} against {own}",
            pooled_at(DVec3::X)
        );
        assert!(
            pooled_at(DVec3::Y) < 0.6 * other,
            "{} against {other}",
            pooled_at(DVec3::Y)
        );
    }

    #[test]
    fn gyroscope_evidence_pools_across_trials_whose_biases_differ() {
        let scale = DVec3::new(0.02, -0.015, 0.01);
        let trial = |bias: DVec3| {
            let s = series(scale, bias, AccelFit::default(), 60.0);
            UnitEvidence::of_series(&s, 250.0, bias + DVec3::splat(0.4))
        };
        let first = trial(DVec3::new(2.0, -3.0, 5.0));
        let mut pooled = first.clone();
        pooled.merge(&trial(DVec3::new(-4.0, 1.0, -2.0)));
        let (_, (alone, alone_sd)) = first.estimate();
        let (_, (both, both_sd)) = pooled.estimate();
        // Two trials' information: the standard deviation shrinks by about
        // the square root of two, and the estimate keeps to the truth.
        let shrunk = both_sd / alone_sd;
        assert!(
            shrunk.max_element() < 0.8,
            "{both_sd:?} against {alone_sd:?}"
        );
        assert!(
            (both - scale).abs().max_element() < 0.002,
            "{both:?} (alone {alone:?})"
        );
    }

    #[test]
    fn turns_about_every_axis_find_the_accelerometer_errors() {
        let errors = accel_errors();
        let s = series(DVec3::ZERO, DVec3::ZERO, errors, 120.0);
        let fit = UnitEvidence::of_series(&s, 250.0, DVec3::ZERO).calibration();
        // Without a common gain in the model, this unit's 3 % read as
        // offsets and tilted it by 1.2 deg.
        for axis in [DVec3::X, DVec3::Y] {
            let tilt = worst_tilt_deg(&fit, &errors, axis);
            assert!(tilt < 0.4, "{tilt} deg about {axis}: {:?}", fit.accel);
        }
        // 0.0044 g off: at one rate per axis a lever arm the fit finds
        // takes a little of the offsets (0.0035 with none fitted, and the
        // worst tilt 0.29 deg where it is 0.36).
        assert!(
            (fit.accel.offset_g - errors.offset_g).length() < 0.005,
            "{:?}",
            fit.accel
        );
    }

    /// A limb turning about each axis in turn (from a tilted start), 36 s
    /// at `slow_dps` then 36 s at `fast_dps` (18 s one way, 18 s back),
    /// its sensor `lever_m` from the turn's centre (sensor frame, m): it
    /// also feels the centripetal acceleration, as a forearm swung at the
    /// shoulder does.
    fn swinging(slow_dps: f64, fast_dps: f64, lever_m: DVec3, accel: AccelFit) -> SensorSeries {
        swinging_read_by(slow_dps, fast_dps, lever_m, accel, DVec3::ZERO)
    }

    /// [`swinging`], its rates read `1 + scale` times the truth.
    fn swinging_read_by(
        slow_dps: f64,
        fast_dps: f64,
        lever_m: DVec3,
        accel: AccelFit,
        scale: DVec3,
    ) -> SensorSeries {
        let mut s = SensorSeries::default();
        let mut q = DQuat::from_axis_angle(DVec3::new(1.0, 1.0, 0.0).normalize(), 50.0 * DEG);
        for k in 0..21_600 {
            let t = k as f64 / 100.0;
            let axis = [DVec3::X, DVec3::Y, DVec3::Z][(t / 72.0) as usize % 3];
            let speed = if t % 72.0 < 36.0 { slow_dps } else { fast_dps };
            let rate_dps = axis * speed * libm::sin(t / 18.0 * core::f64::consts::PI).signum();
            q = (q * DQuat::from_scaled_axis(rate_dps * DEG * 0.01)).normalize();
            let w = rate_dps * DEG;
            let centripetal_g = w.cross(w.cross(lever_m)) / 9.806_65;
            let up = q.inverse() * DVec3::Z;
            let measured = accel.distort(up);
            s.push(
                k as i64 * 10,
                k as f64 * 10.0,
                (measured + centripetal_g).to_array(),
                (rate_dps * (DVec3::ONE + scale)).to_array(),
            );
        }
        s
    }

    #[test]
    fn a_limbs_fast_swings_do_not_bend_the_fit_when_it_also_turns_slowly() {
        let errors = accel_errors();
        // 45 deg/s, 40 cm from the shoulder: up to 0.025 g of swing.
        let lever_m = DVec3::new(-0.3, 0.2, 0.2);
        let s = swinging(10.0, 45.0, lever_m, errors);
        let fit = UnitEvidence::of_series(&s, 250.0, DVec3::ZERO).calibration();
        // From the slow turns alone 0.0016 g off; from every gentle block
        // (the swings' poses too) it read 0.010.
        let off_g = (fit.accel.offset_g - errors.offset_g).length();
        assert!(off_g < 0.004, "{off_g} g off: {:?}", fit.accel);
    }

    /// A stepper's arm: the sensor `lever_m` from the shaft (sensor frame,
    /// m), swung to and fro over 90 deg about its y axis at 30 deg/s from
    /// a pose hanging below it, each swing's rate ramped up and down over
    /// a second; its rates read `1 + scale` times the truth.
    fn on_an_arm(lever_m: DVec3, scale: DVec3) -> SensorSeries {
        let mut s = SensorSeries::default();
        let start = DQuat::from_axis_angle(DVec3::X, 20.0 * DEG);
        let swing_s = 4.0;
        let (mut angle, mut w_before) = (0.0f64, DVec3::ZERO);
        for k in 0..12_000 {
            let t = k as f64 / 100.0;
            let phase = t % swing_s;
            let ramp = (phase.min(swing_s - phase)).min(1.0);
            let sign = if (t / swing_s) as usize % 2 == 0 {
                1.0
            } else {
                -1.0
            };
            let rate_dps = DVec3::Y * 30.0 * sign * ramp;
            angle += rate_dps.y * 0.01;
            let q = start * DQuat::from_axis_angle(DVec3::Y, angle * DEG);
            let w = rate_dps * DEG;
            let dw = (w - w_before) / 0.01;
            w_before = w;
            let own_g = (w.cross(w.cross(lever_m)) + dw.cross(lever_m)) / 9.806_65;
            s.push(
                k as i64 * 10,
                k as f64 * 10.0,
                (q.inverse() * DVec3::Z + own_g).to_array(),
                (rate_dps * (DVec3::ONE + scale)).to_array(),
            );
        }
        s
    }

    #[test]
    fn a_sensor_on_an_arm_reads_its_gyroscope_scale_with_the_arms_swing_taken_off() {
        let scale = DVec3::new(0.0, -0.012, 0.0);
        // 25 cm from the shaft.
        let s = on_an_arm(DVec3::new(-0.25, 0.0, 0.05), scale);
        let blocks = blocks_of(&s, 250.0, DVec3::ZERO);
        let read = |lever| {
            let evidence = UnitEvidence::of_blocks(&blocks, lever).evidence;
            evidence.estimate().1 .0.y
        };
        let (fitted, ignored) = (read(LeverArm::Fitted), read(LeverArm::Ignored));
        assert!(
            (fitted - scale.y).abs() < 0.001,
            "{fitted} (the arm ignored: {ignored})"
        );
        assert!(
            (ignored - scale.y).abs() > 0.002,
            "the arm ignored: {ignored}"
        );
    }

    #[test]
    fn a_trials_gyroscope_is_judged_against_the_accelerometer_all_its_units_trials_fit() {
        let errors = accel_errors();
        let scale = DVec3::new(0.02, -0.015, 0.01);
        let start = DQuat::from_axis_angle(DVec3::new(1.0, 1.0, 0.0).normalize(), 50.0 * DEG);
        let trial = |axes: &[DVec3], seconds| {
            let s = series_about(axes, start, scale, DVec3::ZERO, errors, seconds);
            UnitEvidence::of_series(&s, 250.0, DVec3::ZERO)
        };
        // Turns about x alone show the x scale, and too few poses to fit
        // the accelerometer; turns about y and z show no x scale, and the
        // poses.
        let about_x = trial(&[DVec3::X], 20.0);
        let mut pooled = about_x.clone();
        pooled.merge(&trial(&[DVec3::Y, DVec3::Z], 120.0));
        let (_, (alone, _)) = about_x.estimate();
        let (_, (both, _)) = pooled.estimate();
        // Alone 1 % off; pooled a quarter of that (what is left: turns
        // about one axis at one rate tell a lever arm from a scale only
        // in part).
        let (off_alone, off_pooled) = ((alone.x - scale.x).abs(), (both.x - scale.x).abs());
        assert!(off_alone > 0.005, "alone {alone:?}");
        assert!(off_pooled < off_alone / 3.0, "{both:?} (alone {alone:?})");
    }

    #[test]
    fn finds_a_known_gyroscope_scale_and_bias() {
        let scale = DVec3::new(0.02, -0.015, 0.01);
        let bias = DVec3::new(2.0, -3.0, 5.0);
        // As an estimator knows the bias: half a degree per second off.
        let guess = bias + DVec3::new(0.5, -0.5, 0.3);
        let fit = UnitEvidence::of_series(
            &series(scale, bias, AccelFit::default(), 120.0),
            250.0,
            guess,
        )
        .calibration();
        assert!(
            (fit.gyro_scale - scale).abs().max_element() < 0.002,
            "{:?}",
            fit.gyro_scale
        );
    }

    /// The learner finds the scale as the samples come, once it has seen
    /// enough of them, and not before.
    #[test]
    fn the_learner_finds_a_known_gyroscope_scale_as_the_trial_goes() {
        let scale = DVec3::new(0.02, -0.015, 0.01);
        let bias = DVec3::new(2.0, -3.0, 5.0);
        let s = series(scale, bias, AccelFit::default(), 120.0);
        let mut learner = Learner::new(250.0);
        let mut fits = Vec::new();
        for k in 0..s.len() {
            let time_s = s.timestamp_ms[k] as f64 / 1000.0;
            // As an estimator knows the bias: half a degree per second off.
            let guess = bias + DVec3::new(0.5, -0.5, 0.3);
            if let Some(fit) = learner.push(time_s, s.accel_g(k), s.gyro_dps(k), guess) {
                fits.push(fit);
            }
        }
        // One refit every 10 s of blocks.
        assert!((10..=12).contains(&fits.len()), "{}", fits.len());
        let last = fits.last().unwrap();
        assert!((*last - scale).abs().max_element() < 0.002, "{last:?}");
        // The first refit has seen 10 s: the turns about one axis alone.
        let first = fits[0];
        assert!(
            first.x == 0.0 || first.y == 0.0 || first.z == 0.0,
            "{first:?}"
        );
    }
}
