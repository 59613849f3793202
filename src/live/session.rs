//! The live session: whatever bytes arrive (a dongle or the demo), decoded
//! by the protocol crate, each sensor tracked, the best method's streaming
//! form ([`jointlab_fusion::wrist::WristStream`]) run on the hand and
//! forearm pair, and a snapshot for the view.
//!
//! Pure: time comes in as an argument (host ms), nothing here touches the
//! browser, so it is tested natively.

use super::peaks::PeakHold;
use super::sensor_warning::RecentFlags;
use super::snapshot::{link_state, LiveSnapshot, SensorView, UnitHistory, WINDOW_S};
use jointlab_fusion::input::StreamSample;
use jointlab_fusion::wrist::{self, SelfCalibration, WristParams, WristStream};
use jointlab_fusion::Caveats;
use jointlab_fusion::{AngleSample, Quality, Role, Roles};
use jointlab_protocol::clock::ClockFitter;
use jointlab_protocol::{
    ClockFit, Decoded, LineDecoder, Packet, Scale, SensorId, Status, StreamTracker,
};
use std::collections::VecDeque;

/// Sensors shown at most; packets of further ids are counted and ignored.
pub const MAX_SENSORS: usize = 8;
/// Intervals kept per sensor for the seconds-per-sample plot.
pub const INTERVALS_KEPT: usize = 500;
/// The clock fit is refreshed every this many packets of a sensor.
const REFIT_EVERY: u64 = 100;

struct Track {
    id: SensorId,
    tracker: StreamTracker,
    fitter: ClockFitter,
    fit: Option<ClockFit>,
    first_time_ms: Option<i64>,
    last_host_ms: f64,
    battery_percent: Option<u8>,
    flags: RecentFlags,
    packets_at_last_snapshot: u64,
    flash: bool,
    intervals_s: VecDeque<f64>,
}

/// The running session.
pub struct LiveSession {
    decoder: LineDecoder,
    tracks: Vec<Track>,
    manual_roles: Option<Roles>,
    active_roles: Option<Roles>,
    stream: WristStream,
    scale: Scale,
    latest: Option<AngleSample>,
    latest_quality: Option<Quality>,
    flexion: VecDeque<(f64, f64)>,
    own_angles: [VecDeque<(f64, f64)>; 2],
    ignored_packets: u64,
    units: Vec<UnitHistory>,
    /// Taken off every flexion shown, deg: the pair's table and zero offsets.
    flexion_offset_deg: f64,
    /// The user's "this is flexion" ([`Self::set_flexion_reversed`]).
    flexion_reversed: Option<bool>,
    peaks: PeakHold,
}

impl Default for LiveSession {
    fn default() -> Self {
        Self::new()
    }
}

impl LiveSession {
    pub fn new() -> Self {
        Self {
            decoder: LineDecoder::new(),
            tracks: Vec::new(),
            manual_roles: None,
            active_roles: None,
            stream: new_stream(&Scale::THESIS),
            scale: Scale::THESIS,
            latest: None,
            latest_quality: None,
            flexion: VecDeque::new(),
            own_angles: [VecDeque::new(), VecDeque::new()],
            ignored_packets: 0,
            units: Vec::new(),
            flexion_offset_deg: 0.0,
            flexion_reversed: None,
            peaks: PeakHold::default(),
        }
    }

    /// The offset taken off every flexion the snapshot shows, deg (the
    /// table offset plus the zero: what the stored trial applies too).
    pub fn set_flexion_offset_deg(&mut self, offset_deg: f64) {
        self.flexion_offset_deg = if offset_deg.is_finite() {
            offset_deg
        } else {
            0.0
        };
    }

    /// Chooses the pair by hand; `None` returns to the automatic choice
    /// (with two or more sensors, the two lowest ids: the lower is the hand).
    pub fn set_roles(&mut self, roles: Option<Roles>) {
        self.manual_roles = roles;
        self.restart_pair();
    }

