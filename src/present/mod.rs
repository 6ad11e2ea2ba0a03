//! Presenting: everything a person reads, made from what the stages computed (runs, comparisons, verdicts)
//! and never computing it again; the trace's notes and terminations are worded here ([`notes`],
//! [`termination`]). One number formatter ([`number`]), one set of words for verdicts
//! ([`words`]), one page helper ([`html`]), one palette ([`side_rgb`]); the terminal lines, JUnit XML, Markdown
//! and `diff` outputs are built from them.

pub mod diff;
pub mod html;
pub mod junit;
pub mod markdown;
pub mod notes;
pub mod number;
pub mod palette;
pub mod tables;
pub mod terminal;
pub mod termination;
pub mod text;
pub mod words;

pub use number::{num, pct, sig};
pub use palette::side_rgb;
pub use text::printable;
