//! The sweep grid: engine settings (cartesian product) and analytic flight settings, each point numbered so that
//! shards and merges agree on it.
//!
//! An engine's own axes are any of its settings (`[engine.<engine>] <key> = [values]`), checked against its field
//! table ([`crate::engine_settings`]): the same kinds and ranges a scene file has. Absent, an engine is swept
//! over its fields' built-in sweep values.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use crate::engine_settings::{Field, OwnSettings, Role, Value};
use crate::model::{EngineId, FlightMethod};
use crate::scene::limits::MAX_GRID_POINTS;

/// A grid file (TOML). Every list is optional; absent lists take [`Grid::default`]'s values.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Grid {
    /// The engines swept (default: every engine built in); each is a dimension of its own axes.
    pub engines: Vec<EngineId>,
    /// The engine axes: shared ones, and each engine's own (`[engine.rapier2d]`, `[engine.box2d]`).
    pub engine: EngineAxes,
    /// The analytic flight settings.
    pub analytic: AnalyticAxes,
    /// Timing repeats per point; the median is reported.
    pub repeats: usize,
}

/// Engine axes: the shared ones and each engine's own, swept as a cartesian product per engine.
#[derive(Clone, Debug, PartialEq)]
pub struct EngineAxes {
    /// Engine time steps (s).
    pub dt: Vec<f64>,
    /// Points sampled on a parabolic arc.
    pub polygon_vertices: Vec<usize>,
    /// Each engine's own axes, in its field table's order (every engine has an entry).
    pub own: BTreeMap<EngineId, Vec<Axis>>,
}

/// One of an engine's own settings, swept over its values.
#[derive(Clone, Debug, PartialEq)]
pub struct Axis {
    /// The setting.
    pub field: &'static Field,
    /// Its values, in the order given.
    pub values: Vec<Value>,
}

/// An engine's built-in axes: each of its fields with sweep values.
fn default_axes(id: EngineId) -> Vec<Axis> {
    let defaults = OwnSettings::default();
    defaults
        .of(id)
        .fields()
        .iter()
        .filter(|f| !f.sweep.is_empty())
        .map(|f| Axis { field: f, values: f.sweep.to_vec() })
        .collect()
}

/// Reads `[engine.<id>]` of a grid file: each key a field of the engine, each value an array of its kind.
fn read_axes(id: EngineId, table: &toml::Table) -> Result<Vec<Axis>, String> {
    let defaults = OwnSettings::default();
    let fields = defaults.of(id).fields();
    let mut axes = default_axes(id);
    for (key, v) in table {
        let Some(field) = fields.iter().find(|f| f.key == key) else {
            let known: Vec<&str> = fields.iter().map(|f| f.key).collect();
            return Err(format!("engine.{id}.{key}: not a setting of {id} (expected one of {})", known.join(", ")));
        };
        let list = v.as_array().ok_or_else(|| format!("{}: expected an array of values", field.path))?;
        let mut values = Vec::with_capacity(list.len());
        for (k, x) in list.iter().enumerate() {
            let value = Value::from_toml(field.kind, x)
                .ok_or_else(|| format!("{}[{k}]: expected {}, found {x}", field.path, field.kind.expected()))?;
            if let (Some((lo, hi)), Some(n)) = (field.range, value.number()) {
                if !(lo..=hi).contains(&n) {
                    return Err(format!("{}[{k}]: {n}; expected a value in [{lo}, {hi}] {}", field.path, field.unit));
                }
            }
            values.push(value);
        }
        match axes.iter_mut().find(|a| a.field.key == field.key) {
            Some(a) => a.values = values,
            None => axes.push(Axis { field, values }),
        }
    }
    // In the field table's order, whatever order the file gives.
    axes.sort_by_key(|a| fields.iter().position(|f| f.key == a.field.key));
    Ok(axes)
}

