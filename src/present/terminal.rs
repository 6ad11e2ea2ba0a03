//! What `xcheck run` and `xcheck check` print: one line per scene with its verdict and largest deviation in
//! words, a contact line for scenes with persistent contact, the failures with what to do, and one summary
//! line.

use std::fmt::Write;

use super::number::num as fmt_num;
use super::text::printable;
use super::words;
use crate::gate::{Gate, Status, Verdict};
use crate::sides::RunResult;
use crate::trace::{ContactHistory, TransitionKind};

/// One line for a scene: name, law / friction, impacts exact / engine, verdict and largest deviation.
pub fn scene_line(r: &RunResult, verdicts: Option<&[Verdict]>, name_width: usize) -> String {
    let law = format!("{} / {}", r.scene.contact.law.name(), r.scene.contact.friction.name());
    let impacts = match r.engines.first() {
        Some(e) => format!("{:>3} / {:<3}", r.analytic.impacts.len(), e.run.impacts.len()),
        None => format!("{:>3} / -  ", r.analytic.impacts.len()),
    };
    let verdict = match verdicts {
        Some(vs) => words::verdict_line(vs),
        None if r.engines.is_empty() => "exact side only".into(),
        None => "no agreement file: not judged".into(),
    };
    format!("{:<name_width$}  {:<22} impacts {impacts}  {verdict}", printable(&r.scene.name), law)
}

/// When contact first sticks on any obstacle (a stop, or rolling), if it does.
fn first_stick(h: &ContactHistory) -> Option<f64> {
    h.transitions.iter().find(|t| t.kind == TransitionKind::SlipToStick).map(|t| t.t)
}

/// The contact summary of a scene with persistent contact (exact / engine), or `None` without any.
pub fn contact_line(r: &RunResult) -> Option<String> {
    let exact = &r.reference.contact;
    let engine = r.engines.first().map(|e| &e.run.contact);
    if exact.phases.is_empty() && engine.is_none_or(|e| e.phases.is_empty()) {
        return None;
    }
    let n = r.scene.obstacles.len();
    let total = |h: &ContactHistory, f: &dyn Fn(&ContactHistory, usize) -> f64| (0..n).map(|i| f(h, i)).sum::<f64>();
    let pair = |f: &dyn Fn(&ContactHistory) -> String| format!("{} / {}", f(exact), engine.map_or("-".to_string(), f));
    let stick = |h: &ContactHistory| first_stick(h).map_or("never".to_string(), |t| format!("{} s", fmt_num(t)));
    Some(format!(
        "    contact (exact / engine): sticks or rolls from {}; sticking {} s, sliding {} s; friction work {} J",
        pair(&stick),
        pair(&|h| fmt_num(total(h, &|h, i| h.time_sticking(i)))),
        pair(&|h| fmt_num(total(h, &|h, i| h.time_sliding(i)))),
        pair(&|h| fmt_num(h.total_friction_work())),
    ))
}

/// The suite's summary line: scenes per verdict.
pub fn suite_line(per_scene: &[Status], judged: usize, total: usize) -> String {
    let mut s = format!("{total} scenes");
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
            "{} {}: {}: {}",
            words::status(v.status).to_uppercase(),
            printable(&v.scene),
            v.metric,
            words::advice(v)
        );
    }
    let undocumented = gate.undocumented();
    let mut scenes: Vec<&str> = undocumented.iter().map(|(s, _)| s.as_str()).collect();
    scenes.dedup();
    for scene in scenes {
        let metrics: Vec<&str> = undocumented.iter().filter(|(s, _)| s == scene).map(|(_, m)| m.name()).collect();
        let _ = writeln!(
            s,
            "UNDOCUMENTED {scene}: {}: recorded without a finding: name one in {} ([deviations.{scene}.<metric>] finding)",
            metrics.join(", "),
            gate.deviations.file.display()
        );
    }
    s
}

