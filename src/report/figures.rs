//! The figures of one scene, built from a [`RunResult`] (nothing is recomputed but sampling the exact
//! trajectory, which is closed form). Every figure is bounded: its curves thinned to what it can draw
//! ([`super::decimate`]), its outlines drawn at the first [`MAX_OUTLINED`] impacts of each side, its gaps those of
//! the [`MAX_GAP_LINES`] lines the body comes nearest (of those near it: `sides::Reach`).

use crate::geometry::Shape;
use crate::model::BodyState;
use crate::sides::{EngineSide, Reach, RunResult};
use crate::trace::{GapGeometry, StateSample};

use super::figure::{
    engine_line, engines_key, BarSeries, Bars, Figure, Mark, Outlines, Series, Style, ANALYTIC, REFERENCE,
};
use super::paper::PaperTable;
use crate::model::EngineId;

/// Impacts shown per figure at most.
const MAX_IMPACTS: usize = 6;

/// Even steps of the sampled exact curves.
const CURVE_POINTS: usize = 600;

/// Impacts of each side outlined in the motion figure at most: its first ones (beyond them the outlines
/// cover each other and the data would grow with the run: 429 MB at 10^5 impacts).
pub const MAX_OUTLINED: usize = 100;

/// Vertices of one outline at most (a 1024-gon is drawn as a 256-gon: a quarter of a pixel apart at this size).
const MAX_OUTLINE_POINTS: usize = 256;

/// Lines whose gap the gap figure plots at most: the nearest of the near ones.
pub const MAX_GAP_LINES: usize = 10;

/// The scene's own run sampled for the figures: [`CURVE_POINTS`] even steps to the later end of it and the
/// reference, and every impact time of both (the curves have corners there), with the gaps to the lines.
pub fn exact_curve(r: &RunResult) -> Vec<StateSample> {
    let (scene, analytic, reference) = (&r.scene, &r.analytic, &r.reference);
    let end = analytic.termination.time().min(scene.duration).max(reference.termination.time().min(scene.duration));
    let mut t: Vec<f64> = (0..=CURVE_POINTS).map(|i| end * i as f64 / CURVE_POINTS as f64).collect();
    t.extend(analytic.impacts.iter().chain(&reference.impacts).map(|i| i.t).filter(|&x| x <= end));
    t.sort_by(f64::total_cmp);
    let geometry = GapGeometry::of(scene);
    t.into_iter().map(|t| StateSample::new(scene, Some(&geometry), t, analytic.trajectory.state_at(t))).collect()
}

/// The lines the gap figure plots (scene indices, in scene order): those touched, then the nearest of the other
/// near ones, [`MAX_GAP_LINES`] at most.
fn gap_lines(reach: &Reach) -> Vec<usize> {
    let mut near = reach.near();
    near.sort_by(|&a, &b| {
        reach.touched[b].cmp(&reach.touched[a]).then(reach.clearance[a].total_cmp(&reach.clearance[b]))
    });
    near.truncate(MAX_GAP_LINES);
    near.sort_unstable();
    near
}

/// The engines that ran, in order.
fn engines(r: &RunResult) -> Vec<EngineId> {
    r.engines.iter().map(|e| e.engine).collect()
}

/// An engine's legend label: "engine (rapier2d)".
fn engine_label(e: &EngineSide) -> String {
    format!("engine ({})", e.engine)
}

/// The shape's outline in the world at `s`, closed.
pub fn outline(shape: &Shape, s: &BodyState) -> Vec<[f64; 2]> {
    use nalgebra::Point2;
    let body: Vec<Point2<f64>> = match shape {
        Shape::Parabola(arc) => {
            let n = 40;
            (0..=n).map(|i| arc.point(arc.half_width * (2.0 * i as f64 / n as f64 - 1.0))).rev().collect()
        }
        Shape::Circle { radius } => (0..48)
            .map(|i| {
                let a = std::f64::consts::TAU * i as f64 / 48.0;
                Point2::new(radius * a.cos(), radius * a.sin())
            })
            .collect(),
        _ => shape.vertices(),
    };
    let stride = body.len().div_ceil(MAX_OUTLINE_POINTS).max(1);
    let mut w: Vec<[f64; 2]> = body.iter().step_by(stride).map(|p| s.to_world(p)).map(|p| [p.x, p.y]).collect();
    if let Some(&first) = w.first() {
        w.push(first);
    }
    w
}

