//! The joint's axes from the motion itself: an automatic axis calibration
//! for sensors misplaced or mounted in unknown ways (after Olsson et al.
//! 2020 and Laidig et al. 2021 on 2-DoF joints).
//!
//! The wrist is modelled as a universal joint: flexion about an axis `j1`
//! fixed in the forearm, deviation about an axis `j2` fixed in the hand,
//! always at right angles. So at every instant, with `R_f` and `R_h` the
//! sensors' orientations and `delta` the heading offset between their
//! earth frames, `e = (R_f j1) . Rz(delta) (R_h j2) = 0`. The heading
//! offset drifts only slowly (the gyroscopes' vertical bias errors), so it
//! is modelled as piecewise linear between knots a few seconds apart; the
//! axes and the knots are fitted together by Gauss-Newton, the knots
//! eliminated at each step through their tridiagonal block (the cost stays
//! linear in the trial's length).
//!
//! Whether the motion showed the axes is judged from the fit's curvature in
//! its least excited axis direction: when one segment stays still, or the
//! motion is about one axis alone, some direction of `j1` or `j2` changes
//! nothing and the estimate is reported as not identified.

use super::mounting::Mounting;
use alloc::vec;
use alloc::vec::Vec;
use glam::{DMat3, DMat4, DQuat, DVec2, DVec3, DVec4};

/// One instant: the two sensors' orientations (sensor to their 6-axis
/// earth frames) and the heading offset a first pass found.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AxisSample {
    pub time_s: f64,
    pub forearm: DQuat,
    pub hand: DQuat,
    pub heading_rad: f64,
}

/// The fit's result.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AxisEstimate {
    pub mounting: Mounting,
    /// The motion showed every direction of both axes, and no other
    /// mounting fits it as well.
    pub identified: bool,
    /// Another, different mounting fits the motion about as well (a search
    /// from every direction found it).
    pub ambiguous: bool,
    /// RMS of the constraint residual, deg (how far from a universal joint).
    pub residual_deg: f64,
    /// How strongly the least excited axis direction is seen: the RMS
    /// change of the residual per radian of that direction (0: not at all).
    pub excitation: f64,
    /// Samples used.
    pub samples: usize,
    /// The axes' information (Gauss-Newton's curvature, the heading's
    /// knots eliminated) at the fit, in the tangent planes of [`tangents`].
    information: DMat4,
}

/// Settings of the fit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AxisParams {
    /// Spacing of the heading's knots, s.
    pub knot_spacing_s: f64,
    /// Gauss-Newton steps at most.
    pub iterations: usize,
    /// Least excitation that counts as identified.
    pub min_excitation: f64,
    /// Largest residual that counts as a universal joint, deg.
    pub max_residual_deg: f64,
}

impl Default for AxisParams {
    fn default() -> Self {
        Self {
            knot_spacing_s: 5.0,
            iterations: 12,
            min_excitation: 0.02,
            max_residual_deg: 3.0,
        }
    }
}

/// Two unit vectors at right angles to `v`.
fn tangents(v: DVec3) -> (DVec3, DVec3) {
    let u = v.any_orthonormal_vector();
    (u, v.cross(u))
}

/// The knots' times and each sample's (knot, weight of the next knot).
#[derive(Clone, Debug)]
struct Knots {
    start_s: f64,
    spacing_s: f64,
    count: usize,
}

impl Knots {
    fn new(samples: &[AxisSample], spacing_s: f64) -> Self {
        let start_s = samples.first().map_or(0.0, |s| s.time_s);
        let end_s = samples.last().map_or(0.0, |s| s.time_s);
        let count = libm::ceil((end_s - start_s) / spacing_s) as usize + 1;
        Self {
            start_s,
            spacing_s,
            count: count.max(2),
        }
    }

    fn locate(&self, time_s: f64) -> (usize, f64) {
        let x = ((time_s - self.start_s) / self.spacing_s).max(0.0);
        let k = (x as usize).min(self.count - 2);
        (k, (x - k as f64).min(1.0))
    }
}

/// The fit from `initial`, the knots started from the samples' headings.
pub fn estimate(samples: &[AxisSample], initial: Mounting, params: &AxisParams) -> AxisEstimate {
    let mut fit = AxisFit::new(samples.to_vec(), initial, *params);
    while !fit.step() {}
    fit.result()
}

