//! A scene's observations: sentences written from the numbers of one run (the comparisons made where the sides
//! meet; nothing is recomputed), saying where each engine differs from the like-for-like reference and by how
//! much, the largest disagreement first, and then what the reader needs to place them. (A deviation record's
//! explanation is a [`crate::gate::Finding`]; these are computed, not written by people.)
//!
//! Each observation names what it comes from ([`Source`]): the gate's metric where the gate has one, else the
//! summary.json quantity it reads. A difference is given relative to the reference only when the reference is well
//! away from zero; otherwise absolutely, with its unit.

use std::fmt;

use crate::compare::contact::{ContactComparison, CycleFrictionWork, ObstacleContactComparison};
use crate::compare::Comparison;
use crate::engine::EngineRun;
use crate::gate::Metric;
use crate::model::{EngineId, Regime};
use crate::present::number::{num, pct, precise, sig, signed};
use crate::sides::RunResult;

named_enum! {
    /// A summary.json quantity an observation of context reads, where no gate metric measures it.
    #[derive(Clone, Copy, Debug, PartialEq, Eq)]
    pub enum Context {
        /// The impacts paired with the reference, and the law compared with.
        Pairs = "pairs",
        /// The engine's collision polygon against the exact shape.
        EngineShape = "engine.shape",
        /// The first impact's normal impulse under every law and friction model.
        LawsFirstImpulse = "laws[].impacts[0].lambda_n",
        /// Where each law and friction model's run ended.
        LawsTermination = "laws[].termination",
        /// The notes that flag the scene's own law at its impacts.
        AnalyticNotes = "analytic.impacts[].notes",
    }
}

/// What an observation comes from: a gate metric, or a quantity of context.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Source {
    /// The gate's metric of the disagreement.
    Metric(Metric),
    /// A summary.json quantity no metric measures.
    Context(Context),
}

impl fmt::Display for Source {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Source::Metric(m) => f.write_str(m.name()),
            Source::Context(c) => f.write_str(c.name()),
        }
    }
}

impl From<Metric> for Source {
    fn from(m: Metric) -> Source {
        Source::Metric(m)
    }
}

impl From<Context> for Source {
    fn from(c: Context) -> Source {
        Source::Context(c)
    }
}

/// One observation.
#[derive(Clone, Debug, PartialEq)]
pub struct Observation {
    /// The engine it is about (`None`: the exact side, or context).
    pub engine: Option<EngineId>,
    /// What it comes from: a gate metric, or a summary.json quantity.
    pub source: Source,
    /// The finding in one sentence, with its numbers.
    pub text: String,
    /// A quantity the scene exists to show (friction work per cycle for a vibrating platform, the contact for a
    /// persistent-contact scene, the impact for an impact scene): listed before the others.
    pub primary: bool,
    /// How large the disagreement is, relative to its reference's scale (0 for context): the order within
    /// primary and secondary findings.
    pub weight: f64,
}

fn finding(source: impl Into<Source>, weight: f64, text: String) -> Observation {
    Observation { engine: None, source: source.into(), text, primary: false, weight }
}

fn primary(mut f: Observation) -> Observation {
    f.primary = true;
    f
}

/// A difference in words: `"50 % less"` against a reference well away from zero (`|exact| > floor`), else
/// `"0.049 J more"`; and its size relative to `max(|exact|, floor)`.
fn difference(engine: f64, exact: f64, floor: f64, unit: &str, more: &str, less: &str) -> (String, f64) {
    let d = engine - exact;
    let word = if d >= 0.0 { more } else { less };
    let size = d.abs() / exact.abs().max(floor);
    let text = if exact.abs() > floor {
        format!("{} {word}", pct(d.abs() / exact.abs()))
    } else {
        format!("{} {unit} {word}", precise(d.abs()))
    };
    (text, size)
}

