//! A live trial: rows in as they arrive, one-second chunks out for the
//! store, and the counts the trial record shows. Pure: host time comes in as
//! an argument (ms, the page's monotonic clock), so it is tested natively.
//!
//! Why chunks of [`CHUNK_MS`]: the store appends a chunk and updates the
//! trial record in one transaction; a crash or a closed tab loses only the
//! rows not yet flushed, under a second even with a slow commit.

use crate::model::{Gap, Marker, MarkerKind, Trial};
use jointlab_protocol::recording::{RecordingWriter, Row};
use jointlab_protocol::{Packet, SensorId, StreamTracker};
use std::collections::BTreeMap;

/// Rows are flushed at least this often, ms.
pub const CHUNK_MS: f64 = 500.0;
/// Silence longer than this (no row from any sensor) is a gap, ms.
pub const GAP_MS: f64 = 500.0;

/// Rows ready to be stored as the trial's next chunk.
#[derive(Clone, Debug, PartialEq)]
pub struct PendingChunk {
    pub seq: u32,
    pub rows: u32,
    pub text: String,
}

/// The recorder of one trial.
pub struct TrialRecorder {
    /// Host ms of trial time 0: rows are stored relative to it.
    origin_host_ms: f64,
    writer: RecordingWriter<String>,
    pending_rows: u32,
    next_seq: u32,
    last_flush_host_ms: f64,
    samples: u64,
    lost_before: u64,
    malformed: u64,
    trackers: BTreeMap<SensorId, StreamTracker>,
    last_row_host_ms: Option<f64>,
    markers: Vec<Marker>,
    gaps: Vec<Gap>,
}

impl TrialRecorder {
    /// A new trial starting at `now_host_ms`.
    pub fn start(now_host_ms: f64) -> Self {
        Self {
            origin_host_ms: now_host_ms,
            writer: RecordingWriter::rows_only(String::new()),
            pending_rows: 0,
            next_seq: 0,
            last_flush_host_ms: now_host_ms,
            samples: 0,
            lost_before: 0,
            malformed: 0,
            trackers: BTreeMap::new(),
            last_row_host_ms: None,
            markers: Vec::new(),
            gaps: Vec::new(),
        }
    }

    /// Carries on an interrupted trial. The time since its last row, from
    /// the wall clock, is recorded as a gap, and trial time goes on from
    /// the original start.
    pub fn resume(trial: &Trial, now_host_ms: f64, now_epoch_ms: f64) -> Self {
        let elapsed_ms = (now_epoch_ms - trial.started_epoch_ms).max(trial.duration_s * 1000.0);
        let mut recorder = Self::start(now_host_ms - elapsed_ms);
        recorder.last_flush_host_ms = now_host_ms;
        recorder.next_seq = trial.chunks;
        recorder.samples = trial.samples;
        recorder.lost_before = trial.lost;
        recorder.malformed = trial.malformed;
        recorder.markers = trial.markers.clone();
        recorder.gaps = trial.gaps.clone();
        recorder.last_row_host_ms = Some(recorder.origin_host_ms + trial.duration_s * 1000.0);
        recorder
    }

    /// Trial time at `host_ms`, s.
    pub fn elapsed_s(&self, host_ms: f64) -> f64 {
        (host_ms - self.origin_host_ms) / 1000.0
    }

    /// Stores one well-formed packet that arrived at `host_ms`.
    pub fn push(&mut self, packet: &Packet, host_ms: f64) {
        if let Some(last) = self.last_row_host_ms {
            if host_ms - last > GAP_MS {
                self.gaps.push(Gap {
                    at_s: self.elapsed_s(last),
                    length_s: (host_ms - last) / 1000.0,
                });
            }
        }
        self.last_row_host_ms = Some(host_ms);
        self.trackers.entry(packet.id).or_default().push(
            packet.timestamp_ms,
            packet.status.as_ref(),
            Some(host_ms),
        );
        // 0.1 ms resolution: short rows, and the shortest float text is exact.
        let relative_ms = ((host_ms - self.origin_host_ms) * 10.0).round() / 10.0;
        let row = Row {
            host_ms: Some(relative_ms),
            packet: *packet,
        };
        self.writer
            .write_row(&row)
            .expect("writing to a String cannot fail");
        self.pending_rows += 1;
        self.samples += 1;
    }

