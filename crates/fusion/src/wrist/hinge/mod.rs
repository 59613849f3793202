//! A hinge: a joint that turns about one axis, fixed in both segments
//! (flexion and extension alone, the most common clinical test; an elbow,
//! a knee). Nothing here assumes a wrist or a mounting.
//!
//! - The axis in each sensor's frame comes from the gyroscopes alone
//!   (Seel et al. 2012, Olsson et al. 2020): the two segments' angular
//!   rates differ only along the axis, so their components across it have
//!   the same length, `|w_f x j_f| = |w_h x j_h|`, at every instant, with no
//!   orientation and no heading needed. Fitted by Gauss-Newton from a grid
//!   of starts ([`fit_axes`]), with each axis's standard error.
//! - The heading offset between the two sensors' 6-axis earth frames comes
//!   from the axis itself: it is one direction in space, so `R_f j_f =
//!   Rz(delta) R_h j_h`. Only the axis's horizontal part shows `delta`: a
//!   scalar Kalman filter ([`HeadingFilter`]) takes each sample's reading
//!   weighted by that part and none within [`VERTICAL_DEG`] of vertical,
//!   where a correction can only do harm; between readings `delta` is a
//!   random walk, so its variance says how far the angle can have drifted.
//! - The angle is the relative rotation's turn about the axis.

use super::combine::ForearmAt;
use super::sensor::SensorEstimate;
use alloc::vec::Vec;
use glam::{DMat4, DQuat, DVec2, DVec3, DVec4};

const DEG: f64 = core::f64::consts::PI / 180.0;

mod heading;
pub use heading::{
    drift_variance, heading_confidence, smooth, twist_rad, HeadingFilter, HeadingStep,
};

/// Within this angle of vertical, the axis does not show the heading, deg.
pub const VERTICAL_DEG: f64 = 20.0;

/// One instant of the pair, as the axis fit and the angle take it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HingeSample {
    /// The hand sample's own time, s.
    pub time_s: f64,
    /// Forearm sensor to its 6-axis earth frame.
    pub forearm: DQuat,
    /// Hand sensor to its 6-axis earth frame.
    pub hand: DQuat,
    /// Forearm sensor's angular rate, its own frame, rad/s.
    pub forearm_rate: DVec3,
    /// Hand sensor's angular rate, its own frame, rad/s.
    pub hand_rate: DVec3,
    /// Both accelerometers read gravity alone (neither disturbed): the
    /// sensors' tilts are to be believed here.
    pub tilts_trusted: bool,
}

impl HingeSample {
    pub fn of_pair(hand: &SensorEstimate, forearm: &ForearmAt) -> Self {
        Self {
            time_s: hand.own_ms / 1000.0,
            forearm: forearm.orientation,
            hand: hand.orientation,
            forearm_rate: forearm.rate_rad_s,
            hand_rate: hand.rate_rad_s,
            tilts_trusted: !hand.quality.disturbance && !forearm.quality.disturbance,
        }
    }
}

/// The hinge's axis in each sensor's frame (unit vectors; each sign is
/// the fit's, see [`HingeFit`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HingeAxes {
    pub forearm: DVec3,
    pub hand: DVec3,
}

/// What the gyroscopes show of a hinge.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HingeFit {
    pub axes: HingeAxes,
    /// RMS of `|w_f x j_f| - |w_h x j_h|`, deg/s: near the gyroscopes'
    /// noise for a hinge, near the second axis's rate for a two-axis joint.
    pub residual_dps: f64,
    /// RMS of the difference of the axis's tilt seen from each segment, deg.
    pub tilt_residual_deg: f64,
    /// RMS of the turn's rate about the axis, deg/s.
    pub joint_rate_dps: f64,
    /// How far across itself each axis ([forearm, hand]) may turn before
    /// the cost rises more than noise could explain, deg: the motion's
    /// uncertainty on it ([`pinned`]); infinite where the motion does not
    /// show it (a segment that never turns across the axis).
    pub axis_error_deg: [f64; 2],
    /// Samples fitted.
    pub samples: usize,
}

