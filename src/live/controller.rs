//! Glue between the page and the live machinery: owns the session, the
//! demo source and the serial connection, and refreshes the snapshot the
//! view draws at display rate. The only module here that mixes browser
//! calls and app state; each piece it drives is small and tested alone.

use super::demo::DemoSource;
use super::serial::{self, SerialError};
use super::session::LiveSession;
use super::snapshot::{LiveSnapshot, UnitHistory};
use crate::clock::now_ms;
use crate::study::RecordingController;
use jointlab_fusion::Roles;
use jointlab_study::UnitRecord;
use leptos::prelude::*;
use std::cell::Cell;
use std::rc::Rc;
use web_sys::SerialPort;

/// How often the view is refreshed and the demo pumped, ms.
pub const REFRESH_MS: u64 = 100;

/// What feeds the session right now.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Source {
    None,
    Demo,
    Serial,
}

struct Connection {
    /// The port's reader, so a disconnect can end a read the port never answers.
    reader: web_sys::ReadableStreamDefaultReader,
    /// Asks the read loop to end, release the lock and close the port.
    stop: Rc<Cell<bool>>,
}

/// A cheap, copyable handle (all fields are arena handles).
#[derive(Clone, Copy)]
pub struct LiveController {
    session: StoredValue<LiveSession, LocalStorage>,
    demo: StoredValue<Option<DemoSource>, LocalStorage>,
    connection: StoredValue<Option<Connection>, LocalStorage>,
    /// The view's data, refreshed every [`REFRESH_MS`].
    pub snapshot: RwSignal<LiveSnapshot>,
    pub source: RwSignal<Source>,
    /// A plain-words message about the connection, if any.
    pub message: RwSignal<Option<String>>,
    pub baud: RwSignal<u32>,
    /// The zero set with "Zero here", deg (after the table offset): it
    /// replaces the pair's saved zero calibration, live and in the next
    /// trials, until cleared or the pair changes.
    pub zero_here_deg: RwSignal<Option<f64>>,
    /// The pair's table offset and zero now taken off the live flexion, deg.
    pub offsets_deg: RwSignal<(f64, f64)>,
    /// The user's "this is flexion" (`Some(true)`: the method's flexion
    /// runs the other way), live and in the next trials, until the pair
    /// changes.
    pub flexion_reversed: RwSignal<Option<bool>>,
    /// Packets go here too, for the trial being recorded.
    recording: RecordingController,
}

/// "This is flexion" needs the wrist at least this far from where the
/// measurement began, deg: nearer, sensor noise could pick the sign.
pub const SIGN_MIN_DEG: f64 = 10.0;

/// The stored records as the session takes them.
fn unit_history(records: &[UnitRecord]) -> Vec<UnitHistory> {
    records
        .iter()
        .map(|r| UnitHistory {
            id: r.sensor,
            calibration: r.evidence.calibration(),
            trials: r.evidence.trials,
        })
        .collect()
}

