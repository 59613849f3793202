//! A trial's life on simulated data: recorded live in chunks, assembled,
//! exported every way, and imported back, with nothing lost or altered.

use jointlab_fusion::Method;
use jointlab_protocol::recording::{Recording, HEADER};
use jointlab_protocol::{Decoded, LineDecoder, SensorId};
use jointlab_sim::{Scenario, Simulator};
use jointlab_study::assemble::{self, Disclosure, Identity};
use jointlab_study::export::job::{Job, WorkbookJob};
use jointlab_study::export::{bundle, processed, summary, workbook, TrialRef};
use jointlab_study::import::{import, FileImport, MAX_IMPORT_BYTES};
use jointlab_study::recorder::TrialRecorder;
use jointlab_study::selection::Selection;
use jointlab_study::{process, Chunk, Gap, RangeOfMotion, Trial, TrialStatus, WristSide};
use std::io::Read;

fn simulated(name: &str, seconds: f64) -> (Vec<jointlab_sim::simulator::HostLine>, Recording) {
    let scenario = Scenario::by_name(name).unwrap();
    let mut sim = Simulator::new(scenario, 3);
    let mut lines = Vec::new();
    sim.run_until(seconds, |l| lines.push(l));
    let recording = Simulator::new(scenario, 3).run_to(seconds).recording;
    (lines, recording)
}