/// Observations of one scene, the largest disagreement first, context after.
pub fn observations(r: &RunResult) -> Vec<Observation> {
    let mut out = Vec::new();
    for side in &r.engines {
        let (e, c) = (&side.run, &side.comparison);
        // A run that did not cover the scene compared nothing: say that, and only that.
        if c.completion.failed() {
            out.push(Observation { engine: Some(side.engine), ..primary(not_run(e, c)) });
            continue;
        }
        // What the scene is for comes first: the platform's dissipation, else the contact, else the impact.
        let (cycles, contact, impact) = (cycle_work(&c.contact), contact(r, c), first_impact(r, side.engine, e, c));
        let lead =
            [!cycles.is_empty(), cycles.is_empty() && !contact.is_empty(), cycles.is_empty() && contact.is_empty()];
        let mut mine = Vec::new();
        for (group, lead) in [cycles, contact, impact].into_iter().zip(lead) {
            mine.extend(group.into_iter().map(|f| if lead { primary(f) } else { f }));
        }
        mine.extend(trajectory(r, c));
        out.extend(mine.into_iter().map(|o| Observation { engine: Some(side.engine), ..o }));
    }
    out.extend(uncovered(r));
    out.sort_by(|a, b| b.primary.cmp(&a.primary).then(b.weight.total_cmp(&a.weight)));
    out.extend(context(r));
    out
}

/// What of the scene was not compared: the exact reference ending before the scene does, and each engine asked
/// for that the scene leaves out. Each is a gate failure (`not_compared`), so it leads.
fn uncovered(r: &RunResult) -> Vec<Observation> {
    let mut out = Vec::new();
    let (end, duration) = (&r.reference.termination, r.scene.duration);
    if end.time() < duration * (1.0 - 1e-12) {
        out.push(primary(finding(
            Metric::NotCompared,
            f64::INFINITY,
            format!(
                "The exact reference ({} law, {} friction) ends at t = {} s of the scene's {} s: {}. Nothing after \
                 that is compared, so no engine is judged on the rest of the scene.",
                r.reference.law.law.name(),
                r.reference.law.friction.name(),
                precise(end.time()),
                precise(duration),
                end
            ),
        )));
    }
    for &e in &r.not_run {
        out.push(Observation {
            engine: Some(e),
            ..primary(finding(
                Metric::NotCompared,
                f64::INFINITY,
                "Asked for, but the scene's [engine] engines leaves this engine out: nothing of the scene is \
                 compared in it."
                    .into(),
            ))
        });
    }
    out
}

/// The energy friction takes out per platform cycle, and whether it has settled.
fn cycle_work(c: &ContactComparison) -> Vec<Observation> {
    let (Some(period), Some([a, e])) = (c.vibration_period, c.friction_work_per_cycle) else { return Vec::new() };
    let n = c.cycle_friction_work.len();
    let (what, size) = difference(-e, -a, 1e-6, "J", "more", "less");
    let mut out = vec![finding(
        Metric::CycleWorkRel,
        size,
        format!(
            "Friction dissipation per platform cycle ({} s): the engine dissipates {what} than the exact reference \
             ({} vs {} J per cycle, mean over cycles {}-{}).",
            precise(period),
            precise(-e),
            precise(-a),
            n + 1 - c.cycles,
            n
        ),
    )];
    if n >= 4 {
        let side = |k: usize| trend(&c.cycle_friction_work, k);
        out.push(finding(
            Metric::CycleWorkRel,
            // Right after the per-cycle difference it qualifies.
            size * (1.0 - 1e-9),
            format!(
                "Friction dissipation per cycle over the run: exact {}; engine {}. {}",
                side(0),
                side(1),
                if [0, 1].iter().all(|&k| settled(&c.cycle_friction_work, k)) {
                    "Both have settled, so the means above are steady-state values."
                } else {
                    "The run is too short for a steady state: the means above describe these cycles, not the limit."
                }
            ),
        ));
    }
    out
}

/// The energy dissipated in each cycle by side `k` (J, >= 0).
fn dissipation(cycles: &[CycleFrictionWork], k: usize) -> Vec<f64> {
    cycles.iter().map(|w| -w.work[k].iter().sum::<f64>()).collect()
}

/// Relative change of the dissipation per cycle over the second half of the cycles, from a least-squares line.
fn half_change(cycles: &[CycleFrictionWork], k: usize) -> f64 {
    let d = dissipation(cycles, k);
    let tail = &d[d.len() / 2..];
    let m = tail.len() as f64;
    let (mx, my) = ((m - 1.0) / 2.0, tail.iter().sum::<f64>() / m);
    let (sxy, sxx) = tail.iter().enumerate().fold((0.0, 0.0), |(a, b), (i, y)| {
        let x = i as f64 - mx;
        (a + x * (y - my), b + x * x)
    });
    (sxy / sxx) * (m - 1.0) / my.abs().max(1e-300)
}

