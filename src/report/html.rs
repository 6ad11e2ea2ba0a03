//! The HTML pages: one per scene and the suite index. Self-contained (inline CSS, no script, no external font or
//! file), and well-formed XML so that any XML parser can check them.

use std::fmt::Write;

use crate::gate::{Deviations, Gate, Status, Verdict};
use crate::present::html::{cell, cell_opt, esc, folded_table, page};
use crate::present::words::{self, in_words};
use crate::sides::RunResult;
use crate::trace::ImpactRecord;

use super::figure::Figure;
use super::observations::Observation;
use super::paper::PaperTable;

/// A notes cell: short text as it is, longer text folded behind its first words.
fn notes_cell(text: &str) -> String {
    if text.len() <= 60 {
        return format!("<td class=\"w\">{}</td>", esc(&text));
    }
    let head: String = text.chars().take(40).collect();
    format!("<td class=\"w\"><details><summary>{} ...</summary>{}</details></td>", esc(&head), esc(&text))
}

fn impact_table(impacts: &[ImpactRecord]) -> String {
    let header =
        "<tr><th>#</th><th>t [s]</th><th class=\"l\">obstacle</th><th>gN'_A</th><th>gH'_A</th><th>Lambda_NC</th>\
         <th>Lambda_HC</th><th>Lambda_NE</th><th>Lambda_HE</th><th>Lambda_N</th><th>Lambda_H</th><th>gN'_E</th>\
         <th>gH'_E</th><th>dT [J]</th><th class=\"l\">regime</th><th class=\"l\">notes</th></tr>\n";
    let rows: Vec<String> = impacts
        .iter()
        .enumerate()
        .map(|(k, i)| {
            format!(
                "<tr><td>{}</td><td>{:.9}</td><td class=\"l\">{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td>\
                 <td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td class=\"l\">{}</td>{}</tr>\n",
                k + 1,
                i.t,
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
                notes_cell(&crate::present::notes::joined(&i.notes))
            )
        })
        .collect();
    folded_table(header, &rows)
}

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
    if let Some(vs) = verdicts {
        b.push_str(&verdict_section(vs, deviations));
    }
    b.push_str(&observations_section(observations));
    b.push_str(&figures_section(figures));
    b.push_str(&impacts_section(r));
    b.push_str(&contact_section(r));
    if let Some(p) = paper {
        b.push_str(&paper_section(r, p));
    }
    page(&format!("xcheck: {}", r.scene.name), &b)
}

/// The scene's name, description and settings.
fn header(r: &RunResult) -> String {
    let sc = &r.scene;
    let mut b = String::new();
    let _ = writeln!(
        b,
        "<p><a href=\"../index.html\">all scenes</a></p>\n<h1>{}</h1>\n<p>{}</p>",
        esc(&sc.name),
        esc(&sc.description)
    );
    let c = &sc.contact;
    let _ = writeln!(
        b,
        "<table>\n<tr><th class=\"l\">law</th><th class=\"l\">friction</th><th>e</th><th>mu</th><th>duration [s]</th>\
         <th class=\"l\">engine</th><th class=\"l\">scene file</th></tr>\n<tr><td class=\"l\">{}</td><td class=\"l\">{}</td>\
         <td>{}</td><td>{}</td><td>{}</td><td class=\"l\">rapier2d {:?}, dt {} s, {} iterations, {} arc points, ccd {}</td>\
         <td class=\"l\">{} (sha256 {})</td></tr>\n</table>",
        c.law.name(),
        c.friction.name(),
        c.restitution,
        c.mu,
        sc.duration,
        sc.engine.precision,
        sc.engine.dt,
        sc.engine.solver_iterations,
        sc.engine.polygon_vertices,
        sc.engine.ccd,
        esc(&sc.source.display().to_string()),
        &sc.source_hash()[..12]
    );
    b
}

/// The sentences the run's numbers call for.
fn observations_section(observations: &[Observation]) -> String {
    let mut b = String::new();
    b.push_str("<h2>Observations</h2>\n<ul>\n");
    for f in observations {
        let _ = writeln!(b, "<li>{} <span class=\"metric\">[{}]</span></li>", esc(&f.text), esc(&f.metric));
    }
    b.push_str("</ul>\n");
    b
}

