//! Reports: plotters figures (SVG for the page, PNG beside it, JSON of the plotted data) and HTML pages, one per
//! scene and one for the suite. Reads a [`RunResult`] and the gate's verdicts; never recomputes a run.
//!
//! Bounded whatever the run: each curve of more than [`MAX_POINTS`] points thinned to at most twice that (min/max
//! per pixel column, every extreme kept), outlines at each side's first [`MAX_OUTLINED`] impacts, gaps to
//! [`MAX_GAP_LINES`] lines at most, each table on a page its first [`MAX_ROWS`] rows.

pub(crate) mod contact;
pub(crate) mod decimate;
pub(crate) mod figure;
pub(crate) mod figures;
pub(crate) mod findings;
pub(crate) mod key_figure;
pub(crate) mod observations;
pub(crate) mod page;
pub(crate) mod paper;
pub(crate) mod plot;

use std::path::{Path, PathBuf};

use crate::files::write_atomic;
use crate::gate::{verdict, Deviations, Gate, Verdict};
use crate::sides::RunResult;

pub use decimate::{COLUMNS, MAX_POINTS};
pub use figures::{MAX_GAP_LINES, MAX_OUTLINED};
pub use key_figure::showing as figures_showing;
pub use page::{IndexEngine, IndexRow, MAX_ROWS};
pub use paper::{load_all as load_paper_tables, PaperTable};

/// A report that could not be written.
#[derive(Debug, thiserror::Error)]
#[error("{path}: {message}")]
pub struct ReportError {
    /// The file or folder that could not be written.
    pub path: PathBuf,
    /// What went wrong.
    pub message: String,
}

fn io(path: &Path) -> impl Fn(std::io::Error) -> ReportError + '_ {
    move |e| ReportError { path: path.to_path_buf(), message: e.to_string() }
}

/// Writes `dir/index.html` and every figure of the scene; returns the paths written.
pub fn write_scene(
    r: &RunResult,
    dir: &Path,
    verdicts: Option<&[Verdict]>,
    deviations: Option<&Deviations>,
) -> Result<Vec<PathBuf>, ReportError> {
    let paper = paper::table_for(&r.scene);
    let figs = figures::scene_figures(r, paper.as_ref());
    let mut written = Vec::new();
    for f in &figs {
        written.extend(write_figure(f, dir)?);
    }
    let page = page::scene_page(r, &figs, &observations::observations(r), verdicts, deviations, paper.as_ref());
    let index = dir.join("index.html");
    write_atomic(&index, page.as_bytes()).map_err(io(&index))?;
    written.push(index);
    Ok(written)
}

/// Writes one figure as `dir/<name>.svg`, `.png` and `.json` (the plotted data), each atomically.
pub fn write_figure(f: &figure::Figure, dir: &Path) -> Result<Vec<PathBuf>, ReportError> {
    let svg_path = dir.join(format!("{}.svg", f.name));
    let svg = plot::svg(f).map_err(|m| ReportError { path: svg_path.clone(), message: m })?;
    write_atomic(&svg_path, svg.as_bytes()).map_err(io(&svg_path))?;
    let png_path = dir.join(format!("{}.png", f.name));
    let png = plot::png(f).map_err(|m| ReportError { path: png_path.clone(), message: m })?;
    write_atomic(&png_path, &png).map_err(io(&png_path))?;
    let json_path = dir.join(format!("{}.json", f.name));
    let json = crate::files::to_json(f);
    write_atomic(&json_path, json.as_bytes()).map_err(io(&json_path))?;
    Ok(vec![svg_path, png_path, json_path])
}

/// The suite index row of one scene.
pub fn index_row(r: &RunResult, verdicts: Option<&[Verdict]>) -> page::IndexRow {
    page::IndexRow {
        scene: r.scene.name.clone(),
        law: format!("{} / {}", r.scene.contact.law.name(), r.scene.contact.friction.name()),
        exact_impacts: r.analytic.impacts.len(),
        // Every engine asked for: those that ran, then those the scene leaves out (judged `not compared`).
        engines: r
            .engines
            .iter()
            .map(|e| (e.engine, e.run.impacts.len()))
            .chain(r.not_run.iter().map(|&e| (e, 0)))
            .map(|(engine, impacts)| {
                let mine: Option<Vec<Verdict>> =
                    verdicts.map(|vs| vs.iter().filter(|v| v.engine == engine).cloned().collect());
                page::IndexEngine {
                    engine,
                    settings: crate::present::words::settings(engine, &r.scene),
                    impacts,
                    verdict: mine.as_deref().map(verdict::worst),
                    largest: mine.as_deref().and_then(crate::present::words::largest),
                }
            })
            .collect(),
        verdicts: verdicts.map(<[_]>::to_vec).unwrap_or_default(),
    }
}

/// Writes the suite index `dir/index.html` and, when the gate judged a deviation, its findings figure beside it
/// (`findings.svg`, `.png`, `.json`).
pub fn write_index(dir: &Path, rows: &[page::IndexRow], gate: Option<&Gate>) -> Result<PathBuf, ReportError> {
    let engines = page::index_engines(rows);
    let figure = gate.and_then(|g| findings::figure(rows, g, &engines));
    if let Some(f) = &figure {
        write_figure(f, dir)?;
    }
    let path = dir.join("index.html");
    write_atomic(&path, page::index_page(rows, gate, figure.as_ref()).as_bytes()).map_err(io(&path))?;
    Ok(path)
}