    /// What the sensors' earlier trials showed of their units: the pair's
    /// stream corrects each sensor by its own from the first sample. A
    /// change for the pair in use starts its stream again.
    pub fn set_unit_history(&mut self, units: Vec<UnitHistory>) {
        let pair = |units: &[UnitHistory]| {
            self.active_roles
                .map(|r| [r.hand, r.forearm].map(|id| units.iter().find(|u| u.id == id).copied()))
        };
        let changed = pair(&self.units) != pair(&units);
        self.units = units;
        if changed {
            self.restart_pair();
        }
    }

    fn unit(&self, id: SensorId) -> Option<&UnitHistory> {
        self.units.iter().find(|u| u.id == id)
    }

    /// Feeds bytes that arrived at `host_ms`.
    pub fn feed(&mut self, bytes: &[u8], host_ms: f64) {
        self.feed_with(bytes, host_ms, |_| {});
    }

    /// Feeds bytes and hands every well-formed packet to `on_packet` too
    /// (the trial recorder listens here while recording).
    pub fn feed_with(&mut self, bytes: &[u8], host_ms: f64, mut on_packet: impl FnMut(&Packet)) {
        let mut packets = Vec::new();
        self.decoder.feed(bytes, |d| {
            if let Decoded::Packet(p) = d {
                packets.push(p);
            }
        });
        for packet in packets {
            on_packet(&packet);
            self.on_packet(packet, host_ms);
        }
    }

    /// Lines skipped as not well formed since the session began.
    pub fn malformed_total(&self) -> u64 {
        self.decoder.malformed().total()
    }

    /// Lets go of the peak hold's needles: they start again from the next angle.
    pub fn reset_peaks(&mut self) {
        self.peaks = PeakHold::default();
    }

    /// Forgets the stream (a new connection): sensors, angles and counts.
    pub fn reset(&mut self) {
        let roles = self.manual_roles;
        let units = core::mem::take(&mut self.units);
        *self = Self::new();
        self.manual_roles = roles;
        self.units = units;
    }

    fn on_packet(&mut self, packet: Packet, host_ms: f64) {
        let index = match self.tracks.iter().position(|t| t.id == packet.id) {
            Some(i) => i,
            None if self.tracks.len() < MAX_SENSORS => {
                self.tracks.push(Track {
                    id: packet.id,
                    tracker: StreamTracker::new(),
                    fitter: ClockFitter::default(),
                    fit: None,
                    first_time_ms: None,
                    last_host_ms: host_ms,
                    battery_percent: None,
                    flags: RecentFlags::default(),
                    packets_at_last_snapshot: 0,
                    flash: false,
                    intervals_s: VecDeque::with_capacity(INTERVALS_KEPT),
                });
                self.tracks.sort_by_key(|t| t.id);
                self.update_auto_roles();
                self.tracks
                    .iter()
                    .position(|t| t.id == packet.id)
                    .expect("just added")
            }
            None => {
                self.ignored_packets += 1;
                return;
            }
        };
        let track = &mut self.tracks[index];
        let tracked =
            track
                .tracker
                .push(packet.timestamp_ms, packet.status.as_ref(), Some(host_ms));
        track.last_host_ms = host_ms;
        if let Some(interval) = tracked.interval_ms {
            if track.intervals_s.len() == INTERVALS_KEPT {
                track.intervals_s.pop_front();
            }
            track.intervals_s.push_back(interval as f64 / 1000.0);
        }
        track.battery_percent = packet
            .status
            .and_then(|s| s.battery_percent)
            .or(track.battery_percent);
        if let Some(status) = &packet.status {
            track.flags.note(status, host_ms);
        }
        track.fitter.push(tracked.time_ms as f64, host_ms);
        if track.fit.is_none() || track.tracker.stats().packets % REFIT_EVERY == 0 {
            track.fit = track.fitter.fit();
        }
        let aligned_ms = track
            .fit
            .map_or(host_ms, |f| f.to_host_ms(tracked.time_ms as f64));
        let first = *track.first_time_ms.get_or_insert(tracked.time_ms);
        let Some(roles) = self.active_roles else {
            return;
        };
        // Frozen values (the IMU did not answer) are no measurement: the
        // angle goes on as over a lost packet.
        if packet
            .status
            .is_some_and(|s| s.flags & Status::IMU_ERROR != 0)
        {
            return;
        }
        let sample = StreamSample {
            own_ms: tracked.time_ms as f64,
            aligned_ms,
            accel_g: self.scale.accel_g(packet.accel),
            gyro_dps: self.scale.gyro_dps(packet.gyro),
        };
        let mut outputs = Vec::new();
        if packet.id == roles.hand {
            let time_s = (tracked.time_ms - first) as f64 / 1000.0;
            self.stream
                .push_hand(sample, time_s, &mut |a| outputs.push(a));
            if let Some(e) = self.stream.hand.latest() {
                push_window(&mut self.own_angles[0], (time_s, e.about_y_deg()));
            }
        } else if packet.id == roles.forearm {
            self.stream.push_forearm(sample, &mut |a| outputs.push(a));
            if let (Some(e), Some(latest)) = (self.stream.forearm.latest(), self.latest) {
                push_window(&mut self.own_angles[1], (latest.time_s, e.about_y_deg()));
            }
        }
        for w in outputs {
            self.latest = Some(w.angle);
            self.latest_quality = Some(w.quality);
            self.peaks.push(&w.angle, &w.quality);
            // A provisional angle (the joint still being identified) is not drawn.
            if !w.quality.identifying {
                push_window(&mut self.flexion, (w.angle.time_s, w.angle.flexion_deg));
            }
        }
    }

