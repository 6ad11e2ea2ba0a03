//! What a figure shows, as data: series of paths or bars, with labels and units. The plotting backend
//! ([`super::plot`]) draws it; the same data is written beside the figure as JSON so that a reader (or a test)
//! can check it against the summary it came from.

use serde::Serialize;

use crate::engine::{Marker, Stroke};
use crate::model::{EngineId, Side};
use crate::present::palette::{self, side_rgb, Rgb};

/// How a series is coloured: by the run it belongs to, or as one of a family; decides its colour everywhere.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Style {
    /// A run of the scene: the exact model, its reference, or an engine.
    Side(Side),
    /// The paper's printed values.
    Paper,
    /// Another analytic law, or any other series of a family (index into a 13-colour qualitative palette).
    Law(usize),
    /// The exact side on obstacle `i` (cold colours, one per obstacle).
    ExactOn(usize),
    /// An engine on obstacle `i` (the engine's own shades, one per obstacle).
    EngineOn(EngineId, usize),
    /// Fixed geometry (the lines).
    Geometry,
}

/// Written as the run's name (`analytic`, `reference`, `rapier2d`), `paper`, `geometry`, or `{"law": i}`,
/// `{"exact-on": i}`, `{"engine-on": [engine, i]}`.
impl Serialize for Style {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let indexed = |key: &str, i: usize, s: S| {
            let mut m = s.serialize_map(Some(1))?;
            m.serialize_entry(key, &i)?;
            m.end()
        };
        match *self {
            Style::Side(side) => s.serialize_str(side.name()),
            Style::Paper => s.serialize_str("paper"),
            Style::Geometry => s.serialize_str("geometry"),
            Style::Law(i) => indexed("law", i, s),
            Style::ExactOn(i) => indexed("exact-on", i, s),
            Style::EngineOn(e, i) => {
                let mut m = s.serialize_map(Some(1))?;
                m.serialize_entry("engine-on", &(e, i))?;
                m.end()
            }
        }
    }
}

/// The exact model under the scene's law.
pub const ANALYTIC: Style = Style::Side(Side::Analytic);
/// The like-for-like reference.
pub const REFERENCE: Style = Style::Side(Side::Reference);

impl Style {
    /// Engine `id`'s own colour.
    pub const fn engine(id: EngineId) -> Style {
        Style::Side(Side::Engine(id))
    }

    /// RGB colour (the palette's, `present::palette`).
    pub fn rgb(self) -> Rgb {
        match self {
            Style::Side(side) => side_rgb(side),
            Style::Paper => palette::PAPER,
            Style::Law(i) => palette::QUALITATIVE[i % palette::QUALITATIVE.len()],
            Style::ExactOn(i) => palette::EXACT_ON[i % palette::EXACT_ON.len()],
            // Each engine's own colour first, then shades of it for further obstacles (its descriptor's).
            Style::EngineOn(id, i) => {
                let colours = crate::engine::descriptor(id).look.colours;
                colours[i % colours.len()]
            }
            Style::Geometry => palette::GEOMETRY,
        }
    }
}

/// How a series is drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Mark {
    /// Each path a polyline.
    Line,
    /// Each path a dashed polyline (the second side of a pair, so overlapping curves stay visible).
    Dashed,
    /// Each path a dotted polyline (a third side beside a solid and a dashed one).
    Dotted,
    /// Each point a filled circle.
    Points,
    /// Each point a cross (the second side of a pair of marker series: tells them apart in greyscale).
    Crosses,
    /// Each point a triangle (a third side of marker series).
    Triangles,
}

/// One legend entry: one or more paths.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Series {
    /// Legend text.
    pub label: String,
    /// Which run it belongs to (decides its colour).
    pub style: Style,
    /// How it is drawn.
    pub mark: Mark,
    /// Its paths in data coordinates, each a list of `[x, y]` points.
    pub paths: Vec<Vec<[f64; 2]>>,
    /// How many points the series had before it was thinned to what the figure can draw (see
    /// [`super::decimate`]); absent when every point is kept.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub raw_points: Option<usize>,
    /// A side's outlines in the motion figure when they are drawn at its first impacts only; absent when every
    /// impact is outlined.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub outlines: Option<Outlines>,
}

impl Series {
    /// A series of `paths`, every point kept, no outline count.
    pub fn new(label: &str, style: Style, mark: Mark, paths: Vec<Vec<[f64; 2]>>) -> Series {
        Series { label: label.into(), style, mark, paths, raw_points: None, outlines: None }
    }
}

/// How many of a side's impacts the motion figure outlines.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct Outlines {
    /// Impacts outlined: the first ones of the run.
    pub outlined: usize,
    /// Impacts of the run.
    pub impacts: usize,
}

/// Grouped bars: one group per category (e.g. an impact), one bar per series in each group.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Bars {
    /// Category labels along the x axis, one per group.
    pub groups: Vec<String>,
    /// The series, each with one bar per group.
    pub series: Vec<BarSeries>,
}

/// One bar per group.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct BarSeries {
    /// Legend text.
    pub label: String,
    /// Which run it belongs to (decides its colour).
    pub style: Style,
    /// One value per group, in group order.
    pub values: Vec<f64>,
}

/// A heat map over rectangular cells, coloured on a sequential scale of `log10(value)`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct HeatMap {
    /// What the colour shows (written beside the colour bar).
    pub metric: String,
    /// The cells.
    pub cells: Vec<HeatCell>,
    /// Legend entry of the cells without a value (drawn in a colour off the scale).
    pub missing: String,
}

