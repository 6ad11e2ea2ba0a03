//! Run time against error: one scene over a grid of engine and analytic settings (measure), errors against the
//! exact closed-form model (analyse), CSV rows and figures (report). Shardable: `--shard i/n` runs a
//! deterministic share of the grid, [`merge`] joins the shards' CSVs into the table one run would give.

pub(crate) mod figures;
pub(crate) mod grid;
mod method;

use std::collections::BTreeMap;
use std::path::Path;
use std::time::{Duration, Instant};

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::analytic::{self, AnalyticRun};
use crate::compare::{pairing, ImpactErrors};
use crate::engine::{self, EngineOptions};
use crate::engine_settings::{Role, Value};
use crate::model::{EngineId, FlightMethod, Side};
use crate::scene::Scene;
use crate::sides;
pub use figures::sweep_figures;
pub use grid::{Axis, EngineAxes, Grid, GridWork, Point, Shard};
pub use method::Method;

/// One measured grid point: a CSV row.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Row {
    /// The scene swept (shards of one sweep share it and `scene_sha256`).
    pub scene: String,
    /// First 16 hex digits of the scene file's SHA-256.
    pub scene_sha256: String,
    /// Points of the whole grid (every shard's rows together cover `0..grid_points` once).
    pub grid_points: usize,
    /// First 16 hex digits of the SHA-256 of the grid's points: shards of two grids of the same size differ.
    #[serde(default)]
    pub grid_sha256: String,
    /// `--first-impacts` of the run (empty: every impact), which the error columns depend on.
    #[serde(default)]
    pub first_impacts: Option<usize>,
    /// Position in the grid (stable across shards).
    pub index: usize,
    /// The engine's name, or `analytic`.
    pub side: Side,
    /// What ran: an engine in its precision (`rapier2d-f64`, `rapier2d-f32`, `box2d`) or an analytic flight
    /// method (`closed-form`, `rk4`).
    pub method: Method,
    /// Engine time step, or RK4 step (s); 0 for the closed form.
    pub dt: f64,
    /// Sub-steps per step (the engine's setting of role `Substeps`: rapier2d's solver iterations, Box2D's
    /// sub-steps); 0 on analytic rows.
    pub substeps: usize,
    /// The engine's contact stiffness (Hz; its setting of role `ContactStiffness`); 0 on analytic rows.
    pub contact_hertz: f64,
    /// Points sampled on a parabolic arc; 0 on analytic rows.
    pub polygon_vertices: usize,
    /// Whether continuous collision on the body was on (role `Ccd`); `false` on analytic rows.
    pub ccd: bool,
    /// Median wall time per simulated second (s/s), outputs off.
    pub wall_time_per_sim_s: f64,
    /// Impacts of the run measured.
    pub impacts: usize,
    /// Impacts paired with the reference's, among its first `first_impacts`.
    pub paired: usize,
    /// Reference impacts, among its first `first_impacts`, with no counterpart.
    pub missing: usize,
    /// Impacts of the run with no reference counterpart.
    pub extra: usize,
    /// Worst `|impact time error|` over the paired impacts (s).
    pub impact_time_err: f64,
    /// Worst `|Lambda_N error| / Lambda_N,ref` over the paired impacts.
    pub lambda_n_rel_err: f64,
    /// Worst `|Lambda_H error| / max(|Lambda_H,ref|, 0.05 Lambda_N,ref)` over the paired impacts.
    pub lambda_h_rel_err: f64,
    /// Worst `|gN'_E error|` over the paired impacts (m/s).
    pub g_ne_err: f64,
    /// Worst `|gH'_E error|` over the paired impacts (m/s).
    pub g_he_err: f64,
    /// Largest centre-of-mass distance from the exact trajectory (m).
    pub position_err: f64,
    /// |energy change error| over the compared span (J).
    pub energy_err: f64,
}

impl Row {
    /// The row without its timing, for comparing runs (timings are measurements and differ run to run).
    pub fn without_timing(&self) -> Row {
        Row { wall_time_per_sim_s: 0.0, ..self.clone() }
    }
}

/// Median wall time of `f`, each sample repeating `f` until at least 5 ms have passed.
fn median_time(repeats: usize, mut f: impl FnMut()) -> f64 {
    let mut samples: Vec<f64> = (0..repeats)
        .map(|_| {
            let start = Instant::now();
            let mut n = 0u32;
            while n == 0 || start.elapsed() < Duration::from_millis(5) {
                f();
                n += 1;
            }
            start.elapsed().as_secs_f64() / n as f64
        })
        .collect();
    samples.sort_by(f64::total_cmp);
    samples[samples.len() / 2]
}

