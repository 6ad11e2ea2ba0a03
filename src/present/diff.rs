//! `xcheck diff` for people: the terminal text, a Markdown table and an HTML page of a [`Diff`].

use std::fmt::Write;

use super::html::{esc, page};
use super::text::{markdown_cell, printable};
use super::words;
use crate::gate::diff::{Change, Diff};

/// The engine of a change: `rapier2d`, or `rapier2d -> box2d` when two engines are compared.
fn engine(c: &Change) -> String {
    if c.engine_before == c.engine_after {
        c.engine_before.to_string()
    } else {
        format!("{} -> {}", c.engine_before, c.engine_after)
    }
}

fn relative(c: &Change) -> String {
    if c.before.abs() > 0.0 {
        format!("{:+.1} %", 100.0 * (c.after - c.before) / c.before.abs())
    } else {
        "new".into()
    }
}

/// The headline: what was compared and how much changed, and what only one set has.
fn headline(d: &Diff) -> String {
    let mut s = format!(
        "{} metrics compared, {} changed, {} verdicts changed",
        d.compared,
        d.changes.len(),
        d.verdict_changes().count()
    );
    let runs = d.runs_only_before.len() + d.runs_only_after.len();
    let scenes = d.only_before.len() + d.only_after.len();
    if scenes > 0 {
        let _ = write!(s, "; {scenes} scene{} in one set only", if scenes == 1 { "" } else { "s" });
    }
    if runs > 0 {
        let _ = write!(s, "; {runs} engine run{} in one set only (not compared)", if runs == 1 { "" } else { "s" });
    }
    s
}

/// An engine run that only one set has, in words.
fn run_only(engine: crate::model::EngineId, scene: &str, set: &str) -> String {
    format!("engine {engine} on scene {scene} only in {set}: not compared")
}

/// Terminal text: verdict changes first, then every changed value.
pub fn text(d: &Diff) -> String {
    let mut s = format!("diff {} -> {}: {}\n", printable(&d.before), printable(&d.after), headline(d));
    for c in d.verdict_changes() {
        let _ = writeln!(
            s,
            "  verdict  {} {}: {}: {} -> {} ({} -> {})",
            engine(c),
            printable(&c.scene),
            c.metric,
            words::status(c.status_before),
            words::status(c.status_after),
            words::value(c.unit, c.before),
            words::value(c.unit, c.after)
        );
    }
    for c in d.changes.iter().filter(|c| c.status_before == c.status_after) {
        let _ = writeln!(
            s,
            "  value    {} {}: {}: {} -> {} ({}), still {}",
            engine(c),
            printable(&c.scene),
            c.metric,
            words::value(c.unit, c.before),
            words::value(c.unit, c.after),
            relative(c),
            words::status(c.status_after)
        );
    }
    for (sc, set) in d.only_in() {
        let _ = writeln!(s, "  scene {} only in {}", printable(sc), printable(set));
    }
    for (e, sc, set) in d.runs_only_in() {
        let _ = writeln!(s, "  {}", run_only(e, &printable(sc), &printable(set)));
    }
    s
}

/// A Markdown table of the changes.
pub fn markdown(d: &Diff) -> String {
    let mut s = format!(
        "### xcheck diff\n\n`{}` -> `{}`: {}.\n\n",
        markdown_cell(&d.before),
        markdown_cell(&d.after),
        headline(d)
    );
    if !d.changes.is_empty() {
        s.push_str(
            "| engine | scene | metric | before | after | change | verdict before | verdict after |\n\
             |---|---|---|---:|---:|---:|---|---|\n",
        );
        for c in &d.changes {
            let bold = if c.status_before != c.status_after { "**" } else { "" };
            let _ = writeln!(
                s,
                "| {} | {} | {} | {} | {} | {} | {} | {bold}{}{bold} |",
                engine(c),
                markdown_cell(&c.scene),
                c.metric,
                words::value(c.unit, c.before),
                words::value(c.unit, c.after),
                relative(c),
                words::status(c.status_before),
                words::status(c.status_after)
            );
        }
    }
    for (sc, set) in d.only_in() {
        let _ = writeln!(s, "- scene {} only in `{}`", markdown_cell(sc), markdown_cell(set));
    }
    for (e, sc, set) in d.runs_only_in() {
        let _ = writeln!(s, "- {}", run_only(e, &markdown_cell(sc), &format!("`{}`", markdown_cell(set))));
    }
    s
}

/// A self-contained HTML page of the changes.
pub fn html(d: &Diff) -> String {
    let mut b = format!(
        "<h1>xcheck diff</h1>\n<p><code>{}</code> &#8594; <code>{}</code>: {}.</p>\n<table>\n<tr><th class=\"l\">engine</th>\
         <th class=\"l\">scene</th><th class=\"l\">metric</th><th>before</th><th>after</th><th>change</th>\
         <th class=\"l\">verdict before</th><th class=\"l\">verdict after</th></tr>\n",
        esc(&d.before),
        esc(&d.after),
        esc(&headline(d))
    );
    for c in &d.changes {
        let _ = writeln!(
            b,
            "<tr><td class=\"l\">{}</td><td class=\"l\">{}</td><td class=\"l\">{}</td><td>{}</td><td>{}</td><td>{}</td>\
             <td class=\"l {}\">{}</td><td class=\"l {}\">{}</td></tr>",
            esc(&engine(c)),
            esc(&c.scene),
            c.metric,
            esc(&words::value(c.unit, c.before)),
            esc(&words::value(c.unit, c.after)),
            esc(&relative(c)),
            words::css(c.status_before),
            words::status(c.status_before),
            words::css(c.status_after),
            words::status(c.status_after)
        );
    }
    b.push_str("</table>\n");
    for (sc, set) in d.only_in() {
        let _ = writeln!(b, "<p>scene {} only in <code>{}</code></p>", esc(sc), esc(set));
    }
    for (e, sc, set) in d.runs_only_in() {
        let _ = writeln!(b, "<p>{}</p>", run_only(e, &esc(sc), &format!("<code>{}</code>", esc(set))));
    }
    page("xcheck diff", &b)
}
