//! The plot's time window: zoom, pan, the whole trial, and print.

use jointlab_study::analysis::clock;
use leptos::prelude::*;

/// The window `(from, to)`, s, zoomed by `factor` about its centre
/// (under 1 in, over 1 out), at least 1 s wide, inside `0..end_s`.
fn zoomed((from, to): (f64, f64), factor: f64, end_s: f64) -> (f64, f64) {
    let centre = (from + to) / 2.0;
    let half = ((to - from) * factor / 2.0).clamp(0.5, end_s);
    (
        (centre - half).max(0.0),
        (centre + half).min(end_s.max(centre + half)),
    )
}

/// The window moved by `fraction` of its width (negative: earlier),
/// kept inside `0..end_s`.
fn panned((from, to): (f64, f64), fraction: f64, end_s: f64) -> (f64, f64) {
    let shift = ((to - from) * fraction).clamp(-from, (end_s - to).max(0.0));
    (from + shift, to + shift)
}

/// The buttons that move `window` over a trial `end_s` long.
#[component]
pub(super) fn WindowToolbar(window: RwSignal<(f64, f64)>, end_s: Signal<f64>) -> impl IntoView {
    let zoom = move |factor: f64| {
        window.set(zoomed(
            window.get_untracked(),
            factor,
            end_s.get_untracked(),
        ))
    };
    let pan = move |fraction: f64| {
        window.set(panned(
            window.get_untracked(),
            fraction,
            end_s.get_untracked(),
        ))
    };
    view! {
        <div class="toolbar no-print">
            <button type="button" data-testid="zoom-in" on:click=move |_| zoom(0.5)>"Zoom in"</button>
            <button type="button" data-testid="zoom-out" on:click=move |_| zoom(2.0)>"Zoom out"</button>
            <button type="button" data-testid="pan-left" on:click=move |_| pan(-0.5)>"← Earlier"</button>
            <button type="button" data-testid="pan-right" on:click=move |_| pan(0.5)>"Later →"</button>
            <button type="button" data-testid="zoom-all" on:click=move |_| window.set((0.0, end_s.get_untracked()))>"Whole trial"</button>
            <span data-testid="plot-window">{move || { let (a, b) = window.get(); format!("{} to {}", clock(a), clock(b)) }}</span>
            <button type="button" data-testid="print-report" on:click=move |_| { let _ = web_sys::window().map(|w| w.print()); }>"Print report"</button>
        </div>
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn zoom_and_pan_keep_the_window_inside_the_trial() {
        assert_eq!(zoomed((0.0, 60.0), 0.5, 60.0), (15.0, 45.0));
        assert_eq!(zoomed((15.0, 45.0), 2.0, 60.0), (0.0, 60.0));
        // Never narrower than 1 s.
        assert_eq!(zoomed((10.0, 10.5), 0.5, 60.0), (9.75, 10.75));
        assert_eq!(panned((15.0, 45.0), 0.5, 60.0), (30.0, 60.0));
        assert_eq!(panned((30.0, 60.0), 0.5, 60.0), (30.0, 60.0));
        assert_eq!(panned((5.0, 35.0), -0.5, 60.0), (0.0, 30.0));
    }
}
