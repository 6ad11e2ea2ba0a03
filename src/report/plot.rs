//! The plotting backend: draws a [`Figure`] with plotters, as SVG (for the page) and PNG (for documents).
//! The only module that knows plotters. Text uses DejaVu Sans, embedded in the binary (crate `dejavu`), so
//! figures look the same on every machine and need no system fonts.
//!
//! Layout: the chart on top, the legend in a band below it (never over the data), a colour bar to the right of
//! a heat map. In the SVG every data series is its own `<g class="series" data-label=... data-mark=...>` and the
//! legend is `<g class="legend">`, so that a test can find them in the rendered document.

use std::sync::Once;

use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::figure::{Bars, Dots, Figure, HeatMap, Mark, Style};
use crate::present::number::{percent_tick, percent_value, short, tick};
use crate::present::palette;

/// Width of every figure (px).
pub const WIDTH: u32 = 900;
/// Height of every figure's chart (px); the legend band below adds to the figure's height.
pub const CHART_HEIGHT: u32 = 560;
/// Width of the colour bar beside a heat map.
const COLOUR_BAR: u32 = 170;
const LEGEND_FONT: u32 = 13;
const LEGEND_ROW: u32 = 20;
/// Swatch and gap before a legend label (px).
const SWATCH: u32 = 34;

fn register_font() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        // The embedded font is valid TrueType; a failure here would be a packaging bug.
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, dejavu::sans::regular());
    });
}

/// How a legend entry's sample is drawn.
#[derive(Clone, Copy, PartialEq)]
enum Swatch {
    Mark(Mark),
    Bar,
    Missing,
}

struct Entry {
    label: String,
    color: RGBColor,
    swatch: Swatch,
}

fn rgb(style: Style) -> RGBColor {
    let (r, g, b) = style.rgb();
    RGBColor(r, g, b)
}

fn entries(fig: &Figure) -> Vec<Entry> {
    let mut out: Vec<Entry> = fig
        .series
        .iter()
        .filter(|s| !s.label.is_empty())
        .map(|s| Entry { label: s.label.clone(), color: rgb(s.style), swatch: Swatch::Mark(s.mark) })
        .collect();
    if let Some(b) = &fig.bars {
        out.extend(b.series.iter().map(|s| Entry { label: s.label.clone(), color: rgb(s.style), swatch: Swatch::Bar }));
    }
    if let Some(d) = &fig.dots {
        if joined(d) {
            out.push(Entry { label: JOINED.into(), color: rgb(Style::Geometry), swatch: Swatch::Mark(Mark::Line) });
        }
        out.extend(d.series.iter().map(|s| Entry {
            label: s.label.clone(),
            color: rgb(s.style),
            swatch: Swatch::Mark(s.mark),
        }));
    }
    if let Some(h) = fig.heat.as_ref().filter(|h| h.cells.iter().any(|c| c.value.is_none())) {
        out.push(Entry { label: h.missing.clone(), color: MISSING, swatch: Swatch::Missing });
    }
    out
}

/// Legend grid: `(columns, column width, rows)`.
fn legend_grid(entries: &[Entry]) -> (u32, u32, u32) {
    if entries.is_empty() {
        return (1, WIDTH, 0);
    }
    register_font();
    let font = ("sans-serif", LEGEND_FONT).into_font();
    let widest = entries.iter().map(|e| font.box_size(&e.label).map_or(8 * e.label.len() as u32, |b| b.0)).max();
    let column = widest.unwrap_or(0) + SWATCH + 18;
    let columns = ((WIDTH - 24) / column).clamp(1, entries.len() as u32);
    let rows = (entries.len() as u32).div_ceil(columns);
    (columns, column, rows)
}

/// Height of `fig`'s chart: [`CHART_HEIGHT`], or for rows of markers enough for each row's label and values.
fn chart_height(fig: &Figure) -> u32 {
    match &fig.dots {
        Some(d) => 110 + DOT_ROW * d.rows.len().max(4) as u32,
        None => CHART_HEIGHT,
    }
}

/// Pixel size of `fig`: the chart plus the legend band.
pub fn size(fig: &Figure) -> (u32, u32) {
    let (_, _, rows) = legend_grid(&entries(fig));
    (WIDTH, chart_height(fig) + if rows > 0 { rows * LEGEND_ROW + 16 } else { 0 })
}