/// A steady state: the dissipation per cycle changes by less than 5 % over the second half of the run.
fn settled(cycles: &[CycleFrictionWork], k: usize) -> bool {
    half_change(cycles, k).abs() < 0.05
}

/// The trend of side `k` in words.
fn trend(cycles: &[CycleFrictionWork], k: usize) -> String {
    let d = dissipation(cycles, k);
    let n = d.len();
    let change = half_change(cycles, k);
    let state = if settled(cycles, k) {
        "settled".to_string()
    } else {
        format!("{}, not settled", if change > 0.0 { "still rising" } else { "still falling" })
    };
    format!(
        "{} J in cycle 1, {} J in cycle 2, {} J in cycle {n} ({state}: {} % over cycles {}-{n})",
        precise(d[0]),
        precise(d[1]),
        precise(d[n - 1]),
        signed(100.0 * change, 3),
        n / 2 + 1
    )
}

/// Persistent contact: friction work, time sticking and sliding, normal force, transitions.
fn contact(r: &RunResult, comparison: &Comparison) -> Vec<Observation> {
    let c = &comparison.contact;
    let mut out = Vec::new();
    if c.obstacles.iter().all(|o| o.time_in_contact == [0.0, 0.0]) {
        return out;
    }
    // Without friction there is no friction work to compare, and no stick or slip: only time in contact.
    if c.vibration_period.is_none() && comparison.reference.mu != 0.0 {
        let (what, size) = difference(-c.friction_work_engine, -c.friction_work_reference, 1e-3, "J", "more", "less");
        out.push(finding(
            Metric::FrictionWork,
            size,
            format!(
                "Friction work in persistent contact over the run: the engine dissipates {what} than the exact \
                 reference ({} vs {} J).",
                precise(-c.friction_work_engine),
                precise(-c.friction_work_reference)
            ),
        ));
    }
    type Pick = fn(&ObstacleContactComparison) -> [f64; 2];
    let sticking: Pick = |o| o.time_sticking;
    let sliding: Pick = |o| o.time_sliding;
    let frictionless: Pick = |o| o.time_frictionless;
    for (metric, what, pick) in [
        (Metric::StickingTime, "sticks", sticking),
        (Metric::SlidingTime, "slides", sliding),
        (Metric::ContactTime, "is in (frictionless) contact", frictionless),
    ] {
        let gap = |o: &&ObstacleContactComparison| (pick(o)[1] - pick(o)[0]).abs();
        let Some(o) = c.obstacles.iter().max_by(|a, b| gap(a).total_cmp(&gap(b))) else { continue };
        let [a, e] = pick(o);
        let span = o.time_in_contact[0].max(o.time_in_contact[1]);
        if span <= 0.0 || (e - a).abs() < 1e-9 {
            continue;
        }
        out.push(finding(
            metric,
            (e - a).abs() / span,
            format!(
                "On {}, the engine {what} {} s {} than the exact reference ({} vs {} s of {} s in contact).",
                o.obstacle,
                precise((e - a).abs()),
                if e > a { "longer" } else { "shorter" },
                precise(e),
                precise(a),
                precise(span)
            ),
        ));
    }
    if let Some(o) = c.obstacles.iter().filter(|o| o.normal_force_rms > 0.0).max_by(|a, b| {
        (a.normal_force_rms_error / a.normal_force_rms).total_cmp(&(b.normal_force_rms_error / b.normal_force_rms))
    }) {
        let rel = o.normal_force_rms_error / o.normal_force_rms;
        out.push(finding(
            Metric::NormalForceRel,
            rel,
            format!(
                "Normal contact force on {}: the RMS difference is {} of the exact RMS force ({} of {} N, over \
                 the engine's {} contact samples).",
                o.obstacle,
                pct(rel),
                precise(o.normal_force_rms_error),
                precise(o.normal_force_rms),
                o.samples
            ),
        ));
    }
    let exact = r.reference.contact.transitions.iter().filter(|t| t.t <= comparison.horizon).count();
    if exact > 0 || !c.extra.is_empty() {
        out.push(finding(
            Metric::MissingTransitions,
            c.missing.len() as f64 / exact.max(1) as f64,
            format!(
                "Stick/slip/open/close transitions: {} of the {exact} exact ones have an engine counterpart within {} s \
                 (worst time difference {} s); the engine has {} of its own.",
                c.pairs.len(),
                precise(c.window),
                precise(c.transition_time_error_max),
                c.extra.len()
            ),
        ));
    }
    out
}

