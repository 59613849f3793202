//! Reusable view pieces, each in its own module.

pub mod about;
pub mod nav;

pub use about::AboutPanel;
pub use nav::{NavBar, Page};
