//! Sides: the arm a patient has affected and the wrist a trial measured.

use serde::{Deserialize, Serialize};

/// Which arm is affected.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Side {
    Left,
    Right,
    Both,
}

impl Side {
    pub const ALL: [Side; 3] = [Side::Left, Side::Right, Side::Both];

    pub fn label(self) -> &'static str {
        match self {
            Side::Left => "left",
            Side::Right => "right",
            Side::Both => "both",
        }
    }

    pub fn from_label(label: &str) -> Option<Side> {
        Side::ALL.into_iter().find(|s| s.label() == label)
    }

    /// The wrist a trial of this patient measures unless told otherwise
    /// (`None` for both sides: the clinician chooses).
    pub fn wrist(self) -> Option<WristSide> {
        match self {
            Side::Left => Some(WristSide::Left),
            Side::Right => Some(WristSide::Right),
            Side::Both => None,
        }
    }
}

/// Which wrist a trial measured: what names a deviation radial or ulnar
/// (docs/formats.md, "Deviation's sign").
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum WristSide {
    Left,
    Right,
}

impl WristSide {
    pub const ALL: [WristSide; 2] = [WristSide::Left, WristSide::Right];

    /// `left` or `right`: the Recording CSV's `side=` value.
    pub fn label(self) -> &'static str {
        match self {
            WristSide::Left => "left",
            WristSide::Right => "right",
        }
    }

    pub fn from_label(label: &str) -> Option<WristSide> {
        WristSide::ALL.into_iter().find(|s| s.label() == label)
    }

    /// A signed deviation (the angles' sign, deg) as a clinician names it
    /// on this wrist: `radial` or `ulnar`, and its size. Positive is
    /// towards the thumb on a right hand, the little finger on a left.
    pub fn name_deviation(self, deviation_deg: f64) -> (&'static str, f64) {
        let radial = (deviation_deg >= 0.0) == (self == WristSide::Right);
        (if radial { "radial" } else { "ulnar" }, deviation_deg.abs())
    }
}