/// What one drawing pass draws.
#[derive(Clone, Copy, PartialEq)]
enum Layer {
    /// Everything (the PNG).
    All,
    /// Background, axes, grid, title, colour bar.
    Base,
    /// The k-th data layer (see [`data_layers`]).
    Data(usize),
    Legend,
}

impl Layer {
    fn base(self) -> bool {
        matches!(self, Layer::All | Layer::Base)
    }
    fn data(self, k: usize) -> bool {
        self == Layer::All || self == Layer::Data(k)
    }
}

/// The data layers of a figure, `(label, mark name)`: its series, its bar series, or its heat-map cells.
fn data_layers(fig: &Figure) -> Vec<(String, &'static str)> {
    let name = |m: Mark| match m {
        Mark::Line => "line",
        Mark::Dashed => "dashed",
        Mark::Dotted => "dotted",
        Mark::Points => "points",
        Mark::Crosses => "crosses",
        Mark::Triangles => "triangles",
    };
    if let Some(b) = &fig.bars {
        b.series.iter().map(|s| (s.label.clone(), "bars")).collect()
    } else if let Some(d) = &fig.dots {
        let join = joined(d).then(|| (JOINED.to_string(), "geometry"));
        join.into_iter().chain(d.series.iter().map(|s| (s.label.clone(), name(s.mark)))).collect()
    } else if let Some(h) = &fig.heat {
        vec![(h.metric.clone(), "heat")]
    } else {
        fig.series
            .iter()
            .map(|s| (s.label.clone(), if s.style == Style::Geometry { "geometry" } else { name(s.mark) }))
            .collect()
    }
}

fn render_svg(fig: &Figure, layer: Layer) -> Result<String, String> {
    let mut out = String::new();
    {
        let root = SVGBackend::with_string(&mut out, size(fig)).into_drawing_area();
        draw(&root, fig, layer)?;
        root.present().map_err(|e| e.to_string())?;
    }
    // The elements only, without the document's own <svg> element.
    let start = out.find("<svg").and_then(|i| out[i..].find('>').map(|j| i + j + 1)).unwrap_or(0);
    let end = out.rfind("</svg>").unwrap_or(out.len());
    Ok(out[start..end].trim_matches('\n').to_string() + "\n")
}

/// Draws `fig` as an SVG document, one group per data layer and one for the legend.
pub fn svg(fig: &Figure) -> Result<String, String> {
    register_font();
    let (w, h) = size(fig);
    let mut doc =
        format!("<svg width=\"{w}\" height=\"{h}\" viewBox=\"0 0 {w} {h}\" xmlns=\"http://www.w3.org/2000/svg\">\n");
    doc.push_str(&render_svg(fig, Layer::Base)?);
    for (k, (label, mark)) in data_layers(fig).iter().enumerate() {
        doc.push_str(&format!(
            "<g class=\"series\" data-label=\"{}\" data-mark=\"{mark}\">\n",
            crate::present::html::esc(label)
        ));
        doc.push_str(&render_svg(fig, Layer::Data(k))?);
        doc.push_str("</g>\n");
    }
    if !entries(fig).is_empty() {
        doc.push_str("<g class=\"legend\">\n");
        doc.push_str(&render_svg(fig, Layer::Legend)?);
        doc.push_str("</g>\n");
    }
    doc.push_str("</svg>\n");
    Ok(doc)
}

/// Draws `fig` into a PNG file.
pub fn png(fig: &Figure) -> Result<Vec<u8>, String> {
    register_font();
    let (w, h) = size(fig);
    let mut rgb = vec![0u8; 3 * w as usize * h as usize];
    {
        let root = BitMapBackend::with_buffer(&mut rgb, (w, h)).into_drawing_area();
        draw(&root, fig, Layer::All)?;
        root.present().map_err(|e| format!("{}: {e}", fig.name))?;
    }
    // Encoded here rather than by the backend, so that the bytes go through the one atomic write every output
    // uses.
    let mut out = Vec::new();
    let mut enc = png::Encoder::new(&mut out, w, h);
    enc.set_color(png::ColorType::Rgb);
    enc.set_depth(png::BitDepth::Eight);
    enc.set_compression(png::Compression::Fast);
    // Paeth on every row rather than the best of five per row: the same files within 3 % (figures are mostly
    // flat colour) for 12 % less CPU in the whole suite (adaptive 1.41 s, Paeth 1.23 s of CPU, `--no-log`,
    // mean of 5; Up makes files 5x larger, no filter 9x).
    enc.set_filter(png::FilterType::Paeth);
    enc.set_adaptive_filter(png::AdaptiveFilterType::NonAdaptive);
    let mut writer = enc.write_header().map_err(|e| format!("{}: {e}", fig.name))?;
    writer.write_image_data(&rgb).map_err(|e| format!("{}: {e}", fig.name))?;
    writer.finish().map_err(|e| format!("{}: {e}", fig.name))?;
    Ok(out)
}

