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
            <h3 id="privacy">"Privacy: what is stored, where, and how to delete it"</h3>
            <ul data-testid="privacy-note">
                <li>"Everything stays in this browser on this device (IndexedDB): patients (a study code, and only if you enter them a name, date of birth, affected side and notes), trials (the sensors' raw readings, markers, notes, counts), trial types and calibrations."</li>
                <li>"Nothing is sent anywhere: the app loads from its own address, then works with no network at all and makes no requests. There are no analytics, fonts or scripts from elsewhere."</li>
                <li>"Files leave only when you export them, de-identified by default (study code, times from each trial's start); names and dates only when you tick the box."</li>
                <li>"Delete a trial or a patient (with all their trials) from their lists. Delete everything on the Settings page, or with the browser’s “Clear site data”."</li>
            </ul>
            <dl class="build-info">
                <dt>"Version"</dt>
                <dd data-testid="about-version">{VERSION}</dd>
                <dt>"Build"</dt>
                <dd data-testid="about-commit">{GIT_COMMIT}</dd>
            </dl>
        </section>
    }
}