impl<'de> Deserialize<'de> for EngineAxes {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        use serde::de::Error;
        let mut table = toml::Table::deserialize(d)?;
        let mut axes = EngineAxes::default();
        if let Some(v) = table.remove("dt") {
            axes.dt = v.try_into().map_err(|e| D::Error::custom(format!("engine.dt: {e}")))?;
        }
        if let Some(v) = table.remove("polygon_vertices") {
            axes.polygon_vertices =
                v.try_into().map_err(|e| D::Error::custom(format!("engine.polygon_vertices: {e}")))?;
        }
        for (key, v) in table {
            let id: EngineId = key.parse().map_err(|e| D::Error::custom(format!("engine.{key}: {e}")))?;
            let own = v.as_table().ok_or_else(|| D::Error::custom(format!("engine.{key}: expected a table")))?;
            axes.own.insert(id, read_axes(id, own).map_err(D::Error::custom)?);
        }
        Ok(axes)
    }
}

/// Analytic axes: the closed form once, RK4 at each step.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct AnalyticAxes {
    /// Whether to measure the closed-form flight.
    pub closed_form: bool,
    /// RK4 steps (s), one point each.
    pub rk4_step: Vec<f64>,
}

impl Default for EngineAxes {
    fn default() -> Self {
        EngineAxes {
            dt: vec![4e-3, 2e-3, 1e-3, 5e-4, 2.5e-4],
            polygon_vertices: vec![16, 64, 256],
            own: EngineId::ALL.into_iter().map(|id| (id, default_axes(id))).collect(),
        }
    }
}

impl Default for AnalyticAxes {
    fn default() -> Self {
        AnalyticAxes { closed_form: true, rk4_step: vec![1e-2, 1e-3, 1e-4] }
    }
}

impl Default for Grid {
    fn default() -> Self {
        Grid {
            engines: crate::engine::built().to_vec(),
            engine: EngineAxes::default(),
            analytic: AnalyticAxes::default(),
            repeats: 3,
        }
    }
}

/// The work of a whole grid, summed over its points and their runs (see [`Grid::work`]).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct GridWork {
    /// Engine steps.
    pub engine_steps: f64,
    /// Solver iterations: each step's sub-steps (rapier2d's solver iterations, Box2D's sub-steps).
    pub solver_iterations: f64,
    /// RK4 steps of the analytic points.
    pub rk4_steps: f64,
}

/// One point of the grid.
#[derive(Clone, Debug, PartialEq)]
pub enum Point {
    /// An engine point: one engine, one combination of its axes.
    Engine {
        /// Engine time step (s).
        dt: f64,
        /// Points sampled on a parabolic arc.
        polygon_vertices: usize,
        /// The engine.
        engine: EngineId,
        /// Its own settings at this point: one value per axis, by key.
        own: Vec<(&'static str, Value)>,
    },
    /// An analytic point: the closed form (`rk4_step` 0) or RK4 at `rk4_step` (s).
    Analytic {
        /// Closed form or RK4.
        flight: FlightMethod,
        /// RK4 step (s); 0 for the closed form.
        rk4_step: f64,
    },
}

impl EngineAxes {
    /// Engine `id`'s own axes.
    pub fn of(&self, id: EngineId) -> &[Axis] {
        self.own.get(&id).map_or(&[], Vec::as_slice)
    }

