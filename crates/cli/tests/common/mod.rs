//! What every test of the `jointlab` binary needs: running it, a fresh
//! folder of its own, and a simulated recording to run it on.

#![allow(dead_code)] // each test file uses its own part

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// Runs the real binary with `args`.
pub fn jointlab(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_jointlab"))
        .args(args)
        .output()
        .expect("the jointlab binary runs")
}

/// The binary's standard output, after asserting it succeeded.
pub fn jointlab_ok(args: &[&str]) -> String {
    let out = jointlab(args);
    assert!(
        out.status.success(),
        "jointlab {args:?} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// A folder for one test (`tag`), unique to this process.
pub fn temp_dir(tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("jointlab-test-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// `jointlab simulate` of `scenario` (seed 1) into `dir`; the recording's path.
pub fn simulate(scenario: &str, dir: &Path) -> PathBuf {
    jointlab_ok(&[
        "simulate",
        "--scenario",
        scenario,
        "--seed",
        "1",
        "-o",
        dir.to_str().unwrap(),
    ]);
    dir.join(format!("{scenario}.rec.csv"))
}
