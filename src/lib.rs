//! # JointLab web app
//!
//! A Leptos client-side app: the components live here (not in `main.rs`) so
//! that the browser tests in `tests/` can mount them one at a time.
//!
//! Layout: [`app`] is the shell, [`components`] the reusable pieces,
//! [`pages`] one module per navigation target, [`build_info`] what the About
//! panel reports, [`clock`] the page's monotonic clock.

pub mod app;
pub mod build_info;
pub mod clock;
pub mod components;
pub mod live;
pub mod pages;
pub mod store;
pub mod study;

pub use app::App;