/// Every figure, with its caption and links to its PNG and data.
fn figures_section(figures: &[Figure]) -> String {
    let mut b = String::new();
    b.push_str("<h2>Figures</h2>\n");
    for f in figures {
        let _ = writeln!(
            b,
            "<figure>\n<img src=\"{n}.svg\" alt=\"{t}\" width=\"{w}\" height=\"{h}\"/>\n<figcaption>{c} <a href=\"{n}.png\">PNG</a> \
             <a href=\"{n}.json\">data</a></figcaption>\n</figure>",
            w = super::plot::size(f).0,
            h = super::plot::size(f).1,
            n = esc(&f.name),
            t = esc(&f.title),
            c = esc(&f.caption)
        );
    }
    b
}

/// The impact tables of the exact run, the reference (when its law differs) and each engine.
fn impacts_section(r: &RunResult) -> String {
    let mut b = String::new();
    let _ = writeln!(
        b,
        "<h2>Impacts: exact model, {} law with {} friction</h2>\n<p>{}</p>\n{}",
        r.analytic.law.law.name(),
        r.analytic.law.friction.name(),
        esc(&r.analytic.termination.describe()),
        impact_table(&r.analytic.impacts)
    );
    if r.reference.law != r.analytic.law {
        let _ = writeln!(
            b,
            "<h2>Impacts: like-for-like reference, {} law with {} friction</h2>\n{}",
            r.reference.law.law.name(),
            r.reference.law.friction.name(),
            impact_table(&r.reference.impacts)
        );
    }
    for e in &r.engines {
        let _ = writeln!(b, "<h2>Impacts: engine ({})</h2>\n{}", e.engine, impact_table(&e.run.impacts));
    }
    b
}

/// The paper's table beside the exact model (and the first engine's approach velocities).
fn paper_section(r: &RunResult, p: &PaperTable) -> String {
    let mut b = String::new();
    let _ = writeln!(
        b,
        "<h2>The paper's Table {}</h2>\n<p>{}{}</p>\n<table>\n<tr><th>#</th><th>t paper</th><th>t exact</th>\
         <th>gN'_A paper</th><th>gN'_A exact</th><th>gH'_A paper</th><th>gH'_A exact</th><th>Lambda_NC paper</th>\
         <th>Lambda_NC exact</th><th>Lambda_HC paper</th><th>Lambda_HC exact</th><th>gN'_A engine</th></tr>",
        p.table,
        esc(&p.caption),
        p.caption_corrected.as_ref().map_or(String::new(), |c| format!(" (corrected: {})", esc(c)))
    );
    for (k, row) in p.impacts.iter().enumerate() {
        let ours = r.analytic.impacts.get(k);
        let eng = r.engines.first().and_then(|e| {
            let q = e.comparison.pairs.iter().find(|q| q.analytic == k)?;
            Some(e.run.impacts[q.engine].g_na)
        });
        let _ = writeln!(
            b,
            "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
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
            cell_opt(ours.and_then(|i| i.lambda_hc)),
            cell_opt(eng)
        );
    }
    b.push_str(
        "</table>\n<p>The engine column follows the Newton + Coulomb reference, not the table's law. See \
                reference/README.md for the readings of the paper's example.</p>\n",
    );
    b
}

