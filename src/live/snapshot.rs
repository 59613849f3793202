//! What the live view draws: each sensor's light and figures, the pair's
//! latest angle with its quality and caveats, and the plots' windows, as
//! one value ([`LiveSnapshot`]) the session makes at each refresh.

use super::peaks::PeakHold;
use super::sensor_warning::SensorWarning;
use jointlab_fusion::wrist::{JointModel, SelfCalibration};
use jointlab_fusion::{AngleSample, Caveats, Quality, Role, Roles};
use jointlab_protocol::report::DongleReport;
use jointlab_protocol::{MalformedCounts, SensorId};

/// A sensor is `stale` after this long without a packet, ms.
pub const STALE_AFTER_MS: f64 = 200.0;
/// A sensor is `offline` after this long without a packet, ms.
pub const OFFLINE_AFTER_MS: f64 = 2000.0;
/// The plots' window, s.
pub const WINDOW_S: f64 = 20.0;

/// A sensor's link state, as the status light shows it (`data-state`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LinkState {
    Online,
    Stale,
    Offline,
}

impl LinkState {
    pub fn as_str(self) -> &'static str {
        match self {
            LinkState::Online => "online",
            LinkState::Stale => "stale",
            LinkState::Offline => "offline",
        }
    }

    /// The words beside the light (never colour alone).
    pub fn label(self) -> &'static str {
        match self {
            LinkState::Online => "Online",
            LinkState::Stale => "Stale",
            LinkState::Offline => "Offline",
        }
    }
}

/// What the sensor panel shows for one sensor.
#[derive(Clone, Debug, PartialEq)]
pub struct SensorView {
    pub id: SensorId,
    /// Where it is worn (`None`: not in the pair).
    pub role: Option<Role>,
    pub state: LinkState,
    pub packets: u64,
    pub rate_hz: f64,
    pub loss_percent: f64,
    /// Milliseconds since its last packet.
    pub since_last_ms: f64,
    /// Battery percent when a v2 line carries it.
    pub battery_percent: Option<u8>,
    /// What its own lines say is wrong now (v2 lines only).
    pub warnings: Vec<SensorWarning>,
    /// Flips with each refresh that brought packets (the thesis's flashing light).
    pub flash: bool,
    /// Its own angle about y (thesis sign), deg, when it is in the pair.
    pub own_angle_deg: Option<f64>,
    /// Seconds per sample of its last packets (the thesis's figures 4.8 to 4.11).
    pub intervals_s: Vec<f64>,
    /// How many of its earlier trials correct it ([`UnitHistory`]; 0: none).
    pub calibrated_from_trials: usize,
}

/// A sensor's unit calibration from its earlier trials.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UnitHistory {
    pub id: SensorId,
    pub calibration: SelfCalibration,
    /// How many trials it pools.
    pub trials: usize,
}

/// Everything the live view draws, at one instant.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct LiveSnapshot {
    pub sensors: Vec<SensorView>,
    pub roles: Option<Roles>,
    /// The latest angle, the flexion offset taken off.
    pub latest: Option<AngleSample>,
    /// The offset taken off each flexion shown, deg.
    pub flexion_offset_deg: f64,
    /// What the method knows of the latest angle.
    pub latest_quality: Option<Quality>,
    pub malformed: MalformedCounts,
    pub ignored_packets: u64,
    /// The newest counter line of the project's own dongle, if it sends them.
    pub dongle: Option<DongleReport>,
    /// (time s, flexion deg) over the last [`WINDOW_S`].
    pub flexion: Vec<(f64, f64)>,
    /// Per pair member, (time s, own angle deg): hand then forearm.
    pub own_angles: [Vec<(f64, f64)>; 2],
    /// The joint model the angles follow (identifying until the motion shows it).
    pub model: JointModel,
    /// What the method cannot tell from the motion so far.
    pub caveats: Caveats,
    /// The extremes since the last reset, the flexion offset taken off.
    pub peaks: PeakHold,
}

impl LiveSnapshot {
    pub fn sensor(&self, id: SensorId) -> Option<&SensorView> {
        self.sensors.iter().find(|s| s.id == id)
    }

    /// Why the latest angle is no longer live, in words: a sensor of the
    /// pair has sent nothing for [`STALE_AFTER_MS`] or more (`None` while
    /// both send, or before there is an angle).
    pub fn signal_lost(&self) -> Option<String> {
        self.latest?;
        let roles = self.roles?;
        let lost: Vec<String> = roles
            .pairs()
            .into_iter()
            .filter_map(|(role, id)| match self.sensor(id) {
                Some(s) if s.state == LinkState::Online => None,
                Some(s) => Some(format!(
                    "the {role} sensor ({id}) has sent nothing for {:.1} s",
                    s.since_last_ms / 1000.0
                )),
                None => Some(format!("the {role} sensor ({id}) is not heard")),
            })
            .collect();
        (!lost.is_empty()).then(|| format!("Signal lost: {}", lost.join(", and ")))
    }
}

/// The light for a sensor last heard `since_ms` ago.
pub fn link_state(since_ms: f64) -> LinkState {
    if since_ms >= OFFLINE_AFTER_MS {
        LinkState::Offline
    } else if since_ms >= STALE_AFTER_MS {
        LinkState::Stale
    } else {
        LinkState::Online
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lights_go_stale_then_offline() {
        assert_eq!(link_state(0.0), LinkState::Online);
        assert_eq!(link_state(199.0), LinkState::Online);
        assert_eq!(link_state(200.0), LinkState::Stale);
        assert_eq!(link_state(2000.0), LinkState::Offline);
    }
}