/// A fit in progress, one Gauss-Newton step at a time, so a live stream can
/// spread its cost over several packets.
#[derive(Clone, Debug)]
pub struct AxisFit {
    samples: Vec<AxisSample>,
    params: AxisParams,
    knots: Knots,
    heading: Vec<f64>,
    j1: DVec3,
    j2: DVec3,
    steps: usize,
    done: bool,
    squared_error: f64,
    schur: DMat4,
}

impl AxisFit {
    pub fn new(samples: Vec<AxisSample>, initial: Mounting, params: AxisParams) -> Self {
        let knots = Knots::new(&samples, params.knot_spacing_s);
        let heading = initial_knots(&samples, &knots);
        Self {
            done: samples.is_empty() || params.iterations == 0,
            samples,
            params,
            knots,
            heading,
            j1: initial.flexion_axis(),
            j2: initial.deviation_axis(),
            steps: 0,
            squared_error: 0.0,
            schur: DMat4::ZERO,
        }
    }

    /// One Gauss-Newton step; true once the fit is finished.
    pub fn step(&mut self) -> bool {
        if self.done {
            return true;
        }
        let last = gauss_newton_step(&self.samples, &self.knots, self.j1, self.j2, &self.heading);
        let (t1, t2) = (tangents(self.j1), tangents(self.j2));
        self.j1 = (self.j1 + t1.0 * last.axes.x + t1.1 * last.axes.y).normalize();
        self.j2 = (self.j2 + t2.0 * last.axes.z + t2.1 * last.axes.w).normalize();
        for (d, step) in self.heading.iter_mut().zip(&last.knots) {
            *d += step;
        }
        self.squared_error = last.squared_error;
        self.schur = last.schur;
        self.steps += 1;
        self.done = self.steps >= self.params.iterations || last.axes.length() < 1e-7;
        self.done
    }

    /// The estimate as it stands.
    pub fn result(&self) -> AxisEstimate {
        let n = self.samples.len().max(1) as f64;
        let residual_deg = libm::asin(libm::sqrt(self.squared_error / n).min(1.0)).to_degrees();
        let excitation = libm::sqrt(smallest_eigenvalue(self.schur).max(0.0) / n);
        AxisEstimate {
            mounting: Mounting::from_axes(self.j1, self.j2),
            identified: excitation >= self.params.min_excitation
                && residual_deg <= self.params.max_residual_deg
                && self.samples.len() >= 100,
            residual_deg,
            excitation,
            ambiguous: false,
            samples: self.samples.len(),
            information: self.schur,
        }
    }
}

/// `mounting` with the two turns no motion shows, each sensor's about its
/// own joint axis, set so that the motion's flexion and deviation centre
/// on zero (circular means over `samples`, taken under `mounting`).
///
/// Why this matters beyond the readings' zeros: flexion is read from the
/// hand's long axis projected into the forearm's plane of flexion, and a
/// deviation of `d` shrinks that projection by `cos d`, so every
/// orientation error grows by `1 / cos d` in the flexion read. With a
/// mounting found from every direction the hand's frame is turned about
/// the deviation axis by chance: on the benchmark's free wrist it read a
/// deviation of 57 deg on average, and flexion 1.19 deg RMSE against 0.80
/// centred.
pub fn centred(mounting: Mounting, samples: &[AxisSample]) -> Mounting {
    if samples.is_empty() {
        return mounting;
    }
    let mut deviation = DVec2::ZERO;
    let mut flexion = DVec2::ZERO;
    for s in samples {
        let forearm = s.forearm * mounting.forearm;
        let hand = DQuat::from_rotation_z(s.heading_rad) * s.hand * mounting.hand;
        let m = DMat3::from_quat(forearm.inverse() * hand);
        // Deviation from its sine and cosine (the axial angle is near
        // zero): `asin` alone would fold a turn past 90 deg back.
        let d = libm::atan2(m.x_axis.y, m.y_axis.y);
        let a = libm::atan2(-m.x_axis.z, m.x_axis.x);
        deviation += DVec2::new(libm::cos(d), libm::sin(d));
        flexion += DVec2::new(libm::cos(a), libm::sin(a));
    }
    let d = libm::atan2(deviation.y, deviation.x);
    let a = libm::atan2(flexion.y, flexion.x);
    // `R = Ry(a) Rz(d)` with `a = -flexion`: the forearm's frame turned by
    // `Ry(a)` and the hand's by `Rz(-d)` make the middle pose the identity.
    Mounting {
        forearm: mounting.forearm * DQuat::from_rotation_y(a),
        hand: mounting.hand * DQuat::from_rotation_z(-d),
    }
}

