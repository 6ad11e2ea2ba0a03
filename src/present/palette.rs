//! The colour of each side, the same in figures, pages and the log's 3D panel.

use crate::model::Side;

/// The side's colour, 8-bit RGB: the exact model blue, the like-for-like reference green, each engine its own
/// (its descriptor's; colours of the Tableau 10 palette, the default of matplotlib and most plotting tools).
pub fn side_rgb(side: Side) -> (u8, u8, u8) {
    match side {
        Side::Analytic => (31, 119, 180),
        Side::Reference => (44, 160, 44),
        Side::Engine(id) => crate::engine::descriptor(id).look.colours[0],
    }
}
