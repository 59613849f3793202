//! A gyroscope's scale errors (and its mean bias), fitted from the
//! trial itself: between two gentle blocks the gyroscope's turn must carry
//! gravity's direction at the first to its direction at the second.
//!
//! A scale error makes a filter read every turn short or long (2.5 % is
//! 4.5 deg over 180 deg) and lag by rate × error × time constant; the
//! accelerometer alone sees it, and only once its own errors are corrected
//! ([`super::accel_fit`]), since an accelerometer's scale error bends the
//! inclinations it reads by as much.
//!
//! The model is linear in the parameters: with the rate read as
//! `(1 + k) true + b`, a small change of `k` and `b` turns the predicted
//! direction `g` by `phi = -R_j' (dC k + dD b)` (the blocks' sums,
//! [`super::blocks::Block`]), which moves it by `g x phi`. An accelerometer
//! at `r` from the point its sensor turns about also reads that point's
//! acceleration, `w x (w x r) + dw x r`; taken off, it moves each block's
//! direction by a matrix times `r` ([`Gravity::at`]). Each window adds its
//! three residuals to normal equations over `[k, b, r]` (nine); a prior
//! holds a scale no motion showed at zero, and the trial's own bias and
//! arm are marginalised out of the scale's evidence.
//!
//! The directions are those the accelerometer's fit corrects, and a fit
//! from one trial's poses is only right near them. So the equations also
//! keep, to first order, how their right-hand side moves with that fit's
//! tilting parameters ([`TiltParams`]): pooled over a unit's trials, the
//! scale is then judged against the accelerometer fitted from all their
//! poses, not each trial's own (the simulated units' deviation-only trial
//! of seed 1, judged against its own fit, read the forearm gyroscope's x
//! scale as 4.5 % where it is 0.9 %; against the pooled fit, 1.5 %; no
//! lever arm fitted in either).

use super::accel_fit::{TiltParams, TiltSensitivity};
use super::blocks::Block;
use crate::wrist::lever::{self, cross_matrix};
use alloc::collections::VecDeque;
use glam::{DMat3, DVec3};
use nalgebra::{Matrix3, SMatrix, SVector, Vector3};

/// A window's length, s: long enough for a slow motion to turn the sensor
/// several degrees, short enough that the bias barely adds up.
const WINDOW_S: f64 = 1.0;
/// Windows shorter than this are not used, s.
const MIN_WINDOW_S: f64 = 0.3;
/// The prior: scale errors of this size (the MPU-9150's data sheet gives
/// 3 %) ...
const PRIOR_SCALE_SD: f64 = 0.03;
/// ... and biases of this size, rad/s (its zero-rate tolerance, 20 deg/s).
const PRIOR_BIAS_SD_RAD_S: f64 = 0.35;
/// ... and the accelerometer this far from the point the sensor turns
/// about, m, in each direction (a forearm's length from the elbow).
const PRIOR_LEVER_SD_M: f64 = 0.3;
const STANDARD_GRAVITY_M_S2: f64 = 9.806_65;
/// The parameters: scale errors, biases (rad/s), lever arm (m).
const N: usize = 9;
const DEG: f64 = core::f64::consts::PI / 180.0;

/// The fit's result (the maximum a posteriori estimate).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct GyroEstimate {
    /// Each axis's scale error: the rate reads `1 + scale` times the truth.
    pub scale: DVec3,
    /// The posterior standard deviation of each scale error.
    pub scale_sd: DVec3,
    /// The mean bias beyond the one the blocks were integrated with, deg/s.
    pub bias_dps: DVec3,
    /// The lever arm beyond the one the directions were corrected for, m.
    pub lever_m: DVec3,
    /// How many windows the fit saw.
    pub windows: usize,
    /// The windows' weighted squared residuals at the estimate, per window
    /// (about 1 when the directions agree as well as their noise allows).
    pub cost_per_window: f64,
}

