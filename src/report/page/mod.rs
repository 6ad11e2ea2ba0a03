//! The HTML pages: one per scene and the suite index. Self-contained (inline CSS, no script, no external font or
//! file), and well-formed XML so that any XML parser can check them; the frame, style and number cells are
//! [`crate::present::html`]'s.
//!
//! - `scene`: a scene's page, one function per section;
//! - `verdicts`: an engine's verdict line, findings and metric tables;
//! - `tables`: impact tables and the persistent-contact table;
//! - `index`: the suite index, its first table the findings with one column per engine.

mod index;
mod scene;
mod tables;
mod verdicts;

pub use index::{index_engines, index_page, IndexEngine, IndexRow};
pub use scene::scene_page;
pub use tables::MAX_ROWS;
