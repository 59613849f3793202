//! The trial being recorded: packets from the live session go into a
//! [`TrialRecorder`]; every half second its chunk and the trial's counts go
//! to the store together. `stop` stores the rest and the range of motion.

use super::liveness::TrialLock;
use super::{epoch_ms, StudyState};
use crate::clock::now_ms;
use crate::store::Store;
use jointlab_fusion::Roles;
use jointlab_protocol::recording::Row;
use jointlab_protocol::recording::{key, Recording};
use jointlab_protocol::Packet;
use jointlab_study::analysis::repetitions::{RepetitionCounter, RepetitionParams};
use jointlab_study::recorder::{PendingChunk, TrialRecorder};
use jointlab_study::trial_protocol::{AutoStop, TrialProtocol};
use jointlab_study::{
    assemble, process, units, CalibrationRecord, Chunk, MarkerKind, Trial, TrialStatus, WristSide,
};
use leptos::prelude::*;

/// Where the recording stands.
#[derive(Clone, Debug, PartialEq)]
pub enum RecordingState {
    Idle,
    /// Counting down to the start (host ms).
    Countdown {
        until_ms: f64,
    },
    /// Creating the trial record.
    Starting,
    Recording {
        trial_id: u32,
    },
}

/// What `record` asked for.
#[derive(Clone, Debug, PartialEq)]
pub struct TrialRequest {
    pub patient_id: u32,
    pub trial_type: String,
    pub roles: Option<Roles>,
    /// `demo` or `serial`.
    pub source: String,
    /// The wrist measured, if chosen.
    pub side: Option<WristSide>,
    /// The user's "this is flexion", stored as `flexion_sign`.
    pub flexion_reversed: Option<bool>,
    /// The zero set live with "Zero here", deg: stored as the trial's
    /// `zero_offset_deg` in place of the pair's saved zero calibration.
    pub zero_offset_deg: Option<f64>,
    /// The trial type's protocol: its instruction and automatic stop.
    pub protocol: TrialProtocol,
}

/// A trial's protocol as it runs: the repetitions counted live on the
/// flexion the Live page shows.
struct Follow {
    protocol: TrialProtocol,
    counter: RepetitionCounter,
    /// The live flexion's time already counted, s (the live clock).
    fed_to_s: f64,
    /// When the last repetition counted, s since the trial's start.
    last_repetition_s: Option<f64>,
}

struct Active {
    trial: Trial,
    /// Tells other tabs this trial is being recorded.
    lock: TrialLock,
    recorder: TrialRecorder,
    /// The session's malformed count at the last tick (`None` before the first).
    malformed_seen: Option<u64>,
}

/// A cheap, copyable handle.
#[derive(Clone, Copy)]
pub struct RecordingController {
    study: StudyState,
    /// Rows kept for a guided calibration, while one is capturing.
    capture: StoredValue<Option<Vec<Row>>, LocalStorage>,
    active: StoredValue<Option<Active>, LocalStorage>,
    request: StoredValue<Option<TrialRequest>, LocalStorage>,
    follow: StoredValue<Option<Follow>, LocalStorage>,
    /// Why the protocol stopped the last trial, for its saved message.
    auto_stopped: StoredValue<Option<AutoStop>, LocalStorage>,
    /// The instruction of the trial counted down to or being recorded
    /// (empty: none), shown large on every page.
    pub instruction: RwSignal<String>,
    /// Repetitions counted live in the trial being recorded, and how many
    /// its protocol asks for.
    pub repetitions: RwSignal<(usize, Option<u32>)>,
    pub state: RwSignal<RecordingState>,
    /// Seconds since the start (or left in the countdown, negative).
    pub elapsed_s: RwSignal<f64>,
    /// Rows received in this trial (stored or about to be).
    pub samples: RwSignal<u64>,
    /// Rows safely in the store.
    pub stored_samples: RwSignal<u64>,
    pub message: RwSignal<Option<String>>,
    /// The notes of the trial about to be recorded or being recorded;
    /// cleared when it ends.
    pub notes: RwSignal<String>,
    /// Markers placed in the trial being recorded (0 between trials).
    pub markers: RwSignal<usize>,
    /// The patient the next trial is for: chosen by the user, never by
    /// the app (none at start, after a reload, or once that patient is deleted).
    pub patient: RwSignal<Option<u32>>,
    /// The patient of the trial being recorded (or counted down to), for
    /// the banner every page shows.
    pub recording_patient: RwSignal<Option<u32>>,
    /// The trial type chosen for the next trial (empty: the study's first).
    pub trial_type: RwSignal<String>,
    /// The wrist the next trial measures: set from the patient's affected
    /// side when a patient is chosen, changeable until Record.
    pub side: RwSignal<Option<WristSide>>,
    /// The countdown before the next trial, s (0: none).
    pub countdown_s: RwSignal<f64>,
    /// A trial another tab is recording now, if any.
    pub recording_elsewhere: RwSignal<Option<u32>>,
}