/// Gravity's direction at a gentle block: the accelerometer's corrected
/// mean reading, and how it turns with the correction's tilting
/// parameters ([`super::accel_fit::AccelFit::direction_with_sensitivity`]).
#[derive(Clone, Copy, Debug)]
pub struct Gravity {
    pub direction: DVec3,
    pub sensitivity: TiltSensitivity,
    /// How the direction turns with the accelerometer's lever arm (m, in
    /// the sensor's frame, from the point it turns about): the block's
    /// centripetal and tangential acceleration taken off.
    pub lever: DMat3,
}

impl Gravity {
    /// At a block, its reading corrected by `accel` and for the
    /// acceleration of a lever arm `lever_m` (m, sensor frame).
    pub fn at(block: &Block, accel: &super::accel_fit::AccelFit, lever_m: DVec3) -> Self {
        let reading = block.accel_g - lever_acceleration_g(block, lever_m);
        let (direction, sensitivity) = accel.direction_with_sensitivity(reading);
        let length = accel.apply(reading).length().max(1e-9);
        let moving = lever_matrix(block);
        let project = DMat3::IDENTITY - outer(direction, direction);
        let lever = -(project * moving) * (1.0 / (length * STANDARD_GRAVITY_M_S2));
        Self {
            direction,
            sensitivity,
            lever,
        }
    }

    /// With its lever arm held where it was taken: the fit finds none.
    pub fn lever_ignored(self) -> Self {
        Self {
            lever: DMat3::ZERO,
            ..self
        }
    }
}

/// The matrix that takes a lever arm, m, to its acceleration at a block,
/// m/s^2: `w x (w x r) + dw x r` (the block's mean rate and its change).
fn lever_matrix(block: &Block) -> DMat3 {
    lever::lever_matrix(block.rate_dps * DEG, block.angular_accel_dps2 * DEG)
}

/// What an accelerometer at `lever_m` from the point the sensor turns
/// about (m, sensor frame) reads of its own motion at a block, g.
pub fn lever_acceleration_g(block: &Block, lever_m: DVec3) -> DVec3 {
    lever_matrix(block) * lever_m / STANDARD_GRAVITY_M_S2
}

fn outer(a: DVec3, b: DVec3) -> DMat3 {
    DMat3::from_cols(a * b.x, a * b.y, a * b.z)
}

/// The normal equations, fed block by block.
#[derive(Clone, Debug)]
pub struct GyroFit {
    normal: SMatrix<f64, N, N>,
    rhs: SVector<f64, N>,
    /// How `rhs` moves with the accelerometer's tilting parameters:
    /// `rhs(tilt + d) = rhs(tilt) - by_tilt d`.
    by_tilt: SMatrix<f64, N, 9>,
    /// The weighted squared residuals at zero.
    cost_at_zero: f64,
    windows: usize,
    /// The lever arm the directions were already corrected for, m: the
    /// prior holds the whole arm, this and the fit's own, near zero.
    lever_taken_m: DVec3,
    /// Recent gentle blocks with their gravity directions, oldest first.
    recent: VecDeque<(Block, Gravity)>,
}

impl Default for GyroFit {
    fn default() -> Self {
        Self {
            normal: SMatrix::zeros(),
            rhs: SVector::zeros(),
            by_tilt: SMatrix::zeros(),
            cost_at_zero: 0.0,
            windows: 0,
            lever_taken_m: DVec3::ZERO,
            recent: VecDeque::new(),
        }
    }
}

impl GyroFit {
    /// For directions already corrected for the acceleration of a lever
    /// arm `lever_m` (m, sensor frame; [`Gravity::at`]).
    pub fn with_lever_taken(lever_m: DVec3) -> Self {
        Self {
            lever_taken_m: lever_m,
            ..Self::default()
        }
    }

    /// The right-hand side with the prior's pull on the lever arm: towards
    /// none at all, not towards none beyond the one taken.
    fn rhs_with_prior(&self) -> SVector<f64, N> {
        let mut rhs = self.rhs;
        for i in 0..3 {
            rhs[6 + i] -= self.lever_taken_m[i] / (PRIOR_LEVER_SD_M * PRIOR_LEVER_SD_M);
        }
        rhs
    }