/// Persistent contact: per-obstacle totals on both sides, the paired transitions, and the integrator's accuracy.
fn contact_section(r: &RunResult) -> String {
    let reference = &r.reference.contact;
    let first = r.engines.first();
    let engine = first.map(|e| &e.run.contact);
    if reference.phases.is_empty() && engine.is_none_or(|e| e.phases.is_empty()) {
        return String::new();
    }
    let mut b = String::from(
        "<h2>Persistent contact</h2>\n<table>\n<tr><th class=\"l\">obstacle</th><th>in contact exact [s]</th>\
         <th>engine</th><th>sticking exact [s]</th><th>engine</th><th>sliding exact [s]</th><th>engine</th>\
         <th>friction work exact [J]</th><th>engine</th><th>normal force RMS error [N]</th></tr>\n",
    );
    for (i, line) in r.scene.obstacles.iter().enumerate() {
        let c = first.and_then(|e| e.comparison.contact.obstacles.get(i));
        let e = |f: &dyn Fn(&crate::trace::ContactHistory) -> f64| engine.map_or("-".into(), |h| cell(f(h)));
        let _ = writeln!(
            b,
            "<tr><td class=\"l\">{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td>\
             <td>{}</td><td>{}</td></tr>",
            esc(&line.name),
            cell(reference.time_in(i, |_| true)),
            e(&|h| h.time_in(i, |_| true)),
            cell(reference.time_sticking(i)),
            e(&|h| h.time_sticking(i)),
            cell(reference.time_sliding(i)),
            e(&|h| h.time_sliding(i)),
            cell(reference.friction_work.get(i).copied().unwrap_or(0.0)),
            e(&|h| h.friction_work.get(i).copied().unwrap_or(0.0)),
            c.map_or("-".into(), |c| cell(c.normal_force_rms_error))
        );
    }
    b.push_str("</table>\n");
    for s in &reference.settlings {
        let _ = writeln!(
            b,
            "<p>Impacts on '{}' accumulate at t = {} s (last resolved impact {} s, ratio {}, {} impacts): persistent \
             contact from there.</p>",
            esc(&s.obstacle),
            cell(s.t_accumulation),
            cell(s.t_last_impact),
            cell(s.ratio),
            s.impacts
        );
    }
    let st = &r.reference.stats;
    let tol = r.scene.analytic.contact_tolerance;
    let _ = writeln!(
        b,
        "<p>Exact side: {} contact phases, {} Dormand-Prince 8(5,3) steps at rtol {}, atol {}; largest local error {} of the \
         tolerance; largest constraint drift {} m.</p>",
        st.contact_phases,
        st.contact_steps,
        cell(tol.rtol),
        cell(tol.atol),
        cell(st.contact_max_error),
        cell(st.contact_max_drift)
    );
    if let Some(c) = first.map(|e| &e.comparison.contact) {
        if let (Some(p), Some([a, e])) = (c.vibration_period, c.friction_work_per_cycle) {
            let _ = writeln!(
                b,
                "<p>Energy dissipated by friction per platform cycle ({} s), mean over cycles {}-{}: exact {} J, \
                 engine {} J (every cycle: the figure contact-cycle-work).</p>",
                cell(p),
                c.cycle_friction_work.len() + 1 - c.cycles,
                c.cycle_friction_work.len(),
                cell(-a),
                cell(-e)
            );
        }
        let _ = writeln!(
            b,
            "<p>{} transitions paired within {} s (worst time error {} s); {} of the exact transitions have no engine \
             counterpart, {} engine transitions have none in the exact run.</p>",
            c.pairs.len(),
            cell(c.window),
            cell(c.transition_time_error_max),
            c.missing.len(),
            c.extra.len()
        );
        let header = "<tr><th class=\"l\">obstacle</th><th class=\"l\">transition</th><th>t exact [s]</th>\
                      <th>t engine [s]</th><th>difference [s]</th></tr>\n";
        let rows: Vec<String> = c
            .pairs
            .iter()
            .map(|p| {
                format!(
                    "<tr><td class=\"l\">{}</td><td class=\"l\">{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
                    esc(&p.obstacle),
                    p.kind.name(),
                    cell(p.t_reference),
                    cell(p.t_engine),
                    cell(p.t_engine - p.t_reference)
                )
            })
            .collect();
        b.push_str(&folded_table(header, &rows));
    }
    for w in reference.notes.iter().chain(engine.into_iter().flat_map(|e| e.notes.iter())) {
        let _ = writeln!(b, "<p class=\"fail\">{}</p>", esc(&w.to_string()));
    }
    b
}

/// A verdict cell: the status in its colour.
fn status_cell(st: Status) -> String {
    format!("<td class=\"l {}\">{}</td>", words::css(st), words::status(st))
}