/// Every figure of the scene, each thinned to what it can draw.
pub fn scene_figures(r: &RunResult, paper: Option<&PaperTable>) -> Vec<Figure> {
    let reach = Reach::of(r);
    let lines = gap_lines(&reach);
    let curve = exact_curve(r);
    let mut figs = vec![motion(r, &curve), gaps(r, &curve, &lines, &reach), energy(r, &curve)];
    figs.extend(impulses(r));
    for e in &r.engines {
        figs.push(errors_over_time(r, e));
        figs.extend(impact_errors(e));
    }
    figs.extend(super::contact::contact_figures(r));
    if let Some(p) = paper {
        figs.extend(paper_figures(r, p));
    }
    for f in &mut figs {
        if super::decimate::figure(f) {
            f.caption.push_str(&format!(
                " Curves of more than {} points are drawn from the first, lowest, highest and last point of each of \
                 {} pixel columns (every peak kept; `raw_points` in the data says how many each had).",
                super::decimate::MAX_POINTS,
                super::decimate::COLUMNS
            ));
        }
    }
    figs
}

/// The first impacts' times of a run, [`MAX_OUTLINED`] at most, and how many there are beyond them.
fn outlined(impacts: &[crate::trace::ImpactRecord]) -> (Vec<f64>, Option<Outlines>) {
    let shown = impacts.len().min(MAX_OUTLINED);
    let times = impacts[..shown].iter().map(|i| i.t).collect();
    (times, (shown < impacts.len()).then_some(Outlines { outlined: shown, impacts: impacts.len() }))
}

fn motion(r: &RunResult, curve: &[StateSample]) -> Figure {
    let sc = &r.scene;
    let end = r.analytic.termination.time().min(sc.duration);
    let capped = std::iter::once(r.analytic.impacts.len())
        .chain(r.engines.iter().map(|e| e.run.impacts.len()))
        .any(|n| n > MAX_OUTLINED);
    let title = if capped {
        format!("Motion: outlines at the first {MAX_OUTLINED} impacts and every tenth of the run")
    } else {
        "Motion: outlines at every impact and every tenth of the run".to_string()
    };
    let mut f = Figure::new("motion", &title, "x [m]", "y [m]");
    f.equal_aspect = true;
    let snapshots = |impacts: &[f64]| -> Vec<f64> {
        let mut t: Vec<f64> = (0..=10).map(|i| end * i as f64 / 10.0).collect();
        t.extend(impacts.iter().copied());
        t
    };
    let (exact_impacts, exact_outlines) = outlined(&r.analytic.impacts);
    let exact_path: Vec<[f64; 2]> = curve.iter().map(|s| [s.state.position.x, s.state.position.y]).collect();
    let mut exact_paths = vec![exact_path];
    exact_paths
        .extend(snapshots(&exact_impacts).iter().map(|&t| outline(&sc.body.shape, &r.analytic.trajectory.state_at(t))));
    let law = format!("exact ({} law, {} friction)", r.analytic.law.law.name(), r.analytic.law.friction.name());
    f.series.push(Series { outlines: exact_outlines, ..Series::new(&law, ANALYTIC, Mark::Line, exact_paths) });
    for side in &r.engines {
        let e = &side.run;
        let path: Vec<[f64; 2]> = e.samples.iter().map(|s| [s.state.position.x, s.state.position.y]).collect();
        let (impacts, outlines) = outlined(&e.impacts);
        let mut paths = vec![path];
        for t in snapshots(&impacts) {
            if let Some(s) = e.samples.get(e.samples.partition_point(|s| s.t < t - 1e-12)) {
                paths.push(outline(&sc.body.shape, &s.state));
            }
        }
        let (id, mark) = (side.engine, engine_line(side.engine));
        f.series.push(Series { outlines, ..Series::new(&engine_label(side), Style::engine(id), mark, paths) });
    }
    // The lines, across the region the bodies visit.
    if let Some((x0, x1, y0, y1)) = f.bounds() {
        let span = (x1 - x0).max(y1 - y0);
        let c = nalgebra::Point2::new(0.5 * (x0 + x1), 0.5 * (y0 + y1));
        let paths = sc
            .obstacles
            .iter()
            .map(|l| {
                // Closest point of the line to the centre of the view, then half a span either way.
                let foot = l.point + l.tangent * l.tangent.dot(&(c - l.point));
                let (a, b) = (foot - l.tangent * 0.6 * span, foot + l.tangent * 0.6 * span);
                vec![[a.x, a.y], [b.x, b.y]]
            })
            .collect();
        f.series.push(Series::new("platforms / lines", Style::Geometry, Mark::Line, paths));
    }
    f.caption = format!(
        "Solid: the exact model with the scene's law (centre-of-mass path and outlines); {}.{}",
        engines_key(&engines(r)),
        if capped {
            format!(" Each side's impacts after its first {MAX_OUTLINED} are not outlined (the data say how many).")
        } else {
            String::new()
        }
    );
    f
}

