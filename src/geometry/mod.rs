//! Geometry: shapes, lines, contact frames. Pure functions of a pose; nothing here steps time.

pub mod contact;
pub mod line;
pub mod proximity;
pub mod shape;

pub use contact::{delassus, ContactFrame};
pub use line::{Line, LineAt, LineMotion};
pub use shape::{ParabolicArc, Shape};
