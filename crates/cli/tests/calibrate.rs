//! `jointlab calibrate axes`, run as the real binary: it says whether the
//! motion showed the joint's axes, and why not.

mod common;

use common::{jointlab, temp_dir};
use std::path::PathBuf;

fn simulate(scenario: &str) -> PathBuf {
    common::simulate(scenario, &temp_dir(&format!("calibrate-{scenario}")))
}

/// Success, standard output and standard error.
fn run(args: &[&str]) -> (bool, String, String) {
    let out = jointlab(args);
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn axes_of_free_motion_are_identified_and_a_one_axis_rig_is_not() {
    let free = simulate("free-wrist-misplaced");
    let (ok, out, err) = run(&["calibrate", "axes", free.to_str().unwrap()]);
    assert!(ok, "{err}");
    assert!(
        out.contains("flexion axis in the forearm sensor 12"),
        "{out}"
    );
    assert!(out.lines().last() == Some("identified"), "{out}");
    // The misplaced flexion axis is near, but not on, the nominal y.
    let axis: Vec<f64> = out
        .lines()
        .next()
        .unwrap()
        .rsplit(": ")
        .next()
        .unwrap()
        .split(", ")
        .map(|v| v.parse().unwrap())
        .collect();
    assert!(axis[1].abs() > 0.9 && axis[1].abs() < 0.9999, "{axis:?}");

    let rig = simulate("precise");
    let (ok, out, _) = run(&["calibrate", "axes", rig.to_str().unwrap(), "--any-mounting"]);
    assert!(ok);
    assert!(
        out.lines()
            .last()
            .is_some_and(|l| l.starts_with("not identified: ")),
        "{out}"
    );
}