fn fill_errors(row: &mut Row, worst: &ImpactErrors) {
    row.impact_time_err = worst.time_error;
    row.lambda_n_rel_err = worst.lambda_n_rel_error;
    row.lambda_h_rel_err = worst.lambda_h_rel_error;
    row.g_ne_err = worst.g_ne_error;
    row.g_he_err = worst.g_he_error;
}

fn base_row(index: usize, side: Side, method: Method) -> Row {
    Row {
        scene: String::new(),
        scene_sha256: String::new(),
        grid_points: 0,
        grid_sha256: String::new(),
        first_impacts: None,
        index,
        side,
        method,
        dt: 0.0,
        substeps: 0,
        contact_hertz: 0.0,
        polygon_vertices: 0,
        ccd: false,
        wall_time_per_sim_s: 0.0,
        impacts: 0,
        paired: 0,
        missing: 0,
        extra: 0,
        impact_time_err: 0.0,
        lambda_n_rel_err: 0.0,
        lambda_h_rel_err: 0.0,
        g_ne_err: 0.0,
        g_he_err: 0.0,
        position_err: 0.0,
        energy_err: 0.0,
    }
}

/// Measures one analytic point against the exact run of the scene's law.
fn measure_analytic(
    scene: &Scene,
    exact: &AnalyticRun,
    index: usize,
    flight: FlightMethod,
    h: f64,
    opts: &SweepOptions,
) -> Row {
    let repeats = opts.repeats;
    let mut sc = scene.clone();
    sc.analytic.flight = flight;
    sc.analytic.rk4_step = h;
    let run = analytic::simulate(&sc);
    let method = Method::Flight(if h > 0.0 { FlightMethod::Rk4 } else { FlightMethod::ClosedForm });
    let mut row = base_row(index, Side::Analytic, method);
    row.dt = h;
    row.wall_time_per_sim_s =
        median_time(repeats, || drop(std::hint::black_box(analytic::simulate(&sc)))) / sc.duration;
    let horizon = exact.termination.time().min(sc.duration);
    let m = pairing::pair(&exact.impacts, &run.impacts, horizon, pairing::match_window(&sc));
    let counted = |a: usize| a < opts.first_impacts;
    let errs: Vec<ImpactErrors> = m
        .pairs
        .iter()
        .filter(|(a, _)| counted(*a))
        .map(|&(a, b)| ImpactErrors::between(&exact.impacts[a], &run.impacts[b]))
        .collect();
    fill_errors(&mut row, &ImpactErrors::worst(errs.iter()));
    (row.impacts, row.paired, row.missing, row.extra) =
        (run.impacts.len(), errs.len(), m.missing.iter().filter(|a| counted(**a)).count(), m.extra.len());
    let energy = |s: &crate::model::BodyState| sc.body.kinetic_energy(s) + sc.body.potential_energy(s, &sc.gravity);
    let n = (horizon / 1e-3).ceil() as usize;
    row.position_err = (0..=n)
        .map(|k| (k as f64 * horizon / n as f64).min(horizon))
        .map(|t| (run.trajectory.state_at(t).position - exact.trajectory.state_at(t).position).norm())
        .fold(0.0, f64::max);
    row.energy_err = (energy(&run.trajectory.state_at(horizon)) - energy(&exact.trajectory.state_at(horizon))).abs();
    row
}

/// The scene with one engine point's settings.
fn with_point(scene: &Scene, point: &EnginePoint) -> Scene {
    let mut sc = scene.clone();
    (sc.engine.dt, sc.engine.polygon_vertices) = (point.dt, point.vertices);
    let settings = sc.engine.own.of_mut(point.engine);
    for &(key, value) in point.own {
        // The grid's axes were read against this engine's field table: every key and kind is its own.
        let set = settings.set(key, value);
        debug_assert!(set, "{}: {key}", point.engine);
    }
    sc
}

/// One engine point: its settings.
struct EnginePoint<'a> {
    dt: f64,
    vertices: usize,
    engine: EngineId,
    own: &'a [(&'static str, Value)],
}