/// Each knot's heading from the nearest sample's, those no sample reached
/// from their neighbours.
fn initial_knots(samples: &[AxisSample], knots: &Knots) -> Vec<f64> {
    let mut heading = vec![0.0; knots.count];
    let mut filled = vec![false; knots.count];
    for s in samples {
        let (k, f) = knots.locate(s.time_s);
        let nearest = if f < 0.5 { k } else { k + 1 };
        if !filled[nearest] {
            heading[nearest] = s.heading_rad;
            filled[nearest] = true;
        }
    }
    for k in 1..knots.count {
        if !filled[k] && filled[k - 1] {
            heading[k] = heading[k - 1];
            filled[k] = true;
        }
    }
    for k in (0..knots.count - 1).rev() {
        if !filled[k] {
            heading[k] = heading[k + 1];
        }
    }
    heading
}

impl AxisEstimate {
    /// Why the axes were not identified, in words (`None` when they were).
    pub fn problem(&self, params: &AxisParams) -> Option<&'static str> {
        if self.identified {
            None
        } else if self.samples < 100 {
            Some("too little confident motion to fit the axes")
        } else if self.ambiguous {
            Some("several different mountings fit this motion equally well")
        } else if self.excitation < params.min_excitation {
            Some("the motion did not turn the joint about both of its axes")
        } else {
            Some("the motion does not fit a two-axis joint")
        }
    }

    /// The residual, deg, that `other` would leave on this fit's samples,
    /// to second order: the fit's own plus the curvature along the turn
    /// from this fit's axes to `other`'s (the heading's knots free). A
    /// turn along a direction the motion does not show costs nothing, so
    /// a mounting the motion cannot tell from the fit's reads as well.
    pub fn residual_at(&self, other: Mounting) -> f64 {
        let n = self.samples.max(1) as f64;
        let turn = |from: DVec3, to: DVec3| {
            // Either sign of an axis is the same axis.
            let to = if from.dot(to) < 0.0 { -to } else { to };
            let (u, v) = tangents(from);
            let w = from.cross(to);
            let angle = libm::atan2(w.length(), from.dot(to));
            let along = to - from * from.dot(to);
            let along = along.normalize_or_zero() * angle;
            DVec2::new(along.dot(u), along.dot(v))
        };
        let a = turn(self.mounting.flexion_axis(), other.flexion_axis());
        let b = turn(self.mounting.deviation_axis(), other.deviation_axis());
        let d = DVec4::new(a.x, a.y, b.x, b.y);
        let rms = libm::sin(self.residual_deg.to_radians());
        let squared = rms * rms * n + d.dot(self.information * d).max(0.0);
        libm::asin(libm::sqrt(squared / n).min(1.0)).to_degrees()
    }

    /// Both axes within `tolerance_deg` of `other`'s, either sign.
    pub fn same_axes(&self, other: &AxisEstimate, tolerance_deg: f64) -> bool {
        let close = |a: DVec3, b: DVec3| a.dot(b).abs() >= libm::cos(tolerance_deg.to_radians());
        close(self.mounting.flexion_axis(), other.mounting.flexion_axis())
            && close(
                self.mounting.deviation_axis(),
                other.mounting.deviation_axis(),
            )
    }
}

#[derive(Default)]
struct Step {
    /// The axes' tangent steps: j1's two, then j2's two.
    axes: DVec4,
    knots: Vec<f64>,
    squared_error: f64,
    /// The axes' information with the knots eliminated.
    schur: DMat4,
}

