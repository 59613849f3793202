//! # jointlab-sim
//!
//! A deterministic simulator of the MPU-9150 sensors, their radio link and
//! the dongle, and of the thesis's validation rigs and a moving wrist, each
//! scenario with its ground truth. Pure, and compiles to wasm for the app's
//! demo mode.
