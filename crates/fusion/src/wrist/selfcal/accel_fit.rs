//! An accelerometer's own errors, fitted from the trial itself.
//!
//! Where the motion is gentle an accelerometer reads gravity alone: 1 g in
//! every pose. A unit's offsets `b` and its scale and cross-axis errors
//! `S` (measured = (1 + c) (I + S) true + b, `c` a gain common to every
//! axis) make the magnitude vary with the pose and tilt each inclination
//! it reads (0.02 g is 1.1 deg), an error no filter removes: it comes back
//! with the pose; `c` changes every magnitude alike and tilts nothing. The
//! poses a trial visits show part of `b`, `S` and `c`; a prior holds the
//! rest at zero (a maximum a
//! posteriori fit), so a trial that stays in one pose changes the
//! magnitude there and no inclination. Only the symmetric part of `S` is
//! seen (a rotation keeps every magnitude); the rest is a mounting offset.
//!
//! Each pose counts once, however long it is held: gentle blocks are
//! gathered in cells of direction ([`PoseCells`]), and the fit takes each
//! cell's mean. A minute in one pose is then one observation, not six
//! hundred that would let the fit chase that pose's noise.

use alloc::collections::BTreeMap;
use alloc::vec::Vec;
use glam::{DMat3, DVec3};
use nalgebra::{SMatrix, SVector};

/// A cell's width, deg.
const CELL_DEG: f64 = 5.0;
/// A cell's residual beyond this many of its standard deviations counts
/// less and less (a Cauchy weight): a pose read while the motion's own
/// acceleration got through must not bend the fit.
const ROBUST_SDS: f64 = 3.0;
/// The prior: offsets of this size, g (the MPU-9150's data sheet spread
/// reaches 0.08 g) ...
const PRIOR_OFFSET_SD_G: f64 = 0.05;
/// ... scale errors of this size (the data sheet's 3 % tolerance) ...
const PRIOR_SCALE_SD: f64 = 0.03;
/// ... and cross-axis terms of this size: the same spread of the matrix
/// in every direction (each off-diagonal term counts twice in its
/// Frobenius norm), so that a single pose's correction scales it and
/// does not tilt it.
const PRIOR_CROSS_SD: f64 = PRIOR_SCALE_SD * core::f64::consts::FRAC_1_SQRT_2;
/// ... and a common gain error, every axis alike, of this size: broad,
/// for it is the one error that tilts no pose. Where the poses are few or
/// lie on one arc, the data cannot tell a magnitude off alike in all of
/// them from offsets along them; offsets applied wrongly tilt every other
/// pose, a gain applied wrongly tilts none. Real units show it: the two
/// OpenAXES sensors read 4.5 % low in every pose (the data sheet allows
/// 3 %); read as offsets (0.03 g), their hinge angle was 0.22 and 0.23 deg
/// further off.
const PRIOR_GAIN_SD: f64 = 0.1;
/// Gauss-Newton steps (the model is linearised about the last estimate):
/// this many plain least-squares ones first, since at zero the poses
/// that show the errors best are the furthest from 1 g ...
const PLAIN_ITERATIONS: usize = 3;
/// ... then this many with the robust weights taken at the estimate.
const ROBUST_ITERATIONS: usize = 5;

type Params = SVector<f64, 10>;
/// The parameters that tilt a reading: `[b_x, b_y, b_z, S_xx, S_yy, S_zz,
/// S_xy, S_xz, S_yz]` (g, and unitless).
pub type TiltParams = SVector<f64, 9>;
/// How a reading's direction turns with each of [`TiltParams`], per unit.
pub type TiltSensitivity = SMatrix<f64, 3, 9>;

/// An accelerometer's correction: `true = (I + scale)^-1 (measured - offset) / (1 + gain)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AccelFit {
    pub offset_g: DVec3,
    /// Symmetric: scale errors on the diagonal, cross-axis terms off it.
    pub scale: DMat3,
    /// How many distinct poses the fit saw.
    pub poses: usize,
    /// The common gain error: every axis reads `1 + gain` times what
    /// `scale` alone makes it.
    pub gain: f64,
}