/// Whether paths `a` lie on paths `b` to within a tenth of a pixel of a plot `height` high in data units (about
/// 500 pixels): same points in x, the same y to the eye.
fn covers(a: &[Vec<[f64; 2]>], b: &[Vec<[f64; 2]>], height: f64) -> bool {
    let tol = height / 5000.0;
    !b.is_empty()
        && a.len() == b.len()
        && a.iter().zip(b).all(|(p, q)| {
            p.len() == q.len() && p.iter().zip(q).all(|(u, v)| u[0] == v[0] && (u[1] - v[1]).abs() <= tol)
        })
}

/// Padded data range; a degenerate range is widened so that the axes exist.
fn padded(lo: f64, hi: f64) -> (f64, f64) {
    let span = hi - lo;
    let pad = if span > 0.0 { 0.05 * span } else { 0.5 * lo.abs().max(1.0) };
    (lo - pad, hi + pad)
}

/// The axes of a chart over `(x0, x1, y0, y1)`: labels, ticks, and the grid where `grid`.
fn axes<DB: DrawingBackend>(
    chart: &mut ChartContext<'_, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
    fig: &Figure,
    (x0, x1, y0, y1): (f64, f64, f64, f64),
    grid: bool,
) -> Result<(), String> {
    let mut mesh = chart.configure_mesh();
    if !grid {
        mesh.disable_mesh();
    }
    mesh.x_desc(fig.x_label.as_str())
        .y_desc(fig.y_label.as_str())
        .x_label_formatter(&|v| tick(*v, x1 - x0))
        .y_label_formatter(&|v| tick(*v, y1 - y0))
        .label_style(("sans-serif", 13))
        .draw()
        .map_err(|x| x.to_string())
}

