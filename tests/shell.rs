//! Browser tests of the app shell: mount real components in headless
//! Chromium and click them (`cargo test --target wasm32-unknown-unknown`).
#![cfg(target_arch = "wasm32")]

use jointlab::components::{AboutPanel, NavBar, Page};
use jointlab::App;
use leptos::prelude::*;
use wasm_bindgen::JsCast;
use wasm_bindgen_test::*;

wasm_bindgen_test_configure!(run_in_browser);

/// A fresh container element for one test, so tests do not see each other.
fn container() -> web_sys::HtmlElement {
    let document = web_sys::window().unwrap().document().unwrap();
    let div = document.create_element("div").unwrap();
    document.body().unwrap().append_child(&div).unwrap();
    div.unchecked_into()
}

fn by_testid(root: &web_sys::HtmlElement, id: &str) -> web_sys::HtmlElement {
    root.query_selector(&format!("[data-testid='{id}']"))
        .unwrap()
        .unwrap_or_else(|| panic!("no element with data-testid={id}"))
        .unchecked_into()
}

#[wasm_bindgen_test]
fn clicking_a_nav_button_selects_its_page() {
    let root = container();
    let (page, set_page) = signal(Page::Live);
    let _handle = mount_to(root.clone(), move || view! { <NavBar page set_page /> });

    assert_eq!(
        by_testid(&root, "nav-live")
            .get_attribute("aria-current")
            .as_deref(),
        Some("page")
    );
    by_testid(&root, "nav-trials").click();
    assert_eq!(page.get_untracked(), Page::Trials);
}

#[wasm_bindgen_test]
async fn the_shell_switches_pages_on_click() {
    let root = container();
    let _handle = mount_to(root.clone(), App);
    assert!(root
        .query_selector("[data-testid='page-live']")
        .unwrap()
        .is_some());

    by_testid(&root, "nav-settings").click();
    // Leptos re-renders in its next scheduler tick.
    leptos::task::tick().await;
    assert!(root
        .query_selector("[data-testid='page-settings']")
        .unwrap()
        .is_some());
    assert!(root
        .query_selector("[data-testid='page-live']")
        .unwrap()
        .is_none());
}

#[wasm_bindgen_test]
fn about_shows_version_and_commit() {
    let root = container();
    let _handle = mount_to(root.clone(), AboutPanel);
    assert_eq!(
        by_testid(&root, "about-version").text_content().unwrap(),
        env!("CARGO_PKG_VERSION")
    );
    assert!(!by_testid(&root, "about-commit")
        .text_content()
        .unwrap()
        .is_empty());
}
