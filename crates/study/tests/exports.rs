//! The study crate's exports of recorded trials: the recording, the
//! processed CSV, the summary, the workbook and the bundle, and what
//! each discloses.

mod common;

use common::{named_identity, record, simulated};
use jointlab_fusion::Method;
use jointlab_protocol::recording::{Recording, HEADER};
use jointlab_study::assemble::{self, Disclosure, Identity};
use jointlab_study::export::job::{Job, WorkbookJob};
use jointlab_study::export::{bundle, processed, summary, TrialRef};
use jointlab_study::import::import;
use jointlab_study::selection::Selection;
use jointlab_study::{process, Gap, RangeOfMotion, WristSide};
use std::io::Read;

#[test]
fn the_exported_recording_holds_exactly_the_lines_streamed() {
    let (lines, _) = simulated("free-wrist", 12.0);
    let (trial, chunks, streamed) = record(&lines);
    assert!(trial.samples > 2000, "{} samples", trial.samples);
    assert_eq!(trial.samples as usize, streamed.len());
    let meta = assemble::metadata(&trial, "CP-01", Disclosure::default(), &Identity::default());
    let csv = assemble::recording_csv(&meta, &trial, &chunks).unwrap();
    let rows: Vec<&str> = csv.lines().skip_while(|l| *l != HEADER).skip(1).collect();
    assert_eq!(rows.len(), streamed.len());
    for (row, line) in rows.iter().zip(&streamed) {
        let v1 = std::str::from_utf8(line).unwrap().trim_end();
        let fields = row.split_once(',').unwrap().1;
        assert_eq!(fields, v1, "a stored row differs from the streamed line");
    }
    // Out-of-order chunks are put back in order; a missing one is named.
    let mut shuffled = chunks.clone();
    shuffled.reverse();
    assert_eq!(
        assemble::recording_csv(&meta, &trial, &shuffled).unwrap(),
        csv
    );
    let mut holed = chunks.clone();
    holed.remove(2);
    let err = assemble::recording_csv(&meta, &trial, &holed).unwrap_err();
    assert!(err.to_string().contains("chunk 2"), "{err}");
}

#[test]
fn exports_are_de_identified_unless_asked() {
    let (lines, _) = simulated("fixed-angle-30", 8.0);
    let (mut trial, chunks, _) = record(&lines);
    trial.notes = "first line\nsecond line".into();
    let identity = named_identity();
    let plain = assemble::metadata(&trial, "CP-01", Disclosure::default(), &identity);
    let csv = assemble::recording_csv(&plain, &trial, &chunks).unwrap();
    for secret in ["Ada", "2015-04-30", "2026-12-13"] {
        assert!(
            !csv.contains(secret),
            "{secret} leaked into a de-identified export"
        );
    }
    assert!(
        !csv.contains("first line"),
        "notes are free text: only in identifying exports"
    );
    let recording = Recording::parse(csv.as_bytes()).unwrap();
    assert_eq!(recording.metadata.get("patient"), Some("CP-01"));
    let first_ms = recording.rows[0].host_ms.unwrap();
    assert!(
        (0.0..100.0).contains(&first_ms),
        "times relative to the trial's start: {first_ms}"
    );
    let named = assemble::metadata(&trial, "CP-01", Disclosure { identifying: true }, &identity);
    let csv = assemble::recording_csv(&named, &trial, &chunks).unwrap();
    assert!(
        csv.contains("# patient_name=Ada Example")
            && csv.contains("# started_at=2026-12-13T10:00:00Z")
            && csv.contains("# notes=first line second line\n")
    );
}

