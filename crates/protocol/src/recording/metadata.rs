//! The `# key=value` lines: what JointLab reads from them and how a
//! message quotes their text.

use super::key;
use crate::packet::{Scale, SensorId};
use alloc::string::{String, ToString};
use alloc::vec::Vec;

/// The `# key=value` lines, in file order, with the keys JointLab understands
/// parsed out. Unknown keys are kept (and written back) untouched.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Metadata {
    /// Every entry, in order (known keys included).
    pub entries: Vec<(String, String)>,
}

impl Metadata {
    /// The value of `key`, if present (the last one wins).
    pub fn get(&self, key: &str) -> Option<&str> {
        self.entries
            .iter()
            .rev()
            .find(|(k, _)| k == key)
            .map(|(_, v)| v.as_str())
    }

    /// Sets `key`, replacing an earlier value in place, or appending.
    pub fn set(&mut self, key: &str, value: impl ToString) {
        let value = value.to_string();
        match self.entries.iter_mut().find(|(k, _)| k == key) {
            Some(entry) => entry.1 = value,
            None => self.entries.push((key.to_string(), value)),
        }
    }

    /// The scales, from `acc_lsb_per_g`, `gyro_lsb_per_dps`, `mag_ut_per_lsb`
    /// (thesis defaults where absent). Validated when the file is read.
    pub fn scale(&self) -> Scale {
        let read = |key, default| self.get(key).and_then(parse_positive).unwrap_or(default);
        Scale {
            acc_lsb_per_g: read(key::ACC_LSB_PER_G, Scale::THESIS.acc_lsb_per_g),
            gyro_lsb_per_dps: read(key::GYRO_LSB_PER_DPS, Scale::THESIS.gyro_lsb_per_dps),
            mag_ut_per_lsb: read(key::MAG_UT_PER_LSB, Scale::THESIS.mag_ut_per_lsb),
        }
    }

    /// The hand sensor's id (`hand=11`), if given.
    pub fn hand(&self) -> Option<SensorId> {
        self.get(key::HAND).and_then(parse_id)
    }

    /// The forearm sensor's id (`forearm=12`), if given.
    pub fn forearm(&self) -> Option<SensorId> {
        self.get(key::FOREARM).and_then(parse_id)
    }

    /// Checks the known keys; the error says which key and why.
    pub(super) fn validate(&self, key: &str, value: &str) -> Result<(), String> {
        match key {
            key::ACC_LSB_PER_G | key::GYRO_LSB_PER_DPS | key::MAG_UT_PER_LSB => {
                let (low, high) = plausible_scale(key);
                match parse_positive(value) {
                    Some(v) if (low..=high).contains(&v) => Ok(()),
                    Some(_) => Err(alloc::format!(
                        "{key}={:?} is outside {low:e} to {high:e}: no sensor has that scale",
                        shortened(value)
                    )),
                    None => Err(alloc::format!(
                        "{key}={:?} is not a positive number",
                        shortened(value)
                    )),
                }
            }
            key::HAND | key::FOREARM => parse_id(value).map(|_| ()).ok_or_else(|| {
                alloc::format!("{key}={:?} is not a two-digit sensor id", shortened(value))
            }),
            _ => Ok(()),
        }
    }
}

/// The range a scale key's value may take: wide enough for any 8- to
/// 24-bit sensor at any full scale, narrow enough that a typo or a
/// hostile file cannot turn every sample into noise or infinity.
fn plausible_scale(key: &str) -> (f64, f64) {
    match key {
        key::ACC_LSB_PER_G => (1.0, 1e7),
        key::GYRO_LSB_PER_DPS => (1e-2, 1e6),
        _ => (1e-5, 1e3),
    }
}

/// The most characters of its input a message quotes.
pub const QUOTED_CHARS: usize = 200;

/// At most [`QUOTED_CHARS`] characters of `text`, with "…" where it was
/// cut: what a message quotes of its input.
pub fn shortened(text: &str) -> String {
    let mut chars = text.chars();
    let mut out: String = chars.by_ref().take(QUOTED_CHARS).collect();
    if chars.next().is_some() {
        out.push('…');
    }
    out
}

fn parse_positive(value: &str) -> Option<f64> {
    value
        .trim()
        .parse::<f64>()
        .ok()
        .filter(|v| v.is_finite() && *v > 0.0)
}

fn parse_id(value: &str) -> Option<SensorId> {
    SensorId::parse(value.trim().as_bytes())
}
