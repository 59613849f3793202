//! The navigation bar between the app's pages.

use leptos::prelude::*;

/// A navigation target. Each has a stable `data-testid` (`nav-<slug>`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Page {
    Patients,
    Live,
    Trials,
    Calibrate,
    Settings,
    About,
}

impl Page {
    /// Every page, in the order the bar shows them.
    pub const ALL: [Page; 6] = [
        Page::Patients,
        Page::Live,
        Page::Trials,
        Page::Calibrate,
        Page::Settings,
        Page::About,
    ];

    /// The label a person reads.
    pub fn label(self) -> &'static str {
        match self {
            Page::Patients => "Patients",
            Page::Live => "Live",
            Page::Trials => "Trials",
            Page::Calibrate => "Calibrate",
            Page::Settings => "Settings",
            Page::About => "About",
        }
    }

    /// The lower-case slug used in test ids and element ids.
    pub fn slug(self) -> &'static str {
        match self {
            Page::Patients => "patients",
            Page::Live => "live",
            Page::Trials => "trials",
            Page::Calibrate => "calibrate",
            Page::Settings => "settings",
            Page::About => "about",
        }
    }
}

/// The bar of page buttons; the current one carries `aria-current="page"`.
#[component]
pub fn NavBar(page: ReadSignal<Page>, set_page: WriteSignal<Page>) -> impl IntoView {
    view! {
        <nav class="nav" aria-label="Main">
            {Page::ALL
                .into_iter()
                .map(|target| {
                    view! {
                        <button
                            type="button"
                            class="nav-item"
                            data-testid=format!("nav-{}", target.slug())
                            aria-current=move || (page.get() == target).then_some("page")
                            on:click=move |_| if page.get_untracked() != target { set_page.set(target) }
                        >
                            {target.label()}
                        </button>
                    }
                })
                .collect_view()}
        </nav>
    }
}
