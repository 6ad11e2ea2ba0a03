//! The plotting backend: draws a [`Figure`] with plotters, as SVG (for the page) and PNG (for documents).
//! The only module that knows plotters. Text uses DejaVu Sans, embedded in the binary (crate `dejavu`), so
//! figures look the same on every machine and need no system fonts.

use std::path::Path;
use std::sync::Once;

use plotters::coord::Shift;
use plotters::prelude::*;

use super::figure::{Figure, Mark};

/// Pixel size of every figure.
pub const SIZE: (u32, u32) = (900, 560);

fn register_font() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        // The embedded font is valid TrueType; a failure here would be a packaging bug.
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, dejavu::sans::regular());
    });
}

/// Draws `fig` as an SVG document.
pub fn svg(fig: &Figure) -> Result<String, String> {
    register_font();
    let mut out = String::new();
    {
        let root = SVGBackend::with_string(&mut out, SIZE).into_drawing_area();
        draw(&root, fig)?;
        root.present().map_err(|e| e.to_string())?;
    }
    Ok(out)
}

/// Draws `fig` into a PNG file.
pub fn png(fig: &Figure, path: &Path) -> Result<(), String> {
    register_font();
    let root = BitMapBackend::new(path, SIZE).into_drawing_area();
    draw(&root, fig)?;
    root.present().map_err(|e| format!("{}: {e}", path.display()))
}

fn rgb(side: super::figure::Side) -> RGBColor {
    let (r, g, b) = side.rgb();
    RGBColor(r, g, b)
}

/// Padded data range; a degenerate range is widened so that the axes exist.
fn padded(lo: f64, hi: f64) -> (f64, f64) {
    let span = hi - lo;
    let pad = if span > 0.0 { 0.05 * span } else { 0.5 * lo.abs().max(1.0) };
    (lo - pad, hi + pad)
}

fn draw<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, fig: &Figure) -> Result<(), String> {
    let e = |x: DrawingAreaErrorKind<DB::ErrorType>| x.to_string();
    root.fill(&WHITE).map_err(e)?;
    if let Some(bars) = &fig.bars {
        return draw_bars(root, fig, bars);
    }
    let Some((x0, x1, y0, y1)) = fig.bounds() else { return Ok(()) };
    let (mut x0, mut x1) = padded(x0, x1);
    let (mut y0, mut y1) = padded(y0, y1);
    if fig.equal_aspect {
        // Plot area is about (SIZE.0 - 90) x (SIZE.1 - 100) pixels.
        let aspect = (SIZE.0 as f64 - 90.0) / (SIZE.1 as f64 - 100.0);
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
    let mut chart = ChartBuilder::on(root)
        .caption(&fig.title, ("sans-serif", 20))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(e)?;
    chart
        .configure_mesh()
        .x_desc(fig.x_label.as_str())
        .y_desc(fig.y_label.as_str())
        .label_style(("sans-serif", 13))
        .draw()
        .map_err(e)?;
    for s in &fig.series {
        let color = rgb(s.side);
        let style = color.stroke_width(2);
        for (k, path) in s.paths.iter().enumerate() {
            let pts = path.iter().map(|p| (p[0], p[1]));
            let anno = match s.mark {
                Mark::Line => chart.draw_series(LineSeries::new(pts, style)).map_err(e)?,
                Mark::Dashed => chart.draw_series(DashedLineSeries::new(pts, 6, 4, style)).map_err(e)?,
                Mark::Points => chart.draw_series(pts.map(|p| Circle::new(p, 3, color.filled()))).map_err(e)?,
            };
            if k == 0 && !s.label.is_empty() {
                anno.label(s.label.as_str())
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], color.stroke_width(3)));
            }
        }
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK.mix(0.4))
        .label_font(("sans-serif", 13))
        .position(SeriesLabelPosition::UpperRight)
        .draw()
        .map_err(e)?;
    Ok(())
}

fn draw_bars<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    fig: &Figure,
    bars: &super::figure::Bars,
) -> Result<(), String> {
    let e = |x: DrawingAreaErrorKind<DB::ErrorType>| x.to_string();
    let values = bars.series.iter().flat_map(|s| s.values.iter().copied()).filter(|v| v.is_finite());
    let (lo, hi) = values.fold((0.0f64, 0.0f64), |(a, b), v| (a.min(v), b.max(v)));
    let (y0, y1) = padded(lo, hi);
    let n = bars.groups.len().max(1);
    let groups = bars.groups.clone();
    let mut chart = ChartBuilder::on(root)
        .caption(&fig.title, ("sans-serif", 20))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(-0.5f64..(n as f64 - 0.5), y0..y1)
        .map_err(e)?;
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
        .y_desc(fig.y_label.as_str())
        .label_style(("sans-serif", 13))
        .draw()
        .map_err(e)?;
    let k = bars.series.len().max(1) as f64;
    let width = 0.8 / k;
    for (j, s) in bars.series.iter().enumerate() {
        let color = rgb(s.side);
        let rects = s.values.iter().enumerate().filter(|(_, v)| v.is_finite()).map(move |(g, &v)| {
            let left = g as f64 - 0.4 + j as f64 * width;
            Rectangle::new([(left, 0.0), (left + width * 0.9, v)], color.filled())
        });
        chart
            .draw_series(rects)
            .map_err(e)?
            .label(s.label.as_str())
            .legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 14, y + 5)], color.filled()));
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK.mix(0.4))
        .label_font(("sans-serif", 12))
        .position(SeriesLabelPosition::UpperRight)
        .draw()
        .map_err(e)?;
    Ok(())
}
