//! # jointlab-protocol
//!
//! Everything that crosses a wire or a file boundary, decoded without I/O:
//! the dongle's v1 text line (`SS,T,AX,AY,AZ,GX,GY,GZ,MX,MY,MZ`), the
//! project's v2 radio packet, per-sensor stream tracking (timestamp unwrap,
//! loss, jitter), clock alignment onto the host time base, and the Recording
//! CSV of `contracts.md` section 2.
//!
//! `no_std` with `alloc`, so the firmware can share the formats.
#![cfg_attr(not(feature = "std"), no_std)]
extern crate alloc;