fn new_trial() -> Trial {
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
fn record(lines: &[jointlab_sim::simulator::HostLine]) -> (Trial, Vec<Chunk>, Vec<Vec<u8>>) {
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

/// A patient's name, birth date and trial start, as an identifying export carries them.
fn named_identity() -> Identity {
    Identity {
        name: Some("Ada Example".into()),
        birth_date: Some("2015-04-30".into()),
        started_at: Some("2026-12-13T10:00:00Z".into()),
    }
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
fn an_export_imports_back_to_the_same_rows() {
    let (lines, _) = simulated("pan-tilt-250ms", 10.0);
    let (mut trial, chunks, _) = record(&lines);
    trial.side = Some(WristSide::Right);
    let meta = assemble::metadata(&trial, "CP-01", Disclosure::default(), &Identity::default());
    let csv = assemble::recording_csv(&meta, &trial, &chunks).unwrap();
    let imported = import("CP-01_trial-7.csv", csv.as_bytes(), 2, "Imported", 1.8e12).unwrap();
    assert!(imported.warnings.is_empty());
    assert_eq!(imported.trial.samples, trial.samples);
    assert_eq!(
        imported.trial.trial_type, trial.trial_type,
        "the file's trial_type wins"
    );
    assert_eq!(imported.trial.hand, SensorId::from_number(11));
    assert_eq!(
        imported.trial.side,
        Some(WristSide::Right),
        "side= read back"
    );
    assert!(
        !imported.trial.metadata.iter().any(|(k, _)| k == "side"),
        "the side is the trial's own field"
    );
    assert!(imported.trial.rom.is_some());
    // A side that is neither wrist is refused, with the key and the value.
    let broken = csv.replace("# side=right", "# side=upper");
    let err = import("x.csv", broken.as_bytes(), 2, "Imported", 1.8e12).unwrap_err();
    assert!(
        err.message.contains("side=\"upper\"") && err.message.contains("left or right"),
        "{err:?}"
    );
    let again = assemble::recording(&imported.trial, &imported.chunks).unwrap();
    let original = Recording::parse(csv.as_bytes()).unwrap();
    // The same packets, their host times from the first row's.
    let origin = original.rows[0].host_ms.unwrap();
    assert_eq!(again.rows.len(), original.rows.len());
    for (a, o) in again.rows.iter().zip(&original.rows) {
        assert_eq!(a.packet, o.packet);
        let (a, o) = (a.host_ms.unwrap(), o.host_ms.unwrap() - origin);
        assert!((a - o).abs() <= 5e-4, "{a} against {o}");
    }
}

#[test]
fn identity_does_not_survive_an_export_and_import_into_a_de_identified_export() {
    let (lines, _) = simulated("pan-tilt-250ms", 6.0);
    let (mut trial, chunks, _) = record(&lines);
    trial.notes = "seen with her mother Grace".into();
    let identity = named_identity();
    // Exported with identity, then a site's own key and a wall-clock origin
    // for host times added by another tool.
    let named = assemble::metadata(&trial, "CP-01", Disclosure { identifying: true }, &identity);
    let csv = assemble::recording_csv(&named, &trial, &chunks).unwrap();
    let csv = format!("# clinic=St Example's\n{csv}");
    let recording = Recording::parse(csv.as_bytes()).unwrap();
    let epoch_origin_ms = 1.797e12;
    let mut shifted = String::new();
    for line in csv.lines() {
        match line.split_once(',') {
            Some((host, rest)) if host.parse::<f64>().is_ok() => {
                let host = host.parse::<f64>().unwrap() + epoch_origin_ms;
                shifted.push_str(&format!("{host},{rest}\n"));
            }
            _ => shifted.push_str(&format!("{line}\n")),
        }
    }
    assert_eq!(
        Recording::parse(shifted.as_bytes()).unwrap().rows.len(),
        recording.rows.len()
    );

    let imported = import("CP-01.csv", shifted.as_bytes(), 3, "Imported", 1.8e12).unwrap();
    let mut trial = imported.trial;
    trial.id = Some(9);
    let again = assemble::recording(&trial, &imported.chunks).unwrap();
    trial.rom = process::range_of_motion(&trial, &again);
    let series = process::angles(&trial, &again, Method::Best).unwrap();
    let nobody = Identity::default();
    let t = TrialRef {
        trial: &trial,
        patient_code: "CP-01",
        identity: &nobody,
    };
    let plain = Disclosure::default();
    let meta = assemble::metadata(&trial, "CP-01", plain, &nobody);
    let raw = assemble::recording_csv(&meta, &trial, &imported.chunks).unwrap();
    let angles = processed::processed_csv(t, Method::Best, &series, plain);
    let table = summary::summary_csv(&[t], plain);
    let book = workbook::workbook(&[t], &[Some(&series)], "best", plain).unwrap();
    let entries = vec![
        bundle::Entry {
            path: "recordings/CP-01.csv".into(),
            text: raw.clone(),
        },
        bundle::Entry {
            path: "processed/CP-01.csv".into(),
            text: angles,
        },
        bundle::Entry {
            path: "summary.csv".into(),
            text: table,
        },
    ];
    let zipped = bundle::bundle(&entries).unwrap();
    // Every file of the bundle, and every part of the workbook.
    let mut parts = Vec::new();
    for (outer, zipped) in [("bundle", zipped), ("CP-01.xlsx", book)] {
        let mut archive = zip::ZipArchive::new(std::io::Cursor::new(zipped)).unwrap();
        for i in 0..archive.len() {
            let mut part = archive.by_index(i).unwrap();
            let name = part.name().map(|n| n.to_string()).unwrap_or_default();
            let mut bytes = Vec::new();
            part.read_to_end(&mut bytes).unwrap();
            parts.push((format!("{outer}/{name}"), bytes));
        }
    }
    assert!(parts.len() > 8, "{} parts", parts.len());
    let secrets = [
        "Ada",
        "2015-04-30",
        "2026-12-13",
        "Grace",
        "St Example",
        "clinic",
        "patient_name",
        "birth_date",
        "started_at",
        "179700",
    ];
    for (name, bytes) in &parts {
        let text = String::from_utf8_lossy(bytes);
        for secret in secrets {
            assert!(
                !text.contains(secret),
                "{secret} in {name} of a de-identified export"
            );
        }
    }
    let back = Recording::parse(raw.as_bytes()).unwrap();
    assert_eq!(
        back.rows[0].host_ms,
        Some(0.0),
        "times from the trial's start"
    );
    assert_eq!(back.metadata.get("hand"), Some("11"));
}

#[test]
fn bare_thesis_files_import_and_bad_files_name_the_line() {
    let (_, recording) = simulated("fixed-angle-30", 6.0);
    let mut bare = String::new();
    for row in &recording.rows {
        let mut line = String::new();
        jointlab_protocol::format_v1(&row.packet, &mut line).unwrap();
        bare.push_str(&line);
        bare.push_str("\r\n");
    }
    let imported = import(
        "thesis.txt",
        bare.as_bytes(),
        1,
        "Passive range of motion",
        0.0,
    )
    .unwrap();
    assert_eq!(imported.trial.samples as usize, recording.rows.len());
    assert_eq!(imported.trial.trial_type, "Passive range of motion");
    assert!(
        imported.trial.duration_s > 5.0,
        "duration from the sensors' clocks: {}",
        imported.trial.duration_s
    );

    // A few bad rows are warned about; many are an error naming the first.
    let mut text: Vec<String> = bare.lines().map(String::from).collect();
    text[10] = "11,12,oops".into();
    let imported = import("a.csv", text.join("\n").as_bytes(), 1, "x", 0.0).unwrap();
    assert!(
        imported.warnings[0].contains("line 11"),
        "{:?}",
        imported.warnings
    );
    for k in (20..text.len()).step_by(5) {
        text[k] = "garbage".into();
    }
    let err = import("a.csv", text.join("\n").as_bytes(), 1, "x", 0.0).unwrap_err();
    assert_eq!((err.file.as_str(), err.line), ("a.csv", Some(11)));
    let err = import("b.csv", format!("{HEADER}\n").as_bytes(), 1, "x", 0.0).unwrap_err();
    assert!(err.to_string().starts_with("b.csv: no data rows"), "{err}");
    let err = import("c.csv", b"# acc_lsb_per_g=fast\n", 1, "x", 0.0).unwrap_err();
    assert!(err.to_string().starts_with("c.csv, line 1:"), "{err}");
    // Calibrations are checked as processing will read them, by key.
    let row = "1,11,1,2,3,4,5,6,7,8,9,10\n";
    for (meta, key) in [
        ("# calibration_11=1;2;3\n", "calibration_11"),
        ("# zero_offset_deg=NaN\n", "zero_offset_deg"),
        ("# table_offset_deg=1e308\n", "table_offset_deg"),
    ] {
        let err = import(
            "e.csv",
            format!("{meta}{HEADER}\n{row}").as_bytes(),
            1,
            "x",
            0.0,
        )
        .unwrap_err();
        assert!(err.to_string().contains(key), "{err}");
        assert!(err.to_string().starts_with("e.csv"), "{err}");
    }
    let good = "# zero_offset_deg=2.5\n# calibration_11=0.01;0;0;1;1;1;0.5;0;0\n";
    assert!(import(
        "f.csv",
        format!("{good}{HEADER}\n{row}").as_bytes(),
        1,
        "x",
        0.0
    )
    .is_ok());
    let err = import("d.bin", &[0xff, 0xfe, 0x00], 1, "x", 0.0).unwrap_err();
    assert!(err.to_string().contains("not a text file"), "{err}");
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

/// A file read in slices, as the browser reads it, imports as read whole;
/// one over the app's cap is refused by its size before a byte is read.
#[test]
fn a_file_imported_in_pieces_is_the_file_imported_whole_and_size_is_capped() {
    let (_, recording) = simulated("fixed-angle-30", 6.0);
    let text = recording.to_csv();
    let whole = import("t.csv", text.as_bytes(), 1, "x", 5.0).unwrap();
    for size in [1, 1000, text.len()] {
        let mut file = FileImport::start("t.csv", text.len() as u64).unwrap();
        for piece in text.as_bytes().chunks(size) {
            file.feed(piece).unwrap();
        }
        assert_eq!(
            file.finish(1, "x", 5.0).unwrap(),
            whole,
            "pieces of {size} bytes"
        );
    }
    let err = FileImport::start("big.csv", MAX_IMPORT_BYTES + 1)
        .err()
        .unwrap();
    assert!(
        err.to_string().starts_with("big.csv: the file is 268 MB"),
        "{err}"
    );
    assert!(err.message.contains("command line"), "{err}");
    let mut binary = FileImport::start("b.bin", 4).unwrap();
    assert!(binary
        .feed(&[0xff, 0xfe, b'\n', 0])
        .unwrap_err()
        .message
        .contains("not a text file"));
}

#[test]
fn a_bundle_imports_back_with_its_patients_markers_and_gaps_and_bad_zips_are_named() {
    use jointlab_study::import::{import_bundle, import_gzip};
    use jointlab_study::{Marker, MarkerKind};
    let (lines, _) = simulated("pan-tilt-250ms", 10.0);
    let (mut trial, chunks, _) = record(&lines);
    trial.side = Some(WristSide::Left);
    trial.gaps = vec![Gap {
        at_s: 2.5,
        length_s: 0.75,
    }];
    trial.markers = vec![
        Marker {
            at_s: 1.25,
            kind: MarkerKind::Tap,
            text: String::new(),
        },
        Marker {
            at_s: 4.0,
            kind: MarkerKind::Event,
            text: "cup, lifted".into(),
        },
    ];
    let meta = assemble::metadata(
        &trial,
        "SITE-B-07",
        Disclosure::default(),
        &Identity::default(),
    );
    let csv = assemble::recording_csv(&meta, &trial, &chunks).unwrap();
    let recording = Recording::parse(csv.as_bytes()).unwrap();
    let series = process::angles(&trial, &recording, Method::Best).unwrap();
    let refs = TrialRef {
        trial: &trial,
        patient_code: "SITE-B-07",
        identity: &Identity::default(),
    };
    let angles = processed::processed_csv(refs, Method::Best, &series, Disclosure::default());
    let zip = bundle::bundle(&[
        bundle::Entry {
            path: "recordings/SITE-B-07_trial-7.csv".into(),
            text: csv.clone(),
        },
        bundle::Entry {
            path: "processed/SITE-B-07_trial-7_angles.csv".into(),
            text: angles,
        },
    ])
    .unwrap();
    let trials = import_bundle("site-b.zip", &zip, 1.8e12).unwrap();
    assert_eq!(trials.len(), 1);
    let t = &trials[0].trial;
    assert_eq!(trials[0].patient_code.as_deref(), Some("SITE-B-07"));
    assert_eq!(
        t.source,
        "bundle site-b.zip: recordings/SITE-B-07_trial-7.csv"
    );
    assert_eq!(
        (t.samples, t.side, &t.gaps),
        (trial.samples, trial.side, &trial.gaps)
    );
    let mut expected = trial.markers.clone();
    expected[1].text = "cup; lifted".into(); // the angles file's commas are semicolons
    assert_eq!(t.markers, expected);
    assert!(!t
        .metadata
        .iter()
        .any(|(k, _)| k == "patient" || k == "gaps"));
    let rom = |t: &Trial| {
        t.rom
            .as_ref()
            .map(|r| (r.max_flexion_deg, r.max_extension_deg))
    };
    let original_rom = process::range_of_motion(&trial, &recording);
    assert_eq!(
        rom(t),
        original_rom
            .as_ref()
            .map(|r| (r.max_flexion_deg, r.max_extension_deg))
    );

    // A .csv.gz is the .csv.
    let mut gz = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::default());
    std::io::Write::write_all(&mut gz, csv.as_bytes()).unwrap();
    let gz = gz.finish().unwrap();
    let from_gz = import_gzip("t.csv.gz", &gz, 2, "Imported", 1.8e12).unwrap();
    let plain = import("t.csv", csv.as_bytes(), 2, "Imported", 1.8e12).unwrap();
    assert_eq!(from_gz.chunks, plain.chunks);
    let cut = import_gzip("t.csv.gz", &gz[..gz.len() / 2], 2, "Imported", 1.8e12).unwrap_err();
    assert!(cut.message.contains("damaged or cut short"), "{cut}");

    // Bad zips: one sentence each.
    let cut = import_bundle("cut.zip", &zip[..zip.len() - 30], 1.8e12).unwrap_err();
    assert_eq!(
        cut.to_string(),
        "cut.zip: this is not a zip, or the zip is damaged or cut short: nothing was imported"
    );
    let other = bundle::bundle(&[bundle::Entry {
        path: "photos/a.txt".into(),
        text: "not a recording".into(),
    }])
    .unwrap();
    let e = import_bundle("photos.zip", &other, 1.8e12).unwrap_err();
    assert!(e.message.contains("holds no recordings"), "{e}");
    let anonymous = bundle::bundle(&[bundle::Entry {
        path: "recordings/x.csv".into(),
        text: csv.replace("# patient=SITE-B-07\n", ""),
    }])
    .unwrap();
    let e = import_bundle("anon.zip", &anonymous, 1.8e12).unwrap_err();
    assert!(
        e.to_string()
            .starts_with("anon.zip: recordings/x.csv: it has no patient= line"),
        "{e}"
    );
}

#[test]
fn an_import_refused_for_its_rows_names_the_main_problem_with_a_count_per_reason() {
    let mut text = format!("{HEADER}\n1,11,1,2,3,4,5,6,7,8,9,x\n");
    for k in 0..30 {
        text += &format!("{k},11,{k},2,3,4,5,6,7,8,9\n");
    }
    text += "99,11,1,2,3,4,5,6,7,8,9,10\n";
    let e = import("mostly.csv", text.as_bytes(), 1, "x", 0.0).unwrap_err();
    assert_eq!(e.line, Some(3), "the main problem's first line, not line 2");
    assert_eq!(
        e.message,
        "wrong number of fields; 31 of 32 data rows are not well formed (30 wrong number of fields, 1 a field is not a whole number), so this is not read as a recording"
    );
}