fn draw<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, fig: &Figure, layer: Layer) -> Result<(), String> {
    let e = |x: DrawingAreaErrorKind<DB::ErrorType>| x.to_string();
    if layer.base() {
        root.fill(&WHITE).map_err(e)?;
    }
    let (chart_area, legend_area) = root.split_vertically(chart_height(fig));
    if layer == Layer::All || layer == Layer::Legend {
        draw_legend(&legend_area, &entries(fig))?;
    }
    if let Some(bars) = &fig.bars {
        return draw_bars(&chart_area, fig, bars, layer);
    }
    if let Some(heat) = &fig.heat {
        return draw_heat(&chart_area, fig, heat, layer);
    }
    if let Some(dots) = &fig.dots {
        return draw_dots(&chart_area, fig, dots, layer);
    }
    let Some((x0, x1, y0, y1)) = fig.bounds() else { return Ok(()) };
    let (mut x0, mut x1) = padded(x0, x1);
    let (mut y0, mut y1) = padded(y0, y1);
    if fig.equal_aspect {
        // Plot area is about (WIDTH - 90) x (CHART_HEIGHT - 100) pixels.
        let aspect = (WIDTH as f64 - 90.0) / (CHART_HEIGHT as f64 - 100.0);
        let (w, h) = (x1 - x0, y1 - y0);
        if w / h > aspect {
            let extra = w / aspect - h;
            y0 -= extra / 2.0;
            y1 += extra / 2.0;
        } else {
            let extra = h * aspect - w;
            x0 -= extra / 2.0;
            x1 += extra / 2.0;
        }
    }
    let mut chart = ChartBuilder::on(&chart_area)
        .caption(&fig.title, ("sans-serif", 20).into_font().color(&BLACK.mix(if layer.base() { 1.0 } else { 0.0 })))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(80)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(e)?;
    if layer.base() {
        axes(&mut chart, fig, (x0, x1, y0, y1), true)?;
    }
    for (k, s) in fig.series.iter().enumerate().filter(|(k, _)| layer.data(*k)) {
        let color = rgb(s.style);
        // A solid curve that a later solid curve covers exactly (two platforms both at zero gap) is drawn wide,
        // so that it shows as a border around the one on top instead of vanishing under it.
        let covered = s.mark == Mark::Line
            && fig.series[k + 1..].iter().any(|t| t.mark == Mark::Line && covers(&t.paths, &s.paths, y1 - y0));
        let style = color.stroke_width(match s.style {
            Style::Geometry => 1,
            _ if covered => 6,
            _ => 2,
        });
        for path in &s.paths {
            let pts = path.iter().map(|p| (p[0], p[1]));
            let stretch = dash_stretch(&chart, path);
            match s.mark {
                // A path of one point draws no line: mark it, so that no datum vanishes.
                Mark::Line | Mark::Dashed | Mark::Dotted if path.len() == 1 => {
                    chart.draw_series(pts.map(|p| Circle::new(p, 2, color.filled()))).map_err(e)?;
                }
                Mark::Line => {
                    chart.draw_series(LineSeries::new(pts, style)).map_err(e)?;
                }
                Mark::Dashed => {
                    chart.draw_series(DashedLineSeries::new(pts, 7 * stretch, 5 * stretch, style)).map_err(e)?;
                }
                Mark::Dotted => {
                    chart.draw_series(DashedLineSeries::new(pts, 2 * stretch, 4 * stretch, style)).map_err(e)?;
                }
                Mark::Points => {
                    chart.draw_series(pts.map(|p| Circle::new(p, 4, color.filled()))).map_err(e)?;
                }
                Mark::Crosses => {
                    chart.draw_series(pts.map(|p| Cross::new(p, 5, color.stroke_width(2)))).map_err(e)?;
                }
                Mark::Triangles => {
                    chart.draw_series(pts.map(|p| TriangleMarker::new(p, 5, color.filled()))).map_err(e)?;
                }
            }
        }
    }
    Ok(())
}

/// Dashes one dashed or dotted path is drawn with at most: each is an element of the SVG, and a thinned curve
/// that runs up and down every pixel column is millions of pixels long (a 40 MB gap figure).
const MAX_DASHES: f64 = 5000.0;

/// How much longer than usual the dashes and gaps of `path` are drawn so that it has at most [`MAX_DASHES`] of
/// them (1 for any curve shorter than about 30,000 pixels, 33 widths of the figure).
fn dash_stretch<DB: DrawingBackend>(
    chart: &ChartContext<'_, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
    path: &[[f64; 2]],
) -> u32 {
    let px: Vec<(i32, i32)> = path.iter().map(|p| chart.backend_coord(&(p[0], p[1]))).collect();
    let length: f64 = px.windows(2).map(|w| f64::from(w[1].0 - w[0].0).hypot(f64::from(w[1].1 - w[0].1))).sum();
    // The shortest period drawn (the dotted one: 2 + 4 px).
    (length / 6.0 / MAX_DASHES).ceil().clamp(1.0, 1e6) as u32
}