impl Default for AccelFit {
    fn default() -> Self {
        Self {
            offset_g: DVec3::ZERO,
            scale: DMat3::ZERO,
            poses: 0,
            gain: 0.0,
        }
    }
}

impl AccelFit {
    /// Fits the poses: each one's mean reading, g, and how well it gives
    /// gravity, g.
    pub fn of_poses(means: &[Pose]) -> Self {
        let mut fit = Self {
            poses: means.len(),
            ..Self::default()
        };
        if means.is_empty() {
            return fit;
        }
        for k in 0..PLAIN_ITERATIONS + ROBUST_ITERATIONS {
            fit = fit.step(means, k >= PLAIN_ITERATIONS);
        }
        fit
    }

    /// The corrected reading, g.
    pub fn apply(&self, accel_g: DVec3) -> DVec3 {
        (DMat3::IDENTITY + self.scale).inverse() * (accel_g - self.offset_g) / (1.0 + self.gain)
    }

    /// The corrected reading's direction (a unit vector), and how it turns
    /// with the nine parameters that tilt it ([`TiltParams`]): first order,
    /// per unit of each. The gain tilts nothing.
    pub fn direction_with_sensitivity(&self, accel_g: DVec3) -> (DVec3, TiltSensitivity) {
        let inverse = (DMat3::IDENTITY + self.scale).inverse();
        let v = self.apply(accel_g);
        let length = v.length();
        if length == 0.0 {
            return (DVec3::ZERO, TiltSensitivity::zeros());
        }
        let u = v / length;
        // d(v / |v|) = (I - u u') dv / |v|; dv = -W db / (1 + c) for an
        // offset, -W dS v for a scale (W = (I + S)^-1).
        let project = |dv: DVec3| (dv - u * u.dot(dv)) / length;
        let (x, y, z) = (DVec3::X, DVec3::Y, DVec3::Z);
        let by_offset = |e: DVec3| project(-(inverse * e) / (1.0 + self.gain));
        let by_scale = |dsv: DVec3| project(-(inverse * dsv));
        let columns = [
            by_offset(x),
            by_offset(y),
            by_offset(z),
            by_scale(x * v.x),
            by_scale(y * v.y),
            by_scale(z * v.z),
            by_scale(x * v.y + y * v.x),
            by_scale(x * v.z + z * v.x),
            by_scale(y * v.z + z * v.y),
        ];
        let sensitivity = TiltSensitivity::from_fn(|i, j| columns[j].to_array()[i]);
        (u, sensitivity)
    }

    /// The nine parameters that tilt a reading, in the order
    /// [`Self::direction_with_sensitivity`] gives their effects.
    pub fn tilt_params(&self) -> TiltParams {
        TiltParams::from_fn(|i, _| self.params()[i])
    }

    /// What a unit with these errors reads where the truth is `true_g`, g
    /// ([`Self::apply`] undone).
    #[cfg(test)]
    pub(crate) fn distort(&self, true_g: DVec3) -> DVec3 {
        (1.0 + self.gain) * (DMat3::IDENTITY + self.scale) * true_g + self.offset_g
    }

    /// One Gauss-Newton step of the posterior over the ten parameters
    /// `[b_x, b_y, b_z, S_xx, S_yy, S_zz, S_xy, S_xz, S_yz, gain]`.
    fn step(&self, means: &[Pose], robust: bool) -> Self {
        let (normal, rhs) = self.normal_equations(means, robust);
        match normal.cholesky() {
            Some(c) => Self::from_params(self.params() + c.solve(&rhs), self.poses),
            None => *self,
        }
    }

