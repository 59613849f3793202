//! How the sensors sit for each guided calibration, drawn.

use jointlab_study::CalibrationKind;
use leptos::prelude::*;

#[component]
pub(super) fn Diagram(kind: CalibrationKind) -> impl IntoView {
    let (title, body) = match kind {
        CalibrationKind::Table => ("Both sensors flat on a table, side by side, logos up", view! {
            <rect x="10" y="70" width="220" height="8" fill="#8a96a3" />
            <rect x="40" y="52" width="60" height="18" rx="3" fill="#0b5cad" /><text x="70" y="46" text-anchor="middle">"hand"</text>
            <rect x="140" y="52" width="60" height="18" rx="3" fill="#2f6f3e" /><text x="170" y="46" text-anchor="middle">"forearm"</text>
        }.into_any()),
        CalibrationKind::Zero => ("The wrist held at the zero position you define, arm resting", view! {
            <rect x="20" y="55" width="120" height="22" rx="8" fill="#c9b79c" /><text x="80" y="95" text-anchor="middle">"forearm"</text>
            <rect x="140" y="57" width="70" height="18" rx="8" fill="#dcc7a8" /><text x="175" y="95" text-anchor="middle">"hand"</text>
            <rect x="60" y="47" width="40" height="10" rx="2" fill="#2f6f3e" /><rect x="160" y="49" width="30" height="9" rx="2" fill="#0b5cad" />
        }.into_any()),
        CalibrationKind::SixFace => ("One sensor, turned onto each of its six faces and held still", view! {
            <polygon points="90,30 150,30 170,15 110,15" fill="#9cc3ea" /><rect x="90" y="30" width="60" height="50" fill="#0b5cad" />
            <polygon points="150,30 170,15 170,65 150,80" fill="#08457f" /><text x="120" y="60" text-anchor="middle" fill="#fff">"z"</text>
            <text x="200" y="50">"× 6"</text>
        }.into_any()),
    };
    view! {
        <figure class="diagram">
            <svg viewBox="0 0 240 100" width="240" height="100" role="img" aria-label=title>{body}</svg>
            <figcaption>{title}</figcaption>
        </figure>
    }
}