impl HingeFit {
    /// The hand's axis is known to [`HAND_AXIS_DEG`] (the forearm's may not
    /// be: a forearm that stays still does not show it, and needs not).
    pub fn hand_identified(&self) -> bool {
        self.axis_error_deg[1] <= HAND_AXIS_DEG
    }

    /// The motion turns the joint about a second axis: the hand's axis
    /// pinned, and the rates across it disagreeing by more than a hinge's
    /// may (whatever the tilts say, which a swing's own accelerations can
    /// bend).
    pub fn shows_second_axis(&self) -> bool {
        self.samples >= MIN_SAMPLES
            && self.hand_identified()
            && self.residual_dps
                > HINGE_NOISE_DPS.max(HINGE_RESIDUAL_FRACTION * self.joint_rate_dps)
    }

    /// The rates across the axis agree as a hinge's would, but the motion
    /// has not pinned the hand's axis (nor shown enough samples): it shows
    /// neither a hinge nor a second axis yet.
    pub fn inconclusive(&self) -> bool {
        self.samples < MIN_SAMPLES
            || !self.hand_identified()
                && self.residual_dps
                    <= HINGE_NOISE_DPS.max(HINGE_RESIDUAL_FRACTION * self.joint_rate_dps)
    }

    /// The forearm's axis is known to [`AXIS_ERROR_DEG`]: the motion shows
    /// where it lies, not only its tilt.
    pub fn forearm_identified(&self) -> bool {
        self.axis_error_deg[0] <= AXIS_ERROR_DEG
    }

    /// The motion is a hinge's: the hand's axis identified and the rates
    /// across it agree to within [`HINGE_RESIDUAL_FRACTION`] of the turn's
    /// rate (or the gyroscopes' noise, [`HINGE_NOISE_DPS`]).
    pub fn is_hinge(&self) -> bool {
        self.samples >= MIN_SAMPLES
            && self.hand_identified()
            && self.residual_dps
                <= HINGE_NOISE_DPS.max(HINGE_RESIDUAL_FRACTION * self.joint_rate_dps)
            && self.tilt_residual_deg <= HINGE_TILT_DEG
    }
}

/// How closely an identified axis is pinned, deg: the turn the likelihood
/// test tries ([`pinned`]).
pub const AXIS_ERROR_DEG: f64 = 2.0;
/// How closely the hand's axis must be known to read a hinge by, deg. The
/// angle is the turn about the forearm's axis; the hand's enters through
/// the heading filter, which compares the two axes in the earth frame: one
/// off by an angle traces a cone of that half-angle about the true axis as
/// the hinge turns, which the filter may take for a heading error of up to
/// that much. Looser than the forearm's [`AXIS_ERROR_DEG`], since the first
/// seconds of a robot's hinge, sensors strapped on anyhow, pin the hand's
/// axis to 2 to 6 deg only (`jointlab bench accuracy`'s turned table reads
/// them so).
pub const HAND_AXIS_DEG: f64 = 5.0;
/// A hinge's residual may reach this fraction of its rate about the axis
/// (a two-axis wrist's second axis turns at a third of the first's or more).
pub const HINGE_RESIDUAL_FRACTION: f64 = 0.12;
/// ... or the gyroscopes' noise and a rig's flex, deg/s.
pub const HINGE_NOISE_DPS: f64 = 3.0;
/// ... and the axis's tilt seen from the two segments may differ by this, deg
/// (each inclination's error, and the fit's).
pub const HINGE_TILT_DEG: f64 = 3.0;
/// Fewest moving samples that can show an axis.
const MIN_SAMPLES: usize = 100;
/// Samples closer in time than this share most of their error, s: the
/// likelihood counts one sample in each such span as independent.
const CORRELATION_S: f64 = 0.1;
/// Residuals past this are weighed down (Huber), rad/s (5 deg/s).
const HUBER_RAD_S: f64 = 5.0 * DEG;
/// What one unit of the tilts' residual (the cosine of the axis's angle
/// to vertical, seen from each segment) weighs against the rates', rad/s:
/// a degree of tilt as much as a degree per second of rate, each about
/// its sensor's error.
const TILT_WEIGHT_RAD_S: f64 = 1.0;
/// Keeps the norm across the axis smooth where it is zero, rad/s.
const SMOOTH_RAD_S: f64 = 0.5 * DEG;
/// A sample shows an axis only while one of the sensors turns faster than this, rad/s.
const MOVING_RAD_S: f64 = 5.0 * DEG;