/// The residual and its derivatives at one sample.
fn linearise(s: &AxisSample, j1: DVec3, j2: DVec3, delta: f64) -> (f64, DVec4, f64) {
    let a = s.forearm * j1;
    let rz = DQuat::from_rotation_z(delta);
    let b = rz * (s.hand * j2);
    let e = a.dot(b);
    let (t1, t2) = (tangents(j1), tangents(j2));
    let d_j1 = s.forearm.inverse() * b;
    let d_j2 = s.hand.inverse() * (rz.inverse() * a);
    let axes = DVec4::new(
        d_j1.dot(t1.0),
        d_j1.dot(t1.1),
        d_j2.dot(t2.0),
        d_j2.dot(t2.1),
    );
    let d_delta = a.dot(DVec3::Z.cross(b));
    (e, axes, d_delta)
}

fn gauss_newton_step(
    samples: &[AxisSample],
    knots: &Knots,
    j1: DVec3,
    j2: DVec3,
    heading: &[f64],
) -> Step {
    let k_count = knots.count;
    // [A B; B^T C] [da; dk] = [ga; gk], C tridiagonal (diag, off).
    let mut a = DMat4::ZERO;
    let mut b = vec![DVec4::ZERO; k_count];
    let mut c_diag = vec![0.0; k_count];
    let mut c_off = vec![0.0; k_count];
    let mut ga = DVec4::ZERO;
    let mut gk = vec![0.0; k_count];
    let mut squared_error = 0.0;
    for s in samples {
        let (k, f) = knots.locate(s.time_s);
        let delta = (1.0 - f) * heading[k] + f * heading[k + 1];
        let (e, ja, jd) = linearise(s, j1, j2, delta);
        squared_error += e * e;
        let (w0, w1) = ((1.0 - f) * jd, f * jd);
        a += DMat4::from_cols(ja * ja.x, ja * ja.y, ja * ja.z, ja * ja.w);
        ga -= ja * e;
        b[k] += ja * w0;
        b[k + 1] += ja * w1;
        c_diag[k] += w0 * w0;
        c_diag[k + 1] += w1 * w1;
        c_off[k] += w0 * w1;
        gk[k] -= w0 * e;
        gk[k + 1] -= w1 * e;
    }
    // A weak smoothness between neighbouring knots keeps knots that saw
    // nothing defined; a little damping on everything (Levenberg).
    let smooth = 1e-3 * (samples.len() as f64 / k_count as f64).max(1.0);
    for k in 0..k_count - 1 {
        let diff = heading[k] - heading[k + 1];
        c_diag[k] += smooth;
        c_diag[k + 1] += smooth;
        c_off[k] -= smooth;
        gk[k] -= smooth * diff;
        gk[k + 1] += smooth * diff;
    }
    for d in &mut c_diag {
        *d += 1e-9;
    }
    a += DMat4::from_diagonal(DVec4::splat(1e-9));
    // Knots eliminated: C X = B^T (four columns) and C y = gk.
    let columns: [Vec<f64>; 4] = core::array::from_fn(|i| {
        solve_tridiagonal(&c_diag, &c_off, &b.iter().map(|v| v[i]).collect::<Vec<_>>())
    });
    let y = solve_tridiagonal(&c_diag, &c_off, &gk);
    let mut schur = a;
    let mut rhs = ga;
    for k in 0..k_count {
        let x = DVec4::new(columns[0][k], columns[1][k], columns[2][k], columns[3][k]);
        schur -= DMat4::from_cols(b[k] * x.x, b[k] * x.y, b[k] * x.z, b[k] * x.w);
        rhs -= b[k] * y[k];
    }
    let axes = if schur.determinant().abs() > 1e-30 {
        schur.inverse() * rhs
    } else {
        DVec4::ZERO
    };
    // Keep each step small: the model is only linear near the estimate.
    let axes = if axes.length() > 0.2 {
        axes * (0.2 / axes.length())
    } else {
        axes
    };
    let knots_step = (0..k_count)
        .map(|k| {
            let x = DVec4::new(columns[0][k], columns[1][k], columns[2][k], columns[3][k]);
            y[k] - x.dot(axes)
        })
        .collect();
    Step {
        axes,
        knots: knots_step,
        squared_error,
        schur,
    }
}

