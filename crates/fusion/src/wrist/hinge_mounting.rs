//! What a hinge's fitted axes ([`super::hinge`]) say against the contract's
//! mounting, for both forms alike (the whole-trial one and the live one):
//! the axes pointed the contract's way where they lie near its flexion
//! axis, and the caveats they leave ([`HingeMounting::of`]).

use super::hinge::{HingeAxes, HingeFit, HingeSample};
use crate::output::Caveats;
use glam::{DQuat, DVec3};

/// How far from the contract's axes a joint's may lie and still be taken
/// as mounted as the contract says, deg (a sensor strapped on a little
/// crooked).
pub const NOMINAL_WITHIN_DEG: f64 = 30.0;
/// Its cosine.
const NOMINAL_COS: f64 = 0.866_025_403_784_438_6;
/// The sine of [`NOMINAL_WITHIN_DEG`]: an axis within it of square to another.
const SQUARE_SIN: f64 = 0.5;
/// Within [`super::hinge::VERTICAL_DEG`] of vertical (20 deg).
pub const VERTICAL_COS: f64 = 0.939_692_620_785_908_4;

/// A hinge's axes as its angle takes them, and what they leave unknown.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HingeMounting {
    /// Pointed the contract's way (+y in both sensors) where
    /// [`Self::near_nominal`], else as [`hinge_axes`] points them.
    pub axes: HingeAxes,
    /// Both axes lie near the contract's flexion axis, as far as the motion
    /// showed them: the contract then gives the sign and the zero.
    pub near_nominal: bool,
    /// Deviation not measured; "flexion or deviation: cannot tell" where
    /// the hand's axis lies near the contract's deviation axis; sign
    /// unknown away from the contract's mounting; heading unobservable
    /// where the axis stands within [`super::hinge::VERTICAL_DEG`] of vertical most of
    /// the time.
    pub caveats: Caveats,
}

impl HingeMounting {
    /// From the fit, `start` (the first 5 s or so of samples, whose poses
    /// set a forearm axis the motion did not show: [`hinge_axes`]) and the
    /// forearm's orientations (sensor to its earth frame) over the span the
    /// angle covers.
    pub fn of(
        fit: &HingeFit,
        start: &[HingeSample],
        forearm: impl ExactSizeIterator<Item = DQuat>,
    ) -> Self {
        let axes = hinge_axes(fit, start);
        let near_nominal = near_nominal(fit, &axes);
        let flexion_or_deviation = near_deviation(fit, &axes);
        let axes = if near_nominal {
            contract_signs(axes)
        } else {
            axes
        };
        let span = forearm.len();
        let vertical = forearm
            .filter(|f| (*f * axes.forearm).z.abs() >= VERTICAL_COS)
            .count()
            * 2
            > span;
        Self {
            axes,
            near_nominal,
            caveats: Caveats {
                deviation_not_measured: true,
                flexion_or_deviation,
                sign_unknown: !near_nominal,
                heading_unobservable: vertical,
                ..Caveats::default()
            },
        }
    }
}

/// The fit's axes, pointed the contract's way (y) as a pair. A forearm
/// that never turned across the axis does not show it: it is where the
/// hand's lies in the forearm's frame over `start`'s poses, the two earth
/// frames taken as one (a heading filter then follows any drift).
fn hinge_axes(fit: &HingeFit, start: &[HingeSample]) -> HingeAxes {
    let mut hand = fit.axes.hand;
    let mut forearm = if fit.forearm_identified() {
        fit.axes.forearm
    } else {
        let sum: DVec3 = start
            .iter()
            .map(|s| s.forearm.inverse() * (s.hand * hand))
            .sum();
        sum.try_normalize().unwrap_or(DVec3::Y)
    };
    // The axis the motion pinned decides the pair's direction.
    let pinned = if fit.forearm_identified() {
        forearm
    } else {
        hand
    };
    if pinned.y < 0.0 {
        forearm = -forearm;
        hand = -hand;
    }
    HingeAxes { forearm, hand }
}

/// Both axes lie within 30 deg of the contract's flexion axis (y, either
/// way), as far as the motion showed them: a forearm axis it did not pin
/// is no evidence.
fn near_nominal(fit: &HingeFit, axes: &HingeAxes) -> bool {
    axes.hand.y.abs() >= NOMINAL_COS
        && (!fit.forearm_identified() || axes.forearm.y.abs() >= NOMINAL_COS)
}

/// The hand's axis lies within 30 deg of the contract's deviation axis (z,
/// either way), and the forearm's, as far as the motion showed it, within
/// 30 deg of square to its flexion axis (the contract's deviation axis is
/// the hand's z, and in the forearm it leans with the flexion held): a
/// deviation test at the contract's mounting, or flexion at another. No
/// motion tells which.
fn near_deviation(fit: &HingeFit, axes: &HingeAxes) -> bool {
    axes.hand.z.abs() >= NOMINAL_COS
        && (!fit.forearm_identified() || axes.forearm.y.abs() <= SQUARE_SIN)
}

/// The motion pinned an axis more than 30 deg from the contract's flexion
/// axis (y, either way): evidence against the contract's mounting.
pub fn pinned_off_nominal(fit: &HingeFit) -> bool {
    (fit.forearm_identified() && fit.axes.forearm.y.abs() < NOMINAL_COS)
        || (fit.hand_identified() && fit.axes.hand.y.abs() < NOMINAL_COS)
}

/// The axes as the contract points them (+y in both sensors), for a
/// mounting near the contract's. Where the axis stays level the motion
/// cannot tell the hand's sign from the forearm's (two segments turning
/// together read as two turning against each other); the contract can.
fn contract_signs(axes: HingeAxes) -> HingeAxes {
    let up = |v: DVec3| if v.y < 0.0 { -v } else { v };
    HingeAxes {
        forearm: up(axes.forearm),
        hand: up(axes.hand),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::wrist::hinge::VERTICAL_DEG;

    #[test]
    fn the_vertical_cosine_is_that_of_the_vertical_angle() {
        assert!((VERTICAL_COS - libm::cos(VERTICAL_DEG.to_radians())).abs() < 1e-15);
        assert!((NOMINAL_COS - libm::cos(NOMINAL_WITHIN_DEG.to_radians())).abs() < 1e-15);
        assert!((SQUARE_SIN - libm::sin(NOMINAL_WITHIN_DEG.to_radians())).abs() < 1e-15);
    }
}