/// How often this tab looks for recordings in other tabs, ms.
const OTHER_TABS_EVERY_MS: u64 = 2_000;

impl RecordingController {
    pub fn new(study: StudyState) -> Self {
        Self {
            study,
            capture: StoredValue::new_local(None),
            active: StoredValue::new_local(None),
            request: StoredValue::new_local(None),
            follow: StoredValue::new_local(None),
            auto_stopped: StoredValue::new_local(None),
            instruction: RwSignal::new(String::new()),
            repetitions: RwSignal::new((0, None)),
            state: RwSignal::new(RecordingState::Idle),
            elapsed_s: RwSignal::new(0.0),
            samples: RwSignal::new(0),
            stored_samples: RwSignal::new(0),
            message: RwSignal::new(None),
            notes: RwSignal::new(String::new()),
            markers: RwSignal::new(0),
            patient: RwSignal::new(None),
            recording_patient: RwSignal::new(None),
            trial_type: RwSignal::new(String::new()),
            side: RwSignal::new(None),
            countdown_s: RwSignal::new(0.0),
            recording_elsewhere: RwSignal::new(None),
        }
    }

    /// The study it records into.
    pub fn study(&self) -> StudyState {
        self.study
    }

    /// Starts watching for trials recorded in other tabs (Web Locks).
    pub fn watch_other_tabs(&self) {
        let controller = *self;
        let check = move || {
            leptos::task::spawn_local(async move {
                let own = match controller.state.get_untracked() {
                    RecordingState::Recording { trial_id } => Some(trial_id),
                    _ => None,
                };
                let held = super::liveness::trials_being_recorded()
                    .await
                    .unwrap_or_default();
                let elsewhere = held.into_iter().find(|&id| Some(id) != own);
                if controller.recording_elsewhere.get_untracked() != elsewhere {
                    controller.recording_elsewhere.set(elsewhere);
                }
            });
        };
        check();
        if let Ok(handle) =
            set_interval_with_handle(check, std::time::Duration::from_millis(OTHER_TABS_EVERY_MS))
        {
            on_cleanup(move || handle.clear());
        }
    }

    pub fn is_recording(&self) -> bool {
        !matches!(self.state.get_untracked(), RecordingState::Idle)
    }

    /// [`Self::is_recording`], tracked (for views).
    pub fn is_recording_now(&self) -> bool {
        !matches!(self.state.get(), RecordingState::Idle)
    }

    /// `record`: after `countdown_s` (0 for none), a new trial.
    pub fn record(&self, request: TrialRequest, countdown_s: f64) {
        if self.is_recording() {
            return;
        }
        self.recording_patient.set(Some(request.patient_id));
        self.instruction.set(request.protocol.instruction.clone());
        self.repetitions
            .set((0, request.protocol.stop_after_repetitions));
        self.auto_stopped.set_value(None);
        self.follow.set_value(Some(Follow {
            protocol: request.protocol.clone(),
            counter: RepetitionCounter::new(&RepetitionParams::default()),
            fed_to_s: f64::INFINITY,
            last_repetition_s: None,
        }));
        self.request.set_value(Some(request));
        self.message.set(None);
        self.markers.set(0);
        self.samples.set(0);
        self.stored_samples.set(0);
        if countdown_s > 0.0 {
            self.state.set(RecordingState::Countdown {
                until_ms: now_ms() + countdown_s * 1000.0,
            });
            self.elapsed_s.set(-countdown_s);
        } else {
            self.begin();
        }
    }

