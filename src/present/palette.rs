//! The colour of each side, the same in figures, pages and the log's 3D panel.

use crate::model::{EngineId, Side};

/// The side's colour, 8-bit RGB: the exact model blue, the like-for-like reference green, rapier2d orange,
/// Box2D purple (colours of the Tableau 10 palette, the default of matplotlib and most plotting tools).
pub const fn side_rgb(side: Side) -> (u8, u8, u8) {
    match side {
        Side::Analytic => (31, 119, 180),
        Side::Reference => (44, 160, 44),
        Side::Engine(EngineId::Rapier2d) => (255, 127, 14),
        Side::Engine(EngineId::Box2d) => (148, 103, 189),
    }
}
