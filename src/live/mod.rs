//! The live view's machinery: a pure session core and its thin adapters.
//!
//! | module | job |
//! | --- | --- |
//! | [`session`] | bytes in, sensor states and angles out (no web types; tested natively) |
//! | [`snapshot`] | what the view draws at one instant: each sensor's light, the latest angle, the plots |
//! | [`serial`] | the Web Serial adapter: pick, open, read, close, reconnect |
//! | [`demo`] | the built-in simulated sensors, streaming through the same decoder path |
//! | [`peaks`] | the peak hold: the extremes reached since the last reset |
//! | [`sensor_warning`] | a sensor's low battery, faults and saturations, in words |

pub mod controller;
pub mod demo;
pub mod peaks;
pub mod sensor_warning;
pub mod serial;
pub mod session;
pub mod snapshot;

pub use session::LiveSession;
pub use snapshot::{LinkState, LiveSnapshot, SensorView};