    fn begin(&self) {
        let Some(request) = self.request.get_value() else {
            return;
        };
        let Some(store) = self.study.store() else {
            self.fail("storage is not open, so nothing can be recorded");
            return;
        };
        self.state.set(RecordingState::Starting);
        let now = epoch_ms();
        let mut trial = Trial::new(
            request.patient_id,
            &request.trial_type,
            TrialStatus::Recording,
            now,
            &request.source,
        );
        trial.hand = request.roles.map(|r| r.hand);
        trial.forearm = request.roles.map(|r| r.forearm);
        trial.notes = self.notes.get_untracked();
        trial.side = request.side;
        let controller = *self;
        leptos::task::spawn_local(async move {
            // The stored calibrations of this pair travel in the trial's metadata.
            if let (Some(hand), Some(forearm), Ok(records)) =
                (trial.hand, trial.forearm, store.calibrations().await)
            {
                trial.metadata = CalibrationRecord::metadata_for(&records, hand, forearm);
            }
            if let Some(reversed) = request.flexion_reversed {
                trial.metadata.retain(|(k, _)| k != key::FLEXION_SIGN);
                trial.metadata.push((
                    key::FLEXION_SIGN.into(),
                    process::flexion_sign_value(reversed).into(),
                ));
                trial.metadata.sort();
            }
            if let Some(zero) = request.zero_offset_deg.filter(|z| z.is_finite()) {
                trial.metadata.retain(|(k, _)| k != key::ZERO_OFFSET_DEG);
                trial
                    .metadata
                    .push((key::ZERO_OFFSET_DEG.into(), format!("{zero:.4}")));
                trial.metadata.sort();
            }
            match store.add_trial(&trial).await {
                Ok(id) => {
                    let mut trial = trial;
                    trial.id = Some(id);
                    controller.activate(trial, TrialRecorder::start(now_ms()));
                    controller.study.reload_trials().await;
                }
                Err(e) => controller.fail(&e.to_string()),
            }
        });
    }

    fn activate(&self, trial: Trial, recorder: TrialRecorder) {
        let id = trial.id.unwrap_or(0);
        self.recording_patient.set(Some(trial.patient_id));
        self.markers.set(recorder.markers().len());
        self.samples.set(trial.samples);
        self.stored_samples.set(trial.samples);
        self.active.set_value(Some(Active {
            lock: TrialLock::hold(id),
            trial,
            recorder,
            malformed_seen: None,
        }));
        self.state.set(RecordingState::Recording { trial_id: id });
    }

    /// Chooses the patient of the next trial, and with it the wrist their
    /// affected side names (none for both sides or none recorded).
    pub fn choose_patient(&self, patient_id: Option<u32>) {
        self.patient.set(patient_id);
        let side = patient_id
            .and_then(|id| self.study.patient_untracked(id))
            .and_then(|p| p.side)
            .and_then(|s| s.wrist());
        self.side.set(side);
    }

    /// Ends the active trial here (its lock released), without storing more.
    fn drop_active(&self) {
        if let Some(active) = self.active.try_update_value(Option::take).flatten() {
            active.lock.release();
        }
    }

    /// What belongs to one trial goes with it: its notes, its markers' count,
    /// its patient in the banner.
    fn ended(&self) {
        self.follow.set_value(None);
        self.instruction.set(String::new());
        self.repetitions.set((0, None));
        self.notes.set(String::new());
        self.markers.set(0);
        self.recording_patient.set(None);
    }

    /// No trial began (its notes stay for the next try).
    fn fail(&self, why: &str) {
        self.drop_active();
        self.recording_patient.set(None);
        self.state.set(RecordingState::Idle);
        self.message.set(Some(format!("Not recording: {why}")));
    }

    /// Starts keeping every packet for a calibration (forgets an earlier capture).
    pub fn start_capture(&self) {
        self.capture.set_value(Some(Vec::new()));
    }

    /// Stops keeping packets and hands over what was kept.
    pub fn take_capture(&self) -> Vec<Row> {
        self.capture
            .try_update_value(Option::take)
            .flatten()
            .unwrap_or_default()
    }

    /// Every packet the live session accepts, while recording or capturing.
    pub fn on_packet(&self, packet: &Packet, host_ms: f64) {
        self.capture.update_value(|c| {
            if let Some(rows) = c {
                rows.push(Row {
                    host_ms: Some(host_ms),
                    packet: *packet,
                });
            }
        });
        self.active.update_value(|a| {
            if let Some(a) = a {
                a.recorder.push(packet, host_ms);
            }
        });
    }