/// The legend band: entries in rows of equal columns, each a sample of the mark and its label.
fn draw_legend<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, entries: &[Entry]) -> Result<(), String> {
    let e = |x: DrawingAreaErrorKind<DB::ErrorType>| x.to_string();
    if entries.is_empty() {
        return Ok(());
    }
    let (columns, column, rows) = legend_grid(entries);
    let width = (columns * column).min(WIDTH - 16);
    let left = ((WIDTH - width) / 2) as i32;
    let box_ =
        Rectangle::new([(left - 6, 4), (left + width as i32 + 6, (rows * LEGEND_ROW + 10) as i32)], BLACK.mix(0.4));
    area.draw(&box_).map_err(e)?;
    let text = ("sans-serif", LEGEND_FONT).into_font().color(&BLACK).pos(Pos::new(HPos::Left, VPos::Center));
    for (k, entry) in entries.iter().enumerate() {
        let (row, col) = (k as u32 / columns, k as u32 % columns);
        let x = left + (col * column) as i32;
        let y = (14 + row * LEGEND_ROW) as i32;
        let c = entry.color;
        match entry.swatch {
            Swatch::Mark(Mark::Line) => area.draw(&PathElement::new(vec![(x, y), (x + 24, y)], c.stroke_width(2))),
            Swatch::Mark(Mark::Dashed) => {
                for d in [0, 10, 20] {
                    area.draw(&PathElement::new(vec![(x + d, y), (x + d + 6, y)], c.stroke_width(2))).map_err(e)?;
                }
                Ok(())
            }
            Swatch::Mark(Mark::Dotted) => {
                for d in [0, 6, 12, 18] {
                    area.draw(&PathElement::new(vec![(x + d, y), (x + d + 2, y)], c.stroke_width(2))).map_err(e)?;
                }
                Ok(())
            }
            Swatch::Mark(Mark::Points) => area.draw(&Circle::new((x + 12, y), 4, c.filled())),
            Swatch::Mark(Mark::Crosses) => area.draw(&Cross::new((x + 12, y), 5, c.stroke_width(2))),
            Swatch::Mark(Mark::Triangles) => area.draw(&TriangleMarker::new((x + 12, y), 5, c.filled())),
            Swatch::Bar => area.draw(&Rectangle::new([(x + 4, y - 6), (x + 20, y + 6)], c.filled())),
            Swatch::Missing => {
                area.draw(&Rectangle::new([(x + 4, y - 6), (x + 20, y + 6)], c.filled())).map_err(e)?;
                area.draw(&Cross::new((x + 12, y), 5, BLACK.stroke_width(1)))
            }
        }
        .map_err(e)?;
        area.draw(&Text::new(entry.label.clone(), (x + SWATCH as i32, y), text.clone())).map_err(e)?;
    }
    Ok(())
}

/// Where a bar chart's value axis is cut, if one bar would flatten the rest: at four times the 75th percentile
/// of the nonzero magnitudes, when some bar exceeds that.
pub fn bar_cut(bars: &Bars) -> Option<f64> {
    let mut m: Vec<f64> = bars
        .series
        .iter()
        .flat_map(|s| s.values.iter())
        .map(|v| v.abs())
        .filter(|v| v.is_finite() && *v > 0.0)
        .collect();
    if m.len() < 3 {
        return None;
    }
    m.sort_by(f64::total_cmp);
    let cut = 4.0 * m[(3 * (m.len() - 1)) / 4];
    (m[m.len() - 1] > cut).then_some(cut)
}

fn draw_bars<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    fig: &Figure,
    bars: &Bars,
    layer: Layer,
) -> Result<(), String> {
    let e = |x: DrawingAreaErrorKind<DB::ErrorType>| x.to_string();
    let cut = bar_cut(bars);
    let clip = |v: f64| cut.map_or(v, |c| v.clamp(-c, c));
    let values = bars.series.iter().flat_map(|s| s.values.iter().copied()).filter(|v| v.is_finite()).map(clip);
    let (lo, hi) = values.fold((0.0f64, 0.0f64), |(a, b), v| (a.min(v), b.max(v)));
    let (y0, y1) = padded(lo, hi);
    let n = bars.groups.len().max(1);
    let groups = bars.groups.clone();
    let mut chart = ChartBuilder::on(root)
        .caption(&fig.title, ("sans-serif", 20).into_font().color(&BLACK.mix(if layer.base() { 1.0 } else { 0.0 })))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(80)
        .build_cartesian_2d(-0.5f64..(n as f64 - 0.5), y0..y1)
        .map_err(e)?;
    if layer.base() {
        let y_desc = match cut {
            Some(c) => format!("{} (axis cut at {})", fig.y_label, short(c)),
            None => fig.y_label.clone(),
        };
        chart
            .configure_mesh()
            .disable_x_mesh()
            .x_labels(n)
            .x_label_formatter(&|x| {
                let i = x.round();
                if (x - i).abs() < 1e-6 && i >= 0.0 {
                    groups.get(i as usize).cloned().unwrap_or_default()
                } else {
                    String::new()
                }
            })
            .x_desc(fig.x_label.as_str())
            .y_desc(y_desc)
            .y_label_formatter(&|v| tick(*v, y1 - y0))
            .label_style(("sans-serif", 13))
            .draw()
            .map_err(e)?;
    }
    let k = bars.series.len().max(1) as f64;
    let width = 0.8 / k;
    // The height of a zero bar, so that a zero reads as a zero and not as a missing value.
    let tick = 0.004 * (y1 - y0);
    let label = ("sans-serif", 11).into_font().transform(FontTransform::Rotate90).color(&BLACK);
    for (j, s) in bars.series.iter().enumerate().filter(|(j, _)| layer.data(*j)) {
        let color = rgb(s.style);
        for (g, &v) in s.values.iter().enumerate().filter(|(_, v)| v.is_finite()) {
            let left = g as f64 - 0.4 + j as f64 * width;
            let right = left + width * 0.9;
            let top = if v.abs() < tick { tick.copysign(v) } else { clip(v) };
            chart.draw_series([Rectangle::new([(left, 0.0), (right, top)], color.filled())]).map_err(e)?;
            if clip(v) != v {
                // A white break across the cut bar, below its value written beside it.
                let b = 0.6 * top;
                chart.draw_series([Rectangle::new([(left, b), (right, b - 0.03 * top)], WHITE.filled())]).map_err(e)?;
                chart
                    .draw_series([Text::new(format!("{} (cut)", short(v)), (right, top), label.clone())])
                    .map_err(e)?;
            }
        }
    }
    Ok(())
}

