//! # jointlab-protocol
//!
//! Everything that crosses a wire or a file boundary, decoded without I/O:
//!
//! | module | owns |
//! | --- | --- |
//! | [`packet`] | [`Packet`], [`SensorId`], [`Scale`]: one sample as the sensor measured it |
//! | [`line`] | parsing one dongle line, v1 (`SS,T,AX..MZ`) or v2 (with sequence, status, CRC) |
//! | [`decoder`] | [`LineDecoder`]: bytes split anywhere in, packets out, malformed input counted |
//! | [`malformed`] | why a line was rejected, and the counts by reason |
//! | [`radio`] | the binary v2 radio packet of the project's own firmware |
//! | [`stream`] | [`StreamTracker`]: timestamp unwrap, loss, bursts, duplicates, rate, jitter |
//! | [`clock`] | [`ClockFit`]: one sensor's clock mapped onto the host's time base |
//! | [`recording`] | the Recording CSV of `contracts.md` section 2, reader and writer |
//! | [`summary`] | per-sensor statistics of a whole recording |
//!
//! `no_std` with `alloc`, so the firmware can share the formats; the `std`
//! feature (default) adds the file adapters.
#![cfg_attr(not(feature = "std"), no_std)]
#![forbid(unsafe_code)]
extern crate alloc;

pub mod clock;
pub mod decoder;
pub mod line;
pub mod malformed;
pub mod packet;
pub mod radio;
pub mod recording;
pub mod stream;
pub mod summary;

pub use clock::ClockFit;
pub use decoder::{Decoded, LineDecoder};
pub use line::{format_v1, format_v2, parse_line};
pub use malformed::{Malformed, MalformedCounts};
pub use packet::{Packet, Scale, SensorId, Status};
pub use stream::{SampleEvent, StreamStats, StreamTracker};
