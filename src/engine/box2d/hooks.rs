//! Box2D's assertion and log hooks: an assertion that fails during a run becomes that run's failure, and a
//! warning Box2D logs becomes a note of that run, instead of SIGILL for the whole process (no output for any
//! scene) and a line on stdout.
//!
//! # What the hook may do
//!
//! `B2_ASSERT` calls the assert function and traps (`__builtin_trap`, SIGILL) when it returns non-zero
//! (`b2InternalAssert`, core.c). `boxdd-sys` compiles Box2D with its asserts on (no `NDEBUG`), and `boxdd`'s own
//! hook (`FoundationConfig::with_assert_hook`) always returns 1: a Rust panic cannot unwind through C, so
//! returning is the only way out, and only the return value decides. The hook is therefore installed here with
//! `b2SetAssertFcn` directly. It returns
//!
//! - **0** (go on) for an assertion on a value: a non-finite or non-normalised number, a zero distance or area,
//!   a tolerance ([`on_a_value`]). Box2D then does what a release build of Box2D (`NDEBUG`: asserts compiled
//!   out) does: it computes with a wrong number, not with wrong memory. The assertion is kept in a thread-local,
//!   and the run stops at the end of that step ([`EngineStop::Assertion`]): nothing Box2D computed after it is
//!   compared;
//! - **1** (trap, as before) for an assertion on Box2D's structures (ids, indices, sets, locks, capacities):
//!   going on there would use wrong memory, which could corrupt the other runs of the process. What failed is
//!   printed to stderr first. No scene input is known to reach one (`super::limits` keeps the inputs inside
//!   what Box2D accepts).
//!
//! The log function (`b2SetLogFcn`) keeps Box2D's warnings in the same thread-local (at most [`MAX_MESSAGES`]
//! different ones per run, each with its count), and the run gives them as notes
//! ([`EngineNote::EngineLog`](crate::trace::EngineNote::EngineLog)) instead of Box2D printing them on stdout.
//! Every warning but one means Box2D did not simulate the scene: the first such warning is kept like an
//! assertion, and the run stops at the end of that step ([`EngineStop::Warned`]; "unstable: \<body\>", logged with
//! a non-finite velocity, or any message this list does not know). The one exception ([`HARMLESS`]) is "Pair
//! buffer capacity of N exceeded, too many overlaps" (`b2PairQueryCallback`, broad_phase.c): it does not drop a
//! contact (the pair past the buffer is allocated on the heap and its contact created), and Box2D logs it once per
//! process (a `static` flag), so failing the run on it would fail whichever scene of the process came first and
//! pass the same scene run later. It stays a note.
//!
//! A world is built and stepped on one thread (`World` is `!Send`) with one worker, whose tasks Box2D runs on the
//! calling thread (`b2DefaultAddTaskFcn`, physics_world.c): the thread-local is the run's own. [`reset`] clears it
//! before a world is built.

use std::cell::RefCell;
use std::ffi::{c_char, c_int, CStr};
use std::io::Write;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Once;

use crate::trace::EngineStop;

/// Different log messages kept per run (each with its count; the others are only counted).
pub const MAX_MESSAGES: usize = 16;

/// Substrings of the assertion conditions that are about a value, not about Box2D's structures (see the module
/// documentation): Box2D's validity tests of numbers, the geometric quantities its collision and time of impact
/// assert on, and mass data.
pub const ON_A_VALUE: &[&str] = &[
    "b2IsValid",
    "b2IsNormalized",
    "b2ValidateHull",
    "b2AABB_Contains",
    "distanceSquared",
    "distance > 0.0f",
    "b2Dot(",
    "b2Length(",
    "b2LengthSquared(",
    "area > FLT_EPSILON",
    "target > tolerance",
    "Cost1 < FLT_MAX",
    "Cost2 < FLT_MAX",
    "radius >= 0.0f",
    "inertia >= 0.0f",
    "Inertia >= 0.0f",
];

/// The starts of the log messages that do not mean Box2D left the scene (see the module documentation).
pub const HARMLESS: &[&str] = &["Pair buffer capacity of "];

