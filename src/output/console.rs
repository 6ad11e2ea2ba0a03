//! What `xcheck run` and `xcheck check` print: one line per scene with its verdict and largest deviation in
//! words, a contact line for scenes with persistent contact, and one summary line.

use crate::gate::render::{counts, in_words};
use crate::gate::{fmt_num, verdict, Status, Verdict};
use crate::pipeline::RunResult;
use crate::trace::{ContactHistory, TransitionKind};

/// `s` with control characters (escape sequences, newlines) shown as `\u{..}`: names come from scene files.
pub fn printable(s: &str) -> String {
    s.chars().map(|c| if c.is_control() { c.escape_unicode().to_string() } else { c.to_string() }).collect()
}

/// The scene's verdict and its largest deviation in words, e.g. `known deviation: tangential (friction)
/// impulse short by 33.3 % (agreement 2 %)`.
pub fn verdict_words(verdicts: &[Verdict]) -> String {
    let worst = verdict::worst(verdicts);
    match verdict::largest(verdicts) {
        Some(v) if worst != Status::Agrees => format!(
            "{worst}: {} (agreement {}){}",
            in_words(v),
            v.unit.format(v.agreement),
            match verdicts.iter().filter(|x| x.status != Status::Agrees).count() {
                1 => String::new(),
                n => format!(", +{} metrics", n - 1),
            }
        ),
        Some(v) => {
            format!("agrees (closest: {} at {} of its bound)", v.metric.quantity(), crate::gate::fmt_pct(v.excess()))
        }
        None => "agrees".into(),
    }
}

/// One line for a scene: name, law / friction, impacts exact / engine, verdict and largest deviation.
pub fn scene_line(r: &RunResult, verdicts: Option<&[Verdict]>, name_width: usize) -> String {
    let law = format!("{} / {}", r.scene.contact.law.name(), r.scene.contact.friction.name());
    let impacts = match &r.engine {
        Some(e) => format!("{:>3} / {:<3}", r.analytic.impacts.len(), e.impacts.len()),
        None => format!("{:>3} / -  ", r.analytic.impacts.len()),
    };
    let verdict = match verdicts {
        Some(vs) => verdict_words(vs),
        None if r.engine.is_none() => "exact side only".into(),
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
    let engine = r.engine.as_ref().map(|e| &e.contact);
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
        s += &format!(": {}", counts(per_scene.iter().copied()));
    }
    if judged < total {
        s += &format!(" ({} not judged)", total - judged);
    }
    s
}