/// Two unit vectors at right angles to `v` and to each other.
fn tangents(v: DVec3) -> (DVec3, DVec3) {
    let u = v.any_orthonormal_vector();
    (u, v.cross(u))
}

/// `|w x j|`, smoothed, and its gradient in `j`.
fn across(w: DVec3, j: DVec3) -> (f64, DVec3) {
    let along = w.dot(j);
    let n = libm::sqrt((w.length_squared() - along * along).max(0.0) + SMOOTH_RAD_S * SMOOTH_RAD_S);
    (n, w * (-along / n))
}

struct Normal {
    jtj: DMat4,
    jtr: DVec4,
    cost: f64,
    /// Sums of squares: the rates' residual (rad/s)², the tilts' (unitless).
    squared: [f64; 2],
    /// Samples whose tilts were fitted.
    tilts: usize,
}

fn normal_equations(samples: &[HingeSample], j1: DVec3, j2: DVec3) -> Normal {
    let (t1, t2) = (tangents(j1), tangents(j2));
    let mut out = Normal {
        jtj: DMat4::ZERO,
        jtr: DVec4::ZERO,
        cost: 0.0,
        squared: [0.0; 2],
        tilts: 0,
    };
    let mut add = |r: f64, row: DVec4, huber: f64| {
        let w = if r.abs() <= huber {
            1.0
        } else {
            huber / r.abs()
        };
        out.jtj += DMat4::from_cols(row * row.x, row * row.y, row * row.z, row * row.w) * w;
        out.jtr += row * (w * r);
        out.cost += if r.abs() <= huber {
            r * r
        } else {
            huber * (2.0 * r.abs() - huber)
        };
    };
    let mut squared = [0.0; 2];
    let mut tilts = 0;
    for s in samples {
        let (nf, gf) = across(s.forearm_rate, j1);
        let (nh, gh) = across(s.hand_rate, j2);
        let r = nf - nh;
        add(
            r,
            DVec4::new(gf.dot(t1.0), gf.dot(t1.1), -gh.dot(t2.0), -gh.dot(t2.1)),
            HUBER_RAD_S,
        );
        squared[0] += r * r;
        if s.tilts_trusted {
            // The axis's tilt is the same seen from either segment.
            let (uf, uh) = (s.forearm.inverse() * DVec3::Z, s.hand.inverse() * DVec3::Z);
            let tilt = uf.dot(j1) - uh.dot(j2);
            let w = TILT_WEIGHT_RAD_S;
            add(
                w * tilt,
                DVec4::new(uf.dot(t1.0), uf.dot(t1.1), -uh.dot(t2.0), -uh.dot(t2.1)) * w,
                HUBER_RAD_S,
            );
            squared[1] += tilt * tilt;
            tilts += 1;
        }
    }
    out.squared = squared;
    out.tilts = tilts;
    out
}