    /// The posterior's normal equations for a step from this estimate.
    fn normal_equations(&self, means: &[Pose], robust: bool) -> (SMatrix<f64, 10, 10>, Params) {
        let x0 = self.params();
        let mut normal = SMatrix::<f64, 10, 10>::zeros();
        let mut rhs = Params::zeros();
        for pose in means {
            let corrected = self.apply(pose.accel_g);
            let residual = corrected.length_squared() - 1.0;
            // |a|^2 - 1 is twice the magnitude's error.
            let sd = 2.0 * pose.sd_g;
            let outlier = if robust {
                residual / (ROBUST_SDS * sd)
            } else {
                0.0
            };
            let w = 1.0 / (sd * sd * (1.0 + outlier * outlier));
            let h = jacobian_row(corrected);
            normal += w * h * h.transpose();
            rhs -= w * h * residual;
        }
        for i in 0..10 {
            let sd = match i {
                0..3 => PRIOR_OFFSET_SD_G,
                3..6 => PRIOR_SCALE_SD,
                6..9 => PRIOR_CROSS_SD,
                _ => PRIOR_GAIN_SD,
            };
            normal[(i, i)] += 1.0 / (sd * sd);
            // The prior pulls the whole estimate, not the step, to zero.
            rhs[i] -= x0[i] / (sd * sd);
        }
        (normal, rhs)
    }

    fn params(&self) -> Params {
        let s = self.scale;
        Params::from_column_slice(&[
            self.offset_g.x,
            self.offset_g.y,
            self.offset_g.z,
            s.x_axis.x,
            s.y_axis.y,
            s.z_axis.z,
            s.y_axis.x,
            s.z_axis.x,
            s.z_axis.y,
            self.gain,
        ])
    }

    fn from_params(x: Params, poses: usize) -> Self {
        Self {
            offset_g: DVec3::new(x[0], x[1], x[2]),
            scale: DMat3::from_cols(
                DVec3::new(x[3], x[6], x[7]),
                DVec3::new(x[6], x[4], x[8]),
                DVec3::new(x[7], x[8], x[5]),
            ),
            poses,
            gain: x[9],
        }
    }
}

/// How the corrected magnitude squared, |a|^2 with a = (I + S)^-1 (m - b),
/// changes with each parameter, at the corrected reading `a` (first order:
/// d|a|^2 = -2 a.db - 2 a'dS a).
fn jacobian_row(a: DVec3) -> Params {
    Params::from_column_slice(&[
        -2.0 * a.x,
        -2.0 * a.y,
        -2.0 * a.z,
        -2.0 * a.x * a.x,
        -2.0 * a.y * a.y,
        -2.0 * a.z * a.z,
        -4.0 * a.x * a.y,
        -4.0 * a.x * a.z,
        -4.0 * a.y * a.z,
        -2.0 * a.length_squared(),
    ])
}

/// A pose: its mean reading and how well that gives gravity.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pose {
    pub accel_g: DVec3,
    /// The standard deviation of each axis's reading about gravity, g.
    pub sd_g: f64,
}

/// Gentle blocks' readings gathered by direction.
#[derive(Clone, Debug, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct PoseCells {
    /// Stored as a list of `(cell, sums)`: a map's keys must be strings in
    /// most formats.
    #[cfg_attr(feature = "serde", serde(with = "cells_as_list"))]
    cells: BTreeMap<(i32, i32), Cell>,
}

#[cfg(feature = "serde")]
mod cells_as_list {
    use super::Cell;
    use alloc::collections::BTreeMap;
    use alloc::vec::Vec;
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    pub fn serialize<S: Serializer>(
        cells: &BTreeMap<(i32, i32), Cell>,
        serializer: S,
    ) -> Result<S::Ok, S::Error> {
        cells.iter().collect::<Vec<_>>().serialize(serializer)
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(
        deserializer: D,
    ) -> Result<BTreeMap<(i32, i32), Cell>, D::Error> {
        Ok(Vec::<((i32, i32), Cell)>::deserialize(deserializer)?
            .into_iter()
            .collect())
    }
}

/// A cell's blocks: their readings weighted by how well each gives
/// gravity, and the best of them (a pose counts once: its weight is its
/// best block's, however many it has).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
struct Cell {
    weighted_sum_g: DVec3,
    weights: f64,
    best_sd_g: f64,
}

impl Cell {
    const EMPTY: Self = Self {
        weighted_sum_g: DVec3::ZERO,
        weights: 0.0,
        best_sd_g: f64::INFINITY,
    };
}

impl PoseCells {
    /// Adds a gentle block's mean reading and its standard deviation, g;
    /// true if it opened a new cell.
    pub fn add(&mut self, accel_g: DVec3, sd_g: f64) -> bool {
        let key = cell_of(accel_g);
        let w = 1.0 / (sd_g * sd_g);
        let mut new = false;
        let cell = self.cells.entry(key).or_insert_with(|| {
            new = true;
            Cell::EMPTY
        });
        cell.weighted_sum_g += w * accel_g;
        cell.weights += w;
        cell.best_sd_g = cell.best_sd_g.min(sd_g);
        new
    }

