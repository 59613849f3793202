//! The About panel: what JointLab is and exactly which build is running.

use crate::build_info::{GIT_COMMIT, VERSION};
use leptos::prelude::*;

#[component]
pub fn AboutPanel() -> impl IntoView {
    view! {
        <section class="panel" data-testid="about">
            <h2>"About JointLab"</h2>
            <p>
                "Measures the wrist's flexion and extension from two wireless IMU sensors, "
                "worn on the hand and the forearm, with no calibration pose."
            </p>
            <dl class="build-info">
                <dt>"Version"</dt>
                <dd data-testid="about-version">{VERSION}</dd>
                <dt>"Build"</dt>
                <dd data-testid="about-commit">{GIT_COMMIT}</dd>
            </dl>
        </section>
    }
}