/// The scene's verdict first, then every metric: value, agreement bound, recorded band, verdict, finding.
/// Metrics outside agreement come first, farthest outside first.
fn verdict_section(vs: &[Verdict], deviations: Option<&Deviations>) -> String {
    let worst = crate::gate::verdict::worst(vs);
    let mut b =
        format!("<h2>Verdict</h2>\n<p class=\"verdict {}\">{}</p>\n", words::css(worst), esc(&words::verdict_line(vs)));
    // Worst verdict first, then by importance (the metric order of the headline).
    let mut sorted: Vec<&Verdict> = vs.iter().collect();
    sorted.sort_by(|a, c| c.status.cmp(&a.status).then(a.metric.importance().cmp(&c.metric.importance())));
    let outside = sorted.iter().filter(|v| v.status != Status::Agrees).count();
    // The findings this scene's records name, each once.
    let mut ids: Vec<&str> = Vec::new();
    for id in sorted.iter().filter_map(|v| v.finding.as_deref()) {
        if !ids.contains(&id) {
            ids.push(id);
        }
    }
    let label = |id: &str| ids.iter().position(|x| *x == id).map_or(String::new(), |k| format!("[{}]", k + 1));
    let row = |v: &Verdict| {
        format!(
            "<tr><td class=\"l\">{}</td><td class=\"l\">{}</td><td>{}</td><td>{}</td><td>{}</td>{}<td class=\"l\">{}</td></tr>\n",
            v.metric,
            esc(v.metric.quantity()),
            esc(&words::value(v.unit, v.measured.value)),
            esc(&words::value(v.unit, v.agreement)),
            v.band.map_or("-".into(), |[lo, hi]| esc(&words::range(v.unit, lo, hi))),
            status_cell(v.status),
            v.finding.as_deref().map_or(String::new(), |id| if id.is_empty() { "not written".into() } else { label(id) })
        )
    };
    let head = "<table>\n<tr><th class=\"l\">metric</th><th class=\"l\">quantity</th><th>value</th><th>agreement</th>\
                <th>recorded band</th><th class=\"l\">verdict</th><th class=\"l\">finding</th></tr>\n";
    let _ = writeln!(b, "<p>{outside} of {} metrics are outside agreement with exact mechanics.</p>", vs.len());
    if !ids.is_empty() {
        b.push_str("<ol class=\"findings\">\n");
        for id in &ids {
            let f = deviations.and_then(|d| d.findings.get(*id));
            let _ = writeln!(
                b,
                "<li>{}{}</li>",
                esc(f.map_or("(no finding written)", |f| f.text.as_str())),
                f.and_then(|f| f.upstream.as_ref())
                    .map_or(String::new(), |u| format!(" <small>(upstream: {})</small>", esc(u)))
            );
        }
        b.push_str("</ol>\n");
    }
    if outside > 0 {
        b.push_str(head);
        for v in sorted.iter().filter(|v| v.status != Status::Agrees) {
            b.push_str(&row(v));
        }
        b.push_str("</table>\n");
    }
    let agree: Vec<&&Verdict> = sorted.iter().filter(|v| v.status == Status::Agrees).collect();
    if !agree.is_empty() {
        let _ = writeln!(b, "<details><summary>{} metrics that agree</summary>\n{head}", agree.len());
        for v in agree {
            b.push_str(&row(v));
        }
        b.push_str("</table>\n</details>\n");
    }
    b.push_str(
        "<p>Values are in the scene's own units: steps of the engine's dt, the body's size, each impact's approach \
         speed, the scene's energy scale (reference/agreement.toml says why each bound is what it is).</p>\n",
    );
    b
}

/// One row of the suite index.
#[derive(Clone, Debug, PartialEq)]
pub struct IndexRow {
    /// The scene's name.
    pub scene: String,
    /// `law / friction model` of the scene's own contact law.
    pub law: String,
    /// The engine's settings in short (precision, dt, solver iterations, arc points), or `not run`.
    pub engine: String,
    /// Impacts of the analytic run, and of the engine run if there is one.
    pub impacts: (usize, Option<usize>),
    /// The scene's verdict (the worst of its metrics), if it was judged.
    pub verdict: Option<Status>,
    /// Its largest deviation in words, when it does not agree.
    pub largest: Option<String>,
    /// Every metric's verdict.
    pub verdicts: Vec<Verdict>,
}

