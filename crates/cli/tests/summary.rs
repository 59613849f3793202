//! `jointlab summary DIR`, run as the real binary on a folder of simulated
//! recordings (known repetitions) and one file that is not a recording.

mod common;

use common::jointlab;

#[test]
fn one_row_per_recording_with_repetitions_and_errors() {
    let dir = common::temp_dir("summary");
    let sub = dir.join("session-2");
    std::fs::create_dir_all(&sub).unwrap();
    for (folder, seed) in [(&dir, "1"), (&sub, "2")] {
        let out = jointlab(&[
            "simulate",
            "--scenario",
            "butterfly-slow",
            "--seed",
            seed,
            "-o",
            folder.to_str().unwrap(),
        ]);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
    std::fs::write(dir.join("notes.csv"), "patient,comment\nCP-01,tired\n").unwrap();
    let csv_path = dir.join("summary.out");
    let out = jointlab(&[
        "summary",
        dir.to_str().unwrap(),
        "-o",
        csv_path.to_str().unwrap(),
        "--jobs",
        "2",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("trials/s"), "{stderr}");
    assert!(
        stderr.contains("; 1 could not be read (see the error column)"),
        "only notes.csv fails: {stderr}"
    );
    let text = std::fs::read_to_string(&csv_path).unwrap();
    let mut reader = csv::Reader::from_reader(text.as_bytes());
    let headers = reader.headers().unwrap().clone();
    let col = |name: &str| headers.iter().position(|h| h == name).unwrap();
    let rows: Vec<csv::StringRecord> = reader.records().map(Result::unwrap).collect();
    let files: Vec<&str> = rows.iter().map(|r| &r[col("file")]).collect();
    assert_eq!(
        files,
        [
            "butterfly-slow.rec.csv",
            "notes.csv",
            "session-2/butterfly-slow.rec.csv"
        ],
        "truth files skipped, sorted"
    );
    for r in [&rows[0], &rows[2]] {
        assert_eq!(&r[col("repetitions")], "8", "the rig sweeps eight times");
        let range: f64 = r[col("range_deg")].parse().unwrap();
        assert!((range - 240.0).abs() < 5.0, "range {range}");
        assert_eq!(&r[col("method")], "best");
        assert!(r[col("error")].is_empty());
    }
    assert!(
        rows[1][col("error")].contains("notes.csv: no well-formed data row in the file: mostly wrong number of fields, first at line 1"),
        "{:?}",
        &rows[1]
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `summary --history`: each recording corrected by what the folder's
/// other recordings show of the same sensors.
#[test]
fn with_the_folder_as_the_sensors_history_the_rigs_read_closer_to_their_truth() {
    let dir = common::temp_dir("summary-history");
    for scenario in [
        "butterfly-slow",
        "steppers-synchronized",
        "precise",
        "fixed-angle-60",
        "pan-tilt-250ms",
    ] {
        common::simulate(scenario, &dir);
    }
    let summary = |extra: &[&str]| {
        let mut args = vec!["summary", dir.to_str().unwrap()];
        args.extend_from_slice(extra);
        let text = common::jointlab_ok(&args);
        let mut reader = csv::Reader::from_reader(text.as_bytes());
        let headers = reader.headers().unwrap().clone();
        let col = |name: &str| headers.iter().position(|h| h == name).unwrap();
        let (file, max, range) = (col("file"), col("max_flexion_deg"), col("range_deg"));
        reader
            .records()
            .map(Result::unwrap)
            .map(|r| {
                (
                    r[file].to_owned(),
                    (
                        r[max].parse::<f64>().unwrap(),
                        r[range].parse::<f64>().unwrap(),
                    ),
                )
            })
            .collect::<std::collections::HashMap<_, _>>()
    };
    let (cold, warm) = (summary(&[]), summary(&["--history"]));
    // The butterfly's steps reach 240 deg of relative angle; a gyroscope
    // scale error reads them short (1 % by 2.4 deg). The trial's own fit
    // finds the scale too (239.79 deg), so the history need only keep it.
    let max =
        |rows: &std::collections::HashMap<String, (f64, f64)>| rows["butterfly-slow.rec.csv"].0;
    assert!(
        (max(&warm) - 240.0).abs() < 0.3,
        "{} (alone {})",
        max(&warm),
        max(&cold)
    );
    // The wrist locked at 60 deg holds its angle while the arm waves: the
    // range read is the error, its accelerometers' above all, which one
    // trial's poses show only in part (1.06 deg alone, 0.51 with the
    // history, seed 1).
    let range =
        |rows: &std::collections::HashMap<String, (f64, f64)>| rows["fixed-angle-60.rec.csv"].1;
    assert!(
        range(&warm) < 0.7 * range(&cold),
        "{} against {}",
        range(&warm),
        range(&cold)
    );
}

/// Folders with links back up the tree, a second link to the same file,
/// and a folder nobody may list: every recording once, the rest said, and
/// the summary finishes.
#[cfg(unix)]
#[test]
fn link_loops_duplicate_links_and_unlistable_folders_do_not_stop_the_summary() {
    use std::os::unix::fs::{symlink, PermissionsExt};
    let dir = common::temp_dir("summary-links");
    let recording = common::simulate("fixed-angle-30", &dir);
    symlink(&dir, dir.join("loop-a")).unwrap();
    symlink(&dir, dir.join("loop-b")).unwrap();
    symlink(&recording, dir.join("again.rec.csv")).unwrap();
    let locked = dir.join("locked");
    std::fs::create_dir_all(&locked).unwrap();
    std::fs::copy(&recording, locked.join("hidden.rec.csv")).unwrap();
    std::fs::set_permissions(&locked, std::fs::Permissions::from_mode(0o000)).unwrap();
    // Root may list anything: then the folder is simply listed.
    let root = std::fs::read_dir(&locked).is_ok();
    let out = jointlab(&["summary", dir.to_str().unwrap()]);
    std::fs::set_permissions(&locked, std::fs::Permissions::from_mode(0o755)).unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    let rows = String::from_utf8_lossy(&out.stdout).lines().count() - 1;
    assert_eq!(rows, if root { 2 } else { 1 }, "each file once: {stderr}");
    assert!(
        stderr.contains("a link back to a folder above it"),
        "{stderr}"
    );
    if !root {
        assert!(stderr.contains("locked: skipped"), "{stderr}");
    }
}

/// An output that is one of the recordings, directly or through a link, is
/// refused before anything is written; so is an absurd number of threads.
#[cfg(unix)]
#[test]
fn an_output_over_a_recording_is_refused_and_the_recording_kept() {
    let dir = common::temp_dir("summary-overwrite");
    let recording = common::simulate("fixed-angle-30", &dir);
    let before = std::fs::read(&recording).unwrap();
    let linked = dir.join("linked.csv");
    std::os::unix::fs::symlink(&recording, &linked).unwrap();
    let hard = dir.join("hard.out");
    std::fs::hard_link(&recording, &hard).unwrap();
    let r = recording.to_str().unwrap();
    for target in [r, linked.to_str().unwrap(), hard.to_str().unwrap()] {
        let out = jointlab(&["angles", r, "-o", target]);
        assert_eq!(out.status.code(), Some(1), "angles -o {target}");
        assert!(String::from_utf8_lossy(&out.stderr).contains("would replace it"));
        let out = jointlab(&["summary", dir.to_str().unwrap(), "-o", target]);
        assert_eq!(out.status.code(), Some(1), "summary -o {target}");
    }
    assert_eq!(
        std::fs::read(&recording).unwrap(),
        before,
        "the recording is untouched"
    );
    let out = jointlab(&["summary", dir.to_str().unwrap(), "--jobs", "100000"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        String::from_utf8_lossy(&out.stderr).contains("1..=256")
            || String::from_utf8_lossy(&out.stderr).contains("256")
    );
    for bad in ["NaN", "inf", "-5", "1e308"] {
        let out = jointlab(&["summary", dir.to_str().unwrap(), "--flexion-threshold", bad]);
        assert_eq!(out.status.code(), Some(2), "--flexion-threshold {bad}");
        assert!(
            String::from_utf8_lossy(&out.stderr).contains("is not an angle from 0 to 180 degrees"),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
}

/// `side=` names each recording's deviation radial or ulnar: the same
/// motion read as a left wrist swaps the two; a side that is neither wrist
/// is that file's error, and a file without one says so.
#[test]
fn deviation_is_named_radial_or_ulnar_by_the_side_measured() {
    let dir = common::temp_dir("summary-side");
    let recording = common::simulate("pan-tilt-250ms", &dir);
    let text = std::fs::read_to_string(&recording).unwrap();
    for side in ["left", "right", "sideways"] {
        std::fs::write(
            dir.join(format!("{side}.csv")),
            format!("# side={side}\n{text}"),
        )
        .unwrap();
    }
    let summary = common::jointlab_ok(&["summary", dir.to_str().unwrap()]);
    let mut reader = csv::Reader::from_reader(summary.as_bytes());
    let headers = reader.headers().unwrap().clone();
    let rows: Vec<csv::StringRecord> = reader.records().map(Result::unwrap).collect();
    let cell = |file: &str, name: &str| -> String {
        let col = headers.iter().position(|h| h == name).unwrap();
        let row = rows.iter().find(|r| &r[0] == file).unwrap();
        row[col].to_string()
    };
    let number = |file: &str, name: &str| cell(file, name).parse::<f64>().unwrap();
    // The rig deviates at random both ways.
    assert!(number("right.csv", "max_radial_deg") > 1.0);
    assert!(number("right.csv", "max_ulnar_deg") > 1.0);
    assert_eq!(
        cell("left.csv", "max_radial_deg"),
        cell("right.csv", "max_ulnar_deg")
    );
    assert_eq!(
        cell("left.csv", "max_ulnar_deg"),
        cell("right.csv", "max_radial_deg")
    );
    assert_eq!(cell("left.csv", "side"), "left");
    assert_eq!(cell("left.csv", "deviation"), "measured");
    let arc = number("left.csv", "deviation_range_deg");
    let sum = number("left.csv", "max_radial_deg") + number("left.csv", "max_ulnar_deg");
    assert!((arc - sum).abs() < 0.02, "{arc} against {sum}");
    // Without a side: the arc, not the names.
    let unnamed = "pan-tilt-250ms.rec.csv";
    assert_eq!(cell(unnamed, "max_radial_deg"), "");
    assert_eq!(
        cell(unnamed, "deviation_range_deg"),
        cell("left.csv", "deviation_range_deg")
    );
    assert!(cell(unnamed, "deviation").contains("side not recorded"));
    assert!(
        cell("sideways.csv", "error").contains("side=\"sideways\" is not left or right"),
        "{}",
        cell("sideways.csv", "error")
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `selection_s=` is the part of a recording that counts: its range of
/// motion and repetitions are of that part, and the column says which.
#[test]
fn a_selection_counts_that_part_only() {
    let dir = common::temp_dir("summary-selection");
    let recording = common::simulate("pan-tilt-250ms", &dir);
    let text = std::fs::read_to_string(&recording).unwrap();
    std::fs::write(dir.join("part.csv"), format!("# selection_s=0;6\n{text}")).unwrap();
    std::fs::write(dir.join("broken.csv"), format!("# selection_s=6;2\n{text}")).unwrap();
    let summary = common::jointlab_ok(&["summary", dir.to_str().unwrap()]);
    let mut reader = csv::Reader::from_reader(summary.as_bytes());
    let headers = reader.headers().unwrap().clone();
    let rows: Vec<csv::StringRecord> = reader.records().map(Result::unwrap).collect();
    let cell = |file: &str, name: &str| -> String {
        let col = headers.iter().position(|h| h == name).unwrap();
        let row = rows.iter().find(|r| &r[0] == file).unwrap();
        row[col].to_string()
    };
    let whole = "pan-tilt-250ms.rec.csv";
    assert_eq!(cell("part.csv", "selection_s"), "0.000;6.000");
    assert_eq!(cell(whole, "selection_s"), "");
    let duration: f64 = cell("part.csv", "duration_s").parse().unwrap();
    assert!((5.9..=6.0).contains(&duration), "{duration}");
    assert_ne!(
        cell("part.csv", "range_deg"),
        cell(whole, "range_deg"),
        "the first 6 s are not the whole trial"
    );
    let part: f64 = cell("part.csv", "range_deg").parse().unwrap();
    let all: f64 = cell(whole, "range_deg").parse().unwrap();
    assert!(part <= all);
    assert!(cell("broken.csv", "error").contains("selection_s"));
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A folder whose every file reads says nothing of failures; the count
/// of those that do not is theirs alone.
#[test]
fn the_failure_count_is_of_the_error_column() {
    let dir = common::temp_dir("summary-count");
    common::simulate("pan-tilt-250ms", &dir);
    let clean = jointlab(&["summary", dir.to_str().unwrap()]);
    let stderr = String::from_utf8_lossy(&clean.stderr);
    assert!(clean.status.success(), "{stderr}");
    assert!(stderr.contains("1 recordings"), "{stderr}");
    assert!(!stderr.contains("could not be read"), "{stderr}");
    std::fs::write(dir.join("a.csv"), "not,a\nrecording,\n").unwrap();
    std::fs::write(dir.join("b.csv"), "").unwrap();
    let mixed = jointlab(&["summary", dir.to_str().unwrap()]);
    let stderr = String::from_utf8_lossy(&mixed.stderr);
    assert!(stderr.contains("; 2 could not be read"), "{stderr}");
    std::fs::remove_dir_all(&dir).unwrap();
}
