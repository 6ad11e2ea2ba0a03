//! Geometry: shapes, lines, contact frames. Pure functions of a pose; nothing here steps time.

pub(crate) mod contact;
pub(crate) mod line;
pub(crate) mod proximity;
pub(crate) mod shape;

pub use contact::{delassus, ContactFrame};
pub use line::{Line, LineAt, LineMotion};
pub use proximity::{contact_frame, gap};
pub use shape::{convex_hull, ParabolicArc, Shape};