/// What `--accept` changed.
fn accepted_text(a: &crate::gate::accept::Accepted, scenes: usize, path: &std::path::Path) -> String {
    let list = |v: &[(String, crate::gate::Metric)]| {
        v.iter().map(|(s, m)| format!("{}/{m}", printable(s))).collect::<Vec<_>>().join(", ")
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
    text
}

/// One metric's verdict, for `check --verbose`.
fn verdict_row(v: &Verdict) -> String {
    format!(
        "    {:<16} {:<20} {:>22}  agreement {:>18}  band {}",
        words::status(v.status),
        v.metric,
        words::value(v.unit, v.measured.value),
        words::value(v.unit, v.agreement),
        v.band.map_or("-".into(), |[lo, hi]| words::range(v.unit, lo, hi))
    )
}

/// What `xcheck check` prints: notes for standard error (bounds of scenes not in the suite), and for standard
/// output the stale records, what `--accept` changed, one line per scene (and each metric with `verbose`), the
/// failures with what to do, the gate line and the files written.
pub fn check_report(o: &crate::suite::CheckOutcome, verbose: bool) -> (String, String) {
    let (mut notes, mut text) = (String::new(), String::new());
    let files = &o.gate;
    if o.unrun_bounds > 0 {
        let _ = writeln!(
            notes,
            "note: {} has bounds for {} scenes that are not in the suite",
            files.agreement.file.display(),
            o.unrun_bounds
        );
    }
    for name in &o.stale {
        let _ = writeln!(
            text,
            "STALE {}: recorded in {} but not a scene of the suite: remove its records",
            printable(name),
            files.deviations.file.display()
        );
    }
    if let Some(a) = &o.accepted {
        text += &accepted_text(a, o.scenes.len(), &files.deviations.file);
    }
    let name_width = o.scenes.iter().map(|s| s.result.scene.name.chars().count()).max().unwrap_or(0).min(32);
    for s in &o.scenes {
        let _ = writeln!(text, "{}", scene_line(&s.result, Some(&s.verdicts), name_width));
        if verbose {
            for v in &s.verdicts {
                let _ = writeln!(text, "{}", verdict_row(v));
            }
        }
    }
    let verdicts: Vec<Verdict> = o.verdicts().cloned().collect();
    let failures = failures(&verdicts, &o.gate);
    if !failures.is_empty() {
        let _ = write!(text, "\n{failures}");
    }
    let statuses: Vec<Status> = o.scenes.iter().map(|s| crate::gate::verdict::worst(&s.verdicts)).collect();
    let failed = o.failed();
    let _ = writeln!(
        text,
        "\ngate: {}; {} metrics: {}. {}",
        suite_line(&statuses, statuses.len(), o.scenes.len()),
        verdicts.len(),
        words::counts(verdicts.iter().map(|v| v.status)),
        if failed == 0 {
            "No regression: every metric agrees with exact mechanics or is a known deviation.".to_string()
        } else {
            format!("FAILED: {failed} to act on (above).")
        }
    );
    for p in &o.written {
        let _ = writeln!(text, "wrote {}", p.display());
    }
    (notes, text)
}

/// The sweep's conclusion for the terminal: the exact model's cost and the cheapest engine setting that meets
/// the impact-time and impulse targets (or that none does).
fn cheapest_text(rows: &[crate::sweep::Row], time: f64, impulse: f64) -> String {
    let mut text = String::new();
    if let Some(e) = rows.iter().find(|r| r.method.parse() == Ok(crate::model::FlightMethod::ClosedForm)) {
        text += &format!("exact model (closed form): {:.3e} s per simulated second\n", e.wall_time_per_sim_s);
    }
    text += &match crate::sweep::cheapest(rows, time, impulse) {
        Some(r) => format!(
            "cheapest engine setting with impact time within {time:e} s and impulses within {:.1} %: {} dt {} s, {} \
             iterations, {} arc points, ccd {}: {:.3e} s per simulated second (errors: time {:.2e} s, Lambda_N {:.2e}, \
             Lambda_H {:.2e})\n",
            100.0 * impulse,
            r.method,
            r.dt,
            r.solver_iterations,
            r.polygon_vertices,
            r.ccd,
            r.wall_time_per_sim_s,
            r.impact_time_err,
            r.lambda_n_rel_err,
            r.lambda_h_rel_err
        ),
        None => format!(
            "no engine setting of this grid reaches impact time within {time:e} s and impulses within {:.1} %\n",
            100.0 * impulse
        ),
    };
    text
}

/// What `xcheck sweep` prints: the exact model's cost, the cheapest engine setting that meets the targets, and
/// how many grid points were measured.
pub fn sweep_report(o: &crate::suite::SweepOutcome, time: f64, impulse: f64) -> String {
    format!("{}{} grid points of {}\n", cheapest_text(&o.rows, time, impulse), o.rows.len(), o.grid_points)
}

/// Temporary files of an interrupted run that the run removed, one note per folder (for standard error).
pub fn orphan_notes(o: &crate::suite::RunOutcome) -> String {
    let mut s = String::new();
    for scene in o.scenes.iter().filter(|s| s.orphans > 0) {
        let _ = writeln!(
            s,
            "note: removed {} temporary files of an interrupted run in {}",
            scene.orphans,
            scene.dir.display()
        );
    }
    s
}

/// What `xcheck run` prints: each scene's lines (unless `quiet`), every path written (with `verbose`), the suite
/// line and where the results are.
pub fn run_report(
    o: &crate::suite::RunOutcome,
    out: &std::path::Path,
    quiet: bool,
    verbose: bool,
    log: bool,
) -> String {
    let mut s = String::new();
    let mut written = Vec::new();
    for scene in &o.scenes {
        if !quiet {
            s.push_str(&scene.text);
        }
        written.extend(scene.written.iter());
    }
    written.extend(o.index.iter());
    if verbose {
        s.push_str("\nwrote:\n");
        for p in &written {
            let _ = writeln!(s, "  {}", p.display());
        }
    }
    let statuses: Vec<Status> = o.scenes.iter().filter_map(|s| s.status).collect();
    let _ = writeln!(s, "\n{}", suite_line(&statuses, statuses.len(), o.scenes.len()));
    let _ = match &o.index {
        Some(p) => writeln!(
            s,
            "report: {} (summary.json{} and a page per scene under {}/<scene>/)",
            p.display(),
            if log { ", run.mcap" } else { "" },
            out.display()
        ),
        None => writeln!(s, "results: {}/<scene>/summary.json", out.display()),
    };
    s
}
