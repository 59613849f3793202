//! What this build is: the crate version and the git commit it was built
//! from (set by `build.rs`; `unknown` outside a git checkout).

/// The app's version, from `Cargo.toml`.
pub const VERSION: &str = env!("CARGO_PKG_VERSION");

/// The short git commit of the build, or `unknown`.
pub const GIT_COMMIT: &str = env!("JOINTLAB_GIT_COMMIT");