    /// Counts lines that were not well formed (they are not stored).
    pub fn count_malformed(&mut self, lines: u64) {
        self.malformed += lines;
    }

    /// Places a marker at `host_ms`.
    pub fn mark(&mut self, kind: MarkerKind, text: &str, host_ms: f64) {
        self.markers.push(Marker {
            at_s: self.elapsed_s(host_ms),
            kind,
            text: text.trim().into(),
        });
    }

    pub fn markers(&self) -> &[Marker] {
        &self.markers
    }

    /// Rows stored or pending.
    pub fn samples(&self) -> u64 {
        self.samples
    }

    /// The next chunk, when [`CHUNK_MS`] has passed since the last one and rows wait.
    pub fn take_due_chunk(&mut self, now_host_ms: f64) -> Option<PendingChunk> {
        if now_host_ms - self.last_flush_host_ms < CHUNK_MS {
            return None;
        }
        self.take_chunk(now_host_ms)
    }

    /// Whatever rows wait, now (at `stop`).
    pub fn take_chunk(&mut self, now_host_ms: f64) -> Option<PendingChunk> {
        self.last_flush_host_ms = now_host_ms;
        if self.pending_rows == 0 {
            return None;
        }
        let text = std::mem::replace(&mut self.writer, RecordingWriter::rows_only(String::new()))
            .into_inner();
        let chunk = PendingChunk {
            seq: self.next_seq,
            rows: self.pending_rows,
            text,
        };
        self.next_seq += 1;
        self.pending_rows = 0;
        Some(chunk)
    }

