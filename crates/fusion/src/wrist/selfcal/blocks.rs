//! A sensor's samples summarised in short blocks: where gravity pointed
//! (the block's mean accelerometer reading, when the motion was gentle
//! enough for it to be gravity alone) and how far the gyroscope had turned
//! the sensor by then, with the sums the gyroscope fit needs to say how
//! that turn changes with the gyroscope's scale and bias.

use glam::{DMat3, DQuat, DVec3};

const DEG: f64 = core::f64::consts::PI / 180.0;
/// A block's length, s: short enough that the sensor turns little within
/// it at a wrist's slow speeds, long enough to average the noise.
pub const BLOCK_S: f64 = 0.25;
/// A block reads gravity when the sensor turns slower than this, deg/s:
/// an accelerometer 10 cm from the turning axis then feels at most
/// 0.01 g of centripetal acceleration.
const GENTLE_RATE_DPS: f64 = 60.0;
/// ... its mean rate differs from the block before's by less than this,
/// deg/s (an angular acceleration of 100 deg/s^2: 0.009 g of tangential
/// acceleration at 5 cm; within a block the rate may shake, as a stepper
/// motor's does at 14 Hz, and average out) ...
const GENTLE_RATE_CHANGE_DPS: f64 = 10.0;
/// ... and its accelerometer's magnitude is within this of 1 g (the
/// self-calibration corrects errors of a few hundredths of a g).
const GENTLE_G: f64 = 0.1;
/// ... and its mean reading agrees with the block before's, carried by the
/// gyroscope's turn between them, within this, deg, and within
/// `CONSISTENT_G` in magnitude: a motion's own acceleration rarely stays
/// the same for 0.1 s, so it shows as a change the turn does not explain.
const CONSISTENT_DEG: f64 = 0.5;
const CONSISTENT_G: f64 = 0.005;
/// ... both widened by this many of the two means' standard errors (a
/// motor's shaking leaves some of itself in a mean). Measured on the
/// benchmark: at 0 the fast butterfly's plateaus read 0.63 deg, at 0.5
/// 0.45, at 1 0.56; from 1.5 up the free wrist's motion gets into the fit
/// (1.17 deg at 1.5, 1.31 at 2, against 0.99).
const CONSISTENT_SES: f64 = 0.5;
/// A gentle block's mean reading gives gravity's direction this well, rad
/// (noise, and the rounding of a unit's counts) ...
const DIRECTION_SD_RAD: f64 = 0.003;
/// ... less the centripetal and tangential acceleration of an
/// accelerometer this far from the turning axis, m, that the gyroscope's
/// fit leaves (it fits one lever arm per trial, [`super::gyro_fit`]; what
/// a limb's changing pivot adds on top is unknown, so a sensor on a
/// motor's shaft is trusted less than it could be).
const LEVER_M: f64 = 0.05;
const STANDARD_GRAVITY_M_S2: f64 = 9.806_65;
/// A step longer than this breaks the integration, s (a gap).
const MAX_STEP_S: f64 = 0.1;

/// One block.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Block {
    /// The block's middle sample, on the sensor's own clock, s.
    pub time_s: f64,
    /// The mean accelerometer reading, g (raw).
    pub accel_g: DVec3,
    /// The mean rate, deg/s (raw).
    pub rate_dps: DVec3,
    /// How fast the mean rate changed from the block before's, deg/s^2
    /// (zero for a segment's first block).
    pub angular_accel_dps2: DVec3,
    /// The motion was gentle: the mean reading is gravity alone.
    pub gentle: bool,
    /// How well the mean reading gives gravity's direction, rad (1 rad is
    /// 1 g across it).
    pub direction_sd_rad: f64,
    /// The mean reading's standard error, g.
    pub mean_se_g: f64,
    /// Blocks with the same segment were integrated without a gap or a
    /// saturation between them.
    pub segment: u32,
    /// The gyroscope's turn since the segment began, at the middle sample
    /// (sensor frame then to sensor frame at the segment's start).
    pub turn: DQuat,
    /// Sum over the samples so far of `R(turn_k) diag(rate_k) dt`, rad:
    /// how the turn changes with the gyroscope's scale on each axis.
    pub scale_sum: DMat3,
    /// Sum over the samples so far of `R(turn_k) dt`, s: how the turn
    /// changes with a bias.
    pub bias_sum: DMat3,
}

