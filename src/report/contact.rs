//! Figures of persistent contact: normal and friction force, slip velocity and friction work over time, per
//! obstacle, the exact reference (solid) beside the engine (dashed); the impulses of the impacts between the
//! contact phases as markers in a panel of their own (an impulse is not a force); and with a vibrating platform,
//! the friction work of every platform cycle.

use super::figure::{engine_line, engine_marker, engines_key, Figure, Mark, Series, Style};
use crate::model::EngineId;
use crate::present::number::seconds;
use crate::sides::RunResult;
use crate::trace::{ContactHistory, ContactSample, ImpactRecord};

/// The intervals in which obstacle `i` is in persistent contact: its phases, joined where one mode follows the
/// other without the contact opening (a stick-slip transition does not break the curve).
fn intervals(h: &ContactHistory, i: usize) -> Vec<(f64, f64)> {
    let mut out: Vec<(f64, f64)> = Vec::new();
    for p in h.phases.iter().filter(|p| p.obstacle_index == i) {
        match out.last_mut() {
            Some(last) if p.start <= last.1 => last.1 = last.1.max(p.end),
            _ => out.push((p.start, p.end)),
        }
    }
    out
}

/// One path per contact interval of obstacle `i`: its samples in time order.
fn paths(h: &ContactHistory, i: usize, value: &dyn Fn(&ContactSample) -> f64) -> Vec<Vec<[f64; 2]>> {
    // Samples are stamped at the interval's ends to within rounding.
    let tol = 1e-9;
    intervals(h, i)
        .into_iter()
        .map(|(a, b)| {
            // The samples are in time order: each interval's are found by bisection, not by a scan of all of
            // them (10^4 intervals of 10^6 samples took minutes).
            let from = h.samples.partition_point(|s| s.t < a - tol);
            h.samples[from..]
                .iter()
                .take_while(|s| s.t <= b + tol)
                .filter(|s| s.obstacle_index == i)
                .map(|s| [s.t, value(s)])
                .collect::<Vec<[f64; 2]>>()
        })
        .filter(|p| !p.is_empty())
        .collect()
}

/// The side of a contact series: which run produced it, its label, colour and mark.
#[derive(Clone, Copy)]
enum Run {
    Exact,
    Engine(EngineId),
}

impl Run {
    fn label(self, obstacle: &str) -> String {
        match self {
            Run::Exact => format!("exact, {obstacle}"),
            Run::Engine(id) => format!("{id}, {obstacle}"),
        }
    }
    fn style(self, i: usize) -> Style {
        match self {
            Run::Exact => Style::ExactOn(i),
            Run::Engine(id) => Style::EngineOn(id, i),
        }
    }
    fn line(self) -> Mark {
        match self {
            Run::Exact => Mark::Line,
            Run::Engine(id) => engine_line(id),
        }
    }
    fn marker(self) -> Mark {
        match self {
            Run::Exact => Mark::Points,
            Run::Engine(id) => engine_marker(id),
        }
    }
}

/// The two histories of a run, the exact reference's first.
fn histories(r: &RunResult) -> Vec<(Run, &ContactHistory)> {
    let mut out = vec![(Run::Exact, &r.reference.contact)];
    out.extend(r.engines.iter().map(|e| (Run::Engine(e.engine), &e.run.contact)));
    out
}

/// The caption's key to the engines' markers: "crosses: rapier2d; triangles: box2d".
fn markers_key(r: &RunResult) -> String {
    let word = |m: Mark| if m == Mark::Triangles { "triangles" } else { "crosses" };
    r.engines.iter().map(|e| format!("{}: {}", word(engine_marker(e.engine)), e.engine)).collect::<Vec<_>>().join("; ")
}

/// The contact figures of a scene, if either side was ever in persistent contact.
pub fn contact_figures(r: &RunResult) -> Vec<Figure> {
    let engines: Vec<EngineId> = r.engines.iter().map(|e| e.engine).collect();
    if histories(r).iter().all(|(_, h)| h.samples.is_empty()) {
        return Vec::new();
    }
    // (file stem, title, y label, the quantity, its unit)
    type Spec<'a> = (&'a str, &'a str, &'a str, &'a dyn Fn(&ContactSample) -> f64, &'a str);
    let specs: [Spec; 4] = [
        (
            "contact-normal-force",
            "Normal contact force in persistent contact",
            "lambda_N [N]",
            &|s| s.normal_force,
            "Sum over the obstacle's touching points; the engine's is its normal impulse per step divided by dt. \
             Impacts are in the impulse figure, not here.",
        ),
        (
            "contact-friction-force",
            "Friction force along each line",
            "lambda_H [N]",
            &|s| s.tangential_force,
            "Positive along the line's direction; |lambda_H| = mu lambda_N while sliding, less while sticking.",
        ),
        (
            "contact-slip",
            "Slip velocity relative to each line",
            "gH' [m/s]",
            &|s| s.slip_velocity,
            "Zero while the contact sticks; the engine's sticks below its stick_speed.",
        ),
        (
            "contact-friction-work",
            "Cumulative work of the friction forces",
            "W_friction [J]",
            &|s| s.friction_work,
            "Energy taken out by friction in persistent contact (impacts excluded).",
        ),
    ];
    let mut out = Vec::new();
    for (name, title, y, value, caption) in specs {
        let mut f = Figure::new(name, title, "t [s]", y);
        f.x_range = Some([0.0, r.scene.duration]);
        for (i, line) in r.scene.obstacles.iter().enumerate() {
            for (run, h) in histories(r) {
                let paths = paths(h, i, value);
                if !paths.is_empty() {
                    f.series.push(Series::new(&run.label(&line.name), run.style(i), run.line(), paths));
                }
            }
        }
        f.caption = format!(
            "Solid: the exact reference (Newton + Coulomb); {}; one curve per contact interval (a gap is the \
             contact open). {caption}",
            engines_key(&engines)
        );
        out.push(f);
    }
    out.extend(impact_impulses(r));
    out.extend(cycle_work(r));
    out
}

