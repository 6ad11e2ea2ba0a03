//! A scene's page: its settings, each engine's verdict line first, then the key figure (the one that shows the
//! metric that decided the verdict, [`crate::report::key_figure`]), the metric tables, the other figures, the
//! observations per engine (the first few shown, the rest folded), the impact tables, persistent contact and
//! (for the paper's scenes) the paper's table.

use std::fmt::Write;

use super::tables::{contact_section, impact_table};
use super::verdicts::{engine_verdicts, verdict_lines};
use crate::gate::{Deviations, Verdict};
use crate::present::html::{cell, cell_opt, esc, page};
use crate::present::words;
use crate::report::figure::Figure;
use crate::report::key_figure::key_figure;
use crate::report::observations::Observation;
use crate::report::paper::PaperTable;
use crate::sides::RunResult;

/// The scene page.
pub fn scene_page(
    r: &RunResult,
    figures: &[Figure],
    observations: &[Observation],
    verdicts: Option<&[Verdict]>,
    deviations: Option<&Deviations>,
    paper: Option<&PaperTable>,
) -> String {
    let mut b = header(r);
    let key = verdicts.and_then(|vs| key_figure(figures, vs));
    if let Some(vs) = verdicts {
        let engines: Vec<_> = r.engines.iter().map(|e| e.engine).chain(r.not_run.iter().copied()).collect();
        b.push_str(&verdict_lines(&engines, vs));
        if let Some((deciding, f)) = key {
            b.push_str(&key_figure_html(deciding, f));
        }
        for &e in &engines {
            b.push_str(&engine_verdicts(e, vs, deviations));
        }
        b.push_str(
            "<p>Values are in the scene's own units: steps of the engine's dt, the body's size, each impact's \
             approach speed, the scene's energy scale (reference/agreement.toml says why each bound is what it \
             is).</p>\n",
        );
    }
    let others: Vec<&Figure> = figures.iter().filter(|f| key.is_none_or(|(_, k)| k.name != f.name)).collect();
    b.push_str(&figures_section(&others));
    b.push_str(&observations_section(observations));
    b.push_str(&impacts_section(r));
    b.push_str(&contact_section(r));
    if let Some(p) = paper {
        b.push_str(&paper_section(r, p));
    }
    page(&format!("xcheck: {}", r.scene.name), &b)
}

/// The scene's name, description, law and each engine's settings.
fn header(r: &RunResult) -> String {
    let sc = &r.scene;
    let mut b = format!(
        "<p><a href=\"../index.html\">all scenes</a></p>\n<h1>{}</h1>\n<p>{}</p>\n",
        esc(&sc.name),
        esc(&sc.description)
    );
    let c = &sc.contact;
    let _ = writeln!(
        b,
        "<table>\n<tr><th class=\"l\">law</th><th class=\"l\">friction</th><th>e</th><th>mu</th><th>duration [s]</th>\
         <th class=\"l\">scene file</th></tr>\n<tr><td class=\"l\">{}</td><td class=\"l\">{}</td><td>{}</td><td>{}</td>\
         <td>{}</td><td class=\"l\">{} (sha256 {})</td></tr>\n</table>",
        c.law.name(),
        c.friction.name(),
        c.restitution,
        c.mu,
        sc.duration,
        esc(&sc.source.display().to_string()),
        &sc.source_hash()[..12]
    );
    if !r.engines.is_empty() {
        b.push_str("<table>\n<tr><th class=\"l\">engine</th><th class=\"l\">settings</th><th>steps</th></tr>\n");
        for e in &r.engines {
            let _ = writeln!(
                b,
                "<tr><td class=\"l\">{} {}</td><td class=\"l\">{}</td><td>{}</td></tr>",
                e.engine,
                crate::engine::version(e.engine),
                esc(&words::settings(e.engine, sc)),
                e.run.steps
            );
        }
        b.push_str("</table>\n");
    }
    b
}

/// Observations shown per group before the rest are folded.
const OBSERVATIONS_SHOWN: usize = 3;

/// The sentences the run's numbers call for, per engine, the groups in the order of their first (most
/// important) observation: the first [`OBSERVATIONS_SHOWN`] of each shown, the rest folded.
fn observations_section(observations: &[Observation]) -> String {
    let mut b = String::from("<h2>Observations</h2>\n");
    let mut groups: Vec<Option<crate::model::EngineId>> = Vec::new();
    for o in observations {
        if !groups.contains(&o.engine) {
            groups.push(o.engine);
        }
    }
    for g in groups {
        let mine: Vec<&Observation> = observations.iter().filter(|o| o.engine == g).collect();
        let _ = writeln!(b, "<h3>{}</h3>", g.map_or("Exact side and context".to_string(), |e| e.to_string()));
        let item =
            |o: &Observation| format!("<li>{} <span class=\"metric\">[{}]</span></li>\n", esc(&o.text), o.source);
        b.push_str("<ul>\n");
        mine.iter().take(OBSERVATIONS_SHOWN).for_each(|o| b.push_str(&item(o)));
        b.push_str("</ul>\n");
        if mine.len() > OBSERVATIONS_SHOWN {
            let _ = writeln!(b, "<details><summary>{} more</summary>\n<ul>", mine.len() - OBSERVATIONS_SHOWN);
            mine.iter().skip(OBSERVATIONS_SHOWN).for_each(|o| b.push_str(&item(o)));
            b.push_str("</ul>\n</details>\n");
        }
    }
    b
}

