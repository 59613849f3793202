//! A guard against the AVR code-generation fault this project hit: a
//! multiplication leaves its result in r0, and a frame access at a large
//! offset saves SREG in r0 (`in r0, 0x3f`) before the result is read. The
//! firmware builds at opt-level 2, where it does not occur; this scans the
//! disassembly of both binaries so a toolchain or profile change that
//! brings it back fails here, not on a child's wrist.

use simtests::elf;
use std::process::Command;

/// Instructions that put a product in r1:r0.
const MULTIPLIES: [&str; 6] = ["mul", "muls", "mulsu", "fmul", "fmuls", "fmulsu"];

fn instructions(name: &str) -> Vec<(String, String, Vec<String>)> {
    let output = Command::new("avr-objdump")
        .arg("-d")
        .arg(elf(name))
        .output()
        .expect("avr-objdump (Debian's binutils-avr, with gcc-avr) runs");
    assert!(output.status.success());
    String::from_utf8_lossy(&output.stdout)
        .lines()
        .filter_map(|line| {
            let (address, rest) = line.trim_start().split_once(":\t")?;
            let mut parts = rest.split('\t');
            let _bytes = parts.next()?;
            let op = parts.next()?.trim().to_string();
            let args = parts
                .next()
                .unwrap_or("")
                .split(';')
                .next()
                .unwrap_or("")
                .split(',')
                .map(|a| a.trim().to_string())
                .filter(|a| !a.is_empty())
                .collect();
            Some((address.to_string(), op, args))
        })
        .collect()
}

/// Addresses where r0 is overwritten with SREG while it holds a product.
fn clobbered_products(name: &str) -> Vec<String> {
    let code = instructions(name);
    let mut faults = Vec::new();
    for (k, (address, op, _)) in code.iter().enumerate() {
        if !MULTIPLIES.contains(&op.as_str()) {
            continue;
        }
        for (_, next_op, args) in code.iter().skip(k + 1).take(32) {
            if next_op == "in" && args.first().map(String::as_str) == Some("r0") {
                faults.push(address.clone());
                break;
            }
            let ends = next_op.starts_with("br")
                || [
                    "call", "rcall", "ret", "reti", "jmp", "rjmp", "ijmp", "icall",
                ]
                .contains(&next_op.as_str());
            if ends || args.iter().any(|a| a == "r0") {
                break;
            }
        }
    }
    faults
}

#[test]
fn no_multiplication_result_is_overwritten_by_a_status_save() {
    for name in ["sensor", "dongle"] {
        let code = instructions(name);
        assert!(code.len() > 1_000, "{name}: the disassembly looks empty");
        assert!(
            code.iter()
                .any(|(_, op, _)| MULTIPLIES.contains(&op.as_str())),
            "{name}: no multiplication to check"
        );
        let faults = clobbered_products(name);
        assert!(
            faults.is_empty(),
            "{name}: products clobbered at {faults:?}"
        );
    }
}