/// Builds blocks from samples as they arrive (the offline form feeds a
/// whole series, the streaming form one sample at a time).
#[derive(Clone, Debug)]
pub struct Blocker {
    /// Gyroscope readings at or beyond this are clipped, deg/s.
    clip_dps: f64,
    /// Taken from every rate before it is integrated, deg/s.
    bias_dps: DVec3,
    segment: u32,
    turn: DQuat,
    scale_sum: DMat3,
    bias_sum: DMat3,
    last_s: Option<f64>,
    /// The block in progress.
    start_s: f64,
    count: usize,
    accel_sum: DVec3,
    /// The sum of the readings' squared lengths, g^2 (for their spread).
    accel_sq_sum: f64,
    rate_sum: DVec3,
    /// The block before, in this segment.
    previous: Option<BlockBefore>,
    /// The state at the block's middle sample so far.
    middle: Option<(f64, DQuat, DMat3, DMat3)>,
}

/// What a block leaves for the next one to compare itself with.
#[derive(Clone, Copy, Debug)]
struct BlockBefore {
    /// Mean rate, deg/s.
    rate_dps: DVec3,
    /// Mean reading, g, in the sensor's frame at its middle.
    accel_g: DVec3,
    /// The segment's turn at its middle.
    turn: DQuat,
    /// The mean reading's standard error, g.
    mean_se_g: f64,
}

impl Blocker {
    pub fn new(clip_dps: f64) -> Self {
        Self {
            clip_dps,
            bias_dps: DVec3::ZERO,
            segment: 0,
            turn: DQuat::IDENTITY,
            scale_sum: DMat3::ZERO,
            bias_sum: DMat3::ZERO,
            last_s: None,
            start_s: 0.0,
            count: 0,
            accel_sum: DVec3::ZERO,
            accel_sq_sum: 0.0,
            rate_sum: DVec3::ZERO,
            previous: None,
            middle: None,
        }
    }

    /// Integrates from now on with this bias taken off, deg/s (a new
    /// segment begins: the sums so far were taken with the old one).
    pub fn set_bias_dps(&mut self, bias_dps: DVec3) {
        self.bias_dps = bias_dps;
        let time_s = self.last_s.unwrap_or(0.0);
        self.break_segment(time_s);
    }

    /// One raw sample (own clock, s; g; deg/s); a block when one ends.
    pub fn push(&mut self, time_s: f64, accel_g: [f64; 3], gyro_dps: [f64; 3]) -> Option<Block> {
        let rate_dps = DVec3::from_array(gyro_dps);
        let clipped = rate_dps.abs().max_element() >= self.clip_dps;
        let step_s = self.last_s.map_or(0.0, |last| time_s - last);
        self.last_s = Some(time_s);
        let mut finished = None;
        if !(0.0..=MAX_STEP_S).contains(&step_s) || clipped {
            // The turn is unknown across this sample.
            self.break_segment(time_s);
            return None;
        }
        if self.count == 0 {
            self.start_s = time_s;
        } else if time_s - self.start_s >= BLOCK_S {
            finished = self.finish();
            self.previous = finished.map(|b| BlockBefore {
                rate_dps: b.rate_dps,
                accel_g: b.accel_g,
                turn: b.turn,
                mean_se_g: b.mean_se_g,
            });
            self.reset_block(time_s);
        }
        // The turn over this step, at the rate read at its end. A change
        // of the rate in this step turns every later frame by as much,
        // seen from the frame after the step.
        let rate_rad_s = (rate_dps - self.bias_dps) * DEG;
        self.turn = (self.turn * DQuat::from_scaled_axis(rate_rad_s * step_s)).normalize();
        let rotation = DMat3::from_quat(self.turn);
        self.scale_sum += rotation * DMat3::from_diagonal(rate_rad_s * step_s);
        self.bias_sum += rotation * step_s;
        self.count += 1;
        // In the segment's frame, so that the mean is taken over one
        // direction however the sensor turns within the block.
        let turned = rotation * DVec3::from_array(accel_g);
        self.accel_sum += turned;
        self.accel_sq_sum += turned.length_squared();
        self.rate_sum += rate_dps;
        if time_s - self.start_s <= BLOCK_S / 2.0 {
            self.middle = Some((time_s, self.turn, self.scale_sum, self.bias_sum));
        }
        finished
    }

