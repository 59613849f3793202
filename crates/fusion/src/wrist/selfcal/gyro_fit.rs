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
//! [`super::blocks::Block`]), which moves it by `g x phi`. Each window adds
//! its three residuals to normal equations over `[k_x, k_y, k_z, b_x, b_y,
//! b_z]`; a prior holds a scale no motion showed at zero.

use super::blocks::Block;
use alloc::collections::VecDeque;
use glam::{DMat3, DVec3};
use nalgebra::{Matrix3, Matrix3x6, SMatrix, SVector, Vector3};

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
const DEG: f64 = core::f64::consts::PI / 180.0;

/// The fit's result.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct GyroEstimate {
    /// Each axis's scale error: the rate reads `1 + scale` times the truth.
    pub scale: DVec3,
    /// The posterior standard deviation of each scale error.
    pub scale_sd: DVec3,
    /// The mean bias beyond the one the blocks were integrated with, deg/s.
    pub bias_dps: DVec3,
    /// How many windows the fit saw.
    pub windows: usize,
    /// The windows' weighted squared residuals at the estimate, per window
    /// (about 1 when the directions agree as well as their noise allows).
    pub cost_per_window: f64,
}

/// The normal equations, fed block by block.
#[derive(Clone, Debug)]
pub struct GyroFit {
    normal: SMatrix<f64, 6, 6>,
    rhs: SVector<f64, 6>,
    /// The weighted squared residuals at zero.
    cost_at_zero: f64,
    windows: usize,
    /// Recent gentle blocks with their gravity directions, oldest first.
    recent: VecDeque<(Block, DVec3)>,
}

impl Default for GyroFit {
    fn default() -> Self {
        Self {
            normal: SMatrix::zeros(),
            rhs: SVector::zeros(),
            cost_at_zero: 0.0,
            windows: 0,
            recent: VecDeque::new(),
        }
    }
}