/// Whether Box2D logging `message` means it did not simulate the scene (every message not in [`HARMLESS`]).
pub fn fails_the_run(message: &str) -> bool {
    !HARMLESS.iter().any(|h| message.starts_with(h))
}

/// Whether an assertion on `condition` is about a value (Box2D may go on) rather than its structures.
pub fn on_a_value(condition: &str) -> bool {
    ON_A_VALUE.iter().any(|s| condition.contains(s))
}

/// An assertion that failed: condition, source file (its name), line.
type Assertion = (String, String, u32);

#[derive(Default)]
struct Sink {
    assertion: Option<Assertion>,
    /// The first message that fails the run ([`fails_the_run`]), not yet taken.
    warning: Option<String>,
    messages: Vec<(String, usize)>,
    /// Messages beyond the first [`MAX_MESSAGES`] different ones.
    others: usize,
}

thread_local! {
    static SINK: RefCell<Sink> = RefCell::new(Sink::default());
}

/// Assertions and failing warnings kept and not yet taken, on any thread: lets [`take_stop`], called after every
/// step, skip the thread-local when there are none.
static PENDING: AtomicUsize = AtomicUsize::new(0);

/// Copies a C string Box2D passes (valid for the call; null accepted).
///
/// # Safety
/// `p` is null or points to a NUL-terminated string that stays valid for the call.
unsafe fn text(p: *const c_char) -> String {
    if p.is_null() {
        return String::new();
    }
    // SAFETY: the caller's contract.
    unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
}

fn with_sink(f: impl FnOnce(&mut Sink)) {
    // Never panics: not during the thread's teardown, not when re-entered.
    let _ = SINK.try_with(|s| {
        if let Ok(mut s) = s.try_borrow_mut() {
            f(&mut s);
        }
    });
}

unsafe extern "C" fn on_assert(condition: *const c_char, file: *const c_char, line: c_int) -> c_int {
    let go_on = std::panic::catch_unwind(|| {
        // SAFETY: Box2D passes `#condition` and `__FILE__`, literals.
        let (condition, file) = unsafe { (text(condition), text(file)) };
        let file = file.rsplit(['/', '\\']).next().unwrap_or_default().to_string();
        if on_a_value(&condition) {
            with_sink(|s| {
                if s.assertion.is_none() {
                    s.assertion = Some((condition, file, line.max(0) as u32));
                    PENDING.fetch_add(1, Ordering::Relaxed);
                }
            });
            true
        } else {
            let _ = writeln!(
                std::io::stderr(),
                "BOX2D ASSERTION: {condition}, {file}, line {line} (on Box2D's structures: the process stops)"
            );
            false
        }
    });
    match go_on {
        Ok(true) => 0,
        _ => 1,
    }
}

unsafe extern "C" fn on_log(message: *const c_char) {
    let _ = std::panic::catch_unwind(|| {
        // SAFETY: Box2D passes its formatted buffer, valid for the call.
        let message = unsafe { text(message) }.trim_end().to_string();
        with_sink(|s| {
            if s.warning.is_none() && fails_the_run(&message) {
                s.warning = Some(message.clone());
                PENDING.fetch_add(1, Ordering::Relaxed);
            }
            let known = s.messages.iter().position(|(m, _)| *m == message);
            match known {
                Some(k) => s.messages[k].1 += 1,
                None if s.messages.len() < MAX_MESSAGES => s.messages.push((message, 1)),
                None => s.others += 1,
            }
        });
    });
}

/// Installs the hooks, once per process, before any world is built.
pub fn install() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        // SAFETY: both functions have the signatures Box2D declares (`b2AssertFcn`, `b2LogFcn`), never unwind, and
        // are set once, before this process builds a world through this module.
        unsafe {
            boxdd_sys::ffi::b2SetAssertFcn(Some(on_assert));
            boxdd_sys::ffi::b2SetLogFcn(Some(on_log));
        }
    });
}

/// Forgets what the hooks kept on this thread (before a world is built).
pub fn reset() {
    while take_stop().is_some() {}
    with_sink(|s| *s = Sink::default());
}

