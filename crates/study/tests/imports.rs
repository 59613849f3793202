//! The study crate's imports: files and bundles back into trials, in
//! pieces or whole, what they refuse and say, and what identity an
//! import carries.

mod common;

use common::{named_identity, record, simulated};
use jointlab_fusion::Method;
use jointlab_protocol::recording::{Recording, HEADER};
use jointlab_protocol::SensorId;
use jointlab_study::assemble::{self, Disclosure, Identity};
use jointlab_study::export::{bundle, processed, summary, workbook, TrialRef};
use jointlab_study::import::{import, FileImport, MAX_IMPORT_BYTES};
use jointlab_study::{process, Gap, Trial, WristSide};
use std::io::Read;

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