impl LiveController {
    /// Creates the controller, starts the refresh timer, listens for
    /// plug events and reopens a port granted before.
    pub fn start(recording: RecordingController) -> Self {
        let controller = Self {
            session: StoredValue::new_local(LiveSession::new()),
            demo: StoredValue::new_local(None),
            connection: StoredValue::new_local(None),
            snapshot: RwSignal::new(LiveSnapshot::default()),
            source: RwSignal::new(Source::None),
            message: RwSignal::new(None),
            // The rate chosen before on this device, so a granted port reopens at it.
            baud: RwSignal::new(
                crate::store::settings::baud(&serial::BAUD_RATES).unwrap_or(serial::DEFAULT_BAUD),
            ),
            zero_here_deg: RwSignal::new(None),
            offsets_deg: RwSignal::new((0.0, 0.0)),
            flexion_reversed: RwSignal::new(None),
            recording,
        };
        let handle = set_interval_with_handle(
            move || controller.tick(),
            std::time::Duration::from_millis(REFRESH_MS),
        );
        if let Ok(handle) = handle {
            on_cleanup(move || handle.clear());
        }
        serial::on_connection_change(move |connected| {
            if connected {
                controller.reconnect_granted();
            } else if controller.source.get_untracked() == Source::Serial {
                controller
                    .message
                    .set(Some(SerialError::Lost("unplugged".into()).message()));
            }
        });
        controller.reconnect_granted();
        // Each sensor's unit history, as it is loaded and as trials add to it.
        let units = recording.study().units;
        Effect::new(move |_| {
            let history = units.with(|records| unit_history(records));
            controller
                .session
                .update_value(|s| s.set_unit_history(history));
        });
        // The pair's saved table and zero calibrations (or the zero set here)
        // apply to the live number, as they will to the stored trial.
        let calibrations = recording.study().calibrations;
        let pair = Memo::new(move |_| controller.snapshot.with(|s| s.roles));
        Effect::new(move |previous: Option<Option<Roles>>| {
            let roles = pair.get();
            if previous.is_some_and(|p| p != roles) {
                controller.zero_here_deg.set(None);
                controller.flexion_reversed.set(None);
            }
            roles
        });
        Effect::new(move |_| {
            // A new pair's session starts unsigned: told again with it.
            pair.track();
            let reversed = controller.flexion_reversed.get();
            controller
                .session
                .update_value(|s| s.set_flexion_reversed(reversed));
        });
        Effect::new(move |_| {
            let (table, saved_zero) = match pair.get() {
                Some(r) => calibrations
                    .with(|c| jointlab_study::CalibrationRecord::offsets_for(c, r.hand, r.forearm)),
                None => (0.0, 0.0),
            };
            let zero = controller.zero_here_deg.get().unwrap_or(saved_zero);
            controller.offsets_deg.set((table, zero));
            controller
                .session
                .update_value(|s| s.set_flexion_offset_deg(table + zero));
        });
        controller
    }

    /// "Zero here": the flexion shown now becomes the zero (after the
    /// pair's table offset); `None` when there is no angle to take.
    pub fn zero_here(&self) -> Option<f64> {
        let (table, zero) = self.offsets_deg.get_untracked();
        let shown = self.snapshot.with_untracked(|s| s.latest)?.flexion_deg;
        // What the method read, less the table offset.
        let new_zero = shown + table + zero - table;
        self.zero_here_deg.set(Some(new_zero));
        Some(new_zero)
    }

    /// "This is flexion", pressed with the wrist flexed (towards the palm):
    /// the way the method's flexion runs is taken from the sign of its
    /// latest reading, live and for the next trials; the live zero is
    /// cleared (it was set in the other sign). Refused, with what to do,
    /// while the wrist is within [`SIGN_MIN_DEG`] of where the measurement
    /// began. Returns whether the method's flexion was reversed.
    pub fn this_is_flexion(&self) -> Result<bool, String> {
        let flexion = self
            .session
            .with_value(|s| s.method_flexion_deg())
            .ok_or("No angle yet: connect the sensors first.")?;
        if flexion.abs() < SIGN_MIN_DEG {
            return Err(format!(
                "Flex the wrist towards the palm, at least {SIGN_MIN_DEG:.0}° from where the measurement began, and press again."
            ));
        }
        let reversed = flexion < 0.0;
        self.zero_here_deg.set(None);
        self.flexion_reversed.set(Some(reversed));
        Ok(reversed)
    }

    /// Lets go of the peak hold's needles.
    pub fn reset_peaks(&self) {
        self.session.update_value(|s| s.reset_peaks());
    }

    fn tick(&self) {
        let now = now_ms();
        let bytes = self
            .demo
            .try_update_value(|d| d.as_mut().map(|d| d.pump(now)))
            .flatten();
        let recording = self.recording;
        let malformed = self
            .session
            .try_update_value(|s| {
                if let Some(bytes) = &bytes {
                    s.feed_with(bytes, now, |p| recording.on_packet(p, now));
                }
                s.malformed_total()
            })
            .unwrap_or(0);
        recording.tick(now, malformed);
        let snap = self
            .session
            .try_update_value(|s| s.snapshot(now))
            .unwrap_or_default();
        recording.follow_protocol(&snap.flexion);
        self.snapshot.set(snap);
    }