/// The gaps to `lines` (scene indices).
fn gaps(r: &RunResult, curve: &[StateSample], lines: &[usize], reach: &Reach) -> Figure {
    let sc = &r.scene;
    let mut f = Figure::new("gap", "Normal distance g_N to each line", "t [s]", "g_N [m]");
    for &i in lines {
        let line = &sc.obstacles[i];
        let exact: Vec<[f64; 2]> = curve.iter().map(|s| [s.t, s.gap(i)]).collect();
        f = f.line(&format!("exact, {}", line.name), Style::ExactOn(i), Mark::Line, exact);
        for side in &r.engines {
            let pts = side.run.samples.iter().map(|s| [s.t, s.gap(i)]).collect();
            let (id, mark) = (side.engine, engine_line(side.engine));
            f = f.line(&format!("{id}, {}", line.name), Style::EngineOn(id, i), mark, pts);
        }
    }
    let persistent = has_persistent_contact(r);
    let (near, far) = (reach.near().len() - lines.len(), sc.obstacles.len() - reach.near().len());
    let m = reach.margin;
    let left_out = match (near, far) {
        (0, 0) => String::new(),
        (0, far) => {
            format!(
                " The other {far} lines are left out: the body never comes within {m} m (its bounding radius) of them."
            )
        }
        (near, far) => format!(
            " The {} lines the body comes nearest are shown; {near} more come within {m} m (its bounding radius){}: \
             their gaps are in run.mcap.",
            lines.len(),
            if far > 0 { format!(" and {far} never do") } else { String::new() }
        ),
    };
    f.caption = format!(
        "Solid: exact model; {}. A curve touching zero is an impact{}{}{left_out}",
        engines_key(&engines(r)),
        if persistent { ", one staying at zero persistent contact" } else { "" },
        if paper_scene(r) { " (the paper's figure 3c for this reading)." } else { "." },
    );
    f
}