    fn update_auto_roles(&mut self) {
        if self.manual_roles.is_none() && self.active_roles.is_none() && self.tracks.len() >= 2 {
            self.restart_pair();
        }
    }

    fn restart_pair(&mut self) {
        self.active_roles = self.manual_roles.or(match self.tracks.as_slice() {
            [a, b, ..] => Some(Roles {
                hand: a.id,
                forearm: b.id,
            }),
            _ => None,
        });
        let calibrations = self
            .active_roles
            .map_or([SelfCalibration::default(); 2], |r| {
                [r.hand, r.forearm]
                    .map(|id| self.unit(id).map(|u| u.calibration).unwrap_or_default())
            });
        // Each gyroscope's scale is learnt as the trial goes along the
        // axes the unit's history has not shown.
        self.stream = new_stream(&self.scale)
            .with_calibrations(calibrations)
            .learning_unseen_scales();
        self.latest = None;
        self.latest_quality = None;
        self.peaks = PeakHold::default();
        self.flexion.clear();
        self.own_angles.iter_mut().for_each(VecDeque::clear);
        for t in &mut self.tracks {
            t.first_time_ms = None;
        }
    }

    /// The view's data at `now_ms` (host time). Marks the flash of sensors
    /// that sent packets since the last snapshot.
    pub fn snapshot(&mut self, now_ms: f64) -> LiveSnapshot {
        let roles = self.active_roles;
        let stream = &self.stream;
        let units = &self.units;
        let sensors = self
            .tracks
            .iter_mut()
            .map(|t| {
                let stats = t.tracker.stats();
                let since = (now_ms - t.last_host_ms).max(0.0);
                if stats.packets != t.packets_at_last_snapshot {
                    t.flash = !t.flash;
                    t.packets_at_last_snapshot = stats.packets;
                }
                let role = roles.and_then(|r| r.role_of(t.id));
                let own_angle_deg = match role {
                    Some(Role::Hand) => stream.hand.latest().map(|e| e.about_y_deg()),
                    Some(Role::Forearm) => stream.forearm.latest().map(|e| e.about_y_deg()),
                    None => None,
                };
                SensorView {
                    id: t.id,
                    role,
                    state: link_state(since),
                    packets: stats.packets,
                    rate_hz: stats.rate_hz,
                    loss_percent: stats.loss_percent,
                    since_last_ms: since,
                    battery_percent: t.battery_percent,
                    warnings: t.flags.warnings(t.battery_percent, now_ms),
                    flash: t.flash,
                    own_angle_deg,
                    intervals_s: t.intervals_s.iter().copied().collect(),
                    calibrated_from_trials: units
                        .iter()
                        .find(|u| u.id == t.id)
                        .map_or(0, |u| u.trials),
                }
            })
            .collect();
        LiveSnapshot {
            sensors,
            roles,
            latest: self.latest.map(|a| AngleSample {
                flexion_deg: self.shown_flexion(a.flexion_deg),
                ..a
            }),
            flexion_offset_deg: self.flexion_offset_deg,
            peaks: self
                .peaks
                .signed(self.flexion_sign())
                .less_flexion_offset(self.flexion_offset_deg),
            latest_quality: self.latest_quality,
            malformed: *self.decoder.malformed(),
            ignored_packets: self.ignored_packets,
            dongle: self.decoder.dongle_report(),
            flexion: self
                .flexion
                .iter()
                .map(|&(t, f)| (t, self.shown_flexion(f)))
                .collect(),
            own_angles: [
                self.own_angles[0].iter().copied().collect(),
                self.own_angles[1].iter().copied().collect(),
            ],
            model: self.stream.model(),
            caveats: self.caveats(),
        }
    }

