//! Verdicts in words: a status, a metric's value in its unit, the largest disagreement, what to do about a
//! failure, counts of verdicts.

use crate::gate::{verdict, Gate, Metric, Status, Uncovered, Unit, Verdict};
use crate::trace::Termination;

use super::number::{num, pct};

/// `agrees`, `known deviation`, `improved`, `new deviation`, `regressed`.
pub fn status(s: Status) -> &'static str {
    match s {
        Status::Agrees => "agrees",
        Status::KnownDeviation => "known deviation",
        Status::Improved => "improved",
        Status::NewDeviation => "new deviation",
        Status::Regressed => "regressed",
        Status::NotCompared => "not compared",
        Status::EngineFailed => "engine failed",
    }
}

/// The status after a count of `n`: "1 agrees", "5 agree", "18 known deviations".
pub fn counted(s: Status, n: usize) -> &'static str {
    match (s, n) {
        (Status::Agrees, 1) => "agrees",
        (Status::Agrees, _) => "agree",
        (Status::KnownDeviation, 1) => "known deviation",
        (Status::KnownDeviation, _) => "known deviations",
        (Status::NewDeviation, 1) => "new deviation",
        (Status::NewDeviation, _) => "new deviations",
        (s, _) => status(s),
    }
}

/// The CSS class (and colour) of a status in the pages.
pub fn css(s: Status) -> &'static str {
    match s {
        Status::Agrees => "agrees",
        Status::KnownDeviation => "known",
        Status::Improved => "improved",
        Status::NewDeviation | Status::Regressed | Status::NotCompared | Status::EngineFailed => "bad",
    }
}

/// Counts of each status, as "6 agree, 14 known deviations, 1 regressed" (zero counts left out).
pub fn counts<I: IntoIterator<Item = Status>>(statuses: I) -> String {
    let mut n = [0usize; Status::ALL.len()];
    for s in statuses {
        n[s as usize] += 1;
    }
    let parts: Vec<String> =
        Status::ALL.iter().zip(n).filter(|(_, k)| *k > 0).map(|(s, k)| format!("{k} {}", counted(*s, k))).collect();
    if parts.is_empty() {
        "none".into()
    } else {
        parts.join(", ")
    }
}

/// The number of a value in `unit` (a percentage for ratios).
fn number(unit: Unit, v: f64) -> String {
    match unit {
        Unit::Count => format!("{}", v.round()),
        u if u.is_ratio() => num(100.0 * v),
        _ => num(v),
    }
}

/// What follows the number.
fn suffix(unit: Unit) -> &'static str {
    match unit {
        Unit::Steps => "steps",
        Unit::BodySize => "% of the body size",
        Unit::ApproachSpeed => "% of the approach speed",
        Unit::EnergyScale => "% of the energy scale",
        Unit::Relative => "%",
        Unit::Radian => "rad",
        Unit::Count => "",
    }
}

/// How a value in `unit` reads ("3.1 steps", "2.4 % of the body size").
pub fn value(unit: Unit, v: f64) -> String {
    match suffix(unit) {
        "" => number(unit, v),
        s => format!("{} {s}", number(unit, v)),
    }
}

/// A range in `unit`, the unit said once ("9.64 - 10.7 % of the approach speed").
pub fn range(unit: Unit, lo: f64, hi: f64) -> String {
    format!("{} - {}", number(unit, lo), value(unit, hi))
}

/// A metric's disagreement in words: "tangential (friction) impulse short by 33.3 %".
pub fn in_words(v: &Verdict) -> String {
    let less_more = |more: f64| if more < 0.0 { "less" } else { "more" };
    let how = match (v.metric, v.measured.signed) {
        (Metric::NotCompared, _) if v.measured.value > 0.0 => return not_compared(v),
        (Metric::EngineRun, _) => {
            return format!(
                "the engine did not simulate the scene (its run ended at t = {} s, {} of the scene not simulated)",
                num(v.measured.raw),
                pct(v.measured.value)
            );
        }
        (Metric::CycleWorkRel, Some(more)) if v.measured.value > 0.0 => {
            let amount = pct(v.measured.value);
            return format!("the engine dissipates {amount} {} friction work per platform cycle", less_more(more));
        }
        (Metric::FrictionWork, Some(more)) if v.measured.value > 0.0 => {
            return format!(
                "the engine dissipates {} J {} by friction ({})",
                num(v.measured.raw),
                less_more(more),
                value(v.unit, v.measured.value)
            );
        }
        // `e` is the error along the reference impulse's direction: below -1 the engine's points the other way.
        (Metric::LambdaNRel | Metric::LambdaHRel, Some(e)) if e < -1.0 => {
            format!("of the opposite sign (off by {})", value(v.unit, v.measured.value))
        }
        (Metric::LambdaNRel | Metric::LambdaHRel, Some(e)) if e != 0.0 => {
            format!("{} {}", if e < 0.0 { "short by" } else { "over by" }, value(v.unit, v.measured.value))
        }
        (m, _) if m.is_count() => return format!("{}: {}", m.quantity(), num(v.measured.value)),
        _ => format!("off by {}", value(v.unit, v.measured.value)),
    };
    format!("{} {how}", v.metric.quantity())
}

