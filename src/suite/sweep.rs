//! `xcheck sweep SCENE.toml`: one scene over a grid of engine and analytic settings, as CSV and figures;
//! `xcheck merge`: shards of one sweep joined into the table one run would give.

use std::path::{Path, PathBuf};

use crate::files::{write_atomic, Outputs};
use crate::present::number::{num, pct, precise};
use crate::report;
use crate::scene::limits::MAX_THREADS;
use crate::scene::Scene;
use crate::sweep::{self, Grid, Row, Shard};
use crate::Error;

/// What `xcheck sweep` was asked for.
#[derive(Clone, Debug)]
pub struct SweepSettings {
    /// The scene file.
    pub scene: PathBuf,
    /// The grid file (`None`: the built-in grid).
    pub grid: Option<PathBuf>,
    /// Only share i of n of the grid.
    pub shard: Option<Shard>,
    /// Output folder (`None`: `reports/sweep/<scene name>/`).
    pub out: Option<PathBuf>,
    /// Impact-time target for the "cheapest setting" line (s).
    pub target_time: f64,
    /// Relative impulse target for the "cheapest setting" line.
    pub target_impulse: f64,
    /// Worker threads (`None`: every core).
    pub threads: Option<usize>,
    /// Count only the first N impacts in the per-impact errors.
    pub first_impacts: Option<usize>,
    /// The engines to sweep (`None`: the grid's).
    pub engines: Option<Vec<crate::model::EngineId>>,
}

/// A validated sweep: scene and grid loaded, flags checked.
#[derive(Debug)]
pub struct SweepPlan {
    settings: SweepSettings,
    scene: Scene,
    grid: Grid,
}

/// What a sweep (or a merge) measured and wrote.
#[derive(Debug)]
pub struct SweepOutcome {
    /// The rows measured (a merge: every shard's), by grid index.
    pub rows: Vec<Row>,
    /// Points of the whole grid.
    pub grid_points: usize,
    /// Files written: the CSV, then the figures' SVGs.
    pub written: Vec<PathBuf>,
}

/// What [`write_table`] writes: the table and, with `figures`, the figures beside it.
fn table_outputs(csv_path: &Path, figures: bool) -> Outputs {
    let mut outputs = Outputs::default();
    outputs.file(csv_path.to_path_buf());
    if figures {
        outputs.folder(figures_dir(csv_path).to_path_buf(), super::FIGURE_FILES);
    }
    outputs
}

/// The folder of a table's figures: the table's own (`""` for a table in the working folder).
fn figures_dir(csv_path: &Path) -> &Path {
    csv_path.parent().unwrap_or(Path::new("."))
}

/// Writes a sweep table and, for a whole (unsharded) table, its figures; returns the files written.
fn write_table(rows: &[Row], csv_path: &Path, scene: &str, figures: bool) -> Result<Vec<PathBuf>, Error> {
    let csv = sweep::to_csv(rows).map_err(|message| Error::Output { path: csv_path.into(), message })?;
    write_atomic(csv_path, csv.as_bytes()).map_err(Error::write(csv_path))?;
    let mut written = vec![csv_path.to_path_buf()];
    if figures {
        for f in sweep::sweep_figures(scene, rows) {
            written.extend(
                report::write_figure(&f, figures_dir(csv_path))?
                    .into_iter()
                    .filter(|p| p.extension().is_some_and(|x| x == "svg")),
            );
        }
    }
    Ok(written)
}

impl SweepPlan {
    /// Loads the scene and the grid and checks the flags; writes nothing.
    pub fn new(settings: SweepSettings) -> Result<SweepPlan, Error> {
        let scene = Scene::load(&settings.scene)?;
        // A grid refused names its file, or says it is the built-in one (which a long scene can exceed too).
        let refused = |message: String| match &settings.grid {
            Some(p) => Error::InputFile { path: p.clone(), message },
            None => Error::Input(format!("the built-in sweep grid: {message}")),
        };
        let mut grid = match &settings.grid {
            Some(p) => Grid::load(p, scene.duration).map_err(refused)?,
            None => Grid::default(),
        };
        if let Some(engines) = &settings.engines {
            super::check_engines(engines)?;
            grid.engines = engines.clone();
        }
        grid.validate_for(scene.duration).map_err(refused)?;
        if let Some(n) = settings.threads {
            if n == 0 || n > MAX_THREADS {
                return Err(Error::Flag {
                    flag: "--threads",
                    expected: format!("1 to {MAX_THREADS}"),
                    found: n.to_string(),
                });
            }
        }
        for (flag, v) in [("--target-time", settings.target_time), ("--target-impulse", settings.target_impulse)] {
            if !(v.is_finite() && v > 0.0) {
                return Err(Error::Flag { flag, expected: "a finite number > 0".into(), found: v.to_string() });
            }
        }
        let plan = SweepPlan { settings, scene, grid };
        let s = &plan.settings;
        let inputs: Vec<&Path> = [Some(s.scene.as_path()), s.grid.as_deref()].into_iter().flatten().collect();
        super::check_outputs("--out", &plan.dir(), &table_outputs(&plan.csv_path(), s.shard.is_none()), &inputs)?;
        if let Some(sh) = plan.settings.shard {
            if plan.points() == 0 {
                return Err(Error::Flag {
                    flag: "--shard",
                    expected: format!("at most {0}/{0} shards for this grid of {0} points", plan.grid.points().len()),
                    found: format!("{}/{}", sh.index, sh.count),
                });
            }
        }
        Ok(plan)
    }

