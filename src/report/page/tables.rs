//! The tables of a scene page: impacts of each run, persistent contact on each obstacle. Each lists its first
//! [`MAX_ROWS`] rows (and the page its first [`MAX_PARAGRAPHS`] notes of a kind), then says how many more there
//! are: a page of 10^5 impacts would be tens of MB that no reader scrolls, and summary.json has them.

use std::fmt::Write;

use crate::present::html::{cell, cell_opt, esc, folded_table};
use crate::present::notes::joined;
use crate::present::number::fixed;
use crate::sides::RunResult;
use crate::trace::{ContactHistory, ImpactRecord};

/// Rows of one table listed at most.
pub const MAX_ROWS: usize = 1000;

/// Paragraphs of one kind (accumulations, contact notes) at most.
const MAX_PARAGRAPHS: usize = 20;

/// The first [`MAX_ROWS`] of `total` rows (folded after the first few), then how many more `what` there are.
fn bounded_table(header: &str, total: usize, rows: impl Iterator<Item = String>, what: &str) -> String {
    let rows: Vec<String> = rows.take(MAX_ROWS).collect();
    let mut b = folded_table(header, &rows);
    if total > rows.len() {
        let _ = writeln!(b, "<p>And {} more {what}, not listed here (summary.json has them).</p>", total - rows.len());
    }
    b
}

/// The first [`MAX_PARAGRAPHS`] of `total` paragraphs, then how many more `what` there are.
fn bounded_paragraphs(total: usize, items: impl Iterator<Item = String>, what: &str) -> String {
    let mut b: String = items.take(MAX_PARAGRAPHS).map(|p| p + "\n").collect();
    if total > MAX_PARAGRAPHS {
        let _ = writeln!(b, "<p>And {} more {what}.</p>", total - MAX_PARAGRAPHS);
    }
    b
}

/// A notes cell: short text as it is, longer text folded behind its first words.
fn notes_cell(text: &str) -> String {
    if text.chars().count() <= 60 {
        return format!("<td class=\"w\">{}</td>", esc(text));
    }
    let head: String = text.chars().take(40).collect();
    format!("<td class=\"w\"><details><summary>{} ...</summary>{}</details></td>", esc(&head), esc(text))
}

/// One run's impacts, one row each (long lists folded).
pub fn impact_table(impacts: &[ImpactRecord]) -> String {
    let header =
        "<tr><th>#</th><th>t [s]</th><th class=\"l\">obstacle</th><th>gN'_A</th><th>gH'_A</th><th>Lambda_NC</th>\
         <th>Lambda_HC</th><th>Lambda_NE</th><th>Lambda_HE</th><th>Lambda_N</th><th>Lambda_H</th><th>gN'_E</th>\
         <th>gH'_E</th><th>dT [J]</th><th class=\"l\">regime</th><th class=\"l\">notes</th></tr>\n";
    let rows = impacts.iter().enumerate().map(|(k, i)| {
        format!(
            "<tr><td>{}</td><td>{}</td><td class=\"l\">{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td>\
                 <td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td class=\"l\">{}</td>{}</tr>\n",
            k + 1,
            fixed(i.t, 9),
            esc(&i.obstacle),
            cell(i.g_na),
            cell(i.g_ha),
            cell_opt(i.lambda_nc),
            cell_opt(i.lambda_hc),
            cell_opt(i.lambda_ne),
            cell_opt(i.lambda_he),
            cell(i.lambda_n),
            cell(i.lambda_h),
            cell(i.g_ne),
            cell(i.g_he),
            cell(i.delta_energy),
            i.regime.name(),
            notes_cell(&joined(&i.notes))
        )
    });
    bounded_table(header, impacts.len(), rows, "impacts")
}

