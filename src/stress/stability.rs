//! A stability map of the engine: for a disk dropped on a floor (`e = 0.5`, frictionless, rapier f64), the
//! worst engine error of the first impact over a grid of engine time steps and impact speeds. The error is the
//! larger of the relative normal-impulse error and the exact shape's penetration relative to the radius; a
//! missing engine impact counts as infinite. The figure is a heat map drawn as one point series per error band.

use std::path::{Path, PathBuf};

use serde::Serialize;

use super::scene_text;
use crate::analytic::laws::{FrictionModel, ImpactLaw};
use crate::compare;
use crate::engine::{self, EngineOptions};
use crate::output::write_atomic;
use crate::report::figure::{Figure, Mark, Side};
use crate::report::plot;
use crate::scene::file::ShapeFile;

/// Engine time steps of the grid (s).
pub const STEPS: [f64; 7] = [1e-4, 3e-4, 1e-3, 3e-3, 1e-2, 3e-2, 1e-1];
/// Impact speeds of the grid (m/s).
pub const SPEEDS: [f64; 7] = [0.1, 0.3, 1.0, 3.0, 10.0, 30.0, 100.0];
/// Disk radius (m).
pub const RADIUS: f64 = 0.5;
/// Upper edges of the error bands (the last band is everything above, and missed impacts).
pub const BANDS: [f64; 4] = [1e-3, 1e-2, 1e-1, 1.0];

/// One grid cell.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Cell {
    pub dt: f64,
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

/// The grid, its figure and its CSV.
#[derive(Clone, Debug, Serialize)]
pub struct StabilityMap {
    pub cells: Vec<Cell>,
    pub figure: Figure,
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
    let name = format!("stability-dt{dt:.0e}-v{speed:.0e}");
    let what = format!("disk meeting a floor at {speed} m/s, engine dt = {dt} s");
    let mut file = scene_text::scene_file(&name, &what, t_c + (20.0 * dt).max(0.2), [0.0, -g], body);
    file.obstacles.push(scene_text::line("floor", [0.0, 0.0], [1.0, 0.0]));
    file.contact = scene_text::contact(ImpactLaw::Newton, FrictionModel::None, 0.5, None);
    file.engine.dt = dt;
    scene_text::build(&file, &format!("stability map cell: {what}")).expect("stability scene")
}

/// Runs one cell.
pub fn cell(dt: f64, speed: f64) -> Cell {
    let (_, scene) = cell_scene(dt, speed);
    let reference = compare::reference_run(&scene);
    let e = engine::simulate(&scene, &EngineOptions::default());
    let c = compare::compare(&scene, &reference, &e);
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

fn band_label(i: usize) -> String {
    let pct = |x: f64| format!("{}", x * 100.0);
    match i {
        0 => format!("< {} %", pct(BANDS[0])),
        i if i < BANDS.len() => format!("{}-{} %", pct(BANDS[i - 1]), pct(BANDS[i])),
        _ => format!(">= {} % or missed", pct(BANDS[BANDS.len() - 1])),
    }
}

/// The figure of a grid: x = log10 dt, y = log10 speed, one point series per error band.
pub fn figure(cells: &[Cell]) -> Figure {
    let mut fig = Figure::new(
        "stability-map",
        "Disk on a floor (e = 0.5): worst engine error of the first impact",
        "log10 engine dt (s)",
        "log10 impact speed (m/s)",
    );
    for i in 0..=BANDS.len() {
        let lo = if i == 0 { f64::NEG_INFINITY } else { BANDS[i - 1] };
        let hi = BANDS.get(i).copied().unwrap_or(f64::INFINITY);
        let pts: Vec<[f64; 2]> = cells
            .iter()
            .filter(|c| c.worst >= lo && (c.worst < hi || (i == BANDS.len() && c.worst.is_infinite())))
            .map(|c| [c.dt.log10(), c.speed.log10()])
            .collect();
        if !pts.is_empty() {
            fig = fig.line(&band_label(i), Side::Law(i), Mark::Points, pts);
        }
    }
    // Room above the grid for the legend (an unlabelled one-point line: nothing is drawn).
    let top = SPEEDS[SPEEDS.len() - 1].log10() + 1.0;
    fig = fig.line("", Side::Geometry, Mark::Line, vec![[STEPS[0].log10(), top]]);
    fig.caption = "Worst of |Lambda_N,engine / Lambda_N,exact - 1| and penetration / radius at the first impact; \
                   rapier2d f64, 8 solver iterations, exact model Newton frictionless."
        .into();
    fig
}

/// The grid as CSV.
pub fn csv(cells: &[Cell]) -> String {
    let o = |x: Option<f64>| x.map_or(String::new(), |v| format!("{v:e}"));
    let mut s = String::from("dt_s,speed_m_s,found,lambda_n_rel_error,g_ne_rel_error,penetration_m,worst\n");
    for c in cells {
        s.push_str(&format!(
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

/// Runs the whole grid (cells in parallel).
pub fn stability_map() -> StabilityMap {
    use rayon::prelude::*;
    let grid: Vec<(f64, f64)> = STEPS.iter().flat_map(|&dt| SPEEDS.iter().map(move |&v| (dt, v))).collect();
    let cells: Vec<Cell> = grid.par_iter().map(|&(dt, v)| cell(dt, v)).collect();
    StabilityMap { figure: figure(&cells), csv: csv(&cells), cells }
}

/// An I/O error as `path: message`.
pub(crate) fn io_error(p: &Path) -> impl Fn(std::io::Error) -> String + '_ {
    move |e| format!("{}: {e}", p.display())
}

/// Writes a computed map: `stability-map.svg`, `.png`, `.csv` and `.json` (the figure's data) in `dir`.
pub fn write_map(map: &StabilityMap, dir: &Path) -> Result<Vec<PathBuf>, String> {
    let err = io_error;
    std::fs::create_dir_all(dir).map_err(err(dir))?;
    let stem = &map.figure.name;
    let svg_path = dir.join(format!("{stem}.svg"));
    write_atomic(&svg_path, plot::svg(&map.figure)?.as_bytes()).map_err(err(&svg_path))?;
    let png_path = dir.join(format!("{stem}.png"));
    let tmp = dir.join(format!(".{stem}.tmp{}.png", std::process::id()));
    plot::png(&map.figure, &tmp)?;
    std::fs::rename(&tmp, &png_path).map_err(err(&png_path))?;
    let csv_path = dir.join(format!("{stem}.csv"));
    write_atomic(&csv_path, map.csv.as_bytes()).map_err(err(&csv_path))?;
    let json_path = dir.join(format!("{stem}.json"));
    let json = serde_json::to_string_pretty(map).map_err(|e| e.to_string())?;
    write_atomic(&json_path, json.as_bytes()).map_err(err(&json_path))?;
    Ok(vec![svg_path, png_path, csv_path, json_path])
}

/// Computes the map and writes it into `dir`; returns the paths written.
pub fn write_stability_map(dir: &Path) -> Result<Vec<PathBuf>, String> {
    write_map(&stability_map(), dir)
}