/// Colour of heat-map cells without a value.
const MISSING: RGBColor = RGBColor(palette::NO_VALUE.0, palette::NO_VALUE.1, palette::NO_VALUE.2);

/// Viridis ([`palette::VIRIDIS`]) at `u` in [0, 1], between its stops linearly.
fn viridis(u: f64) -> RGBColor {
    const STOPS: [(u8, u8, u8); 9] = palette::VIRIDIS;
    let x = u.clamp(0.0, 1.0) * (STOPS.len() - 1) as f64;
    let i = (x.floor() as usize).min(STOPS.len() - 2);
    let f = x - i as f64;
    let mix = |a: u8, b: u8| (a as f64 + f * (b as f64 - a as f64)).round() as u8;
    let (a, b) = (STOPS[i], STOPS[i + 1]);
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// The `log10` range of a heat map's values, widened to whole decades.
fn heat_range(heat: &HeatMap) -> (f64, f64) {
    let logs = heat.cells.iter().filter_map(|c| c.value).filter(|v| *v > 0.0 && v.is_finite()).map(f64::log10);
    let (lo, hi) = logs.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)));
    if lo > hi {
        (-3.0, 0.0)
    } else {
        (lo.floor(), hi.ceil().max(lo.floor() + 1.0))
    }
}

fn draw_heat<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    fig: &Figure,
    heat: &HeatMap,
    layer: Layer,
) -> Result<(), String> {
    let e = |x: DrawingAreaErrorKind<DB::ErrorType>| x.to_string();
    let Some((x0, x1, y0, y1)) = fig.bounds() else { return Ok(()) };
    let (map_area, bar_area) = root.split_horizontally(WIDTH - COLOUR_BAR);
    let (lo, hi) = heat_range(heat);
    let colour = |v: f64| viridis((v.max(f64::MIN_POSITIVE).log10().max(lo) - lo) / (hi - lo));
    let mut chart = ChartBuilder::on(&map_area)
        .caption(&fig.title, ("sans-serif", 18).into_font().color(&BLACK.mix(if layer.base() { 1.0 } else { 0.0 })))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(e)?;
    if layer.base() {
        axes(&mut chart, fig, (x0, x1, y0, y1), false)?;
        // The colour bar: the scale in decades, and the name of the metric along it.
        let mut bar = ChartBuilder::on(&bar_area)
            .margin_top(44)
            .margin_bottom(52)
            .margin_right(66)
            .y_label_area_size(0)
            .right_y_label_area_size(44)
            .build_cartesian_2d(0.0..1.0, lo..hi)
            .map_err(e)?;
        bar.configure_mesh()
            .disable_mesh()
            .disable_x_axis()
            .y_labels((hi - lo) as usize + 1)
            .y_label_formatter(&|v| format!("1e{}", v.round()))
            .label_style(("sans-serif", 12))
            .draw()
            .map_err(e)?;
        let steps = 64;
        bar.draw_series((0..steps).map(|k| {
            let (a, b) = (lo + (hi - lo) * k as f64 / steps as f64, lo + (hi - lo) * (k + 1) as f64 / steps as f64);
            Rectangle::new([(0.0, a), (1.0, b)], viridis((k as f64 + 0.5) / steps as f64).filled())
        }))
        .map_err(e)?;
        // The metric's name along the bar, centred on it (rotated text runs upwards from its anchor).
        let (w, h) = bar_area.dim_in_pixel();
        let font = ("sans-serif", 13).into_font();
        let length = font.box_size(&heat.metric).map_or(0, |b| b.0) as i32;
        let name = font.transform(FontTransform::Rotate270).color(&BLACK);
        bar_area.draw(&Text::new(heat.metric.clone(), (w as i32 - 22, (h as i32 + length) / 2), name)).map_err(e)?;
    }
    if layer.data(0) {
        let text = ("sans-serif", 12).into_font().color(&BLACK).pos(Pos::new(HPos::Center, VPos::Center));
        for c in &heat.cells {
            let fill = c.value.map_or(MISSING, colour);
            chart.draw_series([Rectangle::new([(c.x[0], c.y[0]), (c.x[1], c.y[1])], fill.filled())]).map_err(e)?;
            let dark = c.value.is_some_and(|v| (v.max(f64::MIN_POSITIVE).log10() - lo) / (hi - lo) < 0.6);
            let centre = (0.5 * (c.x[0] + c.x[1]), 0.5 * (c.y[0] + c.y[1]));
            let label = if c.value.is_none() { "missed".to_string() } else { c.text.clone() };
            chart
                .draw_series([Text::new(label, centre, text.clone().color(if dark { &WHITE } else { &BLACK }))])
                .map_err(e)?;
        }
    }
    Ok(())
}