/// Measures one engine point against the like-for-like reference.
fn measure_engine(
    scene: &Scene,
    reference: &AnalyticRun,
    index: usize,
    point: EnginePoint,
    opts: &SweepOptions,
) -> Row {
    let sc = with_point(scene, &point);
    let id = point.engine;
    let mut row =
        base_row(index, Side::Engine(id), Method::Engine { engine: id, precision: engine::precision(id, &sc) });
    (row.dt, row.polygon_vertices) = (point.dt, point.vertices);
    let own = sc.engine.own.of(id);
    let role = |r: Role| own.by_role(r);
    row.substeps = match role(Role::Substeps) {
        Some(Value::Count(n)) => n,
        _ => 1,
    };
    row.contact_hertz = role(Role::ContactStiffness).and_then(Value::number).unwrap_or(0.0);
    row.ccd = role(Role::Ccd) == Some(Value::Flag(true));
    let quiet = EngineOptions::default();
    row.wall_time_per_sim_s =
        median_time(opts.repeats, || drop(std::hint::black_box(engine::simulate(id, &sc, &quiet)))) / sc.duration;
    let side = sides::engine(&sc, id, reference, &EngineOptions::default());
    let (run, c) = (&side.run, &side.comparison);
    let counted: Vec<_> = c.pairs.iter().filter(|p| p.analytic < opts.first_impacts).collect();
    fill_errors(&mut row, &ImpactErrors::worst(counted.iter().map(|p| &p.errors)));
    let missing = c.missing.iter().filter(|m| m.index < opts.first_impacts).count();
    (row.impacts, row.paired, row.missing, row.extra) = (run.impacts.len(), counted.len(), missing, c.extra.len());
    row.position_err = c.run.position_error_max;
    row.energy_err = c.run.energy_drift_error.abs();
    row
}

/// How points are measured.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SweepOptions {
    /// Timing repeats per point (median).
    pub repeats: usize,
    /// Only the first N reference impacts count in the per-impact errors and the missing count.
    pub first_impacts: usize,
}

/// Runs the grid points of `shard` (all if `None`) in parallel, calling `progress` after each.
pub fn run(
    scene: &Scene,
    grid: &Grid,
    shard: Option<Shard>,
    first_impacts: Option<usize>,
    progress: &(dyn Fn() + Sync),
) -> Vec<Row> {
    let opts = SweepOptions { repeats: grid.repeats, first_impacts: first_impacts.unwrap_or(usize::MAX) };
    let exact = sides::analytic(scene);
    let reference = sides::reference(scene, Some(&exact));
    let points: Vec<(usize, Point)> =
        grid.points().into_iter().enumerate().filter(|(k, _)| shard.is_none_or(|s| s.contains(*k))).collect();
    let mut rows: Vec<Row> = points
        .par_iter()
        .map(|(k, p)| {
            let row = match *p {
                Point::Analytic { flight, rk4_step } => measure_analytic(scene, &exact, *k, flight, rk4_step, &opts),
                Point::Engine { dt, polygon_vertices, engine, ref own } => {
                    let point = EnginePoint { dt, vertices: polygon_vertices, engine, own };
                    measure_engine(scene, &reference, *k, point, &opts)
                }
            };
            progress();
            row
        })
        .collect();
    let (name, hash, total) = (scene.name.clone(), scene.source_hash()[..16].to_string(), grid.points().len());
    let grid_hash = grid_sha256(grid);
    for r in &mut rows {
        (r.scene, r.scene_sha256, r.grid_points) = (name.clone(), hash.clone(), total);
        (r.grid_sha256, r.first_impacts) = (grid_hash.clone(), first_impacts);
    }
    rows.sort_by_key(|r| r.index);
    rows
}

/// Version of the grid points' canonical text ([`grid_text`]); a change of that text changes it.
pub const GRID_TEXT_VERSION: u32 = 1;

/// The grid's points as canonical text, one line per point in grid order, after a first line
/// `xcheck-grid <version>`: `analytic closed-form`, `analytic rk4 h=<s>`, or `<engine> dt=<s> polygon_vertices=<n>`
/// then each own setting as `<key>=<value>` in the order the grid sweeps them. Numbers are written in their
/// shortest form that reads back to the same `f64` (Rust's `Display`); names are those of scene files. It
/// depends on the points only: not on the names or layout of the code that holds them.
pub fn grid_text(grid: &Grid) -> String {
    let mut text = format!("xcheck-grid {GRID_TEXT_VERSION}\n");
    for p in grid.points() {
        let line = match p {
            Point::Analytic { flight: FlightMethod::ClosedForm, .. } => "analytic closed-form".to_string(),
            Point::Analytic { flight, rk4_step } => format!("analytic {flight} h={rk4_step}"),
            Point::Engine { dt, polygon_vertices, engine, own } => {
                let settings: Vec<String> = own.iter().map(|(k, v)| format!(" {k}={}", v.toml())).collect();
                format!("{engine} dt={dt} polygon_vertices={polygon_vertices}{}", settings.concat())
            }
        };
        text += &line;
        text.push('\n');
    }
    text
}

/// First 16 hex digits of the SHA-256 of the grid's canonical text ([`grid_text`]).
fn grid_sha256(grid: &Grid) -> String {
    use sha2::{Digest, Sha256};
    let digest = Sha256::digest(grid_text(grid).as_bytes());
    digest.iter().take(8).map(|b| format!("{b:02x}")).collect()
}