fn energy(r: &RunResult, curve: &[StateSample]) -> Figure {
    let mut f = Figure::new("energy", "Kinetic, potential and total energy", "t [s]", "energy [J]");
    let series = |g: &dyn Fn(&StateSample) -> f64| curve.iter().map(|s| [s.t, g(s)]).collect::<Vec<[f64; 2]>>();
    f = f.line("kinetic, exact", ANALYTIC, Mark::Line, series(&|s| s.kinetic_energy));
    f = f.line("potential, exact", Style::ExactOn(1), Mark::Line, series(&|s| s.potential_energy));
    f = f.line("total, exact", Style::Paper, Mark::Line, series(&|s| s.kinetic_energy + s.potential_energy));
    for side in &r.engines {
        let e = &side.run;
        let pick = |g: &dyn Fn(&StateSample) -> f64| e.samples.iter().map(|s| [s.t, g(s)]).collect();
        let (id, mark) = (side.engine, engine_line(side.engine));
        f = f.line(&format!("kinetic, {id}"), Style::engine(id), mark, pick(&|s| s.kinetic_energy));
        f = f.line(&format!("potential, {id}"), Style::EngineOn(id, 1), mark, pick(&|s| s.potential_energy));
        let total = pick(&|s| s.kinetic_energy + s.potential_energy);
        f = f.line(&format!("total, {id}"), Style::EngineOn(id, 2), mark, total);
    }
    f.caption = energy_caption(r);
    f
}

/// Whether either side was ever in persistent contact.
fn has_persistent_contact(r: &RunResult) -> bool {
    !r.reference.contact.phases.is_empty()
        || !r.analytic.contact.phases.is_empty()
        || r.engines.iter().any(|e| !e.run.contact.phases.is_empty())
}

/// One of the paper's example scenes (their figures are the paper's figure 3): the scene says so (`paper`).
fn paper_scene(r: &RunResult) -> bool {
    r.scene.paper.is_some()
}

/// What the energy curves do in this scene: only a body in free flight between impacts on fixed lines keeps its
/// total energy between impacts.
fn energy_caption(r: &RunResult) -> String {
    let moving = r.scene.obstacles.iter().any(|l| !l.motion.is_fixed());
    let mut s = format!("Solid: exact model; {}. ", engines_key(&engines(r)));
    if has_persistent_contact(r) {
        s.push_str("In persistent contact the total falls by the work of friction; ");
    }
    if moving {
        s.push_str("a moving platform does work on the body, so the total can also rise; ");
    }
    s.push_str("in free flight the total is constant, and it jumps down at dissipative impacts");
    s.push_str(if paper_scene(r) { " (the paper's figure 3d)." } else { "." });
    s
}

/// Normal and tangential impulses of the k-th impact of every law and of the engine.
fn impulses(r: &RunResult) -> Vec<Figure> {
    let n = r.reference.impacts.len().max(r.analytic.impacts.len()).min(MAX_IMPACTS);
    if n == 0 {
        return Vec::new();
    }
    let groups: Vec<String> = (1..=n).map(|k| format!("impact {k}")).collect();
    let mut out = Vec::new();
    for (name, title, unit, pick) in [
        ("impulse_normal", "Normal impulse Lambda_N of each impact, every law and the engine", "Lambda_N [N s]", 0),
        (
            "impulse_tangential",
            "Tangential impulse Lambda_H of each impact, every law and the engine",
            "Lambda_H [N s]",
            1,
        ),
    ] {
        let value = |i: &crate::trace::ImpactRecord| if pick == 0 { i.lambda_n } else { i.lambda_h };
        let mut series: Vec<BarSeries> = r
            .laws
            .iter()
            .enumerate()
            .map(|(j, a)| BarSeries {
                label: format!(
                    "{} / {}{}",
                    a.law.law.name(),
                    a.law.friction.name(),
                    if a.termination.is_physical_end() { "" } else { " (stopped early)" }
                ),
                style: Style::Law(j),
                values: (0..n).map(|k| a.impacts.get(k).map_or(f64::NAN, value)).collect(),
            })
            .collect();
        for side in &r.engines {
            let (e, c) = (&side.run, &side.comparison);
            // The engine's impact paired with the reference's k-th.
            let values = (0..n)
                .map(|k| c.pairs.iter().find(|p| p.analytic == k).map_or(f64::NAN, |p| value(&e.impacts[p.engine])))
                .collect();
            series.push(BarSeries { label: engine_label(side), style: Style::engine(side.engine), values });
        }
        let mut f = Figure::new(name, title, "", unit);
        f.bars = Some(Bars { groups: groups.clone(), series });
        f.caption = "Each law's k-th impact (the runs may part ways after the first); the engine's bar is the \
                     impact paired with the Newton + Coulomb reference's k-th."
            .into();
        out.push(f);
    }
    out
}