/// Whether the engine booked this impact as a whole capped window (persistent contact followed); the engine's
/// impact detection notes it.
pub fn windowed(i: &crate::trace::ImpactRecord) -> bool {
    i.notes.iter().any(|n| matches!(n, crate::trace::ImpactNote::WindowCapped { .. }))
}

/// Where engine `e` applies restitution without friction (the finding's `source` says it in full).
fn restitution_pass_in(e: EngineId) -> &'static str {
    crate::engine::descriptor(e).restitution_pass
}

/// The first paired impact: time, normal and friction impulse, separation velocity.
fn first_impact(r: &RunResult, engine: EngineId, e: &EngineRun, c: &Comparison) -> Vec<Observation> {
    let mut out = Vec::new();
    let Some(p) = c.pairs.first() else { return out };
    let law = &c.reference;
    let (a, g) = (&r.reference.impacts[p.analytic], &e.impacts[p.engine]);
    if windowed(g) {
        out.push(finding(
            Metric::LambdaNRel,
            0.0,
            format!(
                "First contact on {} (not compared): the exact model has an impact of {} N s at {} s; the engine's \
                 contact there lasted its whole {}-step impact window and became persistent contact, so its {} N s is \
                 the impulse of that window, not of an impact.",
                a.obstacle,
                precise(a.lambda_n),
                precise(a.t),
                r.scene.engine.max_impact_steps,
                precise(g.lambda_n)
            ),
        ));
        return out;
    }
    let (what, size) = difference(g.lambda_n, a.lambda_n, 1e-9, "N s", "larger", "smaller");
    out.push(finding(
        Metric::LambdaNRel,
        size,
        format!(
            "First impact ({}): the engine's normal impulse is {what} than the exact one ({} vs {} N s); it starts {} ms \
             {} the exact time {} s (impacts begin in the step that ends in contact); the normal separation \
             velocity differs by {} m/s.",
            a.obstacle,
            precise(g.lambda_n),
            precise(a.lambda_n),
            precise(1e3 * p.errors.time_error.abs()),
            if p.errors.time_error <= 0.0 { "before" } else { "after" },
            sig(a.t, 7),
            signed(p.errors.g_ne_error, 4)
        ),
    ));
    if law.mu > 0.0 && a.lambda_h.abs() > 0.05 * a.lambda_n {
        let ratio = g.lambda_h / a.lambda_h;
        let restitution_pass = 1.0 / (1.0 + law.restitution);
        let why = if a.regime == Regime::Slip && (ratio - restitution_pass).abs() < 0.05 {
            format!(
                " The exact impact slips throughout, so Coulomb gives -mu Lambda_N; the ratio matches 1/(1+e) = {}: \
                 {}, so only the compression impulse carries friction.",
                num(restitution_pass),
                restitution_pass_in(engine)
            )
        } else {
            format!(" The exact impact's regime is {}.", a.regime)
        };
        out.push(finding(
            Metric::LambdaHRel,
            (ratio - 1.0).abs(),
            format!(
                "Friction impulse of the first impact: the engine's is {} times the exact one ({} vs {} N s).{why}",
                num(ratio),
                precise(g.lambda_h),
                precise(a.lambda_h)
            ),
        ));
    }
    if a.feature.len() > 1 {
        let after = e.samples.iter().find(|s| s.t > g.t + 0.01);
        let exact_after = r.reference.trajectory.state_at(a.t + 1e-9);
        if let Some(s) = after {
            let (ratio_e, ratio_a) = (-g.g_ne / g.g_na, -a.g_ne / a.g_na);
            out.push(finding(
                Metric::GNe,
                (ratio_e - ratio_a).abs() / ratio_a.abs().max(0.05),
                format!(
                    "Simultaneous contacts ({}): the exact impact leaves the body spinning at {} rad/s; the engine, \
                     at {} rad/s 10 ms later, with gN'_E/gN'_A = {} instead of {}.",
                    a.features().unwrap_or_default(),
                    num(exact_after.omega),
                    num(s.state.omega),
                    num(ratio_e),
                    num(ratio_a)
                ),
            ));
        }
    }
    out
}