    /// Engine `id`'s own settings at each point of its axes: the product, its sub-steps (role
    /// [`Role::Substeps`]) fastest, the other axes in field-table order, the first slowest.
    fn combinations(&self, id: EngineId) -> Vec<Vec<(&'static str, Value)>> {
        let mut axes: Vec<&Axis> = self.of(id).iter().collect();
        axes.sort_by_key(|a| a.field.role == Some(Role::Substeps));
        let mut out: Vec<Vec<(&'static str, Value)>> = vec![Vec::new()];
        for axis in axes {
            out = out
                .into_iter()
                .flat_map(|prefix| {
                    axis.values.iter().map(move |&v| {
                        let mut p = prefix.clone();
                        p.push((axis.field.key, v));
                        p
                    })
                })
                .collect();
        }
        out
    }

    /// How many combinations engine `id`'s own axes make, and their sub-steps summed (each combination's
    /// setting of role [`Role::Substeps`], 1 without one), without making them.
    fn count(&self, id: EngineId) -> (u128, f64) {
        let axes = self.of(id);
        let len = |a: &Axis| a.values.len() as u128;
        let others: u128 = axes.iter().filter(|a| a.field.role != Some(Role::Substeps)).map(len).product();
        match axes.iter().find(|a| a.field.role == Some(Role::Substeps)) {
            Some(a) => (others * len(a), others as f64 * a.values.iter().filter_map(|v| v.number()).sum::<f64>()),
            None => {
                let n = OwnSettings::default().of(id).by_role(Role::Substeps).and_then(Value::number).unwrap_or(1.0);
                (others, others as f64 * n)
            }
        }
    }
}

impl Grid {
    /// Reads and checks a grid file for a scene of `duration` seconds; the error names the field (the caller
    /// names the file).
    pub fn load(path: &std::path::Path, duration: f64) -> Result<Grid, String> {
        let text = crate::files::read_text(path, crate::files::MAX_SCENE_BYTES).map_err(|e| e.to_string())?;
        let grid: Grid = toml::from_str(&text).map_err(|e| e.to_string().trim().to_string())?;
        grid.validate_for(duration)?;
        Ok(grid)
    }

    /// Checks the grid's values; `Err` names the field.
    pub fn validate(&self) -> Result<(), String> {
        let e = &self.engine;
        if e.dt.iter().any(|&d| !(d > 0.0 && d.is_finite())) {
            return Err("engine.dt: expected positive time steps".into());
        }
        // Each engine's own values are checked against its field table as they are read (`read_axes`).
        if let Some(e) = self.engines.iter().find(|e| !crate::engine::built().contains(e)) {
            return Err(format!("engines: {e} is not built in"));
        }
        if e.polygon_vertices.iter().any(|&v| v < 3) {
            return Err("engine.polygon_vertices: expected values >= 3".into());
        }
        if self.analytic.rk4_step.iter().any(|&h| !(h > 0.0 && h.is_finite())) {
            return Err("analytic.rk4_step: expected positive steps".into());
        }
        if self.repeats == 0 {
            return Err("repeats: expected at least 1".into());
        }
        // Counted before any point is made: a short grid file can multiply out to billions of points.
        let n = self.point_count();
        if n > MAX_GRID_POINTS as u128 {
            return Err(format!("the grid has {n} points; expected at most {MAX_GRID_POINTS}"));
        }
        if n == 0 {
            return Err(
                "the grid has no point: give at least one engine setting (every list non-empty) or the closed form"
                    .into(),
            );
        }
        Ok(())
    }

    /// Checks the grid against a scene of `duration` seconds: every point within the scene limits
    /// (`crate::scene::limits`), so that no grid point runs without bound.
    pub fn validate_for(&self, duration: f64) -> Result<(), String> {
        use crate::scene::limits;
        self.validate()?;
        let e = &self.engine;
        if let Some(dt) = e.dt.iter().find(|&&d| duration / d > limits::MAX_ENGINE_STEPS) {
            return Err(format!(
                "engine.dt: {dt} s gives {:e} steps; expected at most {:e}",
                duration / dt,
                limits::MAX_ENGINE_STEPS
            ));
        }
        if let Some(dt) = e.dt.iter().find(|&&d| duration / d < limits::MIN_ENGINE_STEPS) {
            return Err(format!(
                "engine.dt: {dt} s gives {} steps of the {duration} s scene; expected at least {}",
                duration / dt,
                limits::MIN_ENGINE_STEPS
            ));
        }
        // The solver's work of the costliest point: the finest step with the most sub-steps (each engine's
        // setting of role `Substeps`: rapier2d's solver iterations, Box2D's sub-steps).
        let finest = e.dt.iter().copied().fold(f64::INFINITY, f64::min);
        for id in &self.engines {
            let Some(axis) = e.of(*id).iter().find(|a| a.field.role == Some(Role::Substeps)) else { continue };
            if let Some(n) = axis.values.iter().filter_map(|v| v.number()).reduce(f64::max) {
                let work = duration / finest * n;
                if work > limits::MAX_SOLVER_WORK {
                    return Err(format!(
                        "{}: {n} at dt = {finest} s gives {work:e} solver iterations; expected at most {:e}",
                        axis.field.path,
                        limits::MAX_SOLVER_WORK
                    ));
                }
            }
        }
        if let Some(n) = e.polygon_vertices.iter().find(|&&n| n > limits::MAX_ARC_POINTS) {
            return Err(format!("engine.polygon_vertices: {n}; expected at most {}", limits::MAX_ARC_POINTS));
        }
        if let Some(h) = self.analytic.rk4_step.iter().find(|&&h| duration / h > limits::MAX_RK4_STEPS) {
            return Err(format!(
                "analytic.rk4_step: {h} s gives {:e} steps; expected at most {:e}",
                duration / h,
                limits::MAX_RK4_STEPS
            ));
        }
        if self.repeats > 1000 {
            return Err(format!("repeats: {}; expected at most 1000", self.repeats));
        }
        let work = self.work(duration);
        for (what, total, limit) in [
            ("engine steps", work.engine_steps, limits::MAX_SWEEP_STEPS),
            ("solver iterations (steps times sub-steps)", work.solver_iterations, limits::MAX_SWEEP_SOLVER_WORK),
            ("RK4 steps", work.rk4_steps, limits::MAX_SWEEP_RK4_STEPS),
        ] {
            if total > limit {
                return Err(format!(
                    "the grid's runs take {total:.3e} {what} in all over the {duration} s scene (each point run \
                     {} times: `repeats` timed, once compared); expected at most {limit:e}: fewer points, fewer \
                     repeats or coarser steps",
                    self.repeats + 1
                ));
            }
        }
        Ok(())
    }

