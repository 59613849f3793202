//! The metadata keys a Recording CSV's `# key=value` lines use
//! (`docs/formats.md`). Any other key is kept and carried as it is.

/// The hand sensor's id (`hand=11`).
pub const HAND: &str = "hand";
/// The forearm sensor's id (`forearm=12`).
pub const FOREARM: &str = "forearm";
/// Accelerometer counts per g.
pub const ACC_LSB_PER_G: &str = "acc_lsb_per_g";
/// Gyroscope counts per deg/s.
pub const GYRO_LSB_PER_DPS: &str = "gyro_lsb_per_dps";
/// Magnetometer microtesla per count.
pub const MAG_UT_PER_LSB: &str = "mag_ut_per_lsb";
/// What wrote the file (`jointlab-sim free-wrist`, the app's version).
pub const SOURCE: &str = "source";

/// The patient's code (`CP-01`).
pub const PATIENT: &str = "patient";
/// The patient's name (identifying exports only).
pub const PATIENT_NAME: &str = "patient_name";
/// The patient's date of birth, `YYYY-MM-DD` (identifying exports only).
pub const BIRTH_DATE: &str = "birth_date";
/// When the trial started, `YYYY-MM-DDTHH:MM:SSZ` (identifying exports only).
pub const STARTED_AT: &str = "started_at";
/// The trial type's name (`flexion-extension`).
pub const TRIAL_TYPE: &str = "trial_type";
/// The trial's state: `recording`, `complete`, `interrupted` or `imported`.
pub const STATUS: &str = "status";
/// The wrist measured: `left` or `right`.
pub const SIDE: &str = "side";
/// The trial's notes, on one line (identifying exports only).
pub const NOTES: &str = "notes";
/// Silences over 0.5 s, `AT_s+LENGTH_s` entries joined by `;`.
pub const GAPS: &str = "gaps";
/// `true` when the recording was interrupted (a closed tab, a full disk).
pub const INTERRUPTED: &str = "interrupted";

/// The pair's table calibration (`E_table`), deg.
pub const TABLE_OFFSET_DEG: &str = "table_offset_deg";
/// The pair's zero calibration (`E_placement`), deg.
pub const ZERO_OFFSET_DEG: &str = "zero_offset_deg";
/// The user's "this is flexion": `+1` when the method's flexion runs the
/// right way, `-1` when it runs the other way.
pub const FLEXION_SIGN: &str = "flexion_sign";
/// The part of the trial that counts (its trim), `FROM;TO` in seconds.
pub const SELECTION_S: &str = "selection_s";
/// A sensor's six-face calibration is `calibration_ID` (`calibration_11`).
pub const CALIBRATION_PREFIX: &str = "calibration_";
