//! Reusable view pieces, each in its own module.

pub mod about;
pub mod angle_plot;
pub mod nav;
pub mod sensor_panel;

pub use about::AboutPanel;
pub use angle_plot::AnglePlot;
pub use nav::{NavBar, Page};
pub use sensor_panel::SensorPanel;
