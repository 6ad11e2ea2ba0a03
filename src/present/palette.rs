//! Every colour of the outputs, 8-bit RGB: each side's, the same in figures, pages and the log's 3D panel, and
//! the figures' families and scales. An engine's colour and its shades for further obstacles are its
//! descriptor's (`engine::Descriptor::look`).

use crate::model::Side;

/// An 8-bit RGB colour.
pub type Rgb = (u8, u8, u8);

/// The exact model's blue.
pub const ANALYTIC: Rgb = (31, 119, 180);

/// The side's colour: the exact model blue, the like-for-like reference green, each engine its own (its
/// descriptor's; colours of the Tableau 10 palette, the default of matplotlib and most plotting tools).
pub fn side_rgb(side: Side) -> Rgb {
    match side {
        Side::Analytic => ANALYTIC,
        Side::Reference => (44, 160, 44),
        Side::Engine(id) => crate::engine::descriptor(id).look.colours[0],
    }
}

/// The exact side on obstacle `i`: cold colours, one per obstacle (`i % 3`), its own blue first.
pub const EXACT_ON: [Rgb; 3] = [ANALYTIC, (23, 160, 175), (44, 140, 44)];

/// The paper's printed values: black, which no other series uses.
pub const PAPER: Rgb = (0, 0, 0);

/// Fixed geometry (the lines): a grey darker than any background.
pub const GEOMETRY: Rgb = (90, 90, 90);

/// A qualitative palette that keeps 13 series apart (after Kelly's colours of maximum contrast, without the
/// engine's orange and the paper's black so that those stay unambiguous beside it).
pub const QUALITATIVE: [Rgb; 13] = [
    (190, 0, 50),
    (0, 136, 86),
    (135, 86, 146),
    (243, 195, 0),
    (0, 103, 165),
    (132, 132, 130),
    (136, 45, 23),
    (141, 182, 0),
    (230, 143, 172),
    (96, 78, 151),
    (161, 202, 241),
    (194, 178, 128),
    (43, 61, 38),
];

/// Viridis at nine even stops: a perceptually uniform sequential scale that also reads in greyscale (heat maps).
pub const VIRIDIS: [Rgb; 9] = [
    (68, 1, 84),
    (71, 45, 123),
    (59, 82, 139),
    (44, 114, 142),
    (33, 145, 140),
    (40, 174, 128),
    (94, 201, 98),
    (173, 220, 48),
    (253, 231, 37),
];

/// A heat map's cells without a value: a light grey off the sequential scale.
pub const NO_VALUE: Rgb = (215, 215, 215);