/// Which engines a scene's `[engine] engines` names, in words ("names only rapier2d", "is empty").
fn scene_engines(list: &[crate::model::EngineId]) -> String {
    match list {
        [] => "is empty".into(),
        l => format!("names only {}", l.iter().map(|e| e.name()).collect::<Vec<_>>().join(", ")),
    }
}

/// Why the exact reference ended, for a scene it did not cover: the termination in words.
fn reference_end(t: &Termination) -> String {
    match t {
        Termination::Accumulation { obstacle, .. } => {
            format!("its impacts accumulate on '{obstacle}' and it does not follow persistent contact")
        }
        other => other.to_string(),
    }
}

/// A scene not (wholly) compared, in words: "nothing compared: the scene's [engine] engines names only
/// rapier2d", "compared 0.45 of 100 s: the exact reference ended there (impact limit 1 reached at ...)".
fn not_compared(v: &Verdict) -> String {
    match &v.uncovered {
        Some(Uncovered::NotRun { scene_engines: list }) => {
            format!("nothing compared: the scene's [engine] engines {}", scene_engines(list))
        }
        Some(Uncovered::ReferenceEnded { t, duration, termination }) => format!(
            "compared {} of {} s: the exact reference ended there ({})",
            num(*t),
            num(*duration),
            reference_end(termination)
        ),
        None => format!("{} of the scene not compared", pct(v.measured.value)),
    }
}

/// The scene's verdict and its largest deviation in words, e.g. `known deviation: tangential (friction)
/// impulse short by 33.3 % (agreement 2 %), +7 metrics`.
pub fn verdict_line(verdicts: &[Verdict]) -> String {
    let worst = verdict::worst(verdicts);
    match verdict::largest(verdicts) {
        Some(v) if matches!(worst, Status::EngineFailed | Status::NotCompared) => {
            format!("{}: {}", status(worst), in_words(v))
        }
        Some(v) if worst != Status::Agrees => format!(
            "{}: {} (agreement {}){}",
            status(worst),
            in_words(v),
            value(v.unit, v.agreement),
            match verdicts.iter().filter(|x| x.status != Status::Agrees).count() {
                1 => String::new(),
                n => format!(", +{} metrics", n - 1),
            }
        ),
        Some(v) => format!("agrees (closest: {} at {} of its bound)", v.metric.quantity(), pct(v.excess())),
        None => "agrees".into(),
    }
}

/// The largest deviation of a scene that does not agree, with its bound: "normal impulse short by 1.35 %
/// (agreement 1 %)"; `None` when the scene agrees.
pub fn largest(verdicts: &[Verdict]) -> Option<String> {
    (verdict::worst(verdicts) != Status::Agrees).then(|| verdict::largest(verdicts)).flatten().map(|v| match v.status {
        Status::EngineFailed | Status::NotCompared => in_words(v),
        _ => format!("{} (agreement {})", in_words(v), value(v.unit, v.agreement)),
    })
}

/// The command that re-measures a scene's records with `gate`'s deviations: `xcheck check SCENE.toml --accept`,
/// with `--deviations FILE` where the records are a user's file, or where no file of them was given (outside a
/// checkout the reference records are compiled in, and `--accept` needs a file of one's own).
pub fn accept_command(scene: &str, gate: &Gate) -> String {
    let reference = gate.reference.as_ref().filter(|r| r.deviations);
    let file = &gate.deviations.file;
    if reference.is_none() {
        format!("`xcheck check {scene}.toml --accept --deviations {}`", file.display())
    } else if file.is_file() && reference.is_some_and(|r| r.scenes.names().any(|n| n == scene)) {
        // This checkout's records, for one of its reference scenes (beside them).
        let scenes = file.parent().unwrap_or(std::path::Path::new("")).join("scenes");
        format!("`xcheck check {}/{scene}.toml --accept`", scenes.display())
    } else {
        format!("`xcheck check {scene}.toml --accept --deviations FILE`")
    }
}