    /// A new segment; the block in progress is dropped.
    fn break_segment(&mut self, time_s: f64) {
        self.segment += 1;
        self.turn = DQuat::IDENTITY;
        self.scale_sum = DMat3::ZERO;
        self.bias_sum = DMat3::ZERO;
        self.previous = None;
        self.reset_block(time_s);
    }

    fn reset_block(&mut self, time_s: f64) {
        self.start_s = time_s;
        self.count = 0;
        self.accel_sum = DVec3::ZERO;
        self.accel_sq_sum = 0.0;
        self.rate_sum = DVec3::ZERO;
        self.middle = None;
    }

    fn finish(&self) -> Option<Block> {
        let (time_s, turn, scale_sum, bias_sum) = self.middle?;
        if self.count < 3 {
            return None;
        }
        let n = self.count as f64;
        // Back in the sensor's frame at the block's middle.
        let mean = self.accel_sum / n;
        let accel_g = DMat3::from_quat(turn).transpose() * mean;
        // The mean's standard error: a motor's shaking at 14 Hz leaves
        // some of itself in a 0.25 s mean, noise almost none.
        let spread_g2 = (self.accel_sq_sum / n - mean.length_squared()).max(0.0);
        let mean_se_g = libm::sqrt(spread_g2 / n);
        let rate_dps = self.rate_sum / n;
        // The change of rate since the block before, and whether that
        // block's reading, carried by the turn between, agrees with this one.
        let (rate_change, consistent) = match self.previous {
            Some(before) => {
                let carried = (before.turn.inverse() * turn).inverse() * before.accel_g;
                let noise_g = CONSISTENT_SES * (before.mean_se_g + mean_se_g);
                let agrees = carried.angle_between(accel_g) < CONSISTENT_DEG.to_radians() + noise_g
                    && (carried.length() - accel_g.length()).abs() < CONSISTENT_G + noise_g;
                (Some(rate_dps - before.rate_dps), agrees)
            }
            None => (None, false),
        };
        let angular_accel_dps2 = rate_change.map_or(DVec3::ZERO, |c| c / BLOCK_S);
        let rate_change_dps = rate_change.map_or(f64::INFINITY, DVec3::length);
        let rate_rad_s = rate_dps.length() * DEG;
        let angular_acceleration_rad_s2 = rate_change_dps * DEG / BLOCK_S;
        let direction_sd_rad = DIRECTION_SD_RAD
            + mean_se_g
            + (rate_rad_s * rate_rad_s + angular_acceleration_rad_s2) * LEVER_M
                / STANDARD_GRAVITY_M_S2;
        let gentle = consistent
            && rate_change_dps < GENTLE_RATE_CHANGE_DPS
            && rate_dps.length() < GENTLE_RATE_DPS
            && (accel_g.length() - 1.0).abs() < GENTLE_G;
        Some(Block {
            time_s,
            accel_g,
            rate_dps,
            angular_accel_dps2,
            gentle,
            direction_sd_rad,
            mean_se_g,
            segment: self.segment,
            turn,
            scale_sum,
            bias_sum,
        })
    }
}