/// The whole run: trajectory, penetration, energy.
fn trajectory(r: &RunResult, c: &Comparison) -> Vec<Observation> {
    let m = &c.run;
    let size = r.scene.body.shape.bounding_radius();
    // Energy changes are compared absolutely (a conservative reference changes by ~0), and sized against the
    // energy that moved: the reference's change and its friction work.
    let d = m.energy_drift_engine - m.energy_drift_reference;
    let moved = m.energy_drift_reference.abs().max(c.contact.friction_work_reference.abs()).max(1e-3);
    vec![
        finding(
            Metric::PositionMax,
            m.position_error_max / size,
            format!(
                "Trajectory: the centre of mass differs by at most {} m ({} of the body's radius {} m; RMS {} m), \
                 the angle by {} rad; the runs {}.",
                precise(m.position_error_max),
                pct(m.position_error_max / size),
                precise(size),
                precise(m.position_error_rms),
                precise(m.angle_error_max),
                m.divergence_time
                    .map_or("never part by more than 1 cm".into(), |t| format!("part by 1 cm at t = {} s", precise(t)))
            ),
        ),
        finding(
            Metric::MaxPenetration,
            m.max_penetration / size,
            format!(
                "Penetration: the exact shape at the engine's pose goes at most {} m into a line ({} of the body's \
                 radius).",
                precise(m.max_penetration),
                pct(m.max_penetration / size)
            ),
        ),
        finding(
            Metric::EnergyDrift,
            (d.abs() / moved).min(10.0),
            format!(
                "Energy: the engine ends the run with {} J {} energy than the exact model (change over the run: engine \
                 {} J, exact {} J).",
                precise(d.abs()),
                if d >= 0.0 { "more" } else { "less" },
                precise(m.energy_drift_engine),
                precise(m.energy_drift_reference)
            ),
        ),
    ]
}

/// An engine run that did not cover the scene: where it ended and, if the engine said, why.
fn not_run(e: &EngineRun, c: &Comparison) -> Observation {
    let k = &c.completion;
    let why = e.notes.iter().find(|n| matches!(n, crate::trace::EngineNote::Stopped { .. }));
    finding(
        Metric::EngineRun,
        f64::INFINITY,
        format!(
            "The engine did not simulate the scene: {} of {} steps, ending at t = {} s of {} s{}{}; nothing of this \
             run is compared.",
            k.steps_taken,
            k.steps_asked,
            precise(k.t_end),
            precise(k.duration),
            if k.finite { "" } else { " in a non-finite state" },
            why.map_or(String::new(), |n| format!(" ({n})"))
        ),
    )
}