/// Gauss-Newton (Levenberg damped) from `(j1, j2)`, at most `iterations` steps.
/// `free`: which of [forearm, hand] the descent may move.
fn descend(
    samples: &[HingeSample],
    mut j1: DVec3,
    mut j2: DVec3,
    iterations: usize,
    free: [bool; 2],
) -> (DVec3, DVec3, f64) {
    let mut normal = normal_equations(samples, j1, j2);
    let mut lambda = 1e-3;
    let mask = DVec4::new(
        f64::from(u8::from(free[0])),
        f64::from(u8::from(free[0])),
        f64::from(u8::from(free[1])),
        f64::from(u8::from(free[1])),
    );
    let masked = |m: DMat4| {
        let cols = [m.x_axis, m.y_axis, m.z_axis, m.w_axis];
        let c = |i: usize| cols[i] * mask * mask[i] + DVec4::AXES[i] * (1.0 - mask[i]);
        DMat4::from_cols(c(0), c(1), c(2), c(3))
    };
    for _ in 0..iterations {
        let damping = lambda
            * (normal.jtj.x_axis.x
                + normal.jtj.y_axis.y
                + normal.jtj.z_axis.z
                + normal.jtj.w_axis.w)
            / 4.0
            + 1e-12;
        let a = masked(normal.jtj) + DMat4::from_diagonal(DVec4::splat(damping));
        if a.determinant().abs() < 1e-300 {
            break;
        }
        let mut step = -(a.inverse() * (normal.jtr * mask));
        if step.length() > 0.5 {
            step *= 0.5 / step.length();
        }
        let (t1, t2) = (tangents(j1), tangents(j2));
        let n1 = (j1 + t1.0 * step.x + t1.1 * step.y).normalize();
        let n2 = (j2 + t2.0 * step.z + t2.1 * step.w).normalize();
        let trial = normal_equations(samples, n1, n2);
        if trial.cost < normal.cost {
            (j1, j2, normal) = (n1, n2, trial);
            lambda = (lambda * 0.3).max(1e-9);
            if step.length() < 1e-7 {
                break;
            }
        } else {
            lambda *= 10.0;
            if lambda > 1e6 {
                break;
            }
        }
    }
    (j1, j2, normal.cost)
}

/// Directions for the starts: the cube's axes, face and body diagonals,
/// one of each ± pair (a sign is no matter to the fit).
fn start_directions() -> Vec<DVec3> {
    let mut directions = Vec::new();
    for x in -1i8..=1 {
        for y in -1i8..=1 {
            for z in -1i8..=1 {
                if [x, y, z].into_iter().find(|&c| c != 0) == Some(1) {
                    directions.push(DVec3::new(x as f64, y as f64, z as f64).normalize());
                }
            }
        }
    }
    directions
}

/// Samples the quick starts use at most.
const START_SAMPLES: usize = 400;
/// Samples the final descent and the likelihood test use at most (the
/// test counts samples by their time spacing, so thinning keeps its level).
const FIT_SAMPLES: usize = 1500;

/// The moving samples of `samples`, thinned evenly to at most `most`.
fn moving_thinned(samples: &[HingeSample], most: usize) -> Vec<HingeSample> {
    let moving = samples
        .iter()
        .filter(|s| s.forearm_rate.length().max(s.hand_rate.length()) > MOVING_RAD_S);
    let count = moving.clone().count();
    let stride = count.div_ceil(most).max(1);
    moving.step_by(stride).copied().collect()
}

/// The hinge's axes from the moving samples of `samples`: a short descent
/// from every pair of start directions on a thinned set, the best carried
/// on over more.
pub fn fit_axes(samples: &[HingeSample]) -> HingeFit {
    let thin = moving_thinned(samples, START_SAMPLES);
    let directions = start_directions();
    let mut best = (DVec3::Y, DVec3::Y, f64::INFINITY);
    for &j1 in &directions {
        for j2 in directions.iter().flat_map(|&d| [d, -d]) {
            let fit = descend(&thin, j1, j2, 4, [true, true]);
            if fit.2 < best.2 {
                best = fit;
            }
        }
    }
    finish(samples, best.0, best.1)
}