    /// The output folder: `--out`, or `reports/sweep/<scene name>/`.
    fn dir(&self) -> PathBuf {
        self.settings.out.clone().unwrap_or_else(|| PathBuf::from("reports/sweep").join(&self.scene.name))
    }

    /// The table written: `sweep.csv`, or a shard's `sweep.shard-I-of-N.csv`.
    fn csv_path(&self) -> PathBuf {
        match self.settings.shard {
            Some(sh) => self.dir().join(format!("sweep.shard-{}-of-{}.csv", sh.index, sh.count)),
            None => self.dir().join("sweep.csv"),
        }
    }

    /// Grid points this run measures (its shard's, or all).
    pub fn points(&self) -> usize {
        let shard = self.settings.shard;
        (0..self.grid.points().len()).filter(|&k| shard.is_none_or(|s| s.contains(k))).count()
    }

    /// The scene swept.
    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    /// Measures the grid points (calling `done` after each) and writes the CSV (and, unsharded, the figures).
    pub fn run(self, done: &(dyn Fn() + Sync)) -> Result<SweepOutcome, Error> {
        let s = &self.settings;
        if let Some(n) = s.threads {
            rayon::ThreadPoolBuilder::new().num_threads(n).build_global().map_err(|e| Error::Flag {
                flag: "--threads",
                expected: "a thread pool".into(),
                found: e.to_string(),
            })?;
        }
        let rows = sweep::run(&self.scene, &self.grid, s.shard, s.first_impacts, done);
        let written = write_table(&rows, &self.csv_path(), &self.scene.name, s.shard.is_none())?;
        Ok(SweepOutcome { rows, grid_points: self.grid.points().len(), written })
    }
}

/// What `xcheck merge` was asked for.
#[derive(Clone, Debug)]
pub struct MergeSettings {
    /// The shards' CSV files.
    pub inputs: Vec<PathBuf>,
    /// The merged CSV; its figures are written beside it.
    pub out: PathBuf,
}

/// Reads and joins the shards, writes the table and its figures.
pub fn merge(settings: &MergeSettings) -> Result<SweepOutcome, Error> {
    if settings.inputs.is_empty() {
        return Err(Error::Input("merge: give the sweep CSV files to join".into()));
    }
    let inputs: Vec<&Path> = settings.inputs.iter().map(PathBuf::as_path).collect();
    super::check_outputs("-o", &settings.out, &table_outputs(&settings.out, true), &inputs)?;
    let tables = settings
        .inputs
        .iter()
        .map(|p| sweep::read_csv(p).map(|rows| (p.clone(), rows)))
        .collect::<Result<Vec<_>, _>>()
        .map_err(Error::Input)?;
    let rows = sweep::merge(tables).map_err(Error::Input)?;
    let name = settings.out.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
    let written = write_table(&rows, &settings.out, &name, true)?;
    let grid_points = rows.first().map_or(0, |r| r.grid_points);
    Ok(SweepOutcome { rows, grid_points, written })
}

/// The sweep's conclusion for the terminal: the exact model's cost and, per engine, the cheapest setting that
/// meets the impact-time and impulse targets (or that none does), then which engine reaches them cheapest.
fn cheapest_text(rows: &[Row], time: f64, impulse: f64) -> String {
    let mut text = String::new();
    if let Some(e) =
        rows.iter().find(|r| r.method == crate::sweep::Method::Flight(crate::model::FlightMethod::ClosedForm))
    {
        text += &format!("exact model (closed form): {} s per simulated second\n", precise(e.wall_time_per_sim_s));
    }
    let targets = format!("impact time within {} s and impulses within {}", num(time), pct(impulse));
    let mut bests: Vec<(crate::model::EngineId, &Row)> = Vec::new();
    for engine in crate::model::EngineId::ALL {
        if !rows.iter().any(|r| r.side.engine() == Some(engine)) {
            continue;
        }
        text += &match sweep::cheapest(rows, engine, time, impulse) {
            Some(r) => {
                bests.push((engine, r));
                format!(
                    "cheapest {engine} setting with {targets}: {} dt {} s, {} substeps{}, {} arc points{}: {} s per \
                     simulated second (errors: time {} s, Lambda_N {}, Lambda_H {})\n",
                    r.method,
                    r.dt,
                    r.substeps,
                    if r.contact_hertz > 0.0 { format!(", contacts {} Hz", r.contact_hertz) } else { String::new() },
                    r.polygon_vertices,
                    if r.ccd { ", ccd" } else { "" },
                    precise(r.wall_time_per_sim_s),
                    num(r.impact_time_err),
                    num(r.lambda_n_rel_err),
                    num(r.lambda_h_rel_err)
                )
            }
            None => format!("no {engine} setting of this grid reaches {targets}\n"),
        };
    }
    // Which engine to use, when more than one can: the cheapest, and by how much.
    bests.sort_by(|a, b| a.1.wall_time_per_sim_s.total_cmp(&b.1.wall_time_per_sim_s));
    if let [(first, a), (second, b), ..] = bests[..] {
        text += &format!(
            "cheapest of all: {first} ({}), {} times cheaper than {second}'s cheapest\n",
            a.method,
            num(b.wall_time_per_sim_s / a.wall_time_per_sim_s)
        );
    }
    text
}

impl SweepOutcome {
    /// What `xcheck sweep` prints: the exact model's cost, the cheapest engine setting that meets the targets, and
    /// how many grid points were measured.
    pub fn report(&self, time: f64, impulse: f64) -> String {
        let o = self;
        format!("{}{} grid points of {}\n", cheapest_text(&o.rows, time, impulse), o.rows.len(), o.grid_points)
    }
}