fn errors_over_time(r: &RunResult, side: &EngineSide) -> Figure {
    let (e, c) = (&side.run, &side.comparison);
    let mut f = Figure::new(
        &format!("errors-{}", side.engine),
        &format!("{} minus exact reference over time", side.engine),
        "t [s]",
        "position [m], angle [rad], energy / 1000 [J]",
    );
    let within = e.samples.iter().zip(&c.reference_on_engine_grid).filter(|(s, _)| s.t <= c.horizon);
    let (mut p, mut a, mut en) = (Vec::new(), Vec::new(), Vec::new());
    let e0 = r.scene.body.kinetic_energy(&r.scene.initial)
        + r.scene.body.potential_energy(&r.scene.initial, &r.scene.gravity);
    for (s, rs) in within {
        let x = rs.state;
        let y = s.state;
        p.push([s.t, ((y.position.x - x.position.x).powi(2) + (y.position.y - x.position.y).powi(2)).sqrt()]);
        a.push([s.t, y.angle - x.angle]);
        let ex = rs.kinetic_energy + rs.potential_energy - e0;
        en.push([s.t, (s.kinetic_energy + s.potential_energy - e0 - ex) / 1000.0]);
    }
    f = f.line("centre-of-mass distance [m]", Style::engine(side.engine), Mark::Line, p);
    f = f.line("angle difference [rad]", REFERENCE, Mark::Line, a);
    f = f.line("energy difference / 1000 [J]", ANALYTIC, Mark::Line, en);
    f.caption =
        format!("Differences between {} and the like-for-like exact reference (Newton + Coulomb).", side.engine);
    f
}

/// The per-impact errors, if any impact is paired.
fn impact_errors(side: &EngineSide) -> Option<Figure> {
    let c = &side.comparison;
    let pairs: Vec<_> = c.pairs.iter().take(MAX_IMPACTS).collect();
    if pairs.is_empty() {
        return None;
    }
    let mut f = Figure::new(
        &format!("impact_errors-{}", side.engine),
        &format!("Per-impact errors of {} against the reference", side.engine),
        "",
        "error",
    );
    f.bars = Some(Bars {
        groups: pairs.iter().map(|p| format!("impact {}", p.analytic + 1)).collect(),
        series: vec![
            BarSeries {
                label: "time [ms]".into(),
                style: Style::engine(side.engine),
                values: pairs.iter().map(|p| 1e3 * p.errors.time_error).collect(),
            },
            BarSeries {
                label: "Lambda_N [%]".into(),
                style: ANALYTIC,
                values: pairs.iter().map(|p| 100.0 * p.errors.lambda_n_rel_error).collect(),
            },
            BarSeries {
                label: "Lambda_H [% of max(|Lambda_H|, 5 % Lambda_N)]".into(),
                style: REFERENCE,
                values: pairs.iter().map(|p| 100.0 * p.errors.lambda_h_rel_error).collect(),
            },
            BarSeries {
                label: "gN'_E [cm/s]".into(),
                style: Style::Law(0),
                values: pairs.iter().map(|p| 100.0 * p.errors.g_ne_error).collect(),
            },
        ],
    });
    f.caption = format!("{} minus reference for each paired impact.", side.engine);
    Some(f)
}

