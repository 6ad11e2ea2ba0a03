//! Figures of a sweep: each error against run time with the Pareto front, and each error against dt.

use crate::model::EngineId;
use crate::report::figure::{engine_line, Figure, Mark, Style, ANALYTIC};

use super::{Method, Row};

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

/// The engine methods of the rows, in report order (engines as registered, each in its descriptor's precision
/// first).
fn engine_methods(rows: &[Row]) -> Vec<Method> {
    let mut methods: Vec<Method> = rows.iter().map(|r| r.method).filter(|m| m.engine().is_some()).collect();
    let rank = |m: &Method| match *m {
        Method::Engine { engine, precision } => {
            let d = crate::engine::descriptor(engine);
            (EngineId::ALL.iter().position(|&e| e == engine), precision != d.precision, precision)
        }
        Method::Flight(_) => (None, false, crate::model::Precision::F64),
    };
    methods.sort_by_key(rank);
    methods.dedup();
    methods
}

/// The point groups of the cost figures: method, colour and legend label. An engine in its own precision has
/// its own colour; in another precision, one of the qualitative family.
fn groups(rows: &[Row]) -> Vec<(Method, Style, String)> {
    let mut out = Vec::new();
    let mut other = 1;
    for m in engine_methods(rows) {
        let Method::Engine { engine, precision } = m else { continue };
        let style = if precision == crate::engine::descriptor(engine).precision {
            Style::engine(engine)
        } else {
            other += 1;
            Style::Law(other - 1)
        };
        out.push((m, style, m.label()));
    }
    let rk4 = Method::Flight(crate::model::FlightMethod::Rk4);
    out.push((rk4, ANALYTIC, rk4.label()));
    out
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
        for (method, style, label) in groups(rows) {
            let pts: Vec<[f64; 2]> =
                rows.iter().filter(|r| r.method == method).map(|r| [lg(r.wall_time_per_sim_s), lg(get(r))]).collect();
            if !pts.is_empty() {
                let paths = pts.into_iter().map(|p| vec![p]).collect();
                f.series.push(crate::report::figure::Series::new(&label, style, Mark::Points, paths));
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
        let mut key = Vec::new();
        let mut stiffness = Vec::new();
        const DASHES: [(Mark, &str); 3] = [(Mark::Line, "solid"), (Mark::Dashed, "dashed"), (Mark::Dotted, "dotted")];
        for (m, method) in engine_methods(rows).into_iter().enumerate() {
            let (dash, word) = DASHES[m % DASHES.len()];
            let of_method = || rows.iter().filter(move |r| r.method == method);
            // One contact stiffness per method: its first in the grid.
            let hertz = of_method().next().map_or(0.0, |r| r.contact_hertz);
            let mut substeps: Vec<usize> = of_method().map(|r| r.substeps).collect();
            substeps.sort();
            substeps.dedup();
            let mut drawn = false;
            for n in substeps {
                let mut pts: Vec<[f64; 2]> = of_method()
                    .filter(|r| r.substeps == n && r.polygon_vertices == max_vertices && !r.ccd)
                    .filter(|r| r.contact_hertz == hertz)
                    .map(|r| [lg(r.dt), lg(get(r))])
                    .collect();
                pts.sort_by(|a, b| a[0].total_cmp(&b[0]));
                if !pts.is_empty() {
                    d = d.line(&format!("{method}, {n} substeps"), Style::Law(k), dash, pts);
                    k += 1;
                    drawn = true;
                }
            }
            if drawn {
                key.push(format!("{word} {}", method.label()));
                stiffness.push(format!("{} at {} Hz", method.label(), crate::present::number::sig(hertz, 3)));
            }
        }
        d.caption = format!(
            "Engine settings with {max_vertices} arc points, each engine at its first contact stiffness ({}); {}.",
            stiffness.join(", "),
            key.join(", ")
        );
        figs.push(d);
    }
    figs
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{Precision, Side};

    /// A row of `method` at `dt` with `substeps` and the engine's contact stiffness `hertz`.
    fn row(engine: EngineId, precision: Precision, dt: f64, substeps: usize, hertz: f64) -> Row {
        let mut r = super::super::base_row(0, Side::Engine(engine), Method::Engine { engine, precision });
        (r.dt, r.substeps, r.contact_hertz, r.polygon_vertices) = (dt, substeps, hertz, 64);
        (r.impact_time_err, r.wall_time_per_sim_s) = (dt, 1e-3);
        r
    }

    /// Regression: the dt figure kept only rows at Box2D's first stiffness, so rapier2d's rows (whose stiffness
    /// column was 0) were never drawn beside Box2D's.
    #[test]
    fn the_dt_figure_draws_every_engine_at_its_own_first_stiffness() {
        let mut rows = Vec::new();
        for dt in [1e-3, 5e-4] {
            rows.push(row(EngineId::Rapier2d, Precision::F64, dt, 8, 60.0));
            rows.push(row(EngineId::Box2d, Precision::F32, dt, 4, 30.0));
            rows.push(row(EngineId::Box2d, Precision::F32, dt, 4, 90.0));
        }
        let figs = sweep_figures("s", &rows);
        let dt = figs.iter().find(|f| f.name == "dt_impact_time").expect("the dt figure");
        let labels: Vec<&str> = dt.series.iter().map(|s| s.label.as_str()).collect();
        println!("{labels:?}\n{}", dt.caption);
        assert_eq!(labels, ["rapier2d-f64, 8 substeps", "box2d, 4 substeps"]);
        assert!(dt.caption.contains("rapier2d f64 at 60 Hz, box2d (f32) at 30 Hz"), "{}", dt.caption);
        let pareto = figs.iter().find(|f| f.name == "pareto_impact_time").unwrap();
        let groups: Vec<&str> = pareto.series.iter().map(|s| s.label.as_str()).collect();
        println!("{groups:?}");
        assert!(groups.starts_with(&["rapier2d f64", "box2d (f32)"]), "{groups:?}");
    }
}
