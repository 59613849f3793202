//! Runs a scenario: steps the physics at 1 kHz, samples each sensor at its
//! own ticks, sends the packets over the link, and produces the dongle's
//! lines with their host arrival times, plus the ground truth.
//!
//! Two ways to consume it: [`Simulator::run_until`] streams lines as they
//! reach the host (the app's demo mode feeds those bytes to the same decoder
//! as a real dongle's), and [`Simulator::run_to_end`] collects a whole trial
//! as the Recording CSV and truth CSV of the contract.

use crate::clock::{SensorClock, Tick};
use crate::imu::{Imu, ImuUnit};
use crate::kinematics::{felt, Body};
use crate::link::{Fate, Link, LinkCounts, SerialHop};
use crate::rng::SimRng;
use crate::scenario::{Scenario, SensorSetup, Setup};
use crate::truth::{decompose, Unwrapper};
use jointlab_protocol::recording::{key, Metadata, Recording, Row};
use jointlab_protocol::{format_v1, Packet, SensorId};
use std::collections::VecDeque;
use std::fmt::Write as _;

/// Internal physics step, seconds (1 kHz, the MPU's internal rate).
pub const STEP_S: f64 = 1e-3;
/// The dongle's serial rate.
pub const BAUD: f64 = 115_200.0;

/// One line as it reached the host.
#[derive(Clone, Debug, PartialEq)]
pub struct HostLine {
    pub host_ms: f64,
    /// The bytes, with `\r\n`.
    pub bytes: Vec<u8>,
}

/// One truth sample, at a hand-sensor tick.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TruthRow {
    /// The hand sensor's unwrapped counter since its first sample, seconds.
    pub time_s: f64,
    pub flexion_deg: f64,
    pub deviation_deg: f64,
}

struct SimSensor {
    setup: SensorSetup,
    imu: Imu,
    clock: SensorClock,
    link: Link,
    next: Tick,
    first_counter_ms: Option<i64>,
}

/// A running simulation.
pub struct Simulator {
    setup: Setup,
    sensors: Vec<SimSensor>,
    hop: SerialHop,
    step: u64,
    pending: VecDeque<HostLine>,
    truth: Vec<TruthRow>,
    flexion: Unwrapper,
    garbage_sent: bool,
}

impl Simulator {
    pub fn new(scenario: &Scenario, seed: u64) -> Self {
        let setup = (scenario.build)(seed);
        Self::from_setup(setup, seed)
    }

    pub fn from_setup(setup: Setup, seed: u64) -> Self {
        let sensors = setup
            .sensors
            .iter()
            .enumerate()
            .map(|(k, s)| {
                let stream = 100 * (k as u64 + 1);
                let unit = ImuUnit::draw(&s.imu, &mut SimRng::new(seed, stream));
                let mut clock = SensorClock::new(s.clock, SimRng::new(seed, stream + 1));
                let next = clock.next_tick();
                SimSensor {
                    setup: *s,
                    imu: Imu::new(s.imu, unit, SimRng::new(seed, stream + 2)),
                    clock,
                    link: Link::new(s.link, SimRng::new(seed, stream + 3)),
                    next,
                    first_counter_ms: None,
                }
            })
            .collect();
        let host_offset_ms = SimRng::new(seed, 7).uniform(1e5, 1e6).floor();
        Self {
            hop: SerialHop::new(BAUD, host_offset_ms, SimRng::new(seed, 8)),
            setup,
            sensors,
            step: 0,
            pending: VecDeque::new(),
            truth: Vec::new(),
            flexion: Unwrapper::default(),
            garbage_sent: false,
        }
    }

    /// How long the scenario lasts, seconds of true time.
    pub fn duration_s(&self) -> f64 {
        self.setup.motion.duration_s()
    }

    /// True time simulated so far, seconds.
    pub fn time_s(&self) -> f64 {
        self.step as f64 * STEP_S
    }

    /// The sensor ids, hand first.
    pub fn sensor_ids(&self) -> Vec<SensorId> {
        self.sensors.iter().map(|s| s.setup.id).collect()
    }

    /// The drawn error terms of each sensor (for calibration checks).
    pub fn units(&self) -> Vec<(SensorId, ImuUnit)> {
        self.sensors
            .iter()
            .map(|s| (s.setup.id, *s.imu.unit()))
            .collect()
    }

    /// Each sensor's clock settings (origin, drift, jitter).
    pub fn clocks(&self) -> Vec<(SensorId, crate::clock::ClockModel)> {
        self.sensors
            .iter()
            .map(|s| (s.setup.id, *s.clock.model()))
            .collect()
    }

    /// What each link did so far (the injected loss).
    pub fn link_counts(&self) -> Vec<(SensorId, LinkCounts)> {
        self.sensors
            .iter()
            .map(|s| (s.setup.id, s.link.counts()))
            .collect()
    }

    /// Truth rows so far.
    pub fn truth(&self) -> &[TruthRow] {
        &self.truth
    }

    /// Simulates up to `t_s` of true time and hands over every line that
    /// reached the host by then, in arrival order.
    pub fn run_until(&mut self, t_s: f64, mut on_line: impl FnMut(HostLine)) {
        let end_step = (t_s.min(self.duration_s()) / STEP_S).floor() as u64;
        while self.step < end_step {
            self.advance_one_step();
        }
        let horizon_ms = self.time_s() * 1000.0 + self.hop_host_offset();
        while self
            .pending
            .front()
            .is_some_and(|l| l.host_ms <= horizon_ms)
        {
            on_line(self.pending.pop_front().expect("checked"));
        }
    }

    /// Whether every line has been handed over.
    pub fn finished(&self) -> bool {
        self.step as f64 * STEP_S >= self.duration_s() && self.pending.is_empty()
    }