fn paper_figures(r: &RunResult, p: &PaperTable) -> Vec<Figure> {
    let n = p.impacts.len();
    let groups: Vec<String> = (1..=n).map(|k| format!("impact {k}")).collect();
    let ours = |k: usize| r.analytic.impacts.get(k);
    let first = r.engines.first();
    let engine = |k: usize| {
        let side = first?;
        side.comparison.pairs.iter().find(|q| q.analytic == k).map(|q| &side.run.impacts[q.engine])
    };
    let mut v = Figure::new("paper_velocities", &format!("Table {}: approach velocities", p.table), "", "m/s");
    v.bars = Some(Bars {
        groups: groups.clone(),
        series: vec![
            BarSeries {
                label: "gN'_A paper".into(),
                style: Style::Paper,
                values: p.impacts.iter().map(|i| i.g_na).collect(),
            },
            BarSeries {
                label: "gN'_A exact".into(),
                style: ANALYTIC,
                values: (0..n).map(|k| ours(k).map_or(f64::NAN, |i| i.g_na)).collect(),
            },
            BarSeries {
                label: "gN'_A engine".into(),
                style: first.map_or(Style::Law(1), |e| Style::engine(e.engine)),
                values: (0..n).map(|k| engine(k).map_or(f64::NAN, |i| i.g_na)).collect(),
            },
            BarSeries {
                label: "gH'_A paper".into(),
                style: Style::Law(3),
                values: p.impacts.iter().map(|i| i.g_ha).collect(),
            },
            BarSeries {
                label: "gH'_A exact".into(),
                style: Style::Law(5),
                values: (0..n).map(|k| ours(k).map_or(f64::NAN, |i| i.g_ha)).collect(),
            },
        ],
    });
    v.caption = "Printed values against the exact model of this reading (and the engine, which follows the Newton + \
                 Coulomb reference)."
        .into();
    let mut l = Figure::new("paper_impulses", &format!("Table {}: compression impulses", p.table), "", "N s");
    l.bars = Some(Bars {
        groups,
        series: vec![
            BarSeries {
                label: "Lambda_NC paper".into(),
                style: Style::Paper,
                values: p.impacts.iter().map(|i| i.lambda_nc).collect(),
            },
            BarSeries {
                label: "Lambda_NC exact".into(),
                style: ANALYTIC,
                values: (0..n).map(|k| ours(k).and_then(|i| i.lambda_nc).unwrap_or(f64::NAN)).collect(),
            },
            BarSeries {
                label: "Lambda_HC paper".into(),
                style: Style::Law(3),
                values: p.impacts.iter().map(|i| i.lambda_hc.unwrap_or(f64::NAN)).collect(),
            },
            BarSeries {
                label: "Lambda_HC exact".into(),
                style: Style::Law(5),
                values: (0..n).map(|k| ours(k).and_then(|i| i.lambda_hc).unwrap_or(f64::NAN)).collect(),
            },
        ],
    });
    l.caption = "The engine does not split an impact into compression and expansion, so it has no bar here.".into();
    let mut figs = vec![v, l];
    // A quantity the table does not print (Lambda_HC without friction) has no bars.
    for f in &mut figs {
        if let Some(b) = &mut f.bars {
            b.series.retain(|s| s.values.iter().any(|v| v.is_finite()));
        }
    }
    figs
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::Scene;

    /// The scene's disk dropped on a floor, named `name`, with `paper` as its paper field if given.
    fn run(name: &str, paper: Option<&str>) -> RunResult {
        let text = crate::scene::testing::disk_on_floor(0.5, 1.0, 0.125, 1.0, 0.5).source_text;
        let text = text.replacen("name = \"t\"", &format!("name = \"{name}\""), 1);
        let text = paper.map_or(text.clone(), |p| format!("paper = \"{p}\"\n{text}"));
        let scene = Scene::parse(&text, "t.toml".as_ref()).unwrap();
        crate::run_scene(&scene, &crate::RunOptions::default())
    }

    /// Regression (issue 30): a scene was taken for one of the paper's by the `paper-` prefix of its name; now by
    /// its `paper` field, whatever its name.
    #[test]
    fn the_paper_s_scenes_are_known_by_their_field_not_their_name() {
        for (name, paper, cites) in
            [("paper-mine", None, false), ("drop", Some("Table 2"), true), ("paper-x", Some("Table 3"), true)]
        {
            let r = run(name, paper);
            let caption = energy_caption(&r);
            println!("{name} {paper:?}: {caption}");
            assert_eq!(caption.contains("the paper's figure 3d"), cites, "{name} {paper:?}");
        }
    }
}
