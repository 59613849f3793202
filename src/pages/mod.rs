//! One module per navigation target.

pub mod live;
pub mod patients;
pub mod settings;
pub mod trials;