    /// Copies the counts into the trial record (after a chunk is taken:
    /// `chunks` is the number taken so far).
    pub fn update(&self, trial: &mut Trial, now_epoch_ms: f64) {
        trial.updated_epoch_ms = now_epoch_ms;
        trial.duration_s = self
            .last_row_host_ms
            .map_or(trial.duration_s, |last| self.elapsed_s(last).max(0.0));
        trial.samples = self.samples - u64::from(self.pending_rows);
        trial.lost = self.lost_before + self.trackers.values().map(|t| t.stats().lost).sum::<u64>();
        trial.malformed = self.malformed;
        trial.chunks = self.next_seq;
        trial.markers = self.markers.clone();
        trial.gaps = self.gaps.clone();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::TrialStatus;
    use jointlab_protocol::recording::Recording;

    fn packet(id: u8, t: i16) -> Packet {
        Packet::from_fields(
            SensorId::parse(format!("{id}").as_bytes()).unwrap(),
            [t, 1, 2, 16384, 4, 5, 6, 7, 8, 9],
            None,
        )
    }

    fn trial() -> Trial {
        let mut t = Trial::new(
            1,
            "Active range of motion",
            TrialStatus::Recording,
            1.0e12,
            "demo",
        );
        t.id = Some(1);
        t
    }

    /// 10 ms apart per sensor, two sensors, for `seconds`, starting at host `t0`.
    fn feed(recorder: &mut TrialRecorder, t0: f64, seconds: f64, chunks: &mut Vec<PendingChunk>) {
        let n = (seconds * 100.0) as i32;
        for k in 0..n {
            let host = t0 + 10.0 * k as f64;
            recorder.push(&packet(11, (k * 10) as i16), host);
            recorder.push(&packet(12, (k * 10 + 3) as i16), host + 1.0);
            chunks.extend(recorder.take_due_chunk(host + 1.0));
        }
    }

    #[test]
    fn chunks_come_every_half_second_and_hold_every_row_once() {
        let mut r = TrialRecorder::start(1000.0);
        let mut chunks = Vec::new();
        feed(&mut r, 1000.0, 3.0, &mut chunks);
        chunks.extend(r.take_chunk(4000.0));
        assert!((6..=7).contains(&chunks.len()), "{} chunks", chunks.len());
        for (k, c) in chunks.iter().enumerate() {
            assert_eq!(c.seq as usize, k);
            assert!(c.rows <= 102, "a chunk holds at most ~0.5 s: {}", c.rows);
        }
        let text: String = chunks.iter().map(|c| c.text.as_str()).collect();
        let recording = Recording::parse(
            format!("{}\n{text}", jointlab_protocol::recording::HEADER).as_bytes(),
        )
        .unwrap();
        assert_eq!(recording.rows.len(), 600);
        assert_eq!(recording.rows[0].host_ms, Some(0.0));
        assert_eq!(recording.rows[1].host_ms, Some(1.0));
        assert_eq!(recording.rows[599].packet.timestamp_ms, 2993);
        let mut t = trial();
        r.update(&mut t, 2.0e12);
        assert_eq!((t.samples, t.chunks, t.lost), (600, chunks.len() as u32, 0));
        assert!((t.duration_s - 2.991).abs() < 1e-9, "{}", t.duration_s);
    }

    #[test]
    fn pending_rows_are_not_counted_as_stored() {
        let mut r = TrialRecorder::start(0.0);
        r.push(&packet(11, 0), 10.0);
        let mut t = trial();
        r.update(&mut t, 0.0);
        assert_eq!(t.samples, 0, "a row not yet in a chunk is not stored");
        assert!(r.take_due_chunk(100.0).is_none(), "not due yet");
        let chunk = r.take_chunk(100.0).unwrap();
        r.update(&mut t, 0.0);
        assert_eq!((chunk.rows, t.samples), (1, 1));
    }

    #[test]
    fn silence_is_a_gap_and_losses_are_counted() {
        let mut r = TrialRecorder::start(0.0);
        r.push(&packet(11, 0), 0.0);
        r.push(&packet(11, 10), 10.0);
        r.push(&packet(11, 50), 50.0); // three lost
        r.push(&packet(11, 1050), 1050.0); // a second of silence
        let mut t = trial();
        r.take_chunk(1100.0);
        r.update(&mut t, 0.0);
        assert_eq!(t.gaps.len(), 1);
        assert!((t.gaps[0].at_s - 0.05).abs() < 1e-9);
        assert!((t.gaps[0].length_s - 1.0).abs() < 1e-9);
        assert!(t.lost >= 3 + 99, "lost {}", t.lost);
    }

    #[test]
    fn markers_are_in_trial_time() {
        let mut r = TrialRecorder::start(500.0);
        r.mark(MarkerKind::Tap, "", 1500.0);
        r.mark(MarkerKind::Event, "  child laughed ", 2500.0);
        assert_eq!(r.markers()[0].at_s, 1.0);
        assert_eq!(r.markers()[1].text, "child laughed");
    }

    #[test]
    fn a_resumed_trial_continues_its_chunks_and_notes_the_gap() {
        let mut t = trial();
        t.duration_s = 10.0;
        t.samples = 2000;
        t.chunks = 20;
        t.started_epoch_ms = 1.0e12;
        // Resumed 15 s after the start, at host time 99 000 ms.
        let mut r = TrialRecorder::resume(&t, 99_000.0, 1.0e12 + 15_000.0);
        assert!((r.elapsed_s(99_000.0) - 15.0).abs() < 1e-9);
        r.push(&packet(11, 0), 99_000.0);
        let chunk = r.take_chunk(99_010.0).unwrap();
        assert_eq!(chunk.seq, 20);
        assert!(chunk.text.starts_with("15000,"), "{}", chunk.text);
        r.update(&mut t, 0.0);
        assert_eq!((t.samples, t.chunks), (2001, 21));
        assert_eq!(t.gaps.len(), 1);
        assert!((t.gaps[0].at_s - 10.0).abs() < 1e-9 && (t.gaps[0].length_s - 5.0).abs() < 1e-9);
    }
}
