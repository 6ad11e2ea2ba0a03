//! What a figure shows, as data: series of paths or bars, with labels and units. The plotting backend
//! ([`super::plot`]) draws it; the same data is written beside the figure as JSON so that a reader (or a test)
//! can check it against the summary it came from.

use serde::Serialize;

/// Which run a series belongs to; decides its colour everywhere.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Side {
    /// The analytic model with the scene's own law.
    Analytic,
    /// The like-for-like analytic reference (Newton + Coulomb).
    Reference,
    /// rapier2d.
    Engine,
    /// The paper's printed values.
    Paper,
    /// Another analytic law (index into a palette).
    Law(usize),
    /// Fixed geometry (the lines).
    Geometry,
}

impl Side {
    /// RGB colour.
    pub fn rgb(self) -> (u8, u8, u8) {
        const LAWS: [(u8, u8, u8); 12] = [
            (148, 103, 189),
            (140, 86, 75),
            (227, 119, 194),
            (127, 127, 127),
            (188, 189, 34),
            (23, 190, 207),
            (174, 199, 232),
            (255, 187, 120),
            (152, 223, 138),
            (255, 152, 150),
            (197, 176, 213),
            (196, 156, 148),
        ];
        match self {
            Side::Analytic => (31, 119, 180),
            Side::Reference => (44, 160, 44),
            Side::Engine => (255, 127, 14),
            Side::Paper => (0, 0, 0),
            Side::Law(i) => LAWS[i % LAWS.len()],
            Side::Geometry => (90, 90, 90),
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
    /// Each point a marker.
    Points,
}

/// One legend entry: one or more paths.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Series {
    pub label: String,
    pub side: Side,
    pub mark: Mark,
    pub paths: Vec<Vec<[f64; 2]>>,
}

/// Grouped bars: one group per category (e.g. an impact), one bar per series in each group.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Bars {
    pub groups: Vec<String>,
    pub series: Vec<BarSeries>,
}

/// One bar per group.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct BarSeries {
    pub label: String,
    pub side: Side,
    pub values: Vec<f64>,
}

/// A figure: either line/point series on x-y axes, or grouped bars.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Figure {
    /// File stem (`motion` -> `motion.svg`, `motion.png`, `motion.json`).
    pub name: String,
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    /// Same scale on both axes (for the motion in the plane).
    pub equal_aspect: bool,
    pub series: Vec<Series>,
    pub bars: Option<Bars>,
    /// One sentence under the figure.
    pub caption: String,
}

impl Figure {
    pub fn new(name: &str, title: &str, x_label: &str, y_label: &str) -> Figure {
        Figure {
            name: name.into(),
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            equal_aspect: false,
            series: Vec::new(),
            bars: None,
            caption: String::new(),
        }
    }

    /// Adds a series with a single path.
    pub fn line(mut self, label: &str, side: Side, mark: Mark, points: Vec<[f64; 2]>) -> Figure {
        self.series.push(Series { label: label.into(), side, mark, paths: vec![points] });
        self
    }

    /// Data bounds `(x0, x1, y0, y1)` over every series, or of the bars.
    pub fn bounds(&self) -> Option<(f64, f64, f64, f64)> {
        let pts =
            self.series.iter().flat_map(|s| s.paths.iter().flatten()).filter(|p| p[0].is_finite() && p[1].is_finite());
        let mut b: Option<(f64, f64, f64, f64)> = None;
        for p in pts {
            b = Some(match b {
                None => (p[0], p[0], p[1], p[1]),
                Some((a, c, d, e)) => (a.min(p[0]), c.max(p[0]), d.min(p[1]), e.max(p[1])),
            });
        }
        b
    }
}