    /// The display-rate tick: the countdown, the counters, a due chunk.
    pub fn tick(&self, now: f64, malformed_total: u64) {
        if let RecordingState::Countdown { until_ms } = self.state.get_untracked() {
            self.elapsed_s.set(((now - until_ms) / 1000.0).min(0.0));
            if now >= until_ms {
                self.begin();
            }
            return;
        }
        let notes = self.notes.get_untracked();
        let due = self
            .active
            .try_update_value(|a| {
                let a = a.as_mut()?;
                // Only what arrived since the last tick counts (none before the trial).
                let seen = a
                    .malformed_seen
                    .replace(malformed_total)
                    .unwrap_or(malformed_total);
                a.recorder
                    .count_malformed(malformed_total.saturating_sub(seen));
                self.elapsed_s.set(a.recorder.elapsed_s(now));
                self.samples.set(a.recorder.samples());
                let chunk = a.recorder.take_due_chunk(now)?;
                a.recorder.update(&mut a.trial, epoch_ms());
                a.trial.notes = notes;
                Some((a.trial.clone(), chunk))
            })
            .flatten();
        if let Some((trial, chunk)) = due {
            self.write(trial, chunk, false);
        }
    }

    /// Stores a chunk and its trial record; a failure stops the recording
    /// and says why, keeping all that was stored.
    fn write(&self, trial: Trial, chunk: PendingChunk, last: bool) {
        let Some(store) = self.study.store() else {
            return;
        };
        let controller = *self;
        leptos::task::spawn_local(async move {
            let id = trial.id.unwrap_or(0);
            let chunk = Chunk {
                trial_id: id,
                seq: chunk.seq,
                rows: chunk.rows,
                text: chunk.text,
            };
            match store.append_chunk(&trial, &chunk).await {
                Ok(()) => {
                    controller.stored_samples.set(trial.samples);
                    if last {
                        controller.finish(store, trial).await;
                    }
                }
                Err(e) => {
                    let kept = controller.stored_samples.get_untracked();
                    let why = if e.is_quota() {
                        "the device's storage is full".to_string()
                    } else {
                        e.to_string()
                    };
                    controller.drop_active();
                    controller.ended();
                    controller.state.set(RecordingState::Idle);
                    controller.message.set(Some(format!(
                        "Recording stopped: {why}. The {kept} samples stored before are kept; free some space, then resume the trial."
                    )));
                    let mut interrupted = trial;
                    interrupted.status = TrialStatus::Interrupted;
                    interrupted.was_interrupted = true;
                    interrupted.samples = kept;
                    interrupted.chunks = chunk.seq;
                    let _ = store.save_trial(&interrupted).await;
                    controller.study.reload_trials().await;
                }
            }
        });
    }

    /// `stop`: stores the last rows, closes the trial, works out its range of motion.
    pub fn stop(&self) {
        if matches!(self.state.get_untracked(), RecordingState::Countdown { .. }) {
            // No trial began: the notes typed for it stay for the next try.
            self.state.set(RecordingState::Idle);
            self.recording_patient.set(None);
            self.follow.set_value(None);
            self.instruction.set(String::new());
            return;
        }
        let now = now_ms();
        let notes = self.notes.get_untracked();
        let Some(mut active) = self.active.try_update_value(Option::take).flatten() else {
            return;
        };
        self.state.set(RecordingState::Idle);
        self.ended();
        let chunk = active.recorder.take_chunk(now);
        active.lock.release();
        active.recorder.update(&mut active.trial, epoch_ms());
        active.trial.notes = notes;
        active.trial.status = TrialStatus::Complete;
        match chunk {
            Some(chunk) => self.write(active.trial, chunk, true),
            None => {
                let Some(store) = self.study.store() else {
                    return;
                };
                let controller = *self;
                leptos::task::spawn_local(
                    async move { controller.finish(store, active.trial).await },
                );
            }
        }
    }

    /// Saves a closed trial with its range of motion, then refreshes the list.
    async fn finish(&self, store: Store, mut trial: Trial) {
        if let Some(id) = trial.id {
            if let Ok(chunks) = store.chunks(id).await {
                if let Ok(recording) = assemble::recording(&trial, &chunks) {
                    trial.rom = process::range_of_motion(&trial, &recording);
                    self.add_to_unit_history(&store, &trial, &recording).await;
                }
            }
        }
        if let Err(e) = store.save_trial(&trial).await {
            self.message.set(Some(e.to_string()));
        } else {
            let why = self
                .auto_stopped
                .try_update_value(Option::take)
                .flatten()
                .map(|a| format!("{} ", a.sentence()))
                .unwrap_or_default();
            self.message.set(Some(format!(
                "{why}Trial {} saved: {} samples, {:.1} s.",
                trial.id.unwrap_or(0),
                trial.samples,
                trial.duration_s
            )));
        }
        self.study.reload_trials().await;
    }