/// The normal impulse of every impact over time, per obstacle: the impacts between (and into) the contact phases.
fn impact_impulses(r: &RunResult) -> Option<Figure> {
    let mut f = Figure::new("contact-impacts", "Normal impulse of each impact", "t [s]", "Lambda_N [N s]");
    f.x_range = Some([0.0, r.scene.duration]);
    let runs: Vec<(Run, &[ImpactRecord])> = std::iter::once((Run::Exact, r.reference.impacts.as_slice()))
        .chain(r.engines.iter().map(|e| (Run::Engine(e.engine), e.run.impacts.as_slice())))
        .collect();
    for (i, line) in r.scene.obstacles.iter().enumerate() {
        for (run, impacts) in &runs {
            let pts: Vec<[f64; 2]> =
                impacts.iter().filter(|m| m.obstacle_index == i).map(|m| [m.t, m.lambda_n]).collect();
            if !pts.is_empty() {
                f.series.push(Series::new(&run.label(&line.name), run.style(i), run.marker(), vec![pts]));
            }
        }
    }
    if f.series.is_empty() {
        return None;
    }
    let windowed = r.engines.iter().any(|e| e.run.impacts.iter().any(super::observations::windowed));
    f.caption = format!(
        "Circles: the exact reference's impacts; {}. {}",
        markers_key(r),
        if windowed {
            format!(
                "An engine impact whose window reached {} steps is booked as that whole window's impulse (persistent \
                 contact follows), so it is not comparable with an exact touch.",
                r.scene.engine.max_impact_steps
            )
        } else {
            String::new()
        }
    );
    Some(f)
}

/// With a vibrating platform: the energy friction takes out in each platform cycle, per obstacle and summed.
fn cycle_work(r: &RunResult) -> Option<Figure> {
    // Each comparison holds the reference's cycles (index 0) beside its engine's (index 1).
    let first = &r.engines.first()?.comparison.contact;
    let period = first.vibration_period?;
    if first.cycle_friction_work.is_empty() {
        return None;
    }
    let mut f = Figure::new(
        "contact-cycle-work",
        &format!("Energy dissipated by friction in each platform cycle ({})", seconds(period)),
        "cycle",
        "-W_friction per cycle [J]",
    );
    let runs = std::iter::once((Run::Exact, first, 0))
        .chain(r.engines.iter().map(|e| (Run::Engine(e.engine), &e.comparison.contact, 1)));
    for (run, c, k) in runs {
        let series = |pick: &dyn Fn(&crate::compare::contact::CycleFrictionWork) -> f64| -> Vec<[f64; 2]> {
            c.cycle_friction_work.iter().enumerate().map(|(n, w)| [(n + 1) as f64, -pick(w)]).collect()
        };
        let total = series(&|w| w.work[k].iter().sum());
        let (label, style) = match run {
            Run::Exact => ("exact, all contacts".to_string(), Style::Paper),
            Run::Engine(id) => (format!("{id}, all contacts"), Style::engine(id)),
        };
        f.series.push(Series::new(&label, style, run.line(), vec![total.clone()]));
        f.series.push(Series::new("", style, run.marker(), vec![total]));
        for (i, line) in r.scene.obstacles.iter().enumerate() {
            let per = series(&|w| w.work[k].get(i).copied().unwrap_or(0.0));
            if per.iter().any(|p| p[1] != 0.0) {
                f.series.push(Series::new(&run.label(&line.name), run.style(i), run.line(), vec![per]));
            }
        }
    }
    f.caption = format!(
        "Solid: the exact reference; {}; with markers: the sum over the contacts (black: exact, each engine in its \
         own colour). A flat curve is a steady state; a rising or falling one is not (yet).",
        engines_key(&r.engines.iter().map(|e| e.engine).collect::<Vec<_>>())
    );
    Some(f)
}
