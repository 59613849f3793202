//! The IndexedDB store against real IndexedDB in headless Chromium
//! (`cargo test --target wasm32-unknown-unknown --test store`).
#![cfg(target_arch = "wasm32")]

use jointlab::store::{Store, StoreError, SCHEMA_VERSION};
use jointlab_protocol::SensorId;
use jointlab_study::{
    CalibrationKind, CalibrationRecord, Chunk, Patient, Trial, TrialStatus, UnitRecord,
};
use wasm_bindgen_test::*;

wasm_bindgen_test_configure!(run_in_browser);

fn trial(patient_id: u32) -> Trial {
    let mut t = Trial::new(
        patient_id,
        "Shaking task",
        TrialStatus::Recording,
        1.7e12,
        "demo",
    );
    t.hand = SensorId::from_number(11);
    t.forearm = SensorId::from_number(12);
    t
}

fn chunk(trial_id: u32, seq: u32) -> Chunk {
    Chunk {
        trial_id,
        seq,
        rows: 1,
        text: format!("{seq}.5,11,{seq},1,2,3,4,5,6,7,8,9\n"),
    }
}

/// A database of its own per test, deleted first.
async fn fresh(name: &str, version: u32) -> Store {
    Store::delete_database(name).await.unwrap();
    Store::open_at(name, version).await.unwrap()
}

#[wasm_bindgen_test]
async fn patients_trials_and_chunks_round_trip() {
    let store = fresh("t-round-trip", SCHEMA_VERSION).await;
    let mut p = Patient::with_code("CP-01");
    p.name = Some("Ada".into());
    let id = store.save_patient(&p).await.unwrap();
    let err = store
        .save_patient(&Patient::with_code("cp-01"))
        .await
        .unwrap_err();
    assert!(
        matches!(&err, StoreError::Refused(m) if m.contains("already exists")),
        "{err}"
    );
    assert_eq!(store.patients().await.unwrap().len(), 1);

    let mut t = trial(id);
    let trial_id = store.add_trial(&t).await.unwrap();
    t.id = Some(trial_id);
    for seq in 0..3 {
        t.chunks = seq + 1;
        t.samples = u64::from(seq) + 1;
        store.append_chunk(&t, &chunk(trial_id, seq)).await.unwrap();
    }
    let back = store.trial(trial_id).await.unwrap().unwrap();
    assert_eq!((back.chunks, back.samples), (3, 3));
    let chunks = store.chunks(trial_id).await.unwrap();
    assert_eq!(
        chunks.iter().map(|c| c.seq).collect::<Vec<_>>(),
        vec![0, 1, 2]
    );
    // A second trial's chunks stay apart.
    let other = store.add_trial(&trial(id)).await.unwrap();
    let mut second = trial(id);
    assert!(
        store.append_chunk(&second, &chunk(other, 0)).await.is_err(),
        "a trial without id"
    );
    second.id = Some(other);
    store.append_chunk(&second, &chunk(other, 0)).await.unwrap();
    assert_eq!(store.chunks(trial_id).await.unwrap().len(), 3);
    assert_eq!(store.trials_of(id).await.unwrap().len(), 2);

    // Nothing of a trial being recorded can be deleted: not the trial, not its patient.
    let refused = store.delete_trial(trial_id).await.unwrap_err();
    assert!(refused.to_string().contains("being recorded"), "{refused}");
    assert!(store.delete_patient(id).await.is_err());
    assert_eq!(store.chunks(trial_id).await.unwrap().len(), 3, "all kept");
    for t in [trial_id, other] {
        let mut done = store.trial(t).await.unwrap().unwrap();
        done.status = TrialStatus::Complete;
        store.save_trial(&done).await.unwrap();
    }
    store.delete_trial(trial_id).await.unwrap();
    assert!(store.trial(trial_id).await.unwrap().is_none());
    assert!(store.chunks(trial_id).await.unwrap().is_empty());
    assert_eq!(store.chunks(other).await.unwrap().len(), 1);
    store.delete_patient(id).await.unwrap();
    assert!(store.patients().await.unwrap().is_empty());
    assert!(store.all_trials().await.unwrap().is_empty());
    assert!(store.chunks(other).await.unwrap().is_empty());
}

#[wasm_bindgen_test]
async fn an_import_stores_the_trial_and_every_chunk() {
    let store = fresh("t-import", SCHEMA_VERSION).await;
    let chunks: Vec<Chunk> = (0..5).map(|s| chunk(0, s)).collect();
    let mut t = trial(1);
    t.status = TrialStatus::Imported;
    t.chunks = 5;
    let id = store.import_trial(&t, &chunks).await.unwrap();
    let back = store.trial(id).await.unwrap().unwrap();
    assert_eq!(back.id, Some(id));
    let stored = store.chunks(id).await.unwrap();
    assert_eq!(stored.len(), 5);
    assert!(stored.iter().all(|c| c.trial_id == id));
}

#[wasm_bindgen_test]
async fn older_schemas_are_migrated_not_wiped() {
    let v1 = fresh("t-migrate", 1).await;
    // A schema-1 patient has no study.
    let id = v1
        .save_patient(&Patient::with_code("CP-OLD"))
        .await
        .unwrap();
    let mut t = trial(id);
    let trial_id = v1.add_trial(&t).await.unwrap();
    t.id = Some(trial_id);
    t.chunks = 1;
    v1.append_chunk(&t, &chunk(trial_id, 0)).await.unwrap();
    v1.close();

    let v2 = Store::open_at("t-migrate", SCHEMA_VERSION).await.unwrap();
    let studies = v2.studies().await.unwrap();
    assert_eq!(studies.len(), 1, "the default study is created");
    assert!(studies[0].trial_types.len() >= 10);
    let patients = v2.patients().await.unwrap();
    assert_eq!(patients.len(), 1);
    assert_eq!(patients[0].code, "CP-OLD");
    assert_eq!(patients[0].study_id, studies[0].id, "old patients join it");
    assert_eq!(v2.chunks(trial_id).await.unwrap(), vec![chunk(trial_id, 0)]);
    // Schema 3 added calibrations.
    assert!(v2.calibrations().await.unwrap().is_empty());
    let record = CalibrationRecord {
        key: "table:11-12".into(),
        kind: CalibrationKind::Table,
        sensor: SensorId::from_number(11).unwrap(),
        forearm: SensorId::from_number(12),
        offset_deg: Some(-1.25),
        sensor_calibration: None,
        measured_epoch_ms: 1.0,
    };
    v2.save_calibration(&record).await.unwrap();
    v2.save_calibration(&CalibrationRecord {
        offset_deg: Some(0.5),
        ..record.clone()
    })
    .await
    .unwrap();
    assert_eq!(
        v2.calibrations().await.unwrap()[0].offset_deg,
        Some(0.5),
        "one per key, the latest"
    );
    // Schema 4 added each sensor's unit history.
    assert!(v2.units().await.unwrap().is_empty());
    let mut unit = UnitRecord {
        sensor: SensorId::from_number(11).unwrap(),
        evidence: Default::default(),
        updated_epoch_ms: 1.0,
    };
    v2.save_unit(&unit).await.unwrap();
    unit.updated_epoch_ms = 2.0;
    v2.save_unit(&unit).await.unwrap();
    assert_eq!(
        v2.units().await.unwrap(),
        vec![unit],
        "one per sensor, the latest"
    );
    v2.close();
    // Opening again changes nothing (the record step is idempotent).
    let again = Store::open_at("t-migrate", SCHEMA_VERSION).await.unwrap();
    assert_eq!(again.studies().await.unwrap().len(), 1);
}
