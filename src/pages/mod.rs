//! One module per navigation target.

pub mod calibrate;
pub mod live;
pub mod patients;
pub mod settings;
pub mod trials;
