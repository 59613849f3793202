//! `jointlab calibrate axes`, run as the real binary: it says whether the
//! motion showed the joint's axes, and why not.

use std::path::PathBuf;
use std::process::Command;

fn jointlab(args: &[&str]) -> (bool, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_jointlab"))
        .args(args)
        .output()
        .expect("the jointlab binary runs");
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn simulate(scenario: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!(
        "jointlab-calibrate-{scenario}-{}",
        std::process::id()
    ));
    let (ok, _, err) = jointlab(&[
        "simulate",
        "--scenario",
        scenario,
        "--seed",
        "1",
        "-o",
        dir.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    dir.join(format!("{scenario}.rec.csv"))
}

#[test]
fn axes_of_free_motion_are_identified_and_a_one_axis_rig_is_not() {
    let free = simulate("free-wrist-misplaced");
    let (ok, out, err) = jointlab(&["calibrate", "axes", free.to_str().unwrap()]);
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
    let (ok, out, _) = jointlab(&["calibrate", "axes", rig.to_str().unwrap(), "--any-mounting"]);
    assert!(ok);
    assert!(
        out.lines()
            .last()
            .is_some_and(|l| l.starts_with("not identified: ")),
        "{out}"
    );
}