#[test]
fn processed_summary_workbook_and_bundle() {
    let (lines, _) = simulated("fixed-angle-60", 10.0);
    let (mut trial, chunks, _) = record(&lines);
    let recording = assemble::recording(&trial, &chunks).unwrap();
    trial.rom = process::range_of_motion(&trial, &recording);
    trial.side = Some(WristSide::Left);
    let rom = trial.rom.clone().unwrap();
    assert!(
        (rom.max_flexion_deg - 60.0).abs() < 3.0,
        "the rig holds 60 deg: {rom:?}"
    );
    let series = process::angles(&trial, &recording, Method::Best).unwrap();
    trial.notes = "first visit\nafter the cast".into();
    trial.markers = vec![
        jointlab_study::Marker {
            at_s: 2.5,
            kind: jointlab_study::MarkerKind::Repetition,
            text: String::new(),
        },
        jointlab_study::Marker {
            at_s: 6.25,
            kind: jointlab_study::MarkerKind::Event,
            text: "cup lifted, slowly".into(),
        },
    ];
    let identity = Identity::default();
    let t = TrialRef {
        trial: &trial,
        patient_code: "CP-01",
        identity: &identity,
    };

    let plain = processed::processed_csv(t, Method::Best, &series, Disclosure::default());
    assert!(
        !plain.contains("first visit"),
        "no notes unless identifying"
    );
    let text = processed::processed_csv(t, Method::Best, &series, Disclosure { identifying: true });
    let header_at = text
        .lines()
        .position(|l| l == "time_s,flexion_deg,deviation_deg")
        .unwrap();
    assert!(text
        .lines()
        .take(header_at)
        .any(|l| l.starts_with("# convention=") && l.contains("towards the palm")));
    assert!(text
        .lines()
        .take(header_at)
        .any(|l| l.starts_with("# units=") && l.contains("degrees")));
    assert_eq!(text.lines().count() - header_at - 1, series.samples.len());
    // The notes and the markers travel with the angles, one line each.
    let head: Vec<&str> = text.lines().take(header_at).collect();
    assert!(head.contains(&"# side=left"), "{head:?}");
    assert!(
        head.contains(&"# notes=first visit after the cast"),
        "{head:?}"
    );
    assert!(
        head.contains(&"# marker=2.500,repetition,repetition"),
        "{head:?}"
    );
    assert!(
        head.contains(&"# marker=6.250,event,cup lifted; slowly"),
        "{head:?}"
    );

    let csv = summary::summary_csv(&[t], Disclosure::default());
    let mut reader = csv::Reader::from_reader(csv.as_bytes());
    let headers = reader.headers().unwrap().clone();
    let row = reader.records().next().unwrap().unwrap();
    let cell = |name: &str| {
        row.get(headers.iter().position(|h| h == name).unwrap())
            .unwrap()
            .to_string()
    };
    assert_eq!(
        cell("trial_type"),
        "Active range, \"left\"",
        "quoted, not split"
    );
    assert_eq!(cell("samples"), trial.samples.to_string());
    assert_eq!(cell("range_deg"), format!("{:.2}", rom.range_deg));
    // On a left wrist, negative deviation is towards the thumb.
    let deviation = rom.deviation.unwrap();
    assert_eq!(cell("side"), "left");
    assert_eq!(
        cell("max_radial_deg"),
        format!("{:.2}", deviation.max_negative_deg)
    );
    assert_eq!(
        cell("max_ulnar_deg"),
        format!("{:.2}", deviation.max_positive_deg)
    );
    assert_eq!(
        cell("deviation_range_deg"),
        format!("{:.2}", deviation.range_deg)
    );
    assert_eq!(cell("deviation"), "measured");
    assert!(!headers.iter().any(|h| h == "started_at"));

    // The workbook as the app's file module makes it: from a job that
    // crossed to it serialised, every number back to the bit.
    let job = Job::Workbook(WorkbookJob {
        patient_code: "CP-01".into(),
        trials: vec![(trial.clone(), identity.clone())],
        angles: vec![Some(series.clone())],
        method_name: "best".into(),
        disclosure: Disclosure { identifying: true },
    });
    let crossed: Job = serde_json::from_str(&serde_json::to_string(&job).unwrap()).unwrap();
    assert_eq!(crossed, job);
    let xlsx = crossed.run().unwrap();
    let mut book = zip::ZipArchive::new(std::io::Cursor::new(xlsx)).unwrap();
    let mut sheets = String::new();
    book.by_name("xl/workbook.xml")
        .unwrap()
        .read_to_string(&mut sheets)
        .unwrap();
    assert!(
        sheets.contains("name=\"Summary\"")
            && sheets.contains("Trial 7 Active range, &quot;left&quot;"),
        "{sheets}"
    );
    assert!(
        book.by_name("xl/worksheets/sheet2.xml").unwrap().size() > 10_000,
        "the angles sheet holds the samples"
    );
    let mut strings = String::new();
    book.by_name("xl/sharedStrings.xml")
        .unwrap()
        .read_to_string(&mut strings)
        .unwrap();
    for expected in [
        "marker",
        "cup lifted, slowly",
        "notes: first visit after the cast",
    ] {
        assert!(strings.contains(expected), "{expected} in the workbook");
    }

    let entries = vec![bundle::Entry {
        path: "summary.csv".into(),
        text: csv.clone(),
    }];
    let job = Job::Bundle(entries);
    let zipped = job.run().unwrap();
    let mut archive = zip::ZipArchive::new(std::io::Cursor::new(zipped)).unwrap();
    let mut back = String::new();
    archive
        .by_name("summary.csv")
        .unwrap()
        .read_to_string(&mut back)
        .unwrap();
    assert_eq!(back, csv);
    assert!(archive.by_name("README.txt").is_ok());
}