    /// Adds what the finished trial shows of its two units to their stored
    /// histories (the live view corrects the sensors by them from then on).
    /// A trial without a pair adds nothing; a store failure is shown.
    async fn add_to_unit_history(&self, store: &Store, trial: &Trial, recording: &Recording) {
        let Ok(found) = units::evidence_of(trial, recording) else {
            return;
        };
        let result = async {
            let records = units::with_trial(&store.units().await?, found, epoch_ms());
            for record in &records {
                store.save_unit(record).await?;
            }
            store.units().await
        }
        .await;
        match result {
            Ok(all) => self.study.units.set(all),
            Err(e) => self.message.set(Some(format!(
                "The sensors' calibration history was not saved: {e}"
            ))),
        }
    }

    /// Follows the trial's protocol on the live flexion (`(s, deg)`, the
    /// Live page's window, live clock): counts the repetitions not yet
    /// counted, and stops the trial once the protocol is done.
    pub fn follow_protocol(&self, flexion: &[(f64, f64)]) {
        if !matches!(self.state.get_untracked(), RecordingState::Recording { .. }) {
            return;
        }
        let elapsed_s = self.elapsed_s.get_untracked();
        let due = self
            .follow
            .try_update_value(|f| {
                let f = f.as_mut()?;
                // The flexion before the trial began is not the trial's.
                if f.fed_to_s.is_infinite() {
                    f.fed_to_s = flexion.last().map_or(f64::NEG_INFINITY, |p| p.0);
                }
                let before = f.counter.count();
                let from_s = f.fed_to_s;
                for &(t, deg) in flexion.iter().filter(|p| p.0 > from_s) {
                    f.counter.push(t, deg);
                    f.fed_to_s = t;
                }
                if f.counter.count() > before {
                    f.last_repetition_s = Some(elapsed_s);
                }
                self.repetitions
                    .set((f.counter.count(), f.protocol.stop_after_repetitions));
                f.protocol
                    .due(elapsed_s, f.counter.count(), f.last_repetition_s)
            })
            .flatten();
        if let Some(why) = due {
            self.auto_stopped.set_value(Some(why));
            self.stop();
        }
    }

    /// A marker at this instant.
    pub fn mark(&self, kind: MarkerKind, text: &str) {
        let now = now_ms();
        self.active.update_value(|a| {
            if let Some(a) = a {
                a.recorder.mark(kind, text, now);
            }
        });
        self.markers.set(self.marker_count());
    }

    /// Markers placed so far in this trial.
    pub fn marker_count(&self) -> usize {
        self.active
            .with_value(|a| a.as_ref().map_or(0, |a| a.recorder.markers().len()))
    }

    /// Carries on an interrupted trial from now (the time between is a gap).
    pub fn resume(&self, mut trial: Trial) {
        if self.is_recording() {
            self.message
                .set(Some("A trial is already being recorded.".into()));
            return;
        }
        let recorder = TrialRecorder::resume(&trial, now_ms(), epoch_ms());
        trial.status = TrialStatus::Recording;
        trial.was_interrupted = true;
        trial.updated_epoch_ms = epoch_ms();
        self.notes.set(trial.notes.clone());
        self.message
            .set(Some(format!("Resumed trial {}.", trial.id.unwrap_or(0))));
        let Some(store) = self.study.store() else {
            return;
        };
        let controller = *self;
        let saved = trial.clone();
        self.activate(trial, recorder);
        leptos::task::spawn_local(async move {
            let _ = store.save_trial(&saved).await;
            controller.study.reload_trials().await;
        });
    }

    /// Closes an interrupted trial as it is.
    pub fn close(&self, mut trial: Trial) {
        let Some(store) = self.study.store() else {
            return;
        };
        trial.status = TrialStatus::Complete;
        trial.was_interrupted = true;
        let controller = *self;
        leptos::task::spawn_local(async move { controller.finish(store, trial).await });
    }
}