/// One cell of a heat map: `[x0, x1] x [y0, y1]` in data coordinates, `None` where there is no value, and the
/// value as written in the cell.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct HeatCell {
    /// `[x0, x1]` (data coordinates).
    pub x: [f64; 2],
    /// `[y0, y1]` (data coordinates).
    pub y: [f64; 2],
    /// The value coloured, `None` where there is none.
    pub value: Option<f64>,
    /// The value as written in the cell.
    pub text: String,
}

/// Rows of markers on a logarithmic axis of ratios, drawn in percent (the suite index's findings): one row per
/// category, one marker per series in each row where it has a value, a row's markers joined by a thin line.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Dots {
    /// The rows, top first.
    pub rows: Vec<DotRow>,
    /// The series, each with one entry per row (in row order), `None` where it has no marker.
    pub series: Vec<DotSeries>,
}

/// One row of a [`Dots`] chart.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct DotRow {
    /// What the row stands for (a finding's key).
    pub key: String,
    /// The row's label on the chart.
    pub label: String,
}

/// One marker per row.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct DotSeries {
    /// Legend text.
    pub label: String,
    /// Which run it belongs to (decides its colour).
    pub style: Style,
    /// How its markers are drawn.
    pub mark: Mark,
    /// One marker per row, in row order.
    pub dots: Vec<Option<Dot>>,
}

/// One marker: a ratio (drawn at `100 * value` %) and where it was measured.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Dot {
    /// The ratio (0.33 is drawn at 33 %).
    pub value: f64,
    /// Where it was measured (for the data file and the reader: `metric in scene`).
    pub at: String,
}

/// A figure: line/point series on x-y axes, grouped bars, rows of markers, or a heat map.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Figure {
    /// File stem (`motion` -> `motion.svg`, `motion.png`, `motion.json`).
    pub name: String,
    /// Title above the chart.
    pub title: String,
    /// x axis label, with its unit.
    pub x_label: String,
    /// y axis label, with its unit.
    pub y_label: String,
    /// Same scale on both axes (for the motion in the plane).
    pub equal_aspect: bool,
    /// The x axis spans at least this range (so that figures over the same run share their time axis).
    pub x_range: Option<[f64; 2]>,
    /// Line and point series (empty for bars or a heat map).
    pub series: Vec<Series>,
    /// Grouped bars, for a bar chart.
    pub bars: Option<Bars>,
    /// A heat map.
    pub heat: Option<HeatMap>,
    /// Rows of markers on a logarithmic axis.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub dots: Option<Dots>,
    /// One sentence under the figure.
    pub caption: String,
}

impl Figure {
    /// An empty line chart named `name` (the file stem) with its title and axis labels.
    pub fn new(name: &str, title: &str, x_label: &str, y_label: &str) -> Figure {
        Figure {
            name: name.into(),
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            equal_aspect: false,
            x_range: None,
            series: Vec::new(),
            bars: None,
            heat: None,
            dots: None,
            caption: String::new(),
        }
    }

    /// Adds a series with a single path.
    pub fn line(mut self, label: &str, style: Style, mark: Mark, points: Vec<[f64; 2]>) -> Figure {
        self.series.push(Series::new(label, style, mark, vec![points]));
        self
    }

    /// Data bounds `(x0, x1, y0, y1)` over every series and heat-map cell.
    pub fn bounds(&self) -> Option<(f64, f64, f64, f64)> {
        let corners = self.heat.iter().flat_map(|h| h.cells.iter()).flat_map(|c| [[c.x[0], c.y[0]], [c.x[1], c.y[1]]]);
        let pts = self
            .series
            .iter()
            .flat_map(|s| s.paths.iter().flatten().copied())
            .chain(corners)
            .chain(self.x_range.iter().flat_map(|r| r.map(|x| [x, f64::NAN])))
            .filter(|p| p[0].is_finite() && !p[1].is_infinite());
        let mut b: Option<(f64, f64, f64, f64)> = None;
        // A point without a finite y widens only the x range (f64::min and max ignore NaN).
        for p in pts {
            b = Some(match b {
                None => (p[0], p[0], p[1], p[1]),
                Some((a, c, d, e)) => (a.min(p[0]), c.max(p[0]), d.min(p[1]), e.max(p[1])),
            });
        }
        b.filter(|b| b.2.is_finite() && b.3.is_finite())
    }
}

/// How an engine's curves are drawn beside the exact side's solid ones (its descriptor's stroke).
pub fn engine_line(id: EngineId) -> Mark {
    match crate::engine::descriptor(id).look.stroke {
        Stroke::Dashed => Mark::Dashed,
        Stroke::Dotted => Mark::Dotted,
    }
}

/// How an engine's markers are drawn beside the exact side's circles (its descriptor's marker).
pub fn engine_marker(id: EngineId) -> Mark {
    match crate::engine::descriptor(id).look.marker {
        Marker::Crosses => Mark::Crosses,
        Marker::Triangles => Mark::Triangles,
    }
}

/// The caption's key to the engines' lines: "dashed: rapier2d; dotted: box2d".
pub fn engines_key(engines: &[EngineId]) -> String {
    let word = |m: Mark| match m {
        Mark::Dotted => "dotted",
        _ => "dashed",
    };
    engines.iter().map(|&e| format!("{}: {e}", word(engine_line(e)))).collect::<Vec<_>>().join("; ")
}
