//! Which trials a live tab is recording, through the Web Locks API: the
//! recording tab holds a lock named for its trial, and the browser drops it
//! when that tab closes or crashes. Another tab can then tell at once that
//! a trial marked `recording` is really interrupted, or really in progress
//! elsewhere. Called through `js_sys::Reflect`: web-sys's binding of
//! `navigator.locks` is behind unstable flags and this is four calls.

use js_sys::{Array, Function, Promise, Reflect};
use std::cell::RefCell;
use std::rc::Rc;
use wasm_bindgen::prelude::*;
use wasm_bindgen_futures::JsFuture;

fn lock_name(trial_id: u32) -> String {
    format!("jointlab-recording-{trial_id}")
}

fn locks() -> Option<JsValue> {
    let navigator = web_sys::window()?.navigator();
    Reflect::get(&navigator, &"locks".into())
        .ok()
        .filter(|l| !l.is_undefined())
}

/// What the lock callback and `release` share: the resolver of the
/// promise that keeps the lock, and whether release came first.
#[derive(Default)]
struct Slot {
    resolve: Option<Function>,
    released: bool,
}

/// A held lock, until [`TrialLock::release`] (or the tab goes).
pub struct TrialLock {
    slot: Rc<RefCell<Slot>>,
}

impl TrialLock {
    /// Asks for the trial's lock; it is granted asynchronously, and held
    /// while the promise the callback returns is pending.
    pub fn hold(trial_id: u32) -> TrialLock {
        let slot: Rc<RefCell<Slot>> = Rc::default();
        let Some(locks) = locks() else {
            return TrialLock { slot };
        };
        let inner = slot.clone();
        let callback = Closure::<dyn FnMut(JsValue) -> Promise>::new(move |_lock| {
            let inner = inner.clone();
            Promise::new(&mut |resolve, _reject| {
                let mut s = inner.borrow_mut();
                if s.released {
                    let _ = resolve.call0(&JsValue::NULL);
                } else {
                    s.resolve = Some(resolve);
                }
            })
        });
        if let Ok(request) = Reflect::get(&locks, &"request".into()) {
            let request: Function = request.unchecked_into();
            let _ = request.call2(&locks, &lock_name(trial_id).into(), callback.as_ref());
        }
        // One small closure per recorded trial, kept for the page's life.
        callback.forget();
        TrialLock { slot }
    }

    pub fn release(self) {
        let mut s = self.slot.borrow_mut();
        s.released = true;
        if let Some(resolve) = s.resolve.take() {
            let _ = resolve.call0(&JsValue::NULL);
        }
    }
}

/// The names of the Web Locks held by any tab of this origin; `None`
/// without Web Locks.
async fn held_lock_names() -> Option<Vec<String>> {
    let locks = locks()?;
    let query: Function = Reflect::get(&locks, &"query".into())
        .ok()?
        .dyn_into()
        .ok()?;
    let promise: Promise = query.call0(&locks).ok()?.dyn_into().ok()?;
    let snapshot = JsFuture::from(promise).await.ok()?;
    let held: Array = Reflect::get(&snapshot, &"held".into())
        .ok()?
        .dyn_into()
        .ok()?;
    Some(
        held.iter()
            .filter_map(|l| Reflect::get(&l, &"name".into()).ok()?.as_string())
            .collect(),
    )
}

/// The trials some tab of this origin is recording now (their locks are
/// held); `None` without Web Locks.
pub async fn trials_being_recorded() -> Option<Vec<u32>> {
    let names = held_lock_names().await?;
    Some(
        names
            .iter()
            .filter_map(|n| n.strip_prefix("jointlab-recording-")?.parse().ok())
            .collect(),
    )
}

/// Whether some tab of this origin holds the trial's lock; `None` when the
/// browser has no Web Locks (the caller falls back to the heartbeat).
pub async fn is_recorded_elsewhere(trial_id: u32) -> Option<bool> {
    let name = lock_name(trial_id);
    Some(held_lock_names().await?.contains(&name))
}
