//! `jointlab simulate`, run as the real binary: the scenarios' lengths, and
//! a `--duration` the scenario cannot give refused rather than cut short,
//! and output into a pipe closed early.

mod common;

use common::{jointlab, jointlab_ok, temp_dir};

#[test]
fn the_list_gives_each_scenarios_length() {
    let list = jointlab_ok(&["simulate", "--list"]);
    let line = list
        .lines()
        .find(|l| l.starts_with("free-wrist "))
        .expect("free-wrist is listed");
    assert!(line.contains(" 120 s "), "{line}");
    assert!(
        list.lines()
            .any(|l| l.starts_with("session-60min") && l.contains(" 3600 s ")),
        "{list}"
    );
}

#[test]
fn a_duration_within_the_scenario_cuts_it_and_one_beyond_is_refused() {
    let dir = temp_dir("simulate-duration");
    let out = dir.to_str().unwrap();
    jointlab_ok(&[
        "simulate",
        "--scenario",
        "fixed-angle-30",
        "--duration",
        "5",
        "-o",
        out,
    ]);
    let truth = std::fs::read_to_string(dir.join("fixed-angle-30.truth.csv")).unwrap();
    let last_s: f64 = truth
        .lines()
        .last()
        .and_then(|l| l.split(',').next())
        .and_then(|t| t.parse().ok())
        .unwrap();
    assert!((4.9..=5.0).contains(&last_s), "{last_s}");

    std::fs::remove_file(dir.join("fixed-angle-30.truth.csv")).unwrap();
    let refused = jointlab(&[
        "simulate",
        "--scenario",
        "fixed-angle-30",
        "--duration",
        "300",
        "-o",
        out,
    ]);
    assert!(!refused.status.success());
    let message = String::from_utf8_lossy(&refused.stderr);
    assert!(
        message.contains("--duration 300") && message.contains("lasts 23"),
        "{message}"
    );
    assert!(
        !dir.join("fixed-angle-30.truth.csv").exists(),
        "nothing written when refused"
    );

    let zero = jointlab(&[
        "simulate",
        "--scenario",
        "fixed-angle-30",
        "--duration",
        "0",
        "-o",
        out,
    ]);
    assert!(!zero.status.success());
    assert!(String::from_utf8_lossy(&zero.stderr).contains("positive"));
}

/// `jointlab ... | head` closes the pipe early: the program ends quietly,
/// as other command-line tools do, with no panic, backtrace or message.
#[cfg(unix)]
#[test]
fn a_closed_pipe_ends_the_output_quietly() {
    use std::os::unix::process::ExitStatusExt;
    use std::process::{Command, Stdio};
    let dir = temp_dir("simulate-pipe");
    let out = dir.to_str().unwrap();
    jointlab_ok(&[
        "simulate",
        "--scenario",
        "free-wrist",
        "--seed",
        "1",
        "-o",
        out,
    ]);
    // The angles of 120 s (some 400 kB) overflow any pipe's buffer, so the
    // program is still writing when the reader goes.
    let mut child = Command::new(env!("CARGO_BIN_EXE_jointlab"))
        .args(["angles", &format!("{out}/free-wrist.rec.csv")])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let ended = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&ended.stderr);
    assert_eq!(
        ended.status.signal(),
        Some(libc::SIGPIPE),
        "{:?}: {stderr}",
        ended.status
    );
    assert!(
        !stderr.contains("panicked") && !stderr.contains("Broken pipe"),
        "{stderr}"
    );
}