    /// The work of the whole grid on a scene of `duration` seconds, counted before any point runs: each point is
    /// run `repeats` times for its timing and once more for its errors (a run shorter than the 5 ms a timing
    /// sample takes at least is repeated within that sample: bounded in time, not counted here).
    pub fn work(&self, duration: f64) -> GridWork {
        let runs = (self.repeats + 1) as f64;
        let e = &self.engine;
        let steps: f64 = e.dt.iter().map(|dt| duration / dt).sum::<f64>() * e.polygon_vertices.len() as f64;
        let mut work = GridWork::default();
        for engine in &self.engines {
            // Per engine: its own combinations, and their sub-steps per step summed.
            let (settings, substeps) = e.count(*engine);
            work.engine_steps += runs * steps * settings as f64;
            work.solver_iterations += runs * steps * substeps;
        }
        work.rk4_steps = runs * self.analytic.rk4_step.iter().map(|h| duration / h).sum::<f64>();
        work
    }

    /// How many points [`Grid::points`] makes, without making them (in `u128`: the axes' lengths multiply).
    pub fn point_count(&self) -> u128 {
        let e = &self.engine;
        let len = |n: usize| n as u128;
        let shared = len(e.polygon_vertices.len()) * len(e.dt.len());
        let own = |id: &EngineId| e.count(*id).0;
        len(usize::from(self.analytic.closed_form))
            + len(self.analytic.rk4_step.len())
            + self.engines.iter().map(|id| own(id) * shared).sum::<u128>()
    }

    /// Every point, numbered by position in this list: analytic points first, then per engine (in `engines`
    /// order) the product of its own axes, polygon_vertices and dt (dt fastest).
    pub fn points(&self) -> Vec<Point> {
        let mut p = Vec::new();
        if self.analytic.closed_form {
            p.push(Point::Analytic { flight: FlightMethod::ClosedForm, rk4_step: 0.0 });
        }
        p.extend(self.analytic.rk4_step.iter().map(|&h| Point::Analytic { flight: FlightMethod::Rk4, rk4_step: h }));
        let e = &self.engine;
        for &engine in &self.engines {
            for own in e.combinations(engine) {
                for &polygon_vertices in &e.polygon_vertices {
                    for &dt in &e.dt {
                        p.push(Point::Engine { dt, polygon_vertices, engine, own: own.clone() });
                    }
                }
            }
        }
        p
    }
}

/// A share of the grid: points whose index `k` has `k % count == index - 1` (`index` from 1 to `count`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    /// Which share, from 1 to `count`.
    pub index: usize,
    /// Number of shares.
    pub count: usize,
}

impl std::str::FromStr for Shard {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        let (i, n) = s.split_once('/').ok_or_else(|| format!("expected i/n (e.g. 2/8), found {s:?}"))?;
        let (index, count): (usize, usize) = (
            i.trim().parse().map_err(|_| format!("shard index {i:?}"))?,
            n.trim().parse().map_err(|_| format!("shard count {n:?}"))?,
        );
        if count == 0 || index == 0 || index > count {
            return Err(format!("expected 1 <= i <= n, found {index}/{count}"));
        }
        Ok(Shard { index, count })
    }
}