/// The key figure under the verdict lines, its caption saying which verdict it shows.
fn key_figure_html(deciding: &Verdict, f: &Figure) -> String {
    let lead = format!(
        "Key figure: {}'s {} decided this page's verdict ({}: {}).",
        deciding.engine,
        deciding.metric.quantity(),
        words::status(deciding.status),
        words::in_words(deciding)
    );
    format!("<div class=\"key\">\n{}</div>\n", figure_with(f, &lead))
}

/// Every figure, with its caption and links to its PNG and data.
fn figures_section(figures: &[&Figure]) -> String {
    let mut b = String::from("<h2>Figures</h2>\n");
    for f in figures {
        b.push_str(&figure_html(f));
    }
    b
}

/// One figure: its SVG at its own size, its caption, links to its PNG and its data.
pub(super) fn figure_html(f: &Figure) -> String {
    figure_with(f, "")
}

/// A figure whose caption starts with `lead` (empty: none).
fn figure_with(f: &Figure, lead: &str) -> String {
    let (w, h) = crate::report::plot::size(f);
    let lead = if lead.is_empty() { String::new() } else { format!("<b>{}</b> ", esc(lead)) };
    format!(
        "<figure>\n<img src=\"{n}.svg\" alt=\"{t}\" width=\"{w}\" height=\"{h}\"/>\n<figcaption>{lead}{c} <a href=\"{n}.png\">PNG</a> \
         <a href=\"{n}.json\">data</a></figcaption>\n</figure>\n",
        n = esc(&f.name),
        t = esc(&f.title),
        c = esc(&f.caption)
    )
}

/// The impact tables of the exact run, the reference (when its law differs) and each engine.
fn impacts_section(r: &RunResult) -> String {
    let mut b = format!(
        "<h2>Impacts: exact model, {} law with {} friction</h2>\n<p>{}</p>\n{}",
        r.analytic.law.law.name(),
        r.analytic.law.friction.name(),
        esc(&r.analytic.termination.to_string()),
        impact_table(&r.analytic.impacts)
    );
    if r.reference.law != r.analytic.law && !r.engines.is_empty() {
        let _ = writeln!(
            b,
            "<h2>Impacts: like-for-like reference, {} law with {} friction</h2>\n{}",
            r.reference.law.law.name(),
            r.reference.law.friction.name(),
            impact_table(&r.reference.impacts)
        );
    }
    for e in &r.engines {
        let _ = writeln!(b, "<h2>Impacts: {}</h2>\n{}", e.engine, impact_table(&e.run.impacts));
    }
    b
}

/// The paper's table beside the exact model and each engine's approach velocities.
fn paper_section(r: &RunResult, p: &PaperTable) -> String {
    let engine_heads: String = r.engines.iter().map(|e| format!("<th>gN'_A {}</th>", e.engine)).collect();
    let mut b = format!(
        "<h2>The paper's Table {}</h2>\n<p>{}{}</p>\n<table>\n<tr><th>#</th><th>t paper</th><th>t exact</th>\
         <th>gN'_A paper</th><th>gN'_A exact</th><th>gH'_A paper</th><th>gH'_A exact</th><th>Lambda_NC paper</th>\
         <th>Lambda_NC exact</th><th>Lambda_HC paper</th><th>Lambda_HC exact</th>{engine_heads}</tr>\n",
        p.table,
        esc(&p.caption),
        p.caption_corrected.as_ref().map_or(String::new(), |c| format!(" (corrected: {})", esc(c)))
    );
    for (k, row) in p.impacts.iter().enumerate() {
        let ours = r.analytic.impacts.get(k);
        let engines: String = r
            .engines
            .iter()
            .map(|e| {
                let g = e.comparison.pairs.iter().find(|q| q.analytic == k).map(|q| e.run.impacts[q.engine].g_na);
                format!("<td>{}</td>", cell_opt(g))
            })
            .collect();
        let _ = writeln!(
            b,
            "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td>{engines}</tr>",
            k + 1,
            cell(row.t),
            cell_opt(ours.map(|i| i.t)),
            cell(row.g_na),
            cell_opt(ours.map(|i| i.g_na)),
            cell(row.g_ha),
            cell_opt(ours.map(|i| i.g_ha)),
            cell(row.lambda_nc),
            cell_opt(ours.and_then(|i| i.lambda_nc)),
            cell_opt(row.lambda_hc),
            cell_opt(ours.and_then(|i| i.lambda_hc))
        );
    }
    b.push_str(
        "</table>\n<p>The engine columns follow the Newton + Coulomb reference, not the table's law. See \
         reference/README.md for the readings of the paper's example.</p>\n",
    );
    b
}
