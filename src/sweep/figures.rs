//! Figures of a sweep: each error against run time with the Pareto front, and each error against dt.

use crate::model::EngineId;
use crate::report::figure::{Figure, Mark, Style, ANALYTIC, REFERENCE};

use super::Row;

/// Errors are drawn as log10; exact zeros are drawn at this floor.
const FLOOR: f64 = 1e-16;

fn lg(x: f64) -> f64 {
    x.max(FLOOR).log10()
}

/// `(name, label, accessor)` of the errors drawn.
pub fn metrics() -> Vec<(&'static str, &'static str, fn(&Row) -> f64)> {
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

/// Every figure of a sweep.
pub fn sweep_figures(scene: &str, rows: &[Row]) -> Vec<Figure> {
    let mut figs = Vec::new();
    for (name, label, get) in metrics() {
        let mut f = Figure::new(
            &format!("pareto_{name}"),
            &format!("{scene}: {label} against run time"),
            "log10 wall time per simulated second [s/s]",
            &format!("log10 {label}"),
        );
        let groups: [(&str, Style, &str); 3] = [
            ("rapier2d-f64", Style::engine(EngineId::Rapier2d), "engine f64"),
            ("rapier2d-f32", Style::Law(1), "engine f32"),
            ("rk4", ANALYTIC, "analytic RK4"),
        ];
        for (method, side, label) in groups {
            let pts: Vec<[f64; 2]> =
                rows.iter().filter(|r| r.method == method).map(|r| [lg(r.wall_time_per_sim_s), lg(get(r))]).collect();
            if !pts.is_empty() {
                f.series.push(crate::report::figure::Series {
                    label: label.into(),
                    style: side,
                    mark: Mark::Points,
                    paths: pts.into_iter().map(|p| vec![p]).collect(),
                });
            }
        }
        let engine: Vec<(f64, f64)> =
            rows.iter().filter(|r| r.side.engine().is_some()).map(|r| (r.wall_time_per_sim_s, get(r))).collect();
        let front: Vec<[f64; 2]> = pareto(&engine).into_iter().map(|(t, e)| [lg(t), lg(e)]).collect();
        f = f.line("engine Pareto front", REFERENCE, Mark::Line, front);
        f.caption = format!("Each point a grid setting; errors of 0 are drawn at {FLOOR:e}. The line joins the engine settings no other setting beats on both cost and error.");
        figs.push(f);

        let mut d = Figure::new(
            &format!("dt_{name}"),
            &format!("{scene}: {label} against dt"),
            "log10 dt [s]",
            &format!("log10 {label}"),
        );
        let max_vertices = rows.iter().map(|r| r.polygon_vertices).max().unwrap_or(0);
        let mut iterations: Vec<usize> =
            rows.iter().filter(|r| r.side.engine().is_some()).map(|r| r.solver_iterations).collect();
        iterations.sort();
        iterations.dedup();
        for (k, it) in iterations.iter().enumerate() {
            for (method, dash) in [("rapier2d-f64", Mark::Line), ("rapier2d-f32", Mark::Dashed)] {
                let mut pts: Vec<[f64; 2]> = rows
                    .iter()
                    .filter(|r| {
                        r.method == method && r.solver_iterations == *it && r.polygon_vertices == max_vertices && !r.ccd
                    })
                    .map(|r| [lg(r.dt), lg(get(r))])
                    .collect();
                pts.sort_by(|a, b| a[0].total_cmp(&b[0]));
                if !pts.is_empty() {
                    d = d.line(
                        &format!("{method}, {it} iterations"),
                        Style::Law(k * 2 + usize::from(dash == Mark::Dashed)),
                        dash,
                        pts,
                    );
                }
            }
        }
        d.caption = format!("Engine settings with {max_vertices} arc points; solid f64, dashed f32.");
        figs.push(d);
    }
    figs
}