/// What the reader needs to place the observations: what is compared, each engine's polygon, the other laws.
fn context(r: &RunResult) -> Vec<Observation> {
    let mut out = Vec::new();
    let sc = &r.scene;
    for side in r.engines.iter().filter(|s| !s.comparison.completion.failed()) {
        let (e, c) = (&side.run, &side.comparison);
        let law = &c.reference;
        out.push(finding(
            Context::Pairs,
            0.0,
            format!(
                "{} is compared with the exact {} law with {} friction (e = {}, mu = {}), the like-for-like \
                 reference for its Newton-type velocity law; {} of {} reference impacts are paired, {} missing, {} \
                 extra.",
                side.engine,
                law.law.name(),
                law.friction.name(),
                law.restitution,
                law.mu,
                c.pairs.len(),
                r.reference.impacts.iter().filter(|i| i.t <= c.horizon).count(),
                c.missing.len(),
                c.extra.len()
            ),
        ));
        if e.shape.vertices > 4 {
            out.push(finding(
                Context::EngineShape,
                0.0,
                format!(
                    "{}'s collision polygon has {} vertices{}: area {} % and polar moment {} % against the \
                     exact shape.",
                    side.engine,
                    e.shape.vertices,
                    if e.shape.pieces > 1 { format!(" (as {} convex pieces)", e.shape.pieces) } else { String::new() },
                    signed(100.0 * e.shape.area_error, 3),
                    signed(100.0 * e.shape.inertia_error, 3)
                ),
            ));
        }
    }
    // How the laws differ on the first impact.
    let firsts: Vec<_> = r.laws.iter().filter_map(|a| a.impacts.first().map(|i| (a, i))).collect();
    if firsts.len() > 1 {
        let (lo, hi) = firsts
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), (_, i)| (l.min(i.lambda_n), h.max(i.lambda_n)));
        let gains: Vec<String> = firsts
            .iter()
            .filter(|(_, i)| i.delta_energy > 1e-9 * i.lambda_n.abs().max(1.0))
            .map(|(a, i)| format!("{}/{} ({} J)", a.law.law.name(), a.law.friction.name(), signed(i.delta_energy, 4)))
            .collect();
        out.push(finding(
            Context::LawsFirstImpulse,
            0.0,
            format!(
                "Across the {} laws and friction models, the first impact's normal impulse ranges from {} to {} N s{}.{}",
                firsts.len(),
                precise(lo),
                precise(hi),
                if hi - lo < 1e-9 * hi.abs().max(1.0) { " (they coincide)" } else { "" },
                if gains.is_empty() { String::new() } else { format!(" Energy gained by: {}.", gains.join(", ")) }
            ),
        ));
    }
    // Variants that stopped short of the scene's end for want of budget or a method's failure: their later
    // impacts are missing from the table and the impulse figures.
    let short: Vec<String> = r
        .laws
        .iter()
        .filter(|a| !a.termination.is_physical_end())
        .map(|a| format!("{}/{} ({})", a.law.law.name(), a.law.friction.name(), a.termination))
        .collect();
    if !short.is_empty() {
        out.push(finding(
            Context::LawsTermination,
            0.0,
            format!(
                "{} of the {} laws and friction models stopped before the scene's end, so their later impacts are \
                 missing: {}.",
                short.len(),
                r.laws.len(),
                short.join("; ")
            ),
        ));
    }
    let warned: Vec<String> =
        r.analytic.impacts.iter().flat_map(|i| i.notes.iter().filter(|n| n.flags()).map(|n| n.to_string())).collect();
    if !warned.is_empty() {
        let shown = warned.iter().take(3).cloned().collect::<Vec<_>>().join("; ");
        out.push(finding(
            Context::AnalyticNotes,
            0.0,
            format!(
                "The scene's own law ({} / {}) is flagged at {} impacts: {}{}.",
                sc.contact.law.name(),
                sc.contact.friction.name(),
                warned.len(),
                shown,
                if warned.len() > 3 { "; ... (see the impact table)" } else { "" }
            ),
        ));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{run_scene, RunOptions, Scene};

    fn run(name: &str) -> RunResult {
        let path = format!("scenes/{name}.toml");
        let text = crate::embedded::file(&path).expect("a reference scene");
        let scene = Scene::parse(text, path.as_ref()).expect("a valid reference scene");
        run_scene(&scene, &RunOptions::default())
    }

    /// Regression (issue 30): the friction work in persistent contact was labelled `friction_work_rel`, which is
    /// no metric: the observation names the gate's `friction_work`, for every engine of a sliding scene.
    #[test]
    fn persistent_friction_work_is_observed_under_its_metric() {
        let r = run("box-slide-to-rest");
        let all = observations(&r);
        for side in &r.engines {
            let work: Vec<&Observation> = all
                .iter()
                .filter(|o| o.engine == Some(side.engine) && o.source == Source::Metric(Metric::FrictionWork))
                .collect();
            println!("{}: {:?}", side.engine, work.iter().map(|o| &o.text).collect::<Vec<_>>());
            assert_eq!(work.len(), 1, "{}: one friction-work observation", side.engine);
            assert!(work[0].text.starts_with("Friction work in persistent contact"), "{}", work[0].text);
        }
        for o in &all {
            // Every label is a metric's or a context quantity's name, as the page prints it.
            let label = o.source.to_string();
            assert!(label.parse::<Metric>().is_ok() || label.parse::<Context>().is_ok(), "{label}");
        }
    }

    /// The trend of the dissipation per platform cycle qualifies the gated per-cycle mean, so it names that
    /// metric (it was labelled `cycle_friction_work`, a summary.json list, not a metric).
    #[test]
    fn the_cycle_trend_is_observed_under_the_per_cycle_metric() {
        let r = run("damper-wedge-vibrating");
        let all = observations(&r);
        for side in &r.engines {
            let mine: Vec<&Observation> = all.iter().filter(|o| o.engine == Some(side.engine)).collect();
            let trend = mine.iter().find(|o| o.text.starts_with("Friction dissipation per cycle over the run"));
            println!("{}: {:?}", side.engine, trend.map(|o| (o.source, &o.text)));
            let trend = trend.expect("a vibrating platform's scene has the trend");
            assert_eq!(trend.source, Source::Metric(Metric::CycleWorkRel));
            assert!(trend.primary, "the platform's dissipation leads");
        }
    }
}