/// Why the run must stop, if anything happened on this thread since the last [`reset`] or call: the assertion
/// that failed, else the first warning that fails the run.
pub fn take_stop() -> Option<EngineStop> {
    if PENDING.load(Ordering::Relaxed) == 0 {
        return None;
    }
    let mut out = None;
    with_sink(|s| {
        out = match s.assertion.take() {
            Some((condition, file, line)) => Some(EngineStop::Assertion { condition, file, line }),
            None => s.warning.take().map(|message| EngineStop::Warned { message }),
        }
    });
    if out.is_some() {
        PENDING.fetch_sub(1, Ordering::Relaxed);
    }
    out
}

/// The messages Box2D logged on this thread since the last [`reset`] or call, with their counts, and the number
/// of messages not kept.
pub fn take_messages() -> (Vec<(String, usize)>, usize) {
    let mut out = (Vec::new(), 0);
    with_sink(|s| out = (std::mem::take(&mut s.messages), std::mem::take(&mut s.others)));
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The conditions of Box2D 3.2's asserts (manifold.c, solver.c, dynamic_tree.c, body.c, ...) sort as
    /// values or structures.
    #[test]
    fn value_asserts_go_on_and_structural_ones_trap() {
        let values = [
            "result.distanceSquared > 0.0f",
            "b2IsValidVec2( v )",
            "b2IsValidFloat( w )",
            "b2IsValidPosition( origin )",
            "b2IsNormalized( normal )",
            "distanceOutput.distance > 0.0f && b2IsNormalized( distanceOutput.normal )",
            "target > tolerance",
            "area > FLT_EPSILON",
            "b2AABB_Contains( node->aabb, tree->nodes[child1].aabb )",
        ];
        let structures = [
            "world->locked == false",
            "b2Body_IsValid( bodyId )",
            "0 <= proxyId && proxyId < tree->nodeCapacity",
            "contact->setIndex == b2_awakeSet",
            "stackCount < B2_TREE_STACK_SIZE - 1",
            "false",
        ];
        for c in values {
            assert!(on_a_value(c), "{c}");
        }
        for c in structures {
            assert!(!on_a_value(c), "{c}");
        }
    }

    /// The log hook keeps each message once with its count, at most MAX_MESSAGES of them.
    #[test]
    fn messages_are_counted_and_bounded() {
        reset();
        let say = |m: &str| {
            let c = std::ffi::CString::new(m).unwrap();
            // SAFETY: a valid C string for the call.
            unsafe { on_log(c.as_ptr()) }
        };
        for _ in 0..3 {
            say("Pair buffer capacity of 32 exceeded, too many overlaps");
        }
        for k in 0..40 {
            say(&format!("message {k}"));
        }
        let (kept, others) = take_messages();
        println!("{kept:?}, {others} others");
        assert_eq!(kept.len(), MAX_MESSAGES);
        assert_eq!(kept[0].1, 3);
        assert_eq!(kept.iter().map(|(_, n)| n).sum::<usize>() + others, 43);
        assert_eq!(take_messages(), (Vec::new(), 0));
    }

    /// A warning that means Box2D left the scene stops the run (the first one, once); the pair-buffer message,
    /// which drops nothing, does not.
    #[test]
    fn failing_warnings_stop_the_run_and_the_pair_buffer_one_does_not() {
        reset();
        let say = |m: &str| {
            let c = std::ffi::CString::new(m).unwrap();
            // SAFETY: a valid C string for the call.
            unsafe { on_log(c.as_ptr()) }
        };
        say("Pair buffer capacity of 16 exceeded, too many overlaps");
        assert_eq!(take_stop(), None);
        say("unstable: body");
        say("something Box2D 3.3 might say");
        let stop = take_stop();
        println!("{stop:?}");
        assert_eq!(stop, Some(EngineStop::Warned { message: "unstable: body".into() }));
        assert_eq!(take_stop(), None, "taken once");
        assert_eq!(take_messages().0.len(), 3, "all three stay notes");
        assert!(fails_the_run("something Box2D 3.3 might say") && !fails_the_run(HARMLESS[0]));
    }
}