impl Shard {
    /// Whether grid point `k` belongs to this share.
    pub fn contains(&self, k: usize) -> bool {
        k % self.count == self.index - 1
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_work_of_a_grid_is_counted_before_it_runs() {
        // The built-in grid on a 1 s scene: 4 runs (3 timed, 1 compared) of dt 4, 2, 1, 0.5, 0.25 ms (7750 steps)
        // at 3 arc resolutions for each of 8 rapier2d and 8 Box2D settings.
        let w = Grid::default().work(1.0);
        println!("{w:?}");
        assert!((w.engine_steps - 4.0 * 7750.0 * 3.0 * 16.0).abs() < 1e-3);
        // Sub-steps: rapier2d 2 builds x (1 + 2 + 4 + 8), Box2D 2 stiffnesses x (1 + 2 + 4 + 8).
        assert!((w.solver_iterations - 4.0 * 7750.0 * 3.0 * 60.0).abs() < 1e-3);
        assert!((w.rk4_steps - 4.0 * 11_100.0).abs() < 1e-6);
        assert!(Grid::default().validate_for(60.0).is_ok(), "{:?}", Grid::default().work(60.0));
        // 70 s: every point within the scene's own step limit, the grid's 1.04e8 steps in all beyond it.
        let e = Grid::default().validate_for(70.0).unwrap_err();
        println!("{e}");
        assert!(e.contains("e8 engine steps in all") && e.contains("expected at most 1e8"), "{e}");
        let heavy = Grid { repeats: 1000, ..Grid::default() };
        assert!(heavy.validate_for(1.0).unwrap_err().contains("engine steps in all"));
    }

    #[test]
    fn a_grid_file_sweeps_any_engine_setting_checked_against_its_table() {
        let text = "engines = [\"rapier2d\"]\n[engine]\ndt = [0.001]\npolygon_vertices = [16]\n\
                    [engine.rapier2d]\nstatic_contact_natural_frequency = [30, 90.0]\nsolver_iterations = [2]\n\
                    precision = [\"f64\"]\n[analytic]\nclosed_form = false\nrk4_step = []\n";
        let g: Grid = toml::from_str(text).unwrap();
        let points = g.points();
        println!("{points:?}");
        assert_eq!(points.len(), 2);
        let Point::Engine { own, .. } = &points[1] else { panic!("an engine point") };
        // Field-table order, sub-steps last (fastest); an integer reads as a frequency.
        let keys: Vec<&str> = own.iter().map(|(k, _)| *k).collect();
        assert_eq!(keys, ["precision", "ccd", "static_contact_natural_frequency", "solver_iterations"]);
        assert_eq!(own[2].1, Value::Real(90.0));
        for (bad, says) in [
            ("[engine.rapier2d]\nsubsteps = [4]\n", "engine.rapier2d.substeps: not a setting of rapier2d"),
            ("[engine.box2d]\nsubsteps = [0]\n", "engine.box2d.substeps[0]: 0; expected a value in [1, 1000]"),
            ("[engine.box2d]\ncontact_hertz = [\"x\"]\n", "engine.box2d.contact_hertz[0]: expected a number"),
            ("[engine.box3d]\nsubsteps = [4]\n", "engine.box3d"),
        ] {
            let e = toml::from_str::<Grid>(bad).unwrap_err().to_string();
            println!("{bad:?}: {e}");
            assert!(e.contains(says), "{e}");
        }
    }
}
