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
    let axis = vector_on(&out, "flexion axis in the forearm sensor 12");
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

/// The numbers after a line's last ": ", as a vector.
fn vector_on(out: &str, prefix: &str) -> [f64; 3] {
    let line = out
        .lines()
        .find(|l| l.starts_with(prefix))
        .unwrap_or_else(|| panic!("no line starting {prefix:?} in {out}"));
    let v: Vec<f64> = line
        .rsplit(": ")
        .next()
        .unwrap()
        .split(", ")
        .map(|v| v.parse().unwrap())
        .collect();
    [v[0], v[1], v[2]]
}

#[test]
fn an_unknown_mounting_prints_where_each_segment_lies_at_zero() {
    let free = simulate("free-wrist-unknown-mounting");
    let (ok, out, err) = run(&[
        "calibrate",
        "axes",
        free.to_str().unwrap(),
        "--any-mounting",
    ]);
    assert!(ok, "{err}");
    assert_eq!(out.lines().last(), Some("identified"), "{out}");
    let dot = |a: [f64; 3], b: [f64; 3]| a.iter().zip(&b).map(|(x, y)| x * y).sum::<f64>();
    let flexion = vector_on(&out, "flexion axis in the forearm sensor 12");
    let deviation = vector_on(&out, "deviation axis in the hand sensor 11");
    let forearm = vector_on(&out, "zero pose: segment axis in the forearm sensor 12");
    let hand = vector_on(&out, "zero pose: segment axis in the hand sensor 11");
    // Each long axis is a unit vector across its sensor's joint axis ...
    for (segment, axis) in [(forearm, flexion), (hand, deviation)] {
        assert!((dot(segment, segment) - 1.0).abs() < 1e-3, "{out}");
        assert!(dot(segment, axis).abs() < 1e-3, "{out}");
    }
    // ... and a strapped-on-at-random sensor's is not its own x axis.
    assert!(forearm[0] < 0.99 || hand[0] < 0.99, "{out}");
}