#[test]
fn every_gap_reaches_the_exported_metadata() {
    let (lines, _) = simulated("fixed-angle-30", 4.0);
    let (mut trial, chunks, _) = record(&lines);
    trial.gaps = vec![
        Gap {
            at_s: 1.25,
            length_s: 0.75,
        },
        Gap {
            at_s: 3.0,
            length_s: 12.5,
        },
    ];
    let meta = assemble::metadata(&trial, "CP-01", Disclosure::default(), &Identity::default());
    let csv = assemble::recording_csv(&meta, &trial, &chunks).unwrap();
    let recording = Recording::parse(csv.as_bytes()).unwrap();
    assert_eq!(
        recording.metadata.get("gaps"),
        Some("1.250s+0.750s;3.000s+12.500s")
    );
}

#[test]
fn a_selection_is_what_counts_and_travels_with_the_trial() {
    let (lines, _) = simulated("pan-tilt-250ms", 20.0);
    let (mut trial, chunks, _) = record(&lines);
    let recording = assemble::recording(&trial, &chunks).unwrap();
    let whole = process::angles(&trial, &recording, Method::Best).unwrap();
    let whole_rom = process::range_of_motion(&trial, &recording).unwrap();
    // The first 6 s: the rig's first tilts, not all of them.
    let part = Selection::new(0.0, 6.0).unwrap();
    trial.set_selection(Some(part));
    let recording = assemble::recording(&trial, &chunks).unwrap();
    let rom = process::range_of_motion(&trial, &recording).unwrap();
    // The angles are computed over the whole trial, then cut.
    assert_eq!(
        Some(rom.clone()),
        RangeOfMotion::of(&part.apply(&whole), Method::Best.name())
    );
    assert_ne!(rom, whole_rom, "the part must differ from the whole");
    let counted = process::counted_angles(&trial, &recording, Method::Best).unwrap();
    assert!(counted.samples.iter().all(|s| s.time_s <= 6.0));
    assert!(counted.samples.len() < whole.samples.len());
    // The processed file holds the part's rows and says so.
    trial.rom = Some(rom.clone());
    let identity = Identity::default();
    let t = TrialRef {
        trial: &trial,
        patient_code: "CP-01",
        identity: &identity,
    };
    let csv = processed::processed_csv(t, Method::Best, &counted, Disclosure::default());
    assert!(
        csv.contains("# selection_s=0.000;6.000\n"),
        "{}",
        &csv[..600]
    );
    let rows = csv.lines().filter(|l| !l.starts_with('#')).count() - 1;
    assert_eq!(rows, counted.samples.len());
    // A de-identified raw export carries the selection, and it imports
    // back to the same range of motion.
    let meta = assemble::metadata(&trial, "CP-01", Disclosure::default(), &identity);
    let raw = assemble::recording_csv(&meta, &trial, &chunks).unwrap();
    assert!(raw.contains("# selection_s=0.000;6.000\n"));
    let imported = import("x.csv", raw.as_bytes(), 2, "Imported", 1.8e12).unwrap();
    assert_eq!(imported.trial.selection(), Some(part));
    assert_eq!(imported.trial.rom, Some(rom));
    // A selection that is none is refused at import, with the key.
    let broken = raw.replace("# selection_s=0.000;6.000", "# selection_s=6;2");
    let err = import("x.csv", broken.as_bytes(), 2, "Imported", 1.8e12).unwrap_err();
    assert!(err.message.contains("selection_s"), "{err:?}");
}
