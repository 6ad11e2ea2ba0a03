//! Bounded execution: a unit of work (one random case, one targeted row) runs on its own thread, under
//! `catch_unwind`, and is waited for until a time limit. A unit that does not finish is abandoned (its thread
//! keeps running until the process exits: an infinite loop cannot be interrupted from outside), reported, and
//! the run goes on, so that a stress run finishes in the time it is given even if the code under test hangs.
//!
//! A unit may [`announce`] the scene it is working on, so that a hang is reported with the scene that causes it.

use std::cell::RefCell;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::{mpsc, Arc, Mutex};
use std::time::Instant;

use super::violation::panic_message;

thread_local! {
    static SLOT: RefCell<Option<Arc<Mutex<String>>>> = const { RefCell::new(None) };
}

/// Records `scene_toml` as the scene the current unit works on (no effect outside a unit).
pub fn announce(scene_toml: &str) {
    SLOT.with(|s| {
        if let Some(slot) = s.borrow().as_ref() {
            if let Ok(mut t) = slot.lock() {
                *t = scene_toml.to_string();
            }
        }
    });
}

/// How a unit ended.
#[derive(Debug)]
pub enum Outcome<T> {
    /// It finished, with its result.
    Done(T),
    /// It panicked, with the panic message.
    Panicked(String),
    /// Still running at the limit; the last scene it announced.
    Abandoned {
        /// The scene the unit last announced.
        scene: String,
        /// Time it had run when it was abandoned (s).
        seconds: f64,
    },
}

/// Runs `f` on its own thread and waits for it until `limit`.
pub fn run_bounded<T: Send + 'static>(f: impl FnOnce() -> T + Send + 'static, limit: Instant) -> Outcome<T> {
    let slot = Arc::new(Mutex::new(String::new()));
    let (tx, rx) = mpsc::channel();
    let unit_slot = slot.clone();
    let start = Instant::now();
    let spawned = std::thread::Builder::new().name("stress-unit".into()).spawn(move || {
        SLOT.with(|s| *s.borrow_mut() = Some(unit_slot));
        let r = catch_unwind(AssertUnwindSafe(f)).map_err(|p| panic_message(p.as_ref()));
        let _ = tx.send(r);
    });
    if let Err(e) = spawned {
        return Outcome::Panicked(format!("could not start a thread: {e}"));
    }
    match rx.recv_timeout(limit.saturating_duration_since(Instant::now())) {
        Ok(Ok(v)) => Outcome::Done(v),
        Ok(Err(msg)) => Outcome::Panicked(msg),
        Err(_) => Outcome::Abandoned {
            scene: slot.lock().map(|s| s.clone()).unwrap_or_default(),
            seconds: start.elapsed().as_secs_f64(),
        },
    }
}