/// The same, from an earlier fit's axes alone (a live stream's refit: the
/// axes move little between two).
pub fn refit_axes(samples: &[HingeSample], from: HingeAxes) -> HingeFit {
    finish(samples, from.forearm, from.hand)
}

/// The descent carried on from `(j1, j2)` over up to [`FIT_SAMPLES`], and
/// the fit's verdicts.
fn finish(samples: &[HingeSample], j1: DVec3, j2: DVec3) -> HingeFit {
    let moving = moving_thinned(samples, FIT_SAMPLES);
    let (j1, j2, _) = descend(&moving, j1, j2, 30, [true, true]);
    let normal = normal_equations(&moving, j1, j2);
    let n = moving.len().max(1) as f64;
    let residual = libm::sqrt(normal.squared[0] / n);
    let tilt_residual = libm::sqrt(normal.squared[1] / normal.tilts.max(1) as f64);
    let axis_error_deg = pinned(&moving, j1, j2);
    let (sign, joint_rate) = relative_sign(&moving, j1, j2);
    let j2 = j2 * sign;
    HingeFit {
        axes: HingeAxes {
            forearm: j1,
            hand: j2,
        },
        residual_dps: residual / DEG,
        tilt_residual_deg: libm::asin(tilt_residual.min(1.0)) / DEG,
        joint_rate_dps: joint_rate / DEG,
        axis_error_deg,
        samples: moving.len(),
    }
}

/// The hand axis's sign against the forearm's (+1 or -1), and the RMS of
/// the turn's rate about the axis with it, rad/s.
///
/// Where the axis tilts, its tilt seen from each segment must agree, and
/// that settles it. Where it stays level, nothing in either sensor's
/// readings does: a pair whose segments turn together about the level
/// axis reads the same as one whose segments turn against each other (the
/// two-stepper rigs' "together" and "butterfly"). The sign then is the one
/// in which the joint turns less, and the caveat "sign unknown" stands.
fn relative_sign(samples: &[HingeSample], j1: DVec3, j2: DVec3) -> (f64, f64) {
    let n = samples.len().max(1) as f64;
    let tilt: f64 = samples
        .iter()
        .map(|s| (s.forearm.inverse() * DVec3::Z).dot(j1) * (s.hand.inverse() * DVec3::Z).dot(j2))
        .sum::<f64>()
        / n;
    let rms = |sign: f64| {
        let sum: f64 = samples
            .iter()
            .map(|s| {
                let r = sign * s.hand_rate.dot(j2) - s.forearm_rate.dot(j1);
                r * r
            })
            .sum();
        libm::sqrt(sum / n)
    };
    let sign = if tilt.abs() >= LEVEL_TILT {
        tilt.signum()
    } else if rms(1.0) <= rms(-1.0) {
        1.0
    } else {
        -1.0
    };
    (sign, rms(sign))
}

/// The direction, in axis `which`'s two tangents (0: the forearm's, 1:
/// the hand's), in which the curvature of the cost is least once the
/// other axis follows (the Schur complement of its block): a unit 2-vector.
fn weakest_direction(m: &[[f64; 4]; 4], which: usize) -> DVec2 {
    let (own, other) = if which == 0 { (0, 2) } else { (2, 0) };
    let at = |r: usize, c: usize| m[c][r];
    let block = |r: usize, c: usize| [[at(r, c), at(r, c + 1)], [at(r + 1, c), at(r + 1, c + 1)]];
    let (a, b, d) = (block(own, own), block(own, other), block(other, other));
    let eps = 1e-9 * (d[0][0] + d[1][1]) + 1e-300;
    let det = (d[0][0] + eps) * (d[1][1] + eps) - d[0][1] * d[1][0];
    let inv = [
        [(d[1][1] + eps) / det, -d[0][1] / det],
        [-d[1][0] / det, (d[0][0] + eps) / det],
    ];
    let mut s = a;
    for (i, row) in s.iter_mut().enumerate() {
        for (j, value) in row.iter_mut().enumerate() {
            let mut sum = 0.0;
            for (k, inv_row) in inv.iter().enumerate() {
                for (l, x) in inv_row.iter().enumerate() {
                    sum += b[i][k] * x * b[j][l];
                }
            }
            *value -= sum;
        }
    }
    // The eigenvector of the smaller eigenvalue of [[p, q], [q, r]].
    let (p, q, r) = (s[0][0], 0.5 * (s[0][1] + s[1][0]), s[1][1]);
    let angle = 0.5 * libm::atan2(2.0 * q, p - r) + core::f64::consts::FRAC_PI_2;
    DVec2::new(libm::cos(angle), libm::sin(angle))
}