    /// Runs the whole scenario: the Recording (as the app would store it) and the truth.
    pub fn run_to_end(self) -> Output {
        self.run_to(f64::INFINITY)
    }

    /// Runs the scenario up to `end_s` of true time (or its end) and returns that trial.
    pub fn run_to(mut self, end_s: f64) -> Output {
        let mut lines = Vec::new();
        self.run_until(end_s, |l| lines.push(l));
        lines.extend(self.pending.drain(..));
        let mut metadata = Metadata::default();
        let s = self.setup.sensors[0].imu.scale;
        metadata.set(key::ACC_LSB_PER_G, s.acc_lsb_per_g);
        metadata.set(key::GYRO_LSB_PER_DPS, s.gyro_lsb_per_dps);
        metadata.set(key::MAG_UT_PER_LSB, s.mag_ut_per_lsb);
        metadata.set(key::HAND, self.setup.sensors[0].id);
        metadata.set(key::FOREARM, self.setup.sensors[1].id);
        metadata.set(key::SOURCE, format!("jointlab-sim {}", self.setup.name));
        let mut csv = String::new();
        for (k, v) in &metadata.entries {
            let _ = writeln!(csv, "# {k}={v}");
        }
        csv.push_str(jointlab_protocol::recording::HEADER);
        csv.push('\n');
        for line in &lines {
            let text = String::from_utf8_lossy(&line.bytes);
            let _ = writeln!(
                csv,
                "{:.1},{}",
                line.host_ms,
                text.trim_end_matches(['\r', '\n'])
            );
        }
        let recording =
            Recording::parse(csv.as_bytes()).expect("the simulator writes valid recordings");
        let mut truth_csv = String::from("time_s,flexion_deg,deviation_deg\n");
        for t in &self.truth {
            let _ = writeln!(
                truth_csv,
                "{:.3},{:.4},{:.4}",
                t.time_s, t.flexion_deg, t.deviation_deg
            );
        }
        Output {
            recording_csv: csv,
            recording,
            truth: self.truth.clone(),
            truth_csv,
            link_counts: self.link_counts(),
            units: self.units(),
        }
    }

    fn hop_host_offset(&self) -> f64 {
        self.hop.host_offset_ms()
    }

    fn advance_one_step(&mut self) {
        let t = self.time_s();
        let t_next = t + STEP_S;
        for k in 0..self.sensors.len() {
            let sensor = &mut self.sensors[k];
            let f = felt(
                self.setup.motion.as_ref(),
                sensor.setup.body,
                &sensor.setup.mount,
                t_next,
            );
            sensor.imu.step(&f, STEP_S);
            loop {
                let sensor = &mut self.sensors[k];
                if sensor.next.true_s > t_next {
                    break;
                }
                let tick = sensor.next;
                sensor.next = sensor.clock.next_tick();
                self.sample(k, tick);
            }
        }
        self.step += 1;
    }

    fn sample(&mut self, k: usize, tick: Tick) {
        if !self.garbage_sent && self.setup.garbage_at_connect {
            self.garbage_sent = true;
            let garbage = b"3,-120,42,123,-28,194\r\n".to_vec();
            let host_ms = self.hop.deliver(tick.true_s * 1000.0, garbage.len());
            self.pending.push_back(HostLine {
                host_ms,
                bytes: garbage,
            });
        }
        let sensor = &mut self.sensors[k];
        let reading = sensor.imu.read();
        let first = sensor.first_counter_ms.is_none();
        let first_ms = *sensor.first_counter_ms.get_or_insert(tick.counter_ms);
        if sensor.setup.body == Body::Hand {
            let poses = self.setup.motion.poses(tick.true_s);
            let angles = decompose(poses.forearm.rotation.inverse() * poses.hand.rotation);
            self.truth.push(TruthRow {
                time_s: (tick.counter_ms - first_ms) as f64 / 1000.0,
                flexion_deg: self.flexion.unwrap(angles.flexion_deg),
                deviation_deg: angles.deviation_deg,
            });
        }
        let packet = Packet {
            id: sensor.setup.id,
            timestamp_ms: tick.timestamp(),
            accel: reading.accel,
            gyro: reading.gyro,
            mag: reading.mag,
            status: None,
        };
        let fate = sensor.link.transmit(first);
        let Fate::Printed { copies, corrupt } = fate else {
            return;
        };
        let mut text = String::with_capacity(64);
        format_v1(&packet, &mut text).expect("formatting to a String");
        text.push_str("\r\n");
        let printed_ms = tick.true_s * 1000.0 + sensor.setup.link.latency_ms;
        for copy in 0..copies {
            let mut bytes = text.clone().into_bytes();
            if corrupt && copy == 0 {
                sensor.link.corrupt(&mut bytes);
            }
            let host_ms = self.hop.deliver(printed_ms, bytes.len());
            self.pending.push_back(HostLine { host_ms, bytes });
        }
    }
}

/// A whole simulated trial.
pub struct Output {
    /// The Recording CSV text (contract section 2).
    pub recording_csv: String,
    /// The same, parsed.
    pub recording: Recording,
    pub truth: Vec<TruthRow>,
    /// `time_s,flexion_deg,deviation_deg`.
    pub truth_csv: String,
    /// The loss each link injected.
    pub link_counts: Vec<(SensorId, LinkCounts)>,
    pub units: Vec<(SensorId, ImuUnit)>,
}

impl Output {
    /// The rows of one sensor.
    pub fn rows_of(&self, id: SensorId) -> impl Iterator<Item = &Row> {
        self.recording
            .rows
            .iter()
            .filter(move |r| r.packet.id == id)
    }
}