/// Thomas's algorithm for a symmetric tridiagonal system (`off[k]` couples
/// `k` and `k + 1`).
fn solve_tridiagonal(diag: &[f64], off: &[f64], rhs: &[f64]) -> Vec<f64> {
    let n = diag.len();
    let mut c = vec![0.0; n];
    let mut d = vec![0.0; n];
    let mut denom = diag[0];
    c[0] = off[0] / denom;
    d[0] = rhs[0] / denom;
    for k in 1..n {
        denom = diag[k] - off[k - 1] * c[k - 1];
        c[k] = if k + 1 < n { off[k] / denom } else { 0.0 };
        d[k] = (rhs[k] - off[k - 1] * d[k - 1]) / denom;
    }
    let mut x = d;
    for k in (0..n - 1).rev() {
        let next = x[k + 1];
        x[k] -= c[k] * next;
    }
    x
}

/// The smallest eigenvalue of a symmetric 4x4 matrix (Jacobi rotations).
// Index loops: the textbook's matrix notation reads clearer than iterators here.
#[allow(clippy::needless_range_loop)]
fn smallest_eigenvalue(m: DMat4) -> f64 {
    let mut a = m.to_cols_array_2d();
    for _ in 0..50 {
        let mut off = 0.0;
        for p in 0..4 {
            for q in (p + 1)..4 {
                off += a[p][q] * a[p][q];
            }
        }
        if off < 1e-24 {
            break;
        }
        for p in 0..4 {
            for q in (p + 1)..4 {
                if a[p][q].abs() < 1e-300 {
                    continue;
                }
                let theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
                let t = theta.signum() / (theta.abs() + libm::sqrt(theta * theta + 1.0));
                let t = if theta == 0.0 { 1.0 } else { t };
                let c = 1.0 / libm::sqrt(t * t + 1.0);
                let s = t * c;
                for k in 0..4 {
                    let (akp, akq) = (a[k][p], a[k][q]);
                    a[k][p] = c * akp - s * akq;
                    a[k][q] = s * akp + c * akq;
                }
                for k in 0..4 {
                    let (apk, aqk) = (a[p][k], a[q][k]);
                    a[p][k] = c * apk - s * aqk;
                    a[q][k] = s * apk + c * aqk;
                }
            }
        }
    }
    (0..4).map(|i| a[i][i]).fold(f64::INFINITY, f64::min)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_smallest_eigenvalue_of_a_known_matrix() {
        let r = DMat4::from_quat(DQuat::from_rotation_y(0.7) * DQuat::from_rotation_x(0.3));
        let m = r * DMat4::from_diagonal(DVec4::new(4.0, 0.5, 2.0, 9.0)) * r.transpose();
        assert!((smallest_eigenvalue(m) - 0.5).abs() < 1e-9);
    }

    #[test]
    fn tridiagonal_solve() {
        let (diag, off) = ([4.0, 5.0, 6.0], [1.0, 2.0, 0.0]);
        let x = [1.0, -2.0, 3.0];
        let rhs = [
            4.0 * 1.0 + 1.0 * -2.0,
            1.0 + 5.0 * -2.0 + 2.0 * 3.0,
            2.0 * -2.0 + 6.0 * 3.0,
        ];
        let got = solve_tridiagonal(&diag, &off, &rhs);
        assert!(
            got.iter().zip(x).all(|(g, x)| (g - x).abs() < 1e-12),
            "{got:?}"
        );
    }

    /// A universal joint's motion (flexion 0.9 rad and deviation 0.4 rad
    /// sines about zero, deviation only when `both`), the forearm waved
    /// too, the sensors mounted as `mounting` says, the hand's earth frame
    /// turned 0.5 rad from the forearm's and drifting.
    fn universal_joint(mounting: Mounting, both: bool) -> Vec<AxisSample> {
        (0..3000)
            .map(|k| {
                let t = k as f64 * 0.05;
                let forearm_seg = DQuat::from_rotation_z(0.3 * libm::sin(0.21 * t))
                    * DQuat::from_rotation_y(0.4 * libm::sin(0.13 * t))
                    * DQuat::from_rotation_x(0.8 * libm::sin(0.17 * t));
                let flex = 0.9 * libm::sin(0.7 * t);
                let dev = if both {
                    0.4 * libm::sin(1.1 * t + 0.5)
                } else {
                    0.0
                };
                let hand_seg =
                    forearm_seg * DQuat::from_rotation_y(-flex) * DQuat::from_rotation_z(dev);
                let heading = 0.5 + 0.001 * t;
                AxisSample {
                    time_s: t,
                    forearm: forearm_seg * mounting.forearm.inverse(),
                    hand: DQuat::from_rotation_z(-heading) * hand_seg * mounting.hand.inverse(),
                    heading_rad: 0.5,
                }
            })
            .collect()
    }

    /// Right axes but the zeros off (each sensor's frame turned about its
    /// own axis, as a fit from every direction leaves them): centred, the
    /// readings sit about zero and the flexion read is the truth's.
    #[test]
    fn centred_sets_the_zeros_at_the_middle_of_the_motion() {
        let truth = Mounting {
            forearm: DQuat::from_euler(glam::EulerRot::XYZ, 1.1, -0.4, 2.0),
            hand: DQuat::from_euler(glam::EulerRot::XYZ, -2.2, 0.9, 0.3),
        };
        // The heading is known exactly here, so drop its drift.
        let samples: Vec<AxisSample> = universal_joint(truth, true)
            .into_iter()
            .map(|s| AxisSample {
                heading_rad: 0.5 + 0.001 * s.time_s,
                ..s
            })
            .collect();
        let off = Mounting {
            forearm: truth.forearm * DQuat::from_rotation_y(0.8),
            hand: truth.hand * DQuat::from_rotation_z(1.2),
        };
        let read = |m: Mounting| -> Vec<crate::angles::JointAngles> {
            samples
                .iter()
                .map(|s| {
                    let forearm = s.forearm * m.forearm;
                    let hand = DQuat::from_rotation_z(s.heading_rad) * s.hand * m.hand;
                    crate::angles::decompose(forearm.inverse() * hand)
                })
                .collect()
        };
        let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
        let off_read = read(off);
        let off_deviation: Vec<f64> = off_read.iter().map(|a| a.deviation_deg).collect();
        assert!(
            mean(&off_deviation).abs() > 40.0,
            "{}",
            mean(&off_deviation)
        );

        let centred = centred(off, &samples);
        assert!(centred.flexion_axis().angle_between(truth.flexion_axis()) < 1e-9);
        assert!(
            centred
                .deviation_axis()
                .angle_between(truth.deviation_axis())
                < 1e-9
        );
        let got = read(centred);
        let deviation: Vec<f64> = got.iter().map(|a| a.deviation_deg).collect();
        let flexion: Vec<f64> = got.iter().map(|a| a.flexion_deg).collect();
        assert!(mean(&deviation).abs() < 1.0, "{}", mean(&deviation));
        assert!(mean(&flexion).abs() < 1.0, "{}", mean(&flexion));
        // Against the truth: the same flexion but for a constant.
        let errors: Vec<f64> = samples
            .iter()
            .zip(&flexion)
            .map(|(s, f)| f - (0.9 * libm::sin(0.7 * s.time_s)).to_degrees())
            .collect();
        let offset = mean(&errors);
        assert!(
            errors.iter().all(|e| (e - offset).abs() < 1e-6),
            "offset {offset}"
        );
    }

    /// A universal joint moved about both axes, the forearm waved too, the
    /// sensors mounted off their axes: the fit finds the axes; with the hand
    /// turning about one axis only, it says they are not identified.
    #[test]
    fn finds_misplaced_axes_and_knows_when_it_cannot() {
        let true_mounting = Mounting {
            forearm: DQuat::from_euler(glam::EulerRot::XYZ, 0.15, -0.1, 0.2),
            hand: DQuat::from_euler(glam::EulerRot::XYZ, -0.2, 0.12, 0.05),
        };
        let make = |both: bool| universal_joint(true_mounting, both);
        let fit = estimate(&make(true), Mounting::NOMINAL, &AxisParams::default());
        assert!(fit.identified, "{fit:?}");
        let angle = |a: DVec3, b: DVec3| a.angle_between(b).to_degrees();
        assert!(
            angle(fit.mounting.flexion_axis(), true_mounting.flexion_axis()) < 0.5,
            "{fit:?}"
        );
        assert!(
            angle(
                fit.mounting.deviation_axis(),
                true_mounting.deviation_axis()
            ) < 0.5,
            "{fit:?}"
        );
        let poor = estimate(&make(false), Mounting::NOMINAL, &AxisParams::default());
        assert!(!poor.identified, "{poor:?}");
    }
}