    /// A gentle block with its gravity direction: paired with the gentle
    /// block about `WINDOW_S` before it in the same segment, if any.
    pub fn add(&mut self, block: Block, gravity: Gravity) {
        while self.recent.front().is_some_and(|(b, _)| {
            b.segment != block.segment || block.time_s - b.time_s > 2.0 * WINDOW_S
        }) {
            self.recent.pop_front();
        }
        let earlier = self
            .recent
            .iter()
            .filter(|(b, _)| block.time_s - b.time_s >= MIN_WINDOW_S)
            .min_by(|(a, _), (b, _)| {
                let off = |x: &Block| (block.time_s - x.time_s - WINDOW_S).abs();
                off(a).total_cmp(&off(b))
            })
            .copied();
        if let Some((from, from_gravity)) = earlier {
            self.add_window(&from, from_gravity, &block, gravity);
        }
        self.recent.push_back((block, gravity));
    }

    fn add_window(&mut self, from: &Block, from_gravity: Gravity, to: &Block, to_gravity: Gravity) {
        // Gravity at `to`, in `to`'s frame, as the gyroscope predicts it.
        let relative = from.turn.inverse() * to.turn;
        let carried = DMat3::from_quat(relative.inverse());
        let predicted = carried * from_gravity.direction;
        let residual = to_gravity.direction - predicted;
        let residual_by_tilt =
            to_gravity.sensitivity - to_nalgebra(carried) * from_gravity.sensitivity;
        let to_frame = DMat3::from_quat(to.turn).transpose();
        let by_scale = cross_matrix(predicted) * to_frame * (to.scale_sum - from.scale_sum);
        let by_bias = cross_matrix(predicted) * to_frame * (to.bias_sum - from.bias_sum);
        let by_lever = to_gravity.lever - carried * from_gravity.lever;
        let h = SMatrix::<f64, 3, N>::from_fn(|i, j| match j {
            0..3 => by_scale.col(j)[i],
            3..6 => by_bias.col(j - 3)[i],
            _ => by_lever.col(j - 6)[i],
        });
        let sd = from.direction_sd_rad + to.direction_sd_rad;
        let w = 1.0 / (sd * sd);
        let r = Vector3::new(residual.x, residual.y, residual.z);
        self.normal += w * h.transpose() * h;
        self.rhs -= w * h.transpose() * r;
        self.by_tilt += w * h.transpose() * residual_by_tilt;
        self.cost_at_zero += w * r.norm_squared();
        self.windows += 1;
    }

    /// The maximum a posteriori estimate now.
    pub fn estimate(&self) -> GyroEstimate {
        let mut normal = self.normal;
        for i in 0..N {
            let sd = match i {
                0..3 => PRIOR_SCALE_SD,
                3..6 => PRIOR_BIAS_SD_RAD_S,
                _ => PRIOR_LEVER_SD_M,
            };
            normal[(i, i)] += 1.0 / (sd * sd);
        }
        let Some(c) = normal.cholesky() else {
            return GyroEstimate::default();
        };
        let x = c.solve(&self.rhs_with_prior());
        // |r + H x|^2 summed: the cost at zero, less twice x'(-H'r), plus x'(H'H)x.
        let cost =
            self.cost_at_zero - 2.0 * x.dot(&self.rhs) + (x.transpose() * self.normal * x)[(0, 0)];
        let covariance = c.inverse();
        let sd = |i: usize| libm::sqrt(covariance[(i, i)]);
        GyroEstimate {
            scale: DVec3::new(x[0], x[1], x[2]),
            scale_sd: DVec3::new(sd(0), sd(1), sd(2)),
            bias_dps: DVec3::new(x[3], x[4], x[5]) / DEG,
            lever_m: DVec3::new(x[6], x[7], x[8]),
            windows: self.windows,
            cost_per_window: cost / self.windows.max(1) as f64,
        }
    }
}

