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
//! | [`report`] | the counter line of the project's own dongle (received, corrupted, dropped) |
//! | [`stream`] | [`StreamTracker`]: timestamp unwrap, loss, bursts, duplicates, rate, jitter |
//! | [`clock`] | [`ClockFit`]: one sensor's clock mapped onto the host's time base |
//! | [`recording`] | the Recording CSV of `docs/formats.md`, reader and writer; its metadata keys ([`recording::key`]) |
//! | [`summary`] | per-sensor statistics of a whole recording |
//!
//! Features: with none, `no_std` and no allocator, the part the firmware
//! shares (packet, lines, radio packet, dongle report, malformed reasons); `alloc` adds
//! the decoder, stream statistics, clock fit and the Recording CSV; `std`
//! (default) adds the file adapters.
#![cfg_attr(not(feature = "std"), no_std)]
#![forbid(unsafe_code)]
#[cfg(any(feature = "alloc", test))]
extern crate alloc;

pub mod line;
pub mod malformed;
pub mod packet;
pub mod radio;
pub mod report;

#[cfg(feature = "alloc")]
pub mod clock;
#[cfg(feature = "alloc")]
pub mod decoder;
#[cfg(feature = "alloc")]
pub mod recording;
#[cfg(feature = "alloc")]
pub mod stream;
#[cfg(feature = "alloc")]
pub mod summary;

#[cfg(feature = "alloc")]
pub use clock::ClockFit;
#[cfg(feature = "alloc")]
pub use decoder::{Decoded, LineDecoder};
pub use line::{format_v1, format_v2, parse_line};
pub use malformed::{Malformed, MalformedCounts};
pub use packet::{Packet, Scale, SensorId, Status};
#[cfg(feature = "alloc")]
pub use stream::{SampleEvent, StreamStats, StreamTracker};
