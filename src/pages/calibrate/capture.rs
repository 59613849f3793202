//! A guided calibration's capture as it runs: the choice (kind, sensor),
//! the countdown, the capture from the live sensors, its result worked out
//! and stored, or the run cancelled; and what the user was last told.

use super::phase::{capture_s, prompt, Phase, COUNTDOWN_S};
use super::stored::describe;
use crate::clock::now_ms;
use crate::live::controller::{LiveController, Source};
use crate::study::{epoch_ms, RecordingController, StudyState};
use jointlab_fusion::{Roles, TwoSensorInput};
use jointlab_protocol::recording::{Recording, Row};
use jointlab_protocol::SensorId;
use jointlab_study::guided;
use jointlab_study::{CalibrationKind, CalibrationRecord};
use leptos::prelude::*;

/// One calibration run's state, shared by the page's controls (`Copy`:
/// signals and the app's controllers).
#[derive(Clone, Copy)]
pub(super) struct Capture {
    pub kind: RwSignal<CalibrationKind>,
    /// The six-face calibration's sensor (`None`: the hand sensor).
    pub sensor: RwSignal<Option<SensorId>>,
    phase: RwSignal<Phase>,
    clock_ms: RwSignal<f64>,
    result: RwSignal<Option<String>>,
    study: StudyState,
    rec: RecordingController,
    live: LiveController,
}

impl Capture {
    /// Idle, a table calibration chosen; the app's controllers from context.
    pub fn new() -> Self {
        Self {
            kind: RwSignal::new(CalibrationKind::Table),
            sensor: RwSignal::new(None),
            phase: RwSignal::new(Phase::Idle),
            clock_ms: RwSignal::new(0.0),
            result: RwSignal::new(None),
            study: expect_context::<StudyState>(),
            rec: expect_context::<RecordingController>(),
            live: expect_context::<LiveController>(),
        }
    }

    /// A countdown or a capture is under way (the choice is fixed).
    pub fn running(self) -> bool {
        self.phase.get() != Phase::Idle
    }

    /// What the page says now of the run.
    pub fn prompt(self) -> String {
        prompt(self.phase.get(), self.kind.get(), self.clock_ms.get())
    }

    /// What the last run came to, in words (empty before the first).
    pub fn result(self) -> String {
        self.result.get().unwrap_or_default()
    }

    /// Starts the countdown, or says why not (no live sensors).
    pub fn start(self) {
        if self.live.source.get_untracked() == Source::None {
            self.result.set(Some(
                "Connect the receiver or start the demo first: a calibration needs live sensors."
                    .into(),
            ));
            return;
        }
        self.result.set(None);
        self.phase.set(Phase::Countdown {
            until_ms: now_ms() + COUNTDOWN_S * 1000.0,
        });
    }

    /// Called off: the capture is dropped, nothing is stored.
    pub fn cancel(self) {
        if self.phase.get_untracked() == Phase::Idle {
            return;
        }
        if matches!(self.phase.get_untracked(), Phase::Capturing { .. }) {
            let _ = self.rec.take_capture();
        }
        self.phase.set(Phase::Idle);
        self.result
            .set(Some("Calibration cancelled: nothing was saved.".into()));
    }

    /// The clock's tick (every 100 ms): the capture starts when the
    /// countdown ends and finishes when it has held long enough.
    pub fn tick(self) {
        let now = now_ms();
        self.clock_ms.set(now);
        match self.phase.get_untracked() {
            Phase::Countdown { until_ms } if now >= until_ms => {
                self.rec.start_capture();
                self.phase.set(Phase::Capturing { started_ms: now });
            }
            Phase::Capturing { started_ms }
                if now - started_ms >= capture_s(self.kind.get_untracked()) * 1000.0 =>
            {
                self.finish()
            }
            _ => {}
        }
    }

    /// The captured rows worked out and stored, or why not, in words.
    fn finish(self) {
        let rows = self.rec.take_capture();
        self.phase.set(Phase::Idle);
        let roles = self.live.snapshot.with_untracked(|s| s.roles);
        let chosen = self
            .sensor
            .get_untracked()
            .or_else(|| roles.map(|r| r.hand));
        let (Some(roles), Some(chosen)) = (
            roles.or(chosen.map(|c| Roles {
                hand: c,
                forearm: c,
            })),
            chosen,
        ) else {
            self.result.set(Some(
                "No sensor was streaming: connect the receiver or start the demo.".into(),
            ));
            return;
        };
        let stored = self.study.calibrations.get_untracked();
        let result = self.result;
        let study = self.study;
        match compute(
            self.kind.get_untracked(),
            rows,
            roles,
            chosen,
            &stored,
            self.live.flexion_reversed.get_untracked(),
        ) {
            Ok(record) => {
                let text = format!(
                    "Saved: {} calibration, {}.",
                    record.kind.label(),
                    describe(&record)
                );
                leptos::task::spawn_local(async move {
                    let Some(store) = study.store() else { return };
                    match store.save_calibration(&record).await {
                        Ok(()) => result.set(Some(text)),
                        Err(e) => result.set(Some(e.to_string())),
                    }
                    study.reload().await;
                });
            }
            Err(e) => result.set(Some(format!("Not saved: {e}"))),
        }
    }
}

/// Works out a calibration from captured rows, by the rules of
/// [`jointlab_study::guided`].
fn compute(
    kind: CalibrationKind,
    rows: Vec<Row>,
    roles: Roles,
    sensor: SensorId,
    stored: &[CalibrationRecord],
    flexion_reversed: Option<bool>,
) -> Result<CalibrationRecord, String> {
    let recording = Recording {
        rows,
        ..Recording::default()
    };
    let now = epoch_ms();
    match kind {
        CalibrationKind::SixFace => {
            let one = Roles {
                hand: sensor,
                forearm: sensor,
            };
            let input = TwoSensorInput::from_recording(&recording, one);
            let c = guided::six_face(&input.hand)?;
            Ok(guided::sensor_record(sensor, &c, now))
        }
        CalibrationKind::Table | CalibrationKind::Zero => {
            let (hand, forearm) = (roles.hand, roles.forearm);
            let mut input = TwoSensorInput::from_recording(&recording, roles);
            guided::apply_six_face(stored, &mut input, hand, forearm)?;
            let table = guided::stored_table_offset(stored, hand, forearm);
            // Measured in the sign the live view shows (the user's "this is flexion").
            let offset = guided::pair_offset(kind, &input, table, flexion_reversed)?;
            Ok(guided::pair_record(kind, hand, forearm, offset, now))
        }
    }
}