impl GyroFit {
    /// What the windows say of the scale alone, the bias (this trial's own:
    /// a unit's bias moves from trial to trial, its scale does not)
    /// marginalised out with its prior; `tilt`: the accelerometer
    /// correction's parameters the gravity directions were corrected with.
    pub fn scale_evidence(&self, tilt: &TiltParams) -> ScaleEvidence {
        let mut bias_normal = self.normal.fixed_view::<6, 6>(3, 3).into_owned();
        for i in 0..6 {
            let sd = if i < 3 {
                PRIOR_BIAS_SD_RAD_S
            } else {
                PRIOR_LEVER_SD_M
            };
            bias_normal[(i, i)] += 1.0 / (sd * sd);
        }
        let Some(bias_c) = bias_normal.cholesky() else {
            return ScaleEvidence::default();
        };
        let cross = self.normal.fixed_view::<3, 6>(0, 3).into_owned();
        let through_bias = cross * bias_c.inverse();
        let by_tilt =
            self.by_tilt.fixed_rows::<3>(0) - through_bias * self.by_tilt.fixed_rows::<6>(3);
        let all = self.rhs_with_prior();
        let rhs = all.fixed_rows::<3>(0) - through_bias * all.fixed_rows::<6>(3);
        ScaleEvidence::new(
            self.normal.fixed_view::<3, 3>(0, 0) - through_bias * cross.transpose(),
            // Moved to a tilt of zero, to first order.
            rhs + by_tilt * tilt,
            by_tilt,
            self.windows,
        )
    }
}

fn to_nalgebra(m: DMat3) -> Matrix3<f64> {
    Matrix3::from_fn(|i, j| m.col(j)[i])
}

/// Normal equations over a gyroscope's three scale errors (information
/// and its right-hand side, in the windows' squared radians), summed over
/// trials, with how the right-hand side moves with the accelerometer
/// correction the directions are judged against; plain arrays, so that
/// they are stored as they are.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
// Evidence stored before `by_tilt` reads it as zero: judged against each
// trial's own accelerometer fit, as it was gathered.
#[cfg_attr(feature = "serde", serde(default))]
pub struct ScaleEvidence {
    /// Row-major.
    information: [[f64; 3]; 3],
    /// At an accelerometer correction that tilts nothing (first order).
    rhs: [f64; 3],
    /// Row-major, 3 x 9: `rhs` at a correction with tilting parameters `t`
    /// is `rhs - by_tilt t`.
    by_tilt: [[f64; 9]; 3],
    /// How many windows it sums.
    pub windows: usize,
}

impl ScaleEvidence {
    fn new(
        information: Matrix3<f64>,
        rhs: Vector3<f64>,
        by_tilt: SMatrix<f64, 3, 9>,
        windows: usize,
    ) -> Self {
        Self {
            information: core::array::from_fn(|i| core::array::from_fn(|j| information[(i, j)])),
            rhs: core::array::from_fn(|i| rhs[i]),
            by_tilt: core::array::from_fn(|i| core::array::from_fn(|j| by_tilt[(i, j)])),
            windows,
        }
    }

    fn information(&self) -> Matrix3<f64> {
        Matrix3::from_fn(|i, j| self.information[i][j])
    }

    fn by_tilt(&self) -> SMatrix<f64, 3, 9> {
        SMatrix::from_fn(|i, j| self.by_tilt[i][j])
    }

    /// Adds another trial's.
    pub fn merge(&mut self, other: &Self) {
        *self = Self::new(
            self.information() + other.information(),
            Vector3::from(self.rhs) + Vector3::from(other.rhs),
            self.by_tilt() + other.by_tilt(),
            self.windows + other.windows,
        );
    }

    /// The maximum a posteriori scale errors and their standard
    /// deviations, the directions judged against an accelerometer
    /// corrected with tilting parameters `tilt`.
    pub fn estimate(&self, tilt: &TiltParams) -> (DVec3, DVec3) {
        let prior = Matrix3::identity() / (PRIOR_SCALE_SD * PRIOR_SCALE_SD);
        let Some(c) = (self.information() + prior).cholesky() else {
            return (DVec3::ZERO, DVec3::splat(PRIOR_SCALE_SD));
        };
        let x = c.solve(&(Vector3::from(self.rhs) - self.by_tilt() * tilt));
        let covariance = c.inverse();
        let sd = |i: usize| libm::sqrt(covariance[(i, i)]);
        (
            DVec3::new(x[0], x[1], x[2]),
            DVec3::new(sd(0), sd(1), sd(2)),
        )
    }
}