    #[cfg(test)]
    fn len(&self) -> usize {
        self.cells.len()
    }

    /// Adds another trial's cells: a pose both visited is still one pose.
    pub fn merge(&mut self, other: &Self) {
        for (key, theirs) in &other.cells {
            let cell = self.cells.entry(*key).or_insert(Cell::EMPTY);
            cell.weighted_sum_g += theirs.weighted_sum_g;
            cell.weights += theirs.weights;
            cell.best_sd_g = cell.best_sd_g.min(theirs.best_sd_g);
        }
    }

    /// Each cell's pose.
    pub fn poses(&self) -> Vec<Pose> {
        self.cells
            .values()
            .map(|c| Pose {
                accel_g: c.weighted_sum_g / c.weights,
                sd_g: c.best_sd_g,
            })
            .collect()
    }
}

/// The cell of a direction: bands of elevation `CELL_DEG` wide, each cut
/// into as many azimuth cells as keeps them about `CELL_DEG` wide.
fn cell_of(v: DVec3) -> (i32, i32) {
    let u = v.normalize_or_zero();
    let elevation = libm::asin(u.z.clamp(-1.0, 1.0)).to_degrees();
    let band = libm::floor(elevation / CELL_DEG) as i32;
    let band_middle = (band as f64 + 0.5) * CELL_DEG;
    let per_turn = libm::ceil(360.0 * libm::cos(band_middle.to_radians()) / CELL_DEG).max(1.0);
    let azimuth = libm::atan2(u.y, u.x).to_degrees() + 180.0;
    let sector = libm::floor(azimuth / 360.0 * per_turn) as i32;
    (band, sector.min(per_turn as i32 - 1))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Readings of a unit with known errors at many poses.
    fn readings(offset_g: DVec3, scale: DMat3, poses: usize) -> Vec<Pose> {
        (0..poses)
            .map(|k| {
                let t = k as f64 * 2.399_963; // golden angle: spread over the sphere
                let z = 1.0 - 2.0 * (k as f64 + 0.5) / poses as f64;
                let r = libm::sqrt(1.0 - z * z);
                let g = DVec3::new(r * libm::cos(t), r * libm::sin(t), z);
                Pose {
                    accel_g: (DMat3::IDENTITY + scale) * g + offset_g,
                    sd_g: 0.003,
                }
            })
            .collect()
    }

    #[test]
    fn a_directions_sensitivity_is_how_it_turns_with_each_tilting_parameter() {
        let fit = AccelFit {
            offset_g: DVec3::new(0.02, -0.015, 0.025),
            scale: DMat3::from_cols(
                DVec3::new(0.015, 0.004, -0.003),
                DVec3::new(0.004, -0.01, 0.002),
                DVec3::new(-0.003, 0.002, 0.02),
            ),
            poses: 0,
            gain: 0.03,
        };
        let reading = DVec3::new(0.3, -0.5, 0.8);
        let (direction, sensitivity) = fit.direction_with_sensitivity(reading);
        assert!((direction - fit.apply(reading).normalize()).length() < 1e-12);
        let mut params = fit.params();
        for j in 0..9 {
            let step = 1e-6;
            params[j] += step;
            let moved = AccelFit::from_params(params, 0).apply(reading).normalize();
            params[j] -= step;
            let expected = (moved - direction) / step;
            let got = DVec3::new(
                sensitivity[(0, j)],
                sensitivity[(1, j)],
                sensitivity[(2, j)],
            );
            assert!(
                (got - expected).length() < 1e-4 * expected.length().max(1.0),
                "parameter {j}: {got:?} against {expected:?}"
            );
        }
        assert_eq!(fit.tilt_params().as_slice(), &fit.params().as_slice()[..9]);
    }

    #[test]
    fn recovers_offsets_and_scale_from_poses_all_round() {
        let offset = DVec3::new(0.02, -0.015, 0.03);
        let scale = DMat3::from_cols(
            DVec3::new(0.01, 0.002, -0.003),
            DVec3::new(0.002, -0.012, 0.001),
            DVec3::new(-0.003, 0.001, 0.02),
        );
        let fit = AccelFit::of_poses(&readings(offset, scale, 60));
        assert!(
            (fit.offset_g - offset).length() < 1e-3,
            "{:?}",
            fit.offset_g
        );
        // A common gain and the scale's trace change the magnitudes alike:
        // only their product is seen, and only it matters.
        let matrix = (1.0 + fit.gain) * (DMat3::IDENTITY + fit.scale);
        assert!(
            (matrix - DMat3::IDENTITY - scale).abs_diff_eq(DMat3::ZERO, 1e-3),
            "{fit:?}"
        );
        for pose in readings(offset, scale, 7) {
            assert!((fit.apply(pose.accel_g).length() - 1.0).abs() < 1e-4);
        }
    }

    #[test]
    fn one_pose_changes_its_magnitude_and_not_its_direction() {
        let m = DVec3::new(0.3, -0.2, 0.95).normalize() * 1.02;
        let fit = AccelFit::of_poses(&[Pose {
            accel_g: m,
            sd_g: 0.003,
        }]);
        let corrected = fit.apply(m);
        assert!((corrected.length() - 1.0).abs() < 0.002, "{corrected:?}");
        let tilt_deg = corrected.angle_between(m).to_degrees();
        assert!(tilt_deg < 0.01, "tilted by {tilt_deg} deg");
    }

    /// The OpenAXES forearm's case: poses on one 60 deg arc, every one
    /// reading 4.5 % low. Read as offsets along the arc (without the gain
    /// term: 0.038 g), it tilted the poses off the arc by up to 2.3 deg.
    #[test]
    fn a_gain_common_to_every_axis_tilts_no_pose_off_the_arc() {
        let gain = -0.045;
        let arc: Vec<Pose> = (0..12)
            .map(|k| {
                let t = (-30.0 + 5.0 * k as f64).to_radians();
                Pose {
                    accel_g: (1.0 + gain) * DVec3::new(libm::cos(t), libm::sin(t), 0.0),
                    sd_g: 0.01,
                }
            })
            .collect();
        let fit = AccelFit::of_poses(&arc);
        for off_arc in [DVec3::Z, DVec3::NEG_Y, DVec3::new(-0.6, 0.0, 0.8)] {
            let measured = (1.0 + gain) * off_arc;
            let tilt_deg = fit.apply(measured).angle_between(off_arc).to_degrees();
            assert!(tilt_deg < 0.5, "{off_arc:?} tilted by {tilt_deg} deg");
        }
        assert!((fit.gain - gain).abs() < 0.01, "{fit:?}");
    }

    #[test]
    fn a_pose_held_long_is_one_cell() {
        let mut cells = PoseCells::default();
        let m = DVec3::new(0.31, 0.22, 0.93);
        assert!(cells.add(m, 0.003));
        for k in 0..600 {
            let noise = DVec3::new(1e-4 * (k % 3) as f64, -1e-4 * (k % 2) as f64, 0.0);
            assert!(!cells.add(m + noise, 0.003));
        }
        assert_eq!(cells.len(), 1);
        assert_eq!(cells.poses()[0].sd_g, 0.003);
        assert!(cells.add(DVec3::new(0.5, 0.0, 0.87), 0.003));
        assert_eq!(cells.len(), 2);
    }
}
