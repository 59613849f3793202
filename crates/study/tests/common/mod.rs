//! What the study crate's integration tests share: simulated sessions
//! recorded as the app records them, and a named identity.

#![allow(dead_code)] // each test file uses its own part

use jointlab_protocol::recording::Recording;
use jointlab_protocol::{Decoded, LineDecoder, SensorId};
use jointlab_sim::{Scenario, Simulator};
use jointlab_study::assemble::Identity;
use jointlab_study::recorder::TrialRecorder;
use jointlab_study::{Chunk, Trial, TrialStatus};

pub fn simulated(name: &str, seconds: f64) -> (Vec<jointlab_sim::simulator::HostLine>, Recording) {
    let scenario = Scenario::by_name(name).unwrap();
    let mut sim = Simulator::new(scenario, 3);
    let mut lines = Vec::new();
    sim.run_until(seconds, |l| lines.push(l));
    let recording = Simulator::new(scenario, 3).run_to(seconds).recording;
    (lines, recording)
}

pub fn new_trial() -> Trial {
    let mut t = Trial::new(
        1,
        "Active range, \"left\"",
        TrialStatus::Recording,
        1.7e12,
        "demo",
    );
    t.id = Some(7);
    t.hand = SensorId::from_number(11);
    t.forearm = SensorId::from_number(12);
    t
}

/// Records `lines` the way the app does: decode, push, flush when due.
pub fn record(lines: &[jointlab_sim::simulator::HostLine]) -> (Trial, Vec<Chunk>, Vec<Vec<u8>>) {
    let mut trial = new_trial();
    let mut recorder = TrialRecorder::start(lines[0].host_ms);
    let mut decoder = LineDecoder::new();
    let mut chunks = Vec::new();
    let mut streamed = Vec::new();
    for line in lines {
        decoder.feed(&line.bytes, |d| {
            if let Decoded::Packet(p) = d {
                recorder.push(&p, line.host_ms);
                streamed.push(line.bytes.clone());
            }
        });
        if let Some(c) = recorder.take_due_chunk(line.host_ms) {
            chunks.push(Chunk {
                trial_id: 7,
                seq: c.seq,
                rows: c.rows,
                text: c.text,
            });
        }
    }
    let end = lines.last().unwrap().host_ms + 1.0;
    if let Some(c) = recorder.take_chunk(end) {
        chunks.push(Chunk {
            trial_id: 7,
            seq: c.seq,
            rows: c.rows,
            text: c.text,
        });
    }
    recorder.update(&mut trial, 1.7e12 + 20_000.0);
    trial.status = TrialStatus::Complete;
    (trial, chunks, streamed)
}

/// A patient's name, birth date and trial start, as an identifying export carries them.
pub fn named_identity() -> Identity {
    Identity {
        name: Some("Ada Example".into()),
        birth_date: Some("2015-04-30".into()),
        started_at: Some("2026-12-13T10:00:00Z".into()),
    }
}
