//! The offsets that keep the live two-axis angles continuous across a
//! change of mounting whose zero no motion shows.

use super::mounting::Mounting;
use crate::output::AngleSample;

/// Added to the two-axis model's angles, deg. Where a refit moves a
/// mounting whose zero is not known ([`Mounting::zero_known`]) to another
/// such, the angles carry on from where they were instead of jumping by
/// the change of a zero neither mounting knows. A mounting whose zero is
/// known brings the contract's zero back, and the offsets go.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(super) struct CarriedZero {
    flexion_deg: f64,
    deviation_deg: f64,
}

impl CarriedZero {
    /// `raw` (the combiner's angles) with the offsets added.
    pub fn apply(&self, mut raw: AngleSample) -> AngleSample {
        raw.flexion_deg += self.flexion_deg;
        raw.deviation_deg += self.deviation_deg;
        raw
    }

    /// `to` takes the place of `from`. `before` is a pair's raw angles
    /// under `from`; `after` gives the same pair's raw angles under `to`,
    /// asked for only where the offsets carry.
    pub fn adopt(
        &mut self,
        from: &Mounting,
        to: &Mounting,
        before: &AngleSample,
        after: impl FnOnce() -> AngleSample,
    ) {
        if to.zero_known() {
            *self = Self::default();
        } else if !from.zero_known() {
            let after = after();
            self.flexion_deg += before.flexion_deg - after.flexion_deg;
            self.deviation_deg += before.deviation_deg - after.deviation_deg;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::{DQuat, DVec3};

    fn turned(deg: f64) -> Mounting {
        Mounting {
            hand: DQuat::from_axis_angle(DVec3::X, deg.to_radians()),
            forearm: DQuat::IDENTITY,
        }
    }

    fn angle(flexion_deg: f64, deviation_deg: f64) -> AngleSample {
        AngleSample {
            time_s: 0.0,
            flexion_deg,
            deviation_deg,
        }
    }

    #[test]
    fn carries_between_unknown_zeros_and_drops_at_a_known_one() {
        let (first, second) = (turned(30.0), turned(40.0));
        assert!(!first.zero_known() && !second.zero_known());
        assert!(Mounting::NOMINAL.zero_known());
        let mut carried = CarriedZero::default();

        // Known to unknown: the new mounting's own zero, nothing carried.
        carried.adopt(&Mounting::NOMINAL, &first, &angle(5.0, 1.0), || {
            angle(9.0, 2.0)
        });
        assert_eq!(carried, CarriedZero::default());

        // Unknown to unknown: the shown angle carries on.
        carried.adopt(&first, &second, &angle(9.0, 2.0), || angle(19.0, -3.0));
        let shown = carried.apply(angle(19.0, -3.0));
        assert_eq!((shown.flexion_deg, shown.deviation_deg), (9.0, 2.0));

        // Unknown to known: the contract's zero, offsets dropped.
        carried.adopt(&second, &Mounting::NOMINAL, &angle(19.0, -3.0), || {
            unreachable!("a known zero needs no probe")
        });
        let shown = carried.apply(angle(4.0, 1.0));
        assert_eq!((shown.flexion_deg, shown.deviation_deg), (4.0, 1.0));
    }
}
