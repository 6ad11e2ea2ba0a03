//! Figures of a sweep: each error against run time with the Pareto front, and each error against dt.

use crate::model::EngineId;
use crate::report::figure::{engine_line, Figure, Mark, Style, ANALYTIC};

use super::Row;

/// Errors are drawn as log10; exact zeros are drawn at this floor.
const FLOOR: f64 = 1e-16;

fn lg(x: f64) -> f64 {
    x.max(FLOOR).log10()
}

/// One error drawn: `(name, label, accessor)`.
pub type DrawnError = (&'static str, &'static str, fn(&Row) -> f64);

/// The errors drawn.
pub fn metrics() -> Vec<DrawnError> {
    vec![
        ("impact_time", "impact time error [s]", |r| r.impact_time_err),
        ("lambda_n", "relative normal impulse error", |r| r.lambda_n_rel_err),
        ("g_ne", "post-impact normal velocity error [m/s]", |r| r.g_ne_err),
        ("position", "trajectory error [m]", |r| r.position_err),
    ]
}

/// Points on the Pareto front of (cost, error): nothing is both cheaper and more accurate.
pub fn pareto(points: &[(f64, f64)]) -> Vec<(f64, f64)> {
    let mut p: Vec<(f64, f64)> = points.to_vec();
    p.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    let mut front: Vec<(f64, f64)> = Vec::new();
    for q in p {
        if front.last().is_none_or(|l| q.1 < l.1) {
            front.push(q);
        }
    }
    front
}

/// The point groups of the cost figures: method, colour and legend label.
fn groups() -> [(&'static str, Style, &'static str); 4] {
    [
        ("rapier2d-f64", Style::engine(EngineId::Rapier2d), "rapier2d f64"),
        ("rapier2d-f32", Style::Law(1), "rapier2d f32"),
        ("box2d", Style::engine(EngineId::Box2d), "box2d (f32)"),
        ("rk4", ANALYTIC, "analytic RK4"),
    ]
}

/// Every figure of a sweep: per error, the error against run time with each engine's Pareto front (which engine
/// and settings reach an error cheapest is one picture), and the error against dt per engine and sub-steps.
pub fn sweep_figures(scene: &str, rows: &[Row]) -> Vec<Figure> {
    let mut figs = Vec::new();
    let engines: Vec<EngineId> =
        EngineId::ALL.into_iter().filter(|e| rows.iter().any(|r| r.side.engine() == Some(*e))).collect();
    for (name, label, get) in metrics() {
        let mut f = Figure::new(
            &format!("pareto_{name}"),
            &format!("{scene}: {label} against run time"),
            "log10 wall time per simulated second [s/s]",
            &format!("log10 {label}"),
        );
        for (method, style, label) in groups() {
            let pts: Vec<[f64; 2]> =
                rows.iter().filter(|r| r.method == method).map(|r| [lg(r.wall_time_per_sim_s), lg(get(r))]).collect();
            if !pts.is_empty() {
                let paths = pts.into_iter().map(|p| vec![p]).collect();
                f.series.push(crate::report::figure::Series::new(label, style, Mark::Points, paths));
            }
        }
        for &e in &engines {
            let points: Vec<(f64, f64)> =
                rows.iter().filter(|r| r.side.engine() == Some(e)).map(|r| (r.wall_time_per_sim_s, get(r))).collect();
            let front: Vec<[f64; 2]> = pareto(&points).into_iter().map(|(t, v)| [lg(t), lg(v)]).collect();
            f = f.line(&format!("{e} Pareto front"), Style::engine(e), engine_line(e), front);
        }
        f.caption = format!(
            "Each point a grid setting; errors of 0 are drawn at {FLOOR:e}. Each engine's line joins its settings no \
             other setting of that engine beats on both cost and error; the lowest line at a cost is the engine that \
             reaches that error cheapest."
        );
        figs.push(f);

        let mut d = Figure::new(
            &format!("dt_{name}"),
            &format!("{scene}: {label} against dt"),
            "log10 dt [s]",
            &format!("log10 {label}"),
        );
        let max_vertices = rows.iter().map(|r| r.polygon_vertices).max().unwrap_or(0);
        let mut k = 0;
        for (method, dash) in [("rapier2d-f64", Mark::Line), ("rapier2d-f32", Mark::Dashed), ("box2d", Mark::Dotted)] {
            let mut substeps: Vec<usize> = rows.iter().filter(|r| r.method == method).map(|r| r.substeps).collect();
            substeps.sort();
            substeps.dedup();
            for n in substeps {
                let mut pts: Vec<[f64; 2]> = rows
                    .iter()
                    .filter(|r| r.method == method && r.substeps == n && r.polygon_vertices == max_vertices && !r.ccd)
                    .filter(|r| r.contact_hertz == first_hertz(rows))
                    .map(|r| [lg(r.dt), lg(get(r))])
                    .collect();
                pts.sort_by(|a, b| a[0].total_cmp(&b[0]));
                if !pts.is_empty() {
                    d = d.line(&format!("{method}, {n} substeps"), Style::Law(k), dash, pts);
                    k += 1;
                }
            }
        }
        d.caption = format!(
            "Engine settings with {max_vertices} arc points (Box2D at {} Hz); solid rapier2d f64, dashed f32, dotted \
             box2d.",
            first_hertz(rows)
        );
        figs.push(d);
    }
    figs
}

/// Box2D's first contact stiffness of the grid (the dt figure shows one), or 0 without Box2D rows.
fn first_hertz(rows: &[Row]) -> f64 {
    rows.iter().find(|r| r.method == "box2d").map_or(0.0, |r| r.contact_hertz)
}
