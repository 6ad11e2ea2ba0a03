//! A stability map of an engine: for a disk dropped on a floor (`e = 0.5`, frictionless, the engine's default
//! settings but the time step), the worst engine error of the first impact over a grid of engine time steps and
//! impact speeds. One map per engine, so that where each one breaks down can be set side by side. The error is the
//! larger of the relative normal-impulse error and the exact shape's penetration relative to the radius; a
//! missing engine impact counts as infinite. The figure is a heat map of it on a sequential colour scale.

use std::path::{Path, PathBuf};

use serde::Serialize;

use super::scene_text;
use crate::engine::EngineOptions;
use crate::files::write_atomic;
use crate::model::{EngineId, FrictionModel, ImpactLaw};
use crate::present::pct;
use crate::report::figure::{Figure, HeatCell, HeatMap};
use crate::report::plot;
use crate::scene::file::ShapeFile;
use crate::sides;

/// Engine time steps of the grid (s).
pub const STEPS: [f64; 7] = [1e-4, 3e-4, 1e-3, 3e-3, 1e-2, 3e-2, 1e-1];
/// Impact speeds of the grid (m/s).
pub const SPEEDS: [f64; 7] = [0.1, 0.3, 1.0, 3.0, 10.0, 30.0, 100.0];
/// Disk radius (m).
pub const RADIUS: f64 = 0.5;

/// One grid cell.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Cell {
    /// Engine time step (s).
    pub dt: f64,
    /// Impact speed (m/s).
    pub speed: f64,
    /// The engine had an impact paired with the first exact impact.
    pub found: bool,
    /// `Lambda_N,engine / Lambda_N,exact - 1` of the first impact.
    pub lambda_n_rel_error: Option<f64>,
    /// `(g_NE,engine - g_NE,exact) / g_NE,exact` of the first impact.
    pub g_ne_rel_error: Option<f64>,
    /// Deepest penetration of the exact disk at the engine's pose (m).
    pub penetration: f64,
    /// `max(|lambda_n_rel_error|, penetration / RADIUS)`, infinite when the impact is missing.
    pub worst: f64,
}

/// One engine's grid, its figure and its CSV.
#[derive(Clone, Debug, Serialize)]
pub struct StabilityMap {
    /// The engine mapped.
    pub engine: EngineId,
    /// Every cell, one per (time step, speed).
    pub cells: Vec<Cell>,
    /// The heat map of the cells' `worst`.
    pub figure: Figure,
    /// The cells as CSV text.
    pub csv: String,
}

/// The scene of one cell: the disk meets the floor at `speed` after `t_c = min(0.05 s, speed / g)` of flight
/// (thrown down, or dropped from rest for the slow ones), and the run lasts until 20 steps (at least 0.2 s) later.
pub fn cell_scene(dt: f64, speed: f64) -> (String, crate::scene::Scene) {
    let g = 9.81;
    let t_c = (speed / g).min(0.05);
    let v0 = speed - g * t_c;
    let drop = speed * t_c - 0.5 * g * t_c * t_c;
    let body =
        scene_text::body(1.0, 0.125, [0.0, RADIUS + drop], 0.0, [0.0, -v0], 0.0, ShapeFile::Circle { radius: RADIUS });
    // A scene and file name: a power of ten as `{:.0e}` writes it (`1e-3`).
    let name = format!("stability-dt{dt:.0e}-v{speed:.0e}");
    let what = format!("disk meeting a floor at {speed} m/s, engine dt = {dt} s");
    let mut file = scene_text::scene_file(&name, &what, t_c + (20.0 * dt).max(0.2), [0.0, -g], body);
    file.obstacles.push(scene_text::line("floor", [0.0, 0.0], [1.0, 0.0]));
    file.contact = scene_text::contact(ImpactLaw::Newton, FrictionModel::None, 0.5, None);
    file.engine.dt = dt;
    scene_text::build(&file, &format!("stability map cell: {what}")).expect("stability scene")
}

/// Runs one cell.
pub fn cell(engine: EngineId, dt: f64, speed: f64) -> Cell {
    let (_, scene) = cell_scene(dt, speed);
    let reference = sides::reference(&scene, None);
    let side = sides::engine(&scene, engine, &reference, &EngineOptions::default());
    let (e, c) = (&side.run, &side.comparison);
    let pair = c.pairs.iter().find(|p| p.analytic == 0);
    let lambda = pair.map(|p| p.errors.lambda_n_rel_error);
    let g_ne = pair.map(|p| p.errors.g_ne_error / reference.impacts[0].g_ne.abs().max(1e-300));
    let worst = lambda.map_or(f64::INFINITY, |l| l.abs().max(e.max_penetration / RADIUS));
    Cell {
        dt,
        speed,
        found: pair.is_some(),
        lambda_n_rel_error: lambda,
        g_ne_rel_error: g_ne,
        penetration: e.max_penetration,
        worst,
    }
}