/// Height of one row of a [`Dots`] chart (px): the row's label, and a marker's value above and below it.
const DOT_ROW: u32 = 36;

/// How far a [`Dots`] chart's axis runs past its last decade (a factor): room for a value right of its marker.
const RIGHT_ROOM: f64 = 3.0;

/// Legend text of the thin line that joins a row's markers.
const JOINED: &str = "joined: a finding both engines show";

/// Whether some row of `d` has more than one marker (and so a line joining them).
fn joined(d: &Dots) -> bool {
    (0..d.rows.len()).any(|i| d.series.iter().filter(|s| s.dots.get(i).is_some_and(Option::is_some)).count() > 1)
}

/// The decades `[10^a, 10^b]` around the positive finite values, at least one decade wide.
fn decades(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let logs = values.filter(|v| *v > 0.0 && v.is_finite()).map(f64::log10);
    let (lo, hi) = logs.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)));
    if lo > hi {
        return (0.01, 1.0);
    }
    let (a, b) = (lo.floor(), hi.ceil());
    (10f64.powf(a), 10f64.powf(if b > a { b } else { a + 1.0 }))
}

fn draw_dots<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    fig: &Figure,
    dots: &Dots,
    layer: Layer,
) -> Result<(), String> {
    let e = |x: DrawingAreaErrorKind<DB::ErrorType>| x.to_string();
    let values = dots.series.iter().flat_map(|s| s.dots.iter().flatten()).map(|d| d.value);
    let (lo, hi) = decades(values);
    let n = dots.rows.len().max(1);
    let label_font = ("sans-serif", 13).into_font();
    let widest =
        dots.rows.iter().map(|r| label_font.box_size(&r.label).map_or(8 * r.label.len() as u32, |b| b.0)).max();
    let mut chart = ChartBuilder::on(root)
        .caption(&fig.title, ("sans-serif", 20).into_font().color(&BLACK.mix(if layer.base() { 1.0 } else { 0.0 })))
        .margin(12)
        .margin_right(28)
        .x_label_area_size(44)
        .y_label_area_size(widest.unwrap_or(0).min(WIDTH / 2) + 16)
        // A little room before the first decade, so that a marker on it is not cut by the frame, and half a decade
        // after the last for the value written right of its marker.
        .build_cartesian_2d((lo / 1.25..hi * RIGHT_ROOM).log_scale(), -0.5f64..(n as f64 - 0.5))
        .map_err(e)?;
    // Row i from the top.
    let y = |i: usize| (n - 1 - i) as f64;
    if layer.base() {
        let decade_count = (hi / lo).log10().round() as usize + 1;
        chart
            .configure_mesh()
            .disable_y_mesh()
            .y_labels(0)
            .x_labels(decade_count)
            .x_max_light_lines(0)
            .x_label_formatter(&|v| percent_tick(*v))
            .x_desc(fig.x_label.as_str())
            .label_style(("sans-serif", 13))
            .axis_desc_style(("sans-serif", 14))
            .draw()
            .map_err(e)?;
        // Minor lines at 2..9 of each decade, and a guide along each row.
        let light = BLACK.mix(0.06);
        let mut decade = lo;
        while decade < hi {
            let minor = (2..10).map(|k| decade * k as f64);
            chart
                .draw_series(minor.map(|x| PathElement::new(vec![(x, -0.5), (x, n as f64 - 0.5)], light)))
                .map_err(e)?;
            decade *= 10.0;
        }
        let guide = BLACK.mix(0.15);
        chart
            .draw_series((0..n).map(|i| PathElement::new(vec![(lo / 1.25, y(i)), (hi * RIGHT_ROOM, y(i))], guide)))
            .map_err(e)?;
        let text = label_font.color(&BLACK).pos(Pos::new(HPos::Right, VPos::Center));
        for (i, r) in dots.rows.iter().enumerate() {
            let (px, py) = chart.backend_coord(&(lo / 1.25, y(i)));
            root.draw(&Text::new(r.label.clone(), (px - 8, py), text.clone())).map_err(e)?;
        }
    }
    let join = joined(dots);
    if join && layer.data(0) {
        for i in 0..n {
            let row: Vec<f64> =
                dots.series.iter().filter_map(|s| s.dots.get(i).cloned().flatten()).map(|d| d.value).collect();
            if row.len() > 1 {
                let (a, b) = row.iter().fold((f64::INFINITY, 0.0f64), |(a, b), v| (a.min(*v), b.max(*v)));
                let line = LineSeries::new([(a, y(i)), (b, y(i))], rgb(Style::Geometry).stroke_width(1));
                chart.draw_series(line).map_err(e)?;
            }
        }
    }
    let value_font = ("sans-serif", 12).into_font();
    for (_, s) in dots.series.iter().enumerate().filter(|(k, _)| layer.data(k + usize::from(join))) {
        let color = rgb(s.style);
        for (i, d) in s.dots.iter().enumerate() {
            let Some(d) = d.as_ref().filter(|d| d.value > 0.0 && d.value.is_finite()) else { continue };
            let p = (d.value, y(i));
            match s.mark {
                Mark::Crosses => chart.draw_series([Cross::new(p, 6, color.stroke_width(2))]).map_err(e)?,
                Mark::Triangles => chart.draw_series([TriangleMarker::new(p, 7, color.filled())]).map_err(e)?,
                _ => chart.draw_series([Circle::new(p, 5, color.filled())]).map_err(e)?,
            };
            // The value beside its marker, on the row's line: the smallest of a row's markers to its left, the
            // others to their right, so that two markers close together keep their numbers apart.
            let smallest =
                dots.series.iter().filter_map(|t| t.dots.get(i).cloned().flatten()).all(|o| o.value >= d.value);
            let shared = dots.series.iter().filter(|t| t.dots.get(i).is_some_and(Option::is_some)).count() > 1;
            let (dx, h) = if smallest && shared { (-11, HPos::Right) } else { (11, HPos::Left) };
            let text = value_font.clone().color(&color).pos(Pos::new(h, VPos::Center));
            let (px, py) = chart.backend_coord(&p);
            root.draw(&Text::new(percent_value(d.value), (px + dx, py), text)).map_err(e)?;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A logarithmic axis in percent is labelled in percent at whole decades, never in `log10` values.
    #[test]
    fn log_axes_are_labelled_in_percent_at_decades() {
        let ticks: Vec<String> = [0.001, 0.01, 0.1, 1.0, 10.0, 100.0].map(percent_tick).to_vec();
        println!("{ticks:?}");
        assert_eq!(ticks, ["0.1 %", "1 %", "10 %", "100 %", "1000 %", "10000 %"]);
        assert_eq!(decades([0.053, 0.81, 95.2].into_iter()), (0.01, 100.0));
        assert_eq!(decades([0.1].into_iter()), (0.1, 1.0), "one value: one decade");
        assert_eq!(decades([0.0, f64::NAN].into_iter()), (0.01, 1.0), "nothing to plot: 1-100 %");
        assert_eq!([0.0053, 0.053, 0.81, 95.21].map(percent_value), ["0.53 %", "5.3 %", "81 %", "9521 %"]);
    }
}