/// "Where rapier2d differs from exact mechanics": one row per finding (and one per new or undocumented
/// deviation), most important first.
fn findings_table(rows: &[IndexRow], gate: &Gate) -> String {
    struct Group<'a> {
        text: String,
        upstream: Option<String>,
        worst: Status,
        verdicts: Vec<&'a Verdict>,
    }
    let mut groups: Vec<Group> = Vec::new();
    for v in rows.iter().flat_map(|r| &r.verdicts).filter(|v| v.status != Status::Agrees) {
        let (key, upstream) = match v.finding.as_deref().and_then(|id| gate.deviations.findings.get(id)) {
            Some(f) => (f.text.clone(), f.upstream.clone()),
            None if v.finding.is_some() => ("Recorded, but no finding written yet".to_string(), None),
            None => ("Not recorded: a new deviation".to_string(), None),
        };
        match groups.iter_mut().find(|g| g.text == key) {
            Some(g) => {
                g.worst = g.worst.max(v.status);
                g.verdicts.push(v);
            }
            None => groups.push(Group { text: key, upstream, worst: v.status, verdicts: vec![v] }),
        }
    }
    if groups.is_empty() {
        return "<h2>Where rapier2d differs from exact mechanics</h2>\n<p class=\"agrees\">Nowhere: every metric of \
                every scene agrees.</p>\n"
            .into();
    }
    // Its headline: the most important metric it shows in (as for a scene), then the farthest outside.
    let headline = |g: &Group<'_>| -> usize {
        (0..g.verdicts.len())
            .max_by(|&i, &j| {
                let (a, c) = (g.verdicts[i], g.verdicts[j]);
                c.metric.importance().cmp(&a.metric.importance()).then(a.excess().total_cmp(&c.excess()))
            })
            .expect("a group has a verdict")
    };
    let tops: Vec<usize> = groups.iter().map(headline).collect();
    let mut order: Vec<usize> = (0..groups.len()).collect();
    // Most important first: the worst verdict, then the most important metric, then the most scenes.
    let scenes_of = |g: &Group| {
        let mut s: Vec<&str> = g.verdicts.iter().map(|v| v.scene.as_str()).collect();
        s.dedup();
        s.len()
    };
    let importance = |k: usize| groups[k].verdicts[tops[k]].metric.importance();
    order.sort_by(|&a, &c| {
        groups[c]
            .worst
            .cmp(&groups[a].worst)
            .then(importance(a).cmp(&importance(c)))
            .then(scenes_of(&groups[c]).cmp(&scenes_of(&groups[a])))
    });
    let mut b = String::from(
        "<h2>Where rapier2d differs from exact mechanics</h2>\n<table class=\"findings\">\n<tr><th class=\"l\">finding</th>\
         <th class=\"l\">largest effect</th><th class=\"l\">shows in</th><th class=\"l\">verdict</th></tr>\n",
    );
    for k in order {
        let g = &groups[k];
        let mut scenes: Vec<&str> = g.verdicts.iter().map(|v| v.scene.as_str()).collect();
        scenes.dedup();
        let mut metrics: Vec<&str> = g.verdicts.iter().map(|v| v.metric.name()).collect();
        metrics.sort();
        metrics.dedup();
        let top = g.verdicts[tops[k]];
        let links: Vec<String> = scenes.iter().map(|s| format!("<a href=\"{0}/index.html\">{0}</a>", esc(s))).collect();
        let _ = writeln!(
            b,
            "<tr><td class=\"l\">{}{}</td><td class=\"l\"><b>{}</b><br/>{}; agreement {}</td><td class=\"l\">{}<br/>\
             <small>{}</small></td>{}</tr>",
            esc(&g.text),
            g.upstream.as_ref().map_or(String::new(), |u| format!(" <small>(upstream: {})</small>", esc(u))),
            esc(&in_words(top)),
            esc(&top.scene),
            esc(&words::value(top.unit, top.agreement)),
            links.join(", "),
            esc(&metrics.join(", ")),
            status_cell(g.worst)
        );
    }
    b.push_str("</table>\n");
    b
}

/// The suite index: first where the engine differs from exact mechanics, then every scene with its verdict.
pub fn index_page(rows: &[IndexRow], gate: Option<&Gate>) -> String {
    let statuses: Vec<Status> = rows.iter().filter_map(|r| r.verdict).collect();
    let failing = statuses.iter().filter(|s| s.fails()).count();
    let mut b = format!(
        "<h1>impact-xcheck: rapier2d against exact impact mechanics</h1>\n<p class=\"verdict {}\">{} scenes: {}.{}</p>\n",
        if failing > 0 { "bad" } else if statuses.iter().all(|s| *s == Status::Agrees) { "agrees" } else { "known" },
        rows.len(),
        esc(&words::counts(statuses.iter().copied())),
        if failing > 0 { " The gate fails: see the red rows." } else { "" }
    );
    if let Some(g) = gate {
        b.push_str(&findings_table(rows, g));
    }
    b.push_str(
        "<h2>Scenes</h2>\n<table>\n<tr><th class=\"l\">scene</th><th class=\"l\">law / friction</th>\
         <th class=\"l\">engine</th><th>impacts exact / engine</th><th class=\"l\">verdict</th>\
         <th class=\"l\">largest deviation</th></tr>\n",
    );
    for r in rows {
        let verdict = r.verdict.map_or("<td class=\"l\">not judged</td>".to_string(), status_cell);
        let _ = writeln!(
            b,
            "<tr><td class=\"l\"><a href=\"{s}/index.html\">{s}</a></td><td class=\"l\">{}</td><td class=\"l\">{}</td><td>{} / {}</td>{verdict}<td class=\"l\">{}</td></tr>",
            esc(&r.law),
            esc(&r.engine),
            r.impacts.0,
            r.impacts.1.map_or("-".into(), |n| n.to_string()),
            esc(r.largest.as_deref().unwrap_or("-")),
            s = esc(&r.scene)
        );
    }
    b.push_str(
        "</table>\n<p>Each scene page has its verdicts, figures, findings and impact tables; summary.json beside it \
         has every number. Green: agrees with exact mechanics; amber: a known deviation (outside agreement, inside \
         its recorded band); blue: improved (the record is stale); red: regressed or a new deviation.</p>\n",
    );
    page("impact-xcheck: reference suite", &b)
}
