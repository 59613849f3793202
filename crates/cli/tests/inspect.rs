//! `jointlab inspect`, run as the real binary on files written here.

mod common;

use common::{jointlab, temp_dir};
use serde_json::Value;
use std::path::PathBuf;

fn temp_file(name: &str, contents: &str) -> PathBuf {
    let path = temp_dir("inspect").join(name);
    std::fs::write(&path, contents).unwrap();
    path
}

/// Two sensors at 100 Hz for 10 s; sensor 12 loses samples 100..103 (one
/// burst of 3) and 500 (one random loss); one garbage line and one half line.
fn recording_with_known_loss() -> String {
    let mut text = String::from(
        "# hand=11\n# forearm=12\nhost_ms,sensor,timestamp,ax,ay,az,gx,gy,gz,mx,my,mz\n",
    );
    for k in 0..1000 {
        let t = (30_000 + k * 10) as u16 as i16; // wraps at 32767 along the way
        text += &format!("{}.0,11,{t},0,0,16384,0,0,0,0,0,0\n", 1000 + k * 10);
        if !(100..103).contains(&k) && k != 500 {
            text += &format!(
                "{}.5,12,{},0,0,16384,0,0,0,0,0,0\n",
                1000 + k * 10,
                t.wrapping_add(7)
            );
        }
        if k == 50 {
            text += "garbage\n12,1,2,3\n";
        }
    }
    text
}

#[test]
fn json_reports_the_injected_loss() {
    let path = temp_file("loss.csv", &recording_with_known_loss());
    let out = jointlab(&["inspect", path.to_str().unwrap(), "--json"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let report: Value = serde_json::from_slice(&out.stdout).unwrap();
    let sensors = report["sensors"].as_array().unwrap();
    assert_eq!(sensors.len(), 2);
    assert_eq!(sensors[0]["id"], "11");
    assert_eq!(sensors[0]["packets"], 1000);
    assert_eq!(sensors[0]["lost"], 0);
    assert_eq!(sensors[1]["id"], "12");
    assert_eq!(sensors[1]["packets"], 996);
    assert_eq!(sensors[1]["lost"], 4);
    assert_eq!(sensors[1]["bursts"], 1);
    assert_eq!(sensors[1]["longest_gap_ms"], 40.0);
    assert_eq!(sensors[1]["duplicates"], 0);
    assert!((sensors[0]["rate_hz"].as_f64().unwrap() - 100.0).abs() < 0.01);
    assert_eq!(report["malformed"]["total"], 2);
    assert_eq!(report["malformed"]["by_reason"]["field_count"], 2);
}

#[test]
fn table_names_sensors_and_malformed_lines() {
    let path = temp_file("table.csv", &recording_with_known_loss());
    let out = jointlab(&["inspect", path.to_str().unwrap()]);
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.lines().nth(1).unwrap().starts_with("11 "), "{text}");
    assert!(
        text.contains(
            "malformed lines: 2 (field_count 2); mostly wrong number of fields, first at line"
        ),
        "{text}"
    );
}

#[test]
fn unusable_input_is_one_line_naming_file_and_line_with_exit_1() {
    let path = temp_file("bad-meta.csv", "# gyro_lsb_per_dps=fast\nhost_ms,sensor\n");
    let out = jointlab(&["inspect", path.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8(out.stderr).unwrap();
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(
        err.contains("bad-meta.csv: line 1:") && err.contains("gyro_lsb_per_dps"),
        "{err}"
    );

    let missing = jointlab(&["inspect", "/nonexistent/x.csv"]);
    assert_eq!(missing.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&missing.stderr).contains("/nonexistent/x.csv: cannot open"));

    let empty = temp_file("noise.csv", "hello\nworld\n");
    let out = jointlab(&["inspect", empty.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains(
        "noise.csv: no well-formed data row in the file: mostly wrong number of fields, first at line 1 (2 wrong number of fields)"
    ));
    // The main problem is named first, not the first line's: one row with
    // a letter in it, then many with a field missing.
    let mut text = String::from("11,1,2,3,4,5,6,7,8,9,x\n");
    for k in 0..50 {
        text += &format!("11,{k},2,3,4,5,6,7,8,9\n");
    }
    let mostly = temp_file("mostly.csv", &text);
    let out = jointlab(&["inspect", mostly.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("mostly wrong number of fields, first at line 2 (50 wrong number of fields, 1 a field is not a whole number)"),
        "{err}"
    );
}

#[test]
fn reads_gzip_compressed_recordings() {
    use std::io::Write;
    let mut gz = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::fast());
    gz.write_all(recording_with_known_loss().as_bytes())
        .unwrap();
    let dir = std::env::temp_dir().join(format!("jointlab-cli-gz-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("rec.csv.gz");
    std::fs::write(&path, gz.finish().unwrap()).unwrap();
    let out = jointlab(&["inspect", path.to_str().unwrap(), "--json"]);
    assert!(out.status.success());
    let report: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(report["sensors"][1]["lost"], 4);
}

/// What the project's dongle sends in v2, captured raw (its counter lines
/// included), and the same capture with v1 lines mixed in: `inspect`
/// counts every packet and `angles` reads the same motion as from v1.
#[test]
fn a_raw_v2_capture_and_one_mixed_with_v1_are_read_as_the_dongle_sends_them() {
    use jointlab_protocol::packet::Status;
    use jointlab_protocol::recording::Recording;
    let dir = temp_dir("inspect-v2");
    let recording = common::simulate("pan-tilt-250ms", &dir);
    let parsed = Recording::parse(&std::fs::read(&recording).unwrap()).unwrap();
    let (mut v1, mut v2, mut mixed) = (String::new(), String::new(), String::new());
    let mut sequence = std::collections::BTreeMap::new();
    for (k, row) in parsed.rows.iter().enumerate() {
        let seq = sequence.entry(row.packet.id).or_insert(0u16);
        let packet = jointlab_protocol::Packet {
            status: Some(Status {
                sequence: *seq,
                battery_percent: Some(90),
                flags: 0,
            }),
            ..row.packet
        };
        *seq = seq.wrapping_add(1);
        let (mut one, mut two) = (String::new(), String::new());
        jointlab_protocol::line::format_v1(&row.packet, &mut one).unwrap();
        jointlab_protocol::line::format_v2(&packet, &mut two).unwrap();
        v1 += &format!("{one}\r\n");
        v2 += &format!("{two}\r\n");
        mixed += &format!("{}\r\n", if k % 3 == 0 { &one } else { &two });
        if k % 200 == 0 {
            v2 += "dongle,received=200,corrupted=0,dropped=0\r\n";
        }
    }
    let angles = |name: &str, text: &str| {
        let path = dir.join(name);
        std::fs::write(&path, text).unwrap();
        let out = jointlab(&["inspect", path.to_str().unwrap(), "--json"]);
        assert!(
            out.status.success(),
            "{name}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        let report: Value = serde_json::from_slice(&out.stdout).unwrap();
        assert_eq!(report["malformed"]["total"], 0, "{name}: {report}");
        let packets: u64 = report["sensors"]
            .as_array()
            .unwrap()
            .iter()
            .map(|s| s["packets"].as_u64().unwrap())
            .sum();
        assert_eq!(packets as usize, parsed.rows.len(), "{name}");
        common::jointlab_ok(&["angles", path.to_str().unwrap()])
    };
    let from_v1 = angles("v1.txt", &v1);
    assert_eq!(angles("v2.txt", &v2), from_v1, "v2 reads as v1 does");
    assert_eq!(
        angles("mixed.txt", &mixed),
        from_v1,
        "mixed reads as v1 does"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