    /// The user's "this is flexion": `Some(true)` when the method's
    /// flexion runs the other way (every flexion shown is negated before
    /// the offset is taken off), as the stored trial applies it.
    pub fn set_flexion_reversed(&mut self, reversed: Option<bool>) {
        self.flexion_reversed = reversed;
    }

    /// The method's flexion, -1 or +1.
    fn flexion_sign(&self) -> f64 {
        if self.flexion_reversed == Some(true) {
            -1.0
        } else {
            1.0
        }
    }

    /// A method's flexion as the view shows it, deg.
    fn shown_flexion(&self, flexion_deg: f64) -> f64 {
        self.flexion_sign() * flexion_deg - self.flexion_offset_deg
    }

    /// The stream's caveats, with "sign unknown" settled once the user told
    /// the sign (the zero stays unknown), as the stored trial reads them.
    fn caveats(&self) -> Caveats {
        let mut caveats = self.stream.caveats();
        if self.flexion_reversed.is_some() && caveats.sign_unknown {
            caveats.sign_unknown = false;
            caveats.zero_unknown = true;
        }
        caveats
    }

    /// The method's latest flexion, deg, before the user's sign and the
    /// offsets: what "this is flexion" judges.
    pub fn method_flexion_deg(&self) -> Option<f64> {
        self.latest.map(|a| a.flexion_deg)
    }
}

fn new_stream(scale: &Scale) -> WristStream {
    WristStream::new(WristParams::default(), wrist::gyro_clip_dps(scale))
}

