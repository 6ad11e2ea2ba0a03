//! What `xcheck run` and `xcheck check` print: one line per scene with its verdict and largest deviation in
//! words, a contact line for scenes with persistent contact, the failures with what to do, and one summary
//! line.

use std::fmt::Write;

use super::number::num as fmt_num;
use super::text::printable;
use super::words;
use crate::gate::{Gate, Status, Verdict};
use crate::model::EngineId;
use crate::sides::RunResult;
use crate::trace::{ContactHistory, ContactMode};

/// The lines of a scene: its name, law / friction and exact impacts, then one line per engine with its impacts,
/// verdict and largest deviation (`verdicts`: every engine's), no newline after the last.
pub fn scene_line(r: &RunResult, verdicts: Option<&[Verdict]>, name_width: usize) -> String {
    let law = format!("{} / {}", r.scene.contact.law.name(), r.scene.contact.friction.name());
    let count = |n: usize| format!("{n:>3} impact{}", if n == 1 { " " } else { "s" });
    let mut s =
        format!("{:<name_width$}  {:<22} exact {}", printable(&r.scene.name), law, count(r.analytic.impacts.len()));
    if r.engines.is_empty() && r.not_run.is_empty() {
        s.push_str("  (exact side only)");
    }
    // An exact run that ended before the scene did (or for a reason other than its physics): the comparison
    // covers only what it resolved.
    for run in std::iter::once(&r.analytic).chain((r.reference.law != r.analytic.law).then_some(&r.reference)) {
        let early = run.termination.time() < r.scene.duration * (1.0 - 1e-12);
        if early || !run.termination.is_physical_end() {
            let _ = write!(s, "; exact {} / {}: {}", run.law.law, run.law.friction, run.termination);
        }
    }
    for e in &r.engines {
        let verdict = match verdicts {
            Some(vs) => {
                let mine: Vec<Verdict> = vs.iter().filter(|v| v.engine == e.engine).cloned().collect();
                words::verdict_line(&mine)
            }
            None => "no agreement file: not judged".into(),
        };
        // Engine impacts slower than the touch speed start persistent contact and are compared as contact: a
        // body set down on a line has no impact on either side, only the engine's touch.
        let touch = crate::compare::touch_speed(&r.scene);
        let touches = e.run.impacts.iter().filter(|i| i.g_na >= -touch).count();
        let _ = write!(s, "\n    {:<9} {}", e.engine.name(), count(e.run.impacts.len() - touches));
        if touches > 0 {
            let _ = write!(s, " + {touches} touch{}", if touches == 1 { "" } else { "es" });
        }
        let _ = write!(s, "  {verdict}");
        // Why a run ended early: the engine's own stop note.
        if let Some(stop) = e.run.notes.iter().find(|n| matches!(n, crate::trace::EngineNote::Stopped { .. })) {
            let _ = write!(s, "; {stop}");
        }
    }
    for &e in &r.not_run {
        let verdict = match verdicts {
            Some(vs) => words::verdict_line(&vs.iter().filter(|v| v.engine == e).cloned().collect::<Vec<_>>()),
            None => "not run: the scene's [engine] engines leaves it out".into(),
        };
        let _ = write!(s, "\n    {:<9} {:>11}  {verdict}", e.name(), "-");
    }
    s
}

/// When contact first sticks on any obstacle (a stop, rolling, or sticking from the moment it closes), if it
/// does: the start of the first sticking phase.
fn first_stick(h: &ContactHistory) -> Option<f64> {
    h.phases.iter().filter(|p| p.mode == ContactMode::Stick).map(|p| p.start).min_by(f64::total_cmp)
}

/// The contact summary of a scene with persistent contact (exact / each engine), or `None` without any. Times
/// count the time the body is in contact with at least one obstacle (two obstacles at once count once), so no
/// time exceeds the run's. Without friction a closed contact neither sticks nor slides: only its time in contact
/// is given.
pub fn contact_line(r: &RunResult) -> Option<String> {
    let exact = &r.reference.contact;
    let sides: Vec<&ContactHistory> = std::iter::once(exact).chain(r.engines.iter().map(|e| &e.run.contact)).collect();
    if sides.iter().all(|h| h.phases.is_empty()) {
        return None;
    }
    let names: Vec<&str> = std::iter::once("exact").chain(r.engines.iter().map(|e| e.engine.name())).collect();
    let each = |f: &dyn Fn(&ContactHistory) -> String| sides.iter().map(|h| f(h)).collect::<Vec<_>>().join(" / ");
    let time = |filter: fn(ContactMode) -> bool| move |h: &ContactHistory| fmt_num(h.time_in_any(filter));
    let head = format!("    contact ({})", names.join(" / "));
    if r.reference.law.mu == 0.0 {
        return Some(format!("{head}: frictionless; in contact {} s", each(&time(|_| true))));
    }
    let stick = |h: &ContactHistory| first_stick(h).map_or("never".to_string(), |t| format!("{} s", fmt_num(t)));
    Some(format!(
        "{head}: sticks (or rolls) from {}; sticking {} s, sliding {} s; friction work {} J",
        each(&stick),
        each(&time(|m| m == ContactMode::Stick)),
        each(&time(ContactMode::is_slip)),
        each(&|h| fmt_num(h.total_friction_work())),
    ))
}

/// The suite's summary line: scenes per verdict.
pub fn suite_line(per_scene: &[Status], judged: usize, total: usize) -> String {
    let mut s = format!("{total} scene{}", if total == 1 { "" } else { "s" });
    if judged > 0 {
        s += &format!(": {}", words::counts(per_scene.iter().copied()));
    }
    if judged < total {
        s += &format!(" ({} not judged)", total - judged);
    }
    s
}