/// The mean product of the axis's vertical parts in the two frames under
/// which it counts as level (10 deg from horizontal: sin² 10 deg).
const LEVEL_TILT: f64 = 0.03;

/// How closely the motion pins each axis ([forearm, hand]), deg: a
/// likelihood-ratio test on the cost's profile. The axis is turned by
/// [`AXIS_ERROR_DEG`] each way across itself, the other axis free to
/// follow; the least rise of the cost against what noise could explain
/// (10 log-likelihood units) gives the turn at which the rise would reach
/// it, the cost taken as quadratic in the turn. (The cost's curvature
/// alone misleads here: a segment turning about the axis alone makes
/// `|w x j|` grow with the square of the turn, so its first derivatives
/// vanish at the solution.)
fn pinned(samples: &[HingeSample], j1: DVec3, j2: DVec3) -> [f64; 2] {
    let base = normal_equations(samples, j1, j2).cost;
    let n = samples.len().max(1) as f64;
    let normal = normal_equations(samples, j1, j2);
    let sigma = libm::sqrt(base / (n + normal.tilts as f64)).max(SMOOTH_RAD_S);
    // Samples per independent one: the mean spacing against CORRELATION_S.
    let span_s = match (samples.first(), samples.last()) {
        (Some(a), Some(b)) => (b.time_s - a.time_s).abs(),
        _ => 0.0,
    };
    let per_independent = (CORRELATION_S * n / span_s.max(1e-9)).max(1.0);
    // 10 log-likelihood units.
    let threshold = base + 20.0 * per_independent * sigma * sigma;
    let turn = AXIS_ERROR_DEG * DEG;
    let jtj = normal.jtj.to_cols_array_2d();
    let pins = |which: usize| {
        let axis = if which == 0 { j1 } else { j2 };
        let (u, v) = tangents(axis);
        // The curvature's weakest direction first: a free direction between
        // the tangents would pass a test of the tangents alone.
        let weakest = weakest_direction(&jtj, which);
        let (a, b) = (
            u * weakest.x + v * weakest.y,
            u * -weakest.y + v * weakest.x,
        );
        [a, b, (a + b).normalize(), (a - b).normalize()]
            .into_iter()
            .flat_map(|t| [t, -t])
            .map(|t| {
                let turned = (axis + t * libm::tan(turn)).normalize();
                let cost = if which == 0 {
                    descend(samples, turned, j2, 6, [false, true]).2
                } else {
                    descend(samples, j1, turned, 6, [true, false]).2
                };
                (cost - base) / (threshold - base)
            })
            .fold(f64::INFINITY, f64::min)
    };
    // The rise at the turn, against the threshold's: the turn at which the
    // rise reaches it scales as its square root.
    let error_deg = |rise: f64| {
        if rise > 0.0 {
            AXIS_ERROR_DEG / libm::sqrt(rise)
        } else {
            f64::INFINITY
        }
    };
    [error_deg(pins(0)), error_deg(pins(1))]
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A hinge about `axis_f` in the forearm (`axis_h` in the hand), the
    /// forearm waved about other axes too.
    fn hinge(
        axis_f: DVec3,
        mount_f: DQuat,
        mount_h: DQuat,
        forearm_moves: bool,
    ) -> Vec<HingeSample> {
        let dt = 0.01;
        let seg_at = |t: f64| {
            let f = if forearm_moves {
                DQuat::from_rotation_z(0.8 * libm::sin(0.5 * t))
                    * DQuat::from_rotation_x(0.6 * libm::sin(0.61 * t + 1.0))
            } else {
                DQuat::IDENTITY
            };
            let h = f * DQuat::from_axis_angle(
                axis_f,
                0.8 * libm::sin(0.9 * t) + 0.3 * libm::sin(2.3 * t),
            );
            (f * mount_f, h * mount_h)
        };
        (0..6000)
            .map(|k| {
                let t = k as f64 * dt;
                let (f0, h0) = seg_at(t);
                let (f1, h1) = seg_at(t + dt);
                let rate = |a: DQuat, b: DQuat| {
                    let d = a.inverse() * b;
                    let (axis, angle) = d.to_axis_angle();
                    axis * (angle / dt)
                };
                HingeSample {
                    time_s: t,
                    forearm: f0,
                    hand: h0,
                    forearm_rate: rate(f0, f1),
                    hand_rate: rate(h0, h1),
                    tilts_trusted: true,
                }
            })
            .collect()
    }

    #[test]
    fn finds_a_hinge_axis_in_any_mounting() {
        let axis = DVec3::new(0.3, 0.9, -0.2).normalize();
        let mount_f = DQuat::from_euler(glam::EulerRot::XYZ, 1.0, -2.0, 0.5);
        let mount_h = DQuat::from_euler(glam::EulerRot::XYZ, -0.4, 2.5, 1.4);
        let fit = fit_axes(&hinge(axis, mount_f, mount_h, true));
        let in_f = mount_f.inverse() * axis;
        let in_h = mount_h.inverse() * axis;
        let off = |a: DVec3, b: DVec3| a.dot(b).abs().min(1.0).acos().to_degrees();
        assert!(off(fit.axes.forearm, in_f) < 0.5, "{fit:?}");
        assert!(off(fit.axes.hand, in_h) < 0.5, "{fit:?}");
        assert!(fit.is_hinge() && fit.forearm_identified(), "{fit:?}");
    }

    #[test]
    fn a_still_forearm_does_not_show_its_axis() {
        let axis = DVec3::Y;
        let fit = fit_axes(&hinge(
            axis,
            DQuat::IDENTITY,
            DQuat::from_rotation_x(0.7),
            false,
        ));
        assert!(fit.is_hinge(), "{fit:?}");
        assert!(!fit.forearm_identified(), "{fit:?}");
        let in_h = DQuat::from_rotation_x(0.7).inverse() * axis;
        assert!(fit.axes.hand.dot(in_h).abs() > 0.9999, "{fit:?}");
    }

    #[test]
    fn a_second_axis_is_not_a_hinge() {
        let dt = 0.01;
        let samples: Vec<HingeSample> = (0..6000)
            .map(|k| {
                let t = k as f64 * dt;
                let flex_rate = 0.8 * 0.9 * libm::cos(0.9 * t);
                let dev_rate = 0.3 * 1.3 * libm::cos(1.3 * t);
                let dev = 0.3 * libm::sin(1.3 * t);
                // Forearm still; the hand turns about y and about its own z.
                HingeSample {
                    time_s: t,
                    forearm: DQuat::IDENTITY,
                    hand: DQuat::IDENTITY,
                    forearm_rate: DVec3::ZERO,
                    hand_rate: DQuat::from_rotation_z(-dev) * DVec3::Y * flex_rate
                        + DVec3::Z * dev_rate,
                    tilts_trusted: true,
                }
            })
            .collect();
        let fit = fit_axes(&samples);
        assert!(!fit.is_hinge(), "{fit:?}");
    }
}