fn push_window(window: &mut VecDeque<(f64, f64)>, point: (f64, f64)) {
    window.push_back(point);
    while window.front().is_some_and(|&(t, _)| t < point.0 - WINDOW_S) {
        window.pop_front();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::live::sensor_warning::SensorWarning;
    use crate::live::snapshot::LinkState;
    use jointlab_protocol::report::DongleReport;
    use jointlab_sim::{Scenario, Simulator};

    fn id(n: u8) -> SensorId {
        SensorId::from_number(n).unwrap()
    }

    #[test]
    fn the_dongles_report_line_reaches_the_snapshot_and_is_not_malformed() {
        let mut session = LiveSession::new();
        session.feed(b"dongle,received=120,corrupted=1,dropped=4\r\n", 0.0);
        let snap = session.snapshot(1.0);
        assert_eq!(
            snap.dongle,
            Some(DongleReport {
                received: 120,
                corrupted: 1,
                dropped: 4
            })
        );
        assert_eq!(snap.malformed.total(), 0);
        assert!(snap.sensors.is_empty());
    }

    #[test]
    fn a_simulated_stream_gives_sensors_roles_and_the_offline_angle() {
        let (mut session, sim, last_host) = fed_fixed_angle_60(LiveSession::new());
        let snap = session.snapshot(last_host + 10.0);
        assert_eq!(snap.sensors.len(), 2);
        assert_eq!(
            snap.roles,
            Some(Roles {
                hand: id(11),
                forearm: id(12)
            })
        );
        assert!(snap.sensors.iter().all(|s| s.state == LinkState::Online));
        assert_eq!(snap.sensor(id(11)).unwrap().role, Some(Role::Hand));
        let corrupted: u64 = sim.link_counts().iter().map(|(_, c)| c.corrupted).sum();
        assert_eq!(
            snap.malformed.total(),
            1 + corrupted,
            "the garbage at connect and the damaged lines"
        );
        let latest = snap.latest.expect("angles flow");
        assert!((latest.flexion_deg - 60.0).abs() < 5.0, "{latest:?}");
        assert!(!snap.flexion.is_empty());
        let intervals = &snap.sensor(id(11)).unwrap().intervals_s;
        assert_eq!(intervals.len(), INTERVALS_KEPT);
        assert!(
            intervals.iter().all(|&s| (0.009..=0.2).contains(&s)),
            "{intervals:?}"
        );
        // Later, with no packets: stale, then offline.
        let snap = session.snapshot(last_host + 500.0);
        assert!(snap.sensors.iter().all(|s| s.state == LinkState::Stale));
        let snap = session.snapshot(last_host + 5000.0);
        assert!(snap.sensors.iter().all(|s| s.state == LinkState::Offline));
    }

    /// `session` fed fixed-angle-60's first 15 s (seed 1), with the
    /// simulator and the last line's host time, ms.
    fn fed_fixed_angle_60(mut session: LiveSession) -> (LiveSession, Simulator, f64) {
        let scenario = Scenario::by_name("fixed-angle-60").unwrap();
        let mut sim = Simulator::new(scenario, 1);
        let mut last_host = 0.0;
        sim.run_until(15.0, |line| {
            session.feed(&line.bytes, line.host_ms);
            last_host = line.host_ms;
        });
        (session, sim, last_host)
    }

    /// fixed-angle-60's first 15 s as v2 lines, sequence-numbered, the hand's
    /// battery at 12 %; `fault` damages the hand's packets it is true of
    /// (by ms since the first line) as the firmware does when its IMU does
    /// not answer.
    fn fed_v2(fault: impl Fn(f64) -> bool) -> (LiveSnapshot, f64) {
        let mut session = LiveSession::new();
        let mut sim = Simulator::new(Scenario::by_name("fixed-angle-60").unwrap(), 1);
        let mut last_host = 0.0;
        let mut sequence = 0u16;
        let mut first_host = None;
        sim.run_until(15.0, |line| {
            let since_ms = line.host_ms - *first_host.get_or_insert(line.host_ms);
            let Ok(mut packet) = jointlab_protocol::parse_line(line.bytes.trim_ascii_end()) else {
                return;
            };
            let hand = packet.id == id(11);
            let faulty = hand && fault(since_ms);
            if faulty {
                packet.gyro = [i16::MAX; 3];
                packet.accel = [i16::MIN; 3];
            }
            packet.status = Some(Status {
                sequence,
                battery_percent: Some(if hand { 12 } else { 90 }),
                flags: if faulty { Status::IMU_ERROR } else { 0 },
            });
            sequence = sequence.wrapping_add(1);
            let mut text = String::new();
            jointlab_protocol::line::format_v2(&packet, &mut text).unwrap();
            session.feed(format!("{text}\r\n").as_bytes(), line.host_ms);
            last_host = line.host_ms;
        });
        (session.snapshot(last_host), last_host)
    }

    #[test]
    fn a_low_battery_and_an_imu_fault_are_said_and_frozen_values_left_out() {
        let (clean, _) = fed_v2(|_| false);
        let (faulty, end) = fed_v2(|ms| (6000.0..6300.0).contains(&ms) || ms > end_of_fault(15.0));
        let hand = faulty.sensor(id(11)).unwrap();
        assert_eq!(
            hand.warnings,
            [
                SensorWarning::LowBattery { percent: 12 },
                SensorWarning::ImuError
            ]
        );
        assert_eq!(faulty.sensor(id(12)).unwrap().warnings, []);
        assert_eq!(
            clean.sensor(id(11)).unwrap().warnings,
            [SensorWarning::LowBattery { percent: 12 }]
        );
        let flexion = |s: &LiveSnapshot| s.latest.expect("angles flow").flexion_deg;
        assert!(
            (flexion(&faulty) - flexion(&clean)).abs() < 0.5,
            "full-scale garbage flagged as a fault changes nothing: {} against {} (at {end} ms)",
            flexion(&faulty),
            flexion(&clean)
        );
    }

    /// The last 0.3 s of a run of `seconds`, ms: a fault still being flagged at its end.
    fn end_of_fault(seconds: f64) -> f64 {
        seconds * 1000.0 - 300.0
    }

    /// The latest flexion of fixed-angle-60's first 15 s through a session
    /// holding `units`.
    fn latest_flexion_with(units: Vec<UnitHistory>) -> (f64, LiveSnapshot) {
        let mut session = LiveSession::new();
        session.set_unit_history(units);
        let (mut session, _, last_host) = fed_fixed_angle_60(session);
        let snap = session.snapshot(last_host);
        (snap.latest.expect("angles flow").flexion_deg, snap)
    }

    #[test]
    fn a_silent_sensor_is_said_and_the_offsets_come_off_what_is_shown() {
        let (mut session, _, last_host) = fed_fixed_angle_60(LiveSession::new());
        let live = session.snapshot(last_host);
        assert_eq!(live.signal_lost(), None);
        let raw = live.latest.unwrap().flexion_deg;
        session.set_flexion_offset_deg(60.0);
        let shown = session.snapshot(last_host);
        assert!((shown.latest.unwrap().flexion_deg - (raw - 60.0)).abs() < 1e-9);
        assert!(
            shown.flexion.iter().all(|&(_, f)| f < 30.0),
            "the plot's window too"
        );
        // Half a second without packets: both sensors named, with how long.
        let silent = session.snapshot(last_host + 500.0);
        let why = silent.signal_lost().expect("lost");
        assert!(
            why.contains("the hand sensor (11) has sent nothing for 0.5 s"),
            "{why}"
        );
        assert!(why.contains("the forearm sensor (12)"), "{why}");
    }

    #[test]
    fn the_pair_is_corrected_by_its_units_history_from_the_first_sample() {
        let (plain, _) = latest_flexion_with(Vec::new());
        // The hand's accelerometer said to read 0.05 g too much along x.
        let mut tilted = SelfCalibration::default();
        tilted.accel.offset_g = glam::DVec3::new(0.05, 0.0, 0.0);
        let history = |id| UnitHistory {
            id,
            calibration: tilted,
            trials: 3,
        };
        let (corrected, snap) = latest_flexion_with(vec![history(id(11))]);
        assert!(
            (corrected - plain).abs() > 1.0,
            "{corrected} against {plain}"
        );
        assert_eq!(snap.sensor(id(11)).unwrap().calibrated_from_trials, 3);
        assert_eq!(snap.sensor(id(12)).unwrap().calibrated_from_trials, 0);
        // A sensor outside the pair changes nothing.
        let (other, _) = latest_flexion_with(vec![history(id(31))]);
        assert_eq!(other, plain);
    }

    #[test]
    fn more_than_eight_sensors_are_counted_and_ignored() {
        let mut session = LiveSession::new();
        for n in 10..20u8 {
            session.feed(format!("{n},0,0,0,16384,0,0,0,0,0,0\n").as_bytes(), 0.0);
        }
        let snap = session.snapshot(0.0);
        assert_eq!(snap.sensors.len(), MAX_SENSORS);
        assert_eq!(snap.ignored_packets, 2);
    }

    #[test]
    fn roles_can_be_assigned_by_hand() {
        let mut session = LiveSession::new();
        for n in [11u8, 12, 21] {
            session.feed(format!("{n},0,0,0,16384,0,0,0,0,0,0\n").as_bytes(), 0.0);
        }
        assert_eq!(
            session.snapshot(0.0).roles,
            Some(Roles {
                hand: id(11),
                forearm: id(12)
            })
        );
        session.set_roles(Some(Roles {
            hand: id(21),
            forearm: id(11),
        }));
        let snap = session.snapshot(0.0);
        assert_eq!(snap.sensor(id(21)).unwrap().role, Some(Role::Hand));
        assert_eq!(snap.sensor(id(12)).unwrap().role, None);
    }

    #[test]
    fn garbage_is_counted_never_fatal() {
        let mut session = LiveSession::new();
        session.feed(b"\x00\xff garbage\n12,1,2\n", 0.0);
        session.feed(b"11,0,0,0,16384,0,0,0,0,0,0\n", 1.0);
        let snap = session.snapshot(1.0);
        assert_eq!(snap.malformed.total(), 2);
        assert_eq!(snap.sensors.len(), 1);
    }
}