/// The cheapest row of `engine` within the targets, with no missing impact.
pub fn cheapest(rows: &[Row], engine: EngineId, time_target: f64, impulse_target: f64) -> Option<&Row> {
    rows.iter()
        .filter(|r| r.side == Side::Engine(engine) && r.missing == 0 && r.impact_time_err <= time_target)
        .filter(|r| r.lambda_n_rel_err <= impulse_target && r.lambda_h_rel_err <= impulse_target)
        .min_by(|a, b| a.wall_time_per_sim_s.total_cmp(&b.wall_time_per_sim_s))
}

/// Rows as CSV text.
pub fn to_csv(rows: &[Row]) -> Result<String, String> {
    let mut w = csv::Writer::from_writer(Vec::new());
    for r in rows {
        w.serialize(r).map_err(|e| e.to_string())?;
    }
    String::from_utf8(w.into_inner().map_err(|e| e.to_string())?).map_err(|e| e.to_string())
}

/// Reads a sweep CSV.
pub fn read_csv(path: &Path) -> Result<Vec<Row>, String> {
    let text =
        crate::files::read_text(path, crate::files::MAX_TABLE_BYTES).map_err(|e| format!("{}: {e}", path.display()))?;
    // xcheck writes no byte-order mark: one means the table was saved again by another program (a spreadsheet
    // rewrites numbers), so it is not a shard as measured.
    if text.starts_with('\u{feff}') {
        return Err(format!(
            "{}: starts with a byte-order mark: not a table as `xcheck sweep` wrote it (saved again by another \
             program?); use the shard as written",
            path.display()
        ));
    }
    let mut r = csv::Reader::from_reader(text.as_bytes());
    r.deserialize().map(|x| x.map_err(|e| format!("{}: {e}", path.display()))).collect()
}

/// Joins shard tables (each with the file it came from, for errors) into the table one run gives: every
/// shard must come from the same scene file and grid, and together they must cover the grid once.
pub fn merge(tables: Vec<(std::path::PathBuf, Vec<Row>)>) -> Result<Vec<Row>, String> {
    let Some(first) = tables.iter().find_map(|(p, t)| t.first().map(|r| (p.clone(), r.clone()))) else {
        let names: Vec<String> = tables.iter().map(|(p, _)| p.display().to_string()).collect();
        return Err(format!("{}: no rows (empty shards)", names.join(", ")));
    };
    let (first_path, first) = first;
    let mut owner: BTreeMap<usize, &std::path::Path> = BTreeMap::new();
    let mut out: Vec<Row> = Vec::new();
    for (path, rows) in &tables {
        if rows.is_empty() {
            return Err(format!("{}: an empty shard", path.display()));
        }
        for r in rows {
            let sweep = |r: &Row| (r.scene.clone(), r.scene_sha256.clone(), r.grid_points, r.grid_sha256.clone());
            if sweep(r) != sweep(&first) {
                return Err(format!(
                    "{}: a shard of scene '{}' ({}, a grid of {} points, grid {}), but {} is of '{}' ({}, {} points, \
                     grid {}): shards of different sweeps",
                    path.display(),
                    r.scene,
                    r.scene_sha256,
                    r.grid_points,
                    r.grid_sha256,
                    first_path.display(),
                    first.scene,
                    first.scene_sha256,
                    first.grid_points,
                    first.grid_sha256
                ));
            }
            if r.first_impacts != first.first_impacts {
                let show = |n: Option<usize>| n.map_or("every impact".to_string(), |n| n.to_string());
                return Err(format!(
                    "{}: measured with --first-impacts {}, but {} with {}: the error columns are not comparable",
                    path.display(),
                    show(r.first_impacts),
                    first_path.display(),
                    show(first.first_impacts)
                ));
            }
            if r.grid_points > crate::scene::limits::MAX_GRID_POINTS || r.index >= r.grid_points {
                return Err(format!(
                    "{}: row of grid point {} in a grid of {} points: expected an index below the grid's size, and \
                     at most {} points",
                    path.display(),
                    r.index,
                    r.grid_points,
                    crate::scene::limits::MAX_GRID_POINTS
                ));
            }
            if let Some(other) = owner.insert(r.index, path) {
                return Err(format!(
                    "{}: grid point {} is also in {}: a shard given twice, or shards of different splits",
                    path.display(),
                    r.index,
                    other.display()
                ));
            }
            out.push(r.clone());
        }
    }
    let missing: Vec<usize> = (0..first.grid_points).filter(|k| !owner.contains_key(k)).collect();
    if !missing.is_empty() {
        let names: Vec<String> = tables.iter().map(|(p, _)| p.display().to_string()).collect();
        return Err(format!(
            "{}: {} of {} grid points are in no shard (first: {:?}): a shard is missing",
            names.join(", "),
            missing.len(),
            first.grid_points,
            &missing[..missing.len().min(5)]
        ));
    }
    out.sort_by_key(|r| r.index);
    Ok(out)
}