/// Persistent contact: per obstacle the exact reference's and each engine's totals, the integrator's accuracy,
/// each engine's transitions against the exact ones and its dissipation per platform cycle.
pub fn contact_section(r: &RunResult) -> String {
    let reference = &r.reference.contact;
    let histories: Vec<&ContactHistory> =
        std::iter::once(reference).chain(r.engines.iter().map(|e| &e.run.contact)).collect();
    if histories.iter().all(|h| h.phases.is_empty()) {
        return String::new();
    }
    let names: Vec<String> =
        std::iter::once("exact".to_string()).chain(r.engines.iter().map(|e| e.engine.to_string())).collect();
    let group =
        |what: &str| -> String { names.iter().map(|n| format!("<th>{what} {}</th>", esc(n))).collect::<String>() };
    // Without friction a closed contact neither sticks nor slides and does no friction work: only its time in
    // contact is a fact.
    let frictionless = r.reference.law.mu == 0.0;
    let mut b =
        format!("<h2>Persistent contact</h2>\n<table>\n<tr><th class=\"l\">obstacle</th>{}", group("in contact [s]"));
    if !frictionless {
        b += &format!("{}{}{}", group("sticking [s]"), group("sliding [s]"), group("friction work [J]"));
    }
    b.push_str("</tr>\n");
    for (i, line) in r.scene.obstacles.iter().enumerate() {
        let row = |f: &dyn Fn(&ContactHistory) -> f64| {
            histories.iter().map(|h| format!("<td>{}</td>", cell(f(h)))).collect::<String>()
        };
        let _ = write!(b, "<tr><td class=\"l\">{}</td>{}", esc(&line.name), row(&|h| h.time_in(i, |_| true)));
        if !frictionless {
            let _ = write!(
                b,
                "{}{}{}",
                row(&|h| h.time_sticking(i)),
                row(&|h| h.time_sliding(i)),
                row(&|h| h.friction_work.get(i).copied().unwrap_or(0.0))
            );
        }
        b.push_str("</tr>\n");
    }
    b.push_str("</table>\n");
    let settlings = reference.settlings.iter().map(|s| {
        format!(
            "<p>Impacts on '{}' accumulate at t = {} s (last resolved impact {} s, ratio {}, {} impacts): persistent \
             contact from there.</p>",
            esc(&s.obstacle),
            cell(s.t_accumulation),
            cell(s.t_last_impact),
            cell(s.ratio),
            s.impacts
        )
    });
    b.push_str(&bounded_paragraphs(reference.settlings.len(), settlings, "accumulations"));
    let st = &r.reference.stats;
    let tol = r.scene.analytic.contact_tolerance;
    let _ = writeln!(
        b,
        "<p>Exact side: {} contact phases, {} Dormand-Prince 8(5,3) steps at rtol {}, atol {}; largest local error {} of \
         the tolerance; largest constraint drift {} m.</p>",
        st.contact_phases,
        st.contact_steps,
        cell(tol.rtol),
        cell(tol.atol),
        cell(st.contact_max_error),
        cell(st.contact_max_drift)
    );
    for e in &r.engines {
        let c = &e.comparison.contact;
        let name = e.engine;
        let _ = writeln!(b, "<h3>{name} against the exact reference</h3>");
        if let (Some(p), Some([a, w])) = (c.vibration_period, c.friction_work_per_cycle) {
            let _ = writeln!(
                b,
                "<p>Energy dissipated by friction per platform cycle ({} s), mean over cycles {}-{}: exact {} J, \
                 {name} {} J (every cycle: the figure contact-cycle-work).</p>",
                cell(p),
                c.cycle_friction_work.len() + 1 - c.cycles,
                c.cycle_friction_work.len(),
                cell(-a),
                cell(-w)
            );
        }
        let rms: Vec<String> =
            c.obstacles.iter().map(|o| format!("{} {} N", esc(&o.obstacle), cell(o.normal_force_rms_error))).collect();
        let _ = writeln!(
            b,
            "<p>{} transitions paired within {} s (worst time error {} s); {} of the exact transitions have no \
             counterpart in {name}, {} of {name}'s have none in the exact run. Normal force RMS error: {}.</p>",
            c.pairs.len(),
            cell(c.window),
            cell(c.transition_time_error_max),
            c.missing.len(),
            c.extra.len(),
            rms.join(", ")
        );
        let header = format!(
            "<tr><th class=\"l\">obstacle</th><th class=\"l\">transition</th><th>t exact [s]</th><th>t {name} [s]</th>\
             <th>difference [s]</th></tr>\n"
        );
        let rows = c.pairs.iter().map(|p| {
            format!(
                "<tr><td class=\"l\">{}</td><td class=\"l\">{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
                esc(&p.obstacle),
                p.kind.name(),
                cell(p.t_reference),
                cell(p.t_engine),
                cell(p.t_engine - p.t_reference)
            )
        });
        if !c.pairs.is_empty() {
            b.push_str(&bounded_table(&header, c.pairs.len(), rows, "transitions"));
        }
    }
    let notes =
        histories.iter().flat_map(|h| h.notes.iter()).map(|w| format!("<p class=\"fail\">{}</p>", esc(&w.to_string())));
    b.push_str(&bounded_paragraphs(histories.iter().map(|h| h.notes.len()).sum(), notes, "contact notes"));
    b
}