    /// Starts the built-in simulated sensors (stops a serial connection first).
    pub fn start_demo(&self) {
        self.disconnect();
        self.session.update_value(LiveSession::reset);
        self.demo.set_value(Some(DemoSource::start(now_ms(), 1)));
        self.source.set(Source::Demo);
        self.message
            .set(Some("Demo: simulated sensors on a moving wrist.".into()));
    }

    pub fn stop_demo(&self) {
        self.demo.set_value(None);
        if self.source.get_untracked() == Source::Demo {
            self.source.set(Source::None);
            self.message.set(None);
        }
    }

    pub fn set_roles(&self, roles: Option<Roles>) {
        self.session.update_value(|s| s.set_roles(roles));
    }

    /// The Connect button: the port picker, then open and read.
    pub fn connect(&self, show_all: bool) {
        let controller = *self;
        leptos::task::spawn_local(async move {
            match serial::request_port(show_all).await {
                Ok(port) => {
                    let baud = controller.baud.get_untracked();
                    controller.open_and_read(port, baud).await
                }
                Err(e) => controller.message.set(Some(e.message())),
            }
        });
    }

    /// Closes the serial connection cleanly: the reader cancelled (a read
    /// waiting on a silent port ends with it); the read loop then releases
    /// the reader's lock and closes the port, in that order, with no wait
    /// ([`Self::open_and_read`]). A port that will not close is said.
    pub fn disconnect(&self) {
        if let Some(connection) = self.connection.try_update_value(Option::take).flatten() {
            connection.stop.set(true);
            leptos::task::spawn_local(async move {
                serial::cancel(&connection.reader).await;
            });
        }
        if self.source.get_untracked() == Source::Serial {
            self.source.set(Source::None);
        }
    }

    fn reconnect_granted(&self) {
        if self.source.get_untracked() == Source::Serial {
            return;
        }
        let controller = *self;
        leptos::task::spawn_local(async move {
            if let Some(port) = serial::granted_ports().await.into_iter().next() {
                // The rate this port last opened at (another device may use another).
                let baud = serial::port_key(&port)
                    .and_then(|key| crate::store::settings::port_baud(&key, &serial::BAUD_RATES))
                    .unwrap_or_else(|| controller.baud.get_untracked());
                controller.open_and_read(port, baud).await;
            }
        });
    }

    async fn open_and_read(&self, port: SerialPort, baud: u32) {
        self.demo.set_value(None);
        if let Err(e) = serial::open(&port, baud).await {
            self.message.set(Some(e.message()));
            return;
        }
        if let Some(key) = serial::port_key(&port) {
            crate::store::settings::set_port_baud(&key, baud);
        }
        self.session.update_value(LiveSession::reset);
        let stop = Rc::new(Cell::new(false));
        let reader = serial::reader(&port);
        self.connection.set_value(Some(Connection {
            reader: reader.clone(),
            stop: stop.clone(),
        }));
        self.source.set(Source::Serial);
        self.message.set(Some("Connected to the receiver.".into()));
        let session = self.session;
        let recording = self.recording;
        let result = serial::read_loop(reader, stop.clone(), move |bytes| {
            let now = now_ms();
            session.update_value(|s| s.feed_with(bytes, now, |p| recording.on_packet(p, now)));
        })
        .await;
        // The reader's lock is released: the port can close.
        if stop.get() {
            match serial::close(&port).await {
                Ok(()) => self
                    .message
                    .set(Some("Disconnected from the receiver.".into())),
                Err(why) => self.message.set(Some(format!(
                    "The receiver's port did not close ({why}): unplug it and plug it in again."
                ))),
            }
        } else {
            // Not asked to stop: the device went away or the stream ended.
            self.connection.set_value(None);
            self.source.set(Source::None);
            let error = result
                .err()
                .unwrap_or_else(|| SerialError::Lost("the stream ended".into()));
            self.message.set(Some(error.message()));
            let _ = serial::close(&port).await;
        }
    }
}