impl GyroFit {
    /// A gentle block with its gravity direction (the accelerometer's
    /// corrected mean reading): paired with the gentle block about
    /// `WINDOW_S` before it in the same segment, if any.
    pub fn add(&mut self, block: Block, gravity: DVec3) {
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

    fn add_window(&mut self, from: &Block, from_gravity: DVec3, to: &Block, to_gravity: DVec3) {
        // Gravity at `to`, in `to`'s frame, as the gyroscope predicts it.
        let relative = from.turn.inverse() * to.turn;
        let predicted = relative.inverse() * from_gravity;
        let residual = to_gravity - predicted;
        let to_frame = DMat3::from_quat(to.turn).transpose();
        let by_scale = cross_matrix(predicted) * to_frame * (to.scale_sum - from.scale_sum);
        let by_bias = cross_matrix(predicted) * to_frame * (to.bias_sum - from.bias_sum);
        let h = Matrix3x6::from_fn(|i, j| {
            if j < 3 {
                by_scale.col(j)[i]
            } else {
                by_bias.col(j - 3)[i]
            }
        });
        let sd = from.direction_sd_rad + to.direction_sd_rad;
        let w = 1.0 / (sd * sd);
        let r = Vector3::new(residual.x, residual.y, residual.z);
        self.normal += w * h.transpose() * h;
        self.rhs -= w * h.transpose() * r;
        self.cost_at_zero += w * r.norm_squared();
        self.windows += 1;
    }

    /// The maximum a posteriori estimate now.
    pub fn estimate(&self) -> GyroEstimate {
        let mut normal = self.normal;
        for i in 0..6 {
            let sd = if i < 3 {
                PRIOR_SCALE_SD
            } else {
                PRIOR_BIAS_SD_RAD_S
            };
            normal[(i, i)] += 1.0 / (sd * sd);
        }
        let Some(c) = normal.cholesky() else {
            return GyroEstimate::default();
        };
        let x = c.solve(&self.rhs);
        // |r + H x|^2 summed: the cost at zero, less twice x'(-H'r), plus x'(H'H)x.
        let cost =
            self.cost_at_zero - 2.0 * x.dot(&self.rhs) + (x.transpose() * self.normal * x)[(0, 0)];
        let covariance = c.inverse();
        let sd = |i: usize| libm::sqrt(covariance[(i, i)]);
        GyroEstimate {
            scale: DVec3::new(x[0], x[1], x[2]),
            scale_sd: DVec3::new(sd(0), sd(1), sd(2)),
            bias_dps: DVec3::new(x[3], x[4], x[5]) / DEG,
            windows: self.windows,
            cost_per_window: cost / self.windows.max(1) as f64,
        }
    }
}

impl GyroFit {
    /// What the windows say of the scale alone, the bias (this trial's own:
    /// a unit's bias moves from trial to trial, its scale does not)
    /// marginalised out with its prior.
    pub fn scale_evidence(&self) -> ScaleEvidence {
        let mut bias_normal = self.normal.fixed_view::<3, 3>(3, 3).into_owned();
        for i in 0..3 {
            bias_normal[(i, i)] += 1.0 / (PRIOR_BIAS_SD_RAD_S * PRIOR_BIAS_SD_RAD_S);
        }
        let Some(bias_c) = bias_normal.cholesky() else {
            return ScaleEvidence::default();
        };
        let cross = self.normal.fixed_view::<3, 3>(0, 3).into_owned();
        let through_bias = cross * bias_c.inverse();
        ScaleEvidence::new(
            self.normal.fixed_view::<3, 3>(0, 0) - through_bias * cross.transpose(),
            self.rhs.fixed_rows::<3>(0) - through_bias * self.rhs.fixed_rows::<3>(3),
            self.windows,
        )
    }
}

/// Normal equations over a gyroscope's three scale errors (information
/// and its right-hand side, in the windows' squared radians), summed over
/// trials; plain arrays, so that they are stored as they are.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ScaleEvidence {
    /// Row-major.
    information: [[f64; 3]; 3],
    rhs: [f64; 3],
    /// How many windows it sums.
    pub windows: usize,
}

impl ScaleEvidence {
    fn new(information: Matrix3<f64>, rhs: Vector3<f64>, windows: usize) -> Self {
        Self {
            information: core::array::from_fn(|i| core::array::from_fn(|j| information[(i, j)])),
            rhs: core::array::from_fn(|i| rhs[i]),
            windows,
        }
    }

    fn information(&self) -> Matrix3<f64> {
        Matrix3::from_fn(|i, j| self.information[i][j])
    }

    /// Adds another trial's.
    pub fn merge(&mut self, other: &Self) {
        *self = Self::new(
            self.information() + other.information(),
            Vector3::from(self.rhs) + Vector3::from(other.rhs),
            self.windows + other.windows,
        );
    }

    /// The maximum a posteriori scale errors and their standard deviations.
    pub fn estimate(&self) -> (DVec3, DVec3) {
        let prior = Matrix3::identity() / (PRIOR_SCALE_SD * PRIOR_SCALE_SD);
        let Some(c) = (self.information() + prior).cholesky() else {
            return (DVec3::ZERO, DVec3::splat(PRIOR_SCALE_SD));
        };
        let x = c.solve(&Vector3::from(self.rhs));
        let covariance = c.inverse();
        let sd = |i: usize| libm::sqrt(covariance[(i, i)]);
        (
            DVec3::new(x[0], x[1], x[2]),
            DVec3::new(sd(0), sd(1), sd(2)),
        )
    }
}

/// `[v]x`: the matrix of `w -> v x w`.
fn cross_matrix(v: DVec3) -> DMat3 {
    DMat3::from_cols(
        DVec3::new(0.0, v.z, -v.y),
        DVec3::new(-v.z, 0.0, v.x),
        DVec3::new(v.y, -v.x, 0.0),
    )
}