/// Edges of the cells around sorted grid values: midway between neighbours, as far out at the ends.
fn edges(centres: &[f64]) -> Vec<f64> {
    let n = centres.len();
    let mid = |i: usize| 0.5 * (centres[i] + centres[i + 1]);
    let mut e = vec![if n > 1 { 2.0 * centres[0] - mid(0) } else { centres[0] - 0.5 }];
    e.extend((0..n.saturating_sub(1)).map(mid));
    e.push(if n > 1 { 2.0 * centres[n - 1] - mid(n - 2) } else { centres[0] + 0.5 });
    e
}

/// The name of the metric the map shows.
pub const METRIC: &str = "worst of |Lambda_N rel. error| and penetration / radius";

/// The figure of engine `engine`'s grid: a heat map over x = log10 dt, y = log10 speed, coloured by the cell's
/// worst error on a sequential (log) scale, each cell's value written in it.
pub fn figure(engine: EngineId, cells: &[Cell]) -> Figure {
    let mut fig = Figure::new(
        &format!("stability-map-{engine}"),
        &format!("Disk on a floor (e = 0.5): worst {engine} error of the first impact"),
        "log10 engine dt (s)",
        "log10 impact speed (m/s)",
    );
    let logs = |v: &[f64]| v.iter().map(|x| x.log10()).collect::<Vec<_>>();
    let (xs, ys) = (edges(&logs(&STEPS)), edges(&logs(&SPEEDS)));
    let cell_of = |c: &Cell| {
        let i = STEPS.iter().position(|&d| d == c.dt)?;
        let j = SPEEDS.iter().position(|&v| v == c.speed)?;
        let value = c.worst.is_finite().then_some(c.worst);
        let text = value.map_or(String::new(), pct);
        Some(HeatCell { x: [xs[i], xs[i + 1]], y: [ys[j], ys[j + 1]], value, text })
    };
    fig.heat = Some(HeatMap {
        metric: METRIC.into(),
        cells: cells.iter().filter_map(cell_of).collect(),
        missing: "no engine impact paired (missed)".into(),
    });
    fig.caption = format!(
        "Colour: {METRIC} at the first impact (log scale, colour bar), each cell's value written in it; grey: \
         the engine missed the impact. {engine} with its default settings but dt; exact model Newton \
         frictionless."
    );
    fig
}

/// The grid as CSV.
pub fn csv(cells: &[Cell]) -> String {
    let o = |x: Option<f64>| x.map_or(String::new(), |v| format!("{v:e}"));
    let mut s = String::from("dt_s,speed_m_s,found,lambda_n_rel_error,g_ne_rel_error,penetration_m,worst\n");
    for c in cells {
        s.push_str(&format!(
            // A CSV column: full precision for the reader's own analysis.
            "{:e},{:e},{},{},{},{:e},{:e}\n",
            c.dt,
            c.speed,
            c.found,
            o(c.lambda_n_rel_error),
            o(c.g_ne_rel_error),
            c.penetration,
            c.worst
        ));
    }
    s
}

/// Runs engine `engine`'s whole grid (cells in parallel).
pub fn stability_map(engine: EngineId) -> StabilityMap {
    use rayon::prelude::*;
    let grid: Vec<(f64, f64)> = STEPS.iter().flat_map(|&dt| SPEEDS.iter().map(move |&v| (dt, v))).collect();
    let cells: Vec<Cell> = grid.par_iter().map(|&(dt, v)| cell(engine, dt, v)).collect();
    StabilityMap { engine, figure: figure(engine, &cells), csv: csv(&cells), cells }
}

/// An I/O error as `path: message`.
pub(crate) fn io_error(p: &Path) -> impl Fn(std::io::Error) -> String + '_ {
    move |e| format!("{}: {e}", p.display())
}

/// Writes a computed map: `stability-map-<engine>.svg`, `.png`, `.csv` and `.json` (the figure's data) in `dir`.
pub fn write_map(map: &StabilityMap, dir: &Path) -> Result<Vec<PathBuf>, String> {
    let err = io_error;
    std::fs::create_dir_all(dir).map_err(err(dir))?;
    let stem = &map.figure.name;
    let svg_path = dir.join(format!("{stem}.svg"));
    write_atomic(&svg_path, plot::svg(&map.figure)?.as_bytes()).map_err(err(&svg_path))?;
    let png_path = dir.join(format!("{stem}.png"));
    write_atomic(&png_path, &plot::png(&map.figure)?).map_err(err(&png_path))?;
    let csv_path = dir.join(format!("{stem}.csv"));
    write_atomic(&csv_path, map.csv.as_bytes()).map_err(err(&csv_path))?;
    let json_path = dir.join(format!("{stem}.json"));
    let json = crate::files::to_json_pretty(map);
    write_atomic(&json_path, json.as_bytes()).map_err(err(&json_path))?;
    Ok(vec![svg_path, png_path, csv_path, json_path])
}

/// Computes engine `engine`'s map and writes it into `dir`; returns the paths written.
pub fn write_stability_map(engine: EngineId, dir: &Path) -> Result<Vec<PathBuf>, String> {
    write_map(&stability_map(engine), dir)
}