/// Failing verdicts and undocumented records, one line each, with what to do.
pub fn failures(verdicts: &[Verdict], gate: &Gate) -> String {
    let mut s = String::new();
    for v in verdicts.iter().filter(|v| v.status.fails()) {
        let _ = writeln!(
            s,
            "{} {} {}: {}: {}",
            words::status(v.status).to_uppercase(),
            v.engine,
            printable(&v.scene),
            v.metric,
            words::advice(v, gate)
        );
    }
    let undocumented = gate.undocumented();
    let mut groups: Vec<(EngineId, &str)> = undocumented.iter().map(|k| (k.engine, k.scene.as_str())).collect();
    groups.dedup();
    for (engine, scene) in groups {
        let metrics: Vec<&str> =
            undocumented.iter().filter(|k| k.engine == engine && k.scene == scene).map(|k| k.metric.name()).collect();
        let scene = printable(scene);
        let _ = writeln!(
            s,
            "UNDOCUMENTED {engine} {scene}: {}: recorded without a finding: name one in {} \
             ([deviations.{engine}.{scene}.<metric>] finding)",
            metrics.join(", "),
            gate.deviations.file.display()
        );
    }
    s
}

/// What the reference suite's gate entries do not cover, one line each: scenes named like a reference scene
/// that differ from it (its bound overrides and records do not apply), and, when the records are the reference
/// suite's and a scene of the user's has a new deviation, that no records of the user's were given.
pub fn reference_notes(gate: &Gate, results: &[&RunResult], verdicts: &[Verdict]) -> String {
    use crate::gate::Membership;
    let mut s = String::new();
    let Some(scope) = &gate.reference else { return s };
    let mut strangers_deviate = false;
    for r in results {
        s += &impostor_note(gate, &r.scene);
        if gate.membership(&r.scene) != Some(Membership::Member) {
            strangers_deviate |= verdicts.iter().any(|v| v.scene == r.scene.name && v.status == Status::NewDeviation);
        }
    }
    if scope.deviations && strangers_deviate {
        let _ = writeln!(
            s,
            "note: no deviation records were given for your scenes, so every deviation is new: record the understood \
             ones with `xcheck check SCENES --accept --deviations FILE` (FILE is created) and judge with \
             `--deviations FILE` from then on"
        );
    }
    s
}

/// One `note:` line per [`SceneNote`](crate::scene::SceneNote) of `scene` (a key of a former layout, read as
/// the fields that replace it), as cargo words a renamed manifest key; empty for a scene without notes.
pub fn scene_notes(scene: &crate::scene::Scene) -> String {
    let file = printable(&scene.source.display().to_string());
    scene.notes.iter().map(|n| format!("note: {file}: {}\n", scene_note(n))).collect()
}

/// A scene note in words: "`engine.precision` is deprecated: write `engine.rapier2d.precision` (read as that)".
pub fn scene_note(note: &crate::scene::SceneNote) -> String {
    match note {
        crate::scene::SceneNote::Renamed { from, to } => {
            let to: Vec<String> = to.iter().map(|t| format!("`{t}`")).collect();
            format!("`{from}` is deprecated: write {} (read as that)", to.join(" and "))
        }
    }
}

/// A line saying that `scene` is named like a reference scene but differs from it, so that the reference
/// suite's overrides and records do not apply to it; empty otherwise.
pub fn impostor_note(gate: &Gate, scene: &crate::scene::Scene) -> String {
    if gate.membership(scene) != Some(crate::gate::Membership::Impostor) {
        return String::new();
    }
    format!(
        "note: {} is named like the reference scene '{}' but differs from it: the reference suite's bound overrides \
         and deviation records do not apply to it\n",
        scene.source.display(),
        printable(&scene.name)
    )
}

/// What `--accept` changed.
pub fn accepted_text(a: &crate::gate::accept::Accepted, scenes: usize, path: &std::path::Path) -> String {
    let list = |v: &[crate::gate::RecordKey]| {
        v.iter().map(|k| format!("{}/{}/{}", k.engine, printable(&k.scene), k.metric)).collect::<Vec<_>>().join(", ")
    };
    let mut text = format!(
        "accepted {scenes} scenes into {}: {} records updated, {} added, {} removed, {} unchanged\n",
        path.display(),
        a.updated.len(),
        a.added.len(),
        a.removed.len(),
        a.unchanged
    );
    for (what, v) in [("updated", &a.updated), ("added", &a.added), ("removed", &a.removed)] {
        if !v.is_empty() {
            let _ = writeln!(text, "  {what}: {}", list(v));
        }
    }
    if !a.not_run.is_empty() {
        let runs: Vec<String> = a.not_run.iter().map(|k| format!("{} on {}", k.engine, printable(&k.scene))).collect();
        let _ = writeln!(text, "  not accepted (the engine did not simulate the scene): {}", runs.join(", "));
    }
    text
}

/// One metric's verdict, for `check --verbose`.
pub fn verdict_row(v: &Verdict) -> String {
    format!(
        "    {:<16} {:<20} {:>22}  agreement {:>18}  band {}",
        words::status(v.status),
        v.metric,
        words::value(v.unit, v.measured.value),
        words::value(v.unit, v.agreement),
        v.band.map_or("-".into(), |[lo, hi]| words::range(v.unit, lo, hi))
    )
}