/// What to do about a failing verdict, in one sentence; `gate` says how to record it.
pub fn advice(v: &Verdict, gate: &Gate) -> String {
    let val = value(v.unit, v.measured.value);
    let a = value(v.unit, v.agreement);
    let accept = accept_command(&v.scene, gate);
    match (v.status, v.band) {
        (Status::Regressed, Some([_, hi])) => format!(
            "{val} is worse than the recorded band (up to {}): find what made the engine worse, or if intended run \
             {accept} and say why in the finding",
            value(v.unit, hi)
        ),
        (Status::Improved, Some(_)) if v.measured.value <= v.agreement => {
            format!("{val} now agrees (bound {a}): the record is stale; run {accept} to remove it")
        }
        (Status::Improved, Some([lo, _])) => {
            format!("{val} is better than the recorded band (from {}): run {accept} to record it", value(v.unit, lo))
        }
        (Status::EngineFailed, _) => format!(
            "{}: find why (the engine's notes on the scene page and in summary.json say where it stopped); a run \
             that did not cover the scene cannot be accepted",
            in_words(v)
        ),
        (Status::NotCompared, _) => format!("{}: {}", in_words(v), cover_advice(v)),
        (Status::NewDeviation, _) => format!(
            "{val} is outside agreement ({a}) and not recorded: if it is understood, run {accept} and \
             write its finding"
        ),
        _ => format!("{val} (agreement {a})"),
    }
}

/// What makes a scene that was not compared comparable.
fn cover_advice(v: &Verdict) -> &'static str {
    match &v.uncovered {
        Some(Uncovered::NotRun { .. }) => {
            "name the engine in the scene's [engine] engines (or leave the list out: every engine), or do not ask \
             for it with --engines"
        }
        Some(Uncovered::ReferenceEnded { termination, .. }) => match termination {
            Termination::ImpactLimit { .. } => "raise analytic.max_impacts, or end the scene before the limit",
            Termination::Accumulation { .. } => {
                "set analytic.persistent_contact = true (with closed-form flight) so that the exact side follows \
                 the contact, or end the scene at the accumulation"
            }
            Termination::BudgetExhausted { .. } => "end the scene earlier: the exact side's work budget ran out",
            _ => "end the scene where the exact model ends: nothing after it can be compared",
        },
        None => "end the scene where the exact model ends: nothing after it can be compared",
    }
}

/// An engine's settings in short: "f64, dt 0.001 s, 64 arc points, 8 iterations, contacts 60 Hz", each of its
/// own settings as its field table's [`Brief`](crate::engine_settings::Brief) says.
pub fn settings(engine: crate::model::EngineId, scene: &crate::scene::Scene) -> String {
    use crate::engine_settings::{Brief, Value};
    let e = &scene.engine;
    let own = e.own.of(engine);
    let show = |v: Value| match v {
        Value::Count(n) => n.to_string(),
        Value::Real(x) => num(x),
        Value::Flag(b) => b.to_string(),
        Value::Precision(p) => p.name().to_string(),
    };
    let mut parts = vec![
        crate::engine::precision(engine, scene).name().to_string(),
        format!("dt {} s, {} arc points", num(e.dt), e.polygon_vertices),
    ];
    for f in own.fields() {
        let Some(v) = own.get(f.key) else { continue };
        let unit = if f.unit.is_empty() { String::new() } else { format!(" {}", f.unit) };
        match (f.brief, v) {
            (Brief::Before(word), v) => parts.push(format!("{} {word}", show(v))),
            (Brief::After(word), v) => parts.push(format!("{word} {}{unit}", show(v))),
            (Brief::WhenOn(word), Value::Flag(true)) => parts.push(word.to_string()),
            _ => {}
        }
    }
    parts.join(", ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts_name_each_status_in_number() {
        let s = counts([Status::Agrees, Status::KnownDeviation, Status::KnownDeviation, Status::Regressed]);
        println!("{s}");
        assert_eq!(s, "1 agrees, 2 known deviations, 1 regressed");
        assert_eq!(counts([]), "none");
        assert_eq!(value(Unit::BodySize, 0.024), "2.4 % of the body size");
        assert_eq!(range(Unit::Steps, 1.0, 2.5), "1 - 2.5 steps");
    }
}
