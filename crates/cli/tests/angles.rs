//! `jointlab angles`, run as the real binary on simulated recordings.

mod common;

use common::{jointlab, jointlab_ok, simulate, temp_dir};

/// The rows' numbers; an empty cell (a deviation not measured) is NaN.
fn rows(csv: &str) -> Vec<Vec<f64>> {
    csv.lines()
        .skip(1)
        .map(|l| {
            l.split(',')
                .map(|f| {
                    if f.is_empty() {
                        f64::NAN
                    } else {
                        f.parse().unwrap()
                    }
                })
                .collect()
        })
        .collect()
}

#[test]
fn one_row_per_received_hand_sample_in_time_order_from_zero() {
    let dir = temp_dir("rows");
    let recording = simulate("fixed-angle-60", &dir);
    let out = jointlab(&["angles", recording.to_str().unwrap(), "--method", "thesis"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).unwrap();
    assert_eq!(
        text.lines().next(),
        Some("time_s,flexion_deg,deviation_deg")
    );
    let rows = rows(&text);
    let parsed =
        jointlab_protocol::recording::Recording::parse(&std::fs::read(&recording).unwrap())
            .unwrap();
    let hand_rows = parsed
        .rows
        .iter()
        .filter(|r| r.packet.id.number() == 11)
        .count();
    assert_eq!(rows.len(), hand_rows);
    assert_eq!(rows[0][0], 0.0);
    assert!(rows.windows(2).all(|w| w[1][0] >= w[0][0]));
    // The wrist is locked at 60 deg of flexion: the mean reads about that (positive = flexion).
    let mean = rows.iter().map(|r| r[1]).sum::<f64>() / rows.len() as f64;
    assert!((mean - 60.0).abs() < 2.0, "{mean}");
}

#[test]
fn writes_to_a_file_and_best_is_the_default() {
    let dir = temp_dir("file");
    let recording = simulate("precise", &dir);
    let out_path = dir.join("angles.csv");
    let out = jointlab(&[
        "angles",
        recording.to_str().unwrap(),
        "-o",
        out_path.to_str().unwrap(),
    ]);
    assert!(out.status.success());
    assert!(out.stdout.is_empty());
    // The precise rig turns the arm about one axis: a hinge, said once on
    // standard error, and no deviation written.
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert!(
        stderr.starts_with("warning: ") && stderr.contains("hinge only: deviation not measured"),
        "{stderr}"
    );
    let text = std::fs::read_to_string(&out_path).unwrap();
    assert_eq!(
        text.lines().next(),
        Some("time_s,flexion_deg,deviation_deg,rest,disturbance,gap,saturation,confidence")
    );
    let rows = rows(&text);
    assert!(rows.len() > 10_000);
    assert!(rows.iter().all(|r| r[2].is_nan()));
    // The arm rests 5 s at each set angle: most rows are at rest, none
    // saturated (the stepper turns at 30 deg/s), confidence in [0, 1].
    let share =
        |col: usize| rows.iter().filter(|r| r[col] == 1.0).count() as f64 / rows.len() as f64;
    assert!(share(3) > 0.5, "rest share {}", share(3));
    assert_eq!(share(6), 0.0, "saturation");
    assert!(rows.iter().all(|r| (0.0..=1.0).contains(&r[7])));
    assert!(rows.iter().filter(|r| r[7] > 0.9).count() as f64 > 0.8 * rows.len() as f64);
}

#[test]
fn roles_can_be_swapped_and_bad_input_fails_with_a_clear_line() {
    let dir = temp_dir("roles");
    let recording = simulate("fixed-angle-30", &dir);
    let path = recording.to_str().unwrap();
    let swapped = jointlab(&[
        "angles",
        path,
        "--hand",
        "12",
        "--forearm",
        "11",
        "--method",
        "thesis",
    ]);
    assert!(swapped.status.success());
    let rows = rows(&String::from_utf8(swapped.stdout).unwrap());
    let mean = rows.iter().map(|r| r[1]).sum::<f64>() / rows.len() as f64;
    assert!(
        (mean + 30.0).abs() < 2.0,
        "swapped roles read extension: {mean}"
    );

    let missing = jointlab(&["angles", path, "--hand", "33"]);
    assert_eq!(missing.status.code(), Some(1));
    let err = String::from_utf8(missing.stderr).unwrap();
    assert!(
        err.contains("fixed-angle-30.rec.csv") && err.contains("hand sensor 33 has no data"),
        "{err}"
    );

    let bad_method = jointlab(&["angles", path, "--method", "magic"]);
    assert_ne!(bad_method.status.code(), Some(0));
    assert!(String::from_utf8_lossy(&bad_method.stderr).contains("unknown method \"magic\""));

    let one_sensor = dir.join("one.csv");
    std::fs::write(
        &one_sensor,
        "11,0,0,0,16384,0,0,0,0,0,0\n11,10,0,0,16384,0,0,0,0,0,0\n",
    )
    .unwrap();
    let out = jointlab(&["angles", one_sensor.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("two sensors are needed, found only 11"));
}

/// Offset-free RMSE, deg, of an `angles` output against the simulator's
/// truth file (the output's samples at the truth's nearest earlier time;
/// those without an angle, while the live form identifies the joint, left out).
fn offset_free_rmse(angles_csv: &str, truth_path: &std::path::Path) -> f64 {
    let truth = rows(&std::fs::read_to_string(truth_path).unwrap());
    let out = rows(angles_csv);
    let errors: Vec<f64> = out
        .iter()
        .filter(|r| !r[1].is_nan())
        .map(|r| {
            let k = truth.partition_point(|t| t[0] <= r[0]).saturating_sub(1);
            r[1] - truth[k][1]
        })
        .collect();
    let mean = errors.iter().sum::<f64>() / errors.len() as f64;
    (errors.iter().map(|e| (e - mean).powi(2)).sum::<f64>() / errors.len() as f64).sqrt()
}

#[test]
fn a_history_of_the_same_sensors_corrects_the_live_form_from_its_first_sample() {
    let dir = temp_dir("history");
    let trial = simulate("steppers-synchronized", &dir);
    for earlier in ["butterfly-slow", "precise", "fixed-angle-60"] {
        simulate(earlier, &dir);
    }
    std::fs::write(dir.join("broken.csv"), "not a recording\n").unwrap();
    let path = trial.to_str().unwrap();
    let cold = jointlab(&["angles", path, "--method", "best-streaming"]);
    let warm = jointlab(&[
        "angles",
        path,
        "--method",
        "best-streaming",
        "--history",
        dir.to_str().unwrap(),
    ]);
    assert!(warm.status.success());
    let err = String::from_utf8_lossy(&warm.stderr).into_owned();
    // The trial itself is left out, and so is the file that is no recording.
    assert!(
        err.contains("history: sensor 11 from 3 recording(s)"),
        "{err}"
    );
    assert!(
        err.contains("history: sensor 12 from 3 recording(s)"),
        "{err}"
    );
    assert!(err.contains("broken.csv"), "{err}");
    let truth = dir.join("steppers-synchronized.truth.csv");
    let rmse = |out: &std::process::Output| {
        offset_free_rmse(&String::from_utf8_lossy(&out.stdout), &truth)
    };
    let (cold, warm) = (rmse(&cold), rmse(&warm));
    assert!(
        warm < 0.6 * cold,
        "with the history {warm:.2} deg, without {cold:.2}"
    );

    let missing = jointlab(&["angles", path, "--history", "no-such-folder"]);
    assert_eq!(missing.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&missing.stderr).contains("no-such-folder"));
}

/// The user's "this is flexion" (`flexion_sign=-1`) on a hinge whose sign
/// the data cannot tell: flexion negated, "sign unknown" settled, the zero
/// still unknown; a value that is no sign is refused with its key.
#[test]
fn a_flexion_sign_from_the_user_settles_the_sign_and_not_the_zero() {
    let dir = temp_dir("sign");
    let recording = simulate("hinge-any-mounting", &dir);
    let text = std::fs::read_to_string(&recording).unwrap();
    let run = |header: &str| {
        let path = dir.join("signed.csv");
        std::fs::write(&path, format!("{header}{text}")).unwrap();
        jointlab(&["angles", path.to_str().unwrap()])
    };
    let plain = run("");
    let plain_warning = String::from_utf8_lossy(&plain.stderr).into_owned();
    assert!(plain_warning.contains("sign unknown"), "{plain_warning}");
    let signed = run("# flexion_sign=-1\n");
    assert!(signed.status.success());
    let warning = String::from_utf8_lossy(&signed.stderr);
    assert!(
        !warning.contains("sign unknown") && warning.contains("zero unknown"),
        "{warning}"
    );
    let (a, b) = (
        rows(&String::from_utf8_lossy(&plain.stdout)),
        rows(&String::from_utf8_lossy(&signed.stdout)),
    );
    assert_eq!(a.len(), b.len());
    assert!(a.iter().zip(&b).all(|(a, b)| a[1] == -b[1]), "negated");
    let broken = run("# flexion_sign=down\n");
    assert!(!broken.status.success());
    assert!(
        String::from_utf8_lossy(&broken.stderr).contains("flexion_sign=\"down\" is not +1 or -1"),
        "{}",
        String::from_utf8_lossy(&broken.stderr)
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Rows sorted in reverse, or a timestamp column that never moves, cannot
/// be timed: refused with a line that says so, not angles that look right
/// (an isolated backward step, a sensor reset, is counted and read past:
/// the protocol's stream tests).
#[test]
fn timestamps_mostly_backwards_or_constant_are_refused() {
    let dir = temp_dir("angles-order");
    let text = std::fs::read_to_string(simulate("pan-tilt-250ms", &dir)).unwrap();
    let (head, data): (Vec<&str>, Vec<&str>) = text
        .lines()
        .partition(|l| l.starts_with('#') || l.starts_with("host_ms"));
    let with_rows = |rows: Vec<String>| format!("{}\n{}\n", head.join("\n"), rows.join("\n"));
    let reversed = with_rows(data.iter().rev().map(|l| l.to_string()).collect());
    let constant = with_rows(
        data.iter()
            .map(|l| {
                let mut f: Vec<&str> = l.split(',').collect();
                f[2] = "1000";
                f.join(",")
            })
            .collect(),
    );
    for (name, body) in [("reversed", reversed), ("constant", constant)] {
        let path = dir.join(format!("{name}.csv"));
        std::fs::write(&path, body).unwrap();
        let out = jointlab(&["angles", path.to_str().unwrap()]);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success(), "{name}: exit 0");
        assert!(out.stdout.is_empty(), "{name}: no angles written");
        assert!(stderr.contains("cannot be timed"), "{name}: {stderr}");
        assert!(stderr.lines().count() == 1, "{name}: one line: {stderr}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `jointlab` run by a shell that first limits its address space to `kib`.
#[cfg(target_os = "linux")]
fn jointlab_limited(kib: u32, args: &[&str]) -> std::process::Output {
    std::process::Command::new("sh")
        .arg("-c")
        .arg(format!("ulimit -v {kib} && exec \"$0\" \"$@\""))
        .arg(env!("CARGO_BIN_EXE_jointlab"))
        .args(args)
        .output()
        .expect("sh runs")
}

#[cfg(target_os = "linux")]
#[test]
fn out_of_memory_is_the_one_line_error() {
    let dir = temp_dir("oom");
    let small = simulate("pan-tilt-250ms", &dir);
    jointlab_ok(&[
        "simulate",
        "--scenario",
        "session-60min",
        "--duration",
        "600",
        "-o",
        dir.to_str().unwrap(),
    ]);
    let large = dir.join("session-60min.rec.csv");
    // 30 MiB of address space: enough for a 26 s trial, not for 10 minutes
    // searched from every direction (the search holds both passes' pairs).
    let limit = 30 * 1024;
    let fits = jointlab_limited(limit, &["angles", small.to_str().unwrap()]);
    assert!(
        fits.status.success(),
        "the limit leaves room to run: {}",
        String::from_utf8_lossy(&fits.stderr)
    );
    let out = jointlab_limited(
        limit,
        &[
            "angles",
            large.to_str().unwrap(),
            "--method",
            "best-any-mounting",
        ],
    );
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert!(
        stderr.starts_with("jointlab: out of memory: ") && stderr.contains(" MiB more"),
        "{stderr}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The live form on sensors that never move writes no angle, and says so
/// rather than leaving a column of empty cells unexplained.
#[test]
fn a_live_form_that_never_identified_the_joint_says_so() {
    let dir = temp_dir("never-identified");
    let recording = simulate("table-calibration", &dir);
    let out = jointlab(&[
        "angles",
        recording.to_str().unwrap(),
        "--method",
        "best-streaming",
    ]);
    assert!(out.status.success());
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.starts_with("warning: ")
            && stderr.contains("no angle: the joint was never identified"),
        "{stderr}"
    );
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(rows(&text).iter().all(|r| r[1].is_nan()));
}
