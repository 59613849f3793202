//! # jointlab-fusion
//!
//! Turns two sensors' raw readings into the wrist's flexion/extension and
//! deviation angles (`contracts.md` section 3). Pure: no I/O, no clocks.
//! It will own the thesis's chapter 5 algorithm (`--method thesis`) and the
//! project's best method (`--method best`).
