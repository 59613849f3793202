//! Drawing a canvas in a task of its own, after the refresh that asked for
//! it.
//!
//! Why: the live view's refresh updates the text, the lights and the plots
//! at once; in one task, a slow moment anywhere in it (a garbage
//! collection, the machine pausing the browser) stretches the whole task
//! past the 50 ms that makes a page feel stuck. Each plot drawn in a task
//! of its own keeps every task short. A plot asked for again before it was
//! drawn is drawn once, with the newest data: the drawing reads its data
//! when it runs, not when it was asked for.

use leptos::html::Canvas;
use leptos::prelude::*;
use std::cell::Cell;
use std::rc::Rc;

/// One canvas's pending draw.
#[derive(Clone, Default)]
pub struct DeferredDraw {
    pending: Rc<Cell<bool>>,
}

impl DeferredDraw {
    /// Runs `draw` in a new task, unless a draw is already waiting.
    fn request(&self, draw: impl FnOnce() + 'static) {
        if self.pending.replace(true) {
            return;
        }
        let pending = self.pending.clone();
        gloo_timers::callback::Timeout::new(0, move || {
            pending.set(false);
            draw();
        })
        .forget();
    }

    /// Draws on `canvas` in a new task, once it is mounted. Called inside
    /// an effect, the effect reruns when the canvas mounts.
    pub fn canvas(
        &self,
        canvas: NodeRef<Canvas>,
        draw: impl FnOnce(&web_sys::HtmlCanvasElement) + 'static,
    ) {
        if canvas.get().is_none() {
            return;
        }
        self.request(move || {
            if let Some(canvas) = canvas.try_get_untracked().flatten() {
                draw(&canvas);
            }
        });
    }
}
