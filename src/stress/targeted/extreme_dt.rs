//! Extreme engine time steps: 1e-5 s and 0.05 s beside the default 1 ms, on a bouncing disk and on the paper's
//! example (fitted reading, frictionless). Measurements only: the engine's impacts against the reference, its
//! impulse and timing errors, penetration and energy drift; the requirement is finite engine output.

use serde::Serialize;

use super::build;
use crate::engine::EngineOptions;
use crate::model::{EngineId, FrictionModel, ImpactLaw};
use crate::scene::file::ShapeFile;
use crate::scene::SceneFile;
use crate::sides;
use crate::stress::case::check_engine;
use crate::stress::invariants::energy_scale;
use crate::stress::scene_text;
use crate::stress::violation::Violation;

/// Engine steps (s).
pub const STEPS: [f64; 3] = [1e-5, 1e-3, 0.05];
const PAPER: &str = include_str!("../../../reference/scenes/paper-fitted-newton-frictionless.toml");

/// One scene at one step.
#[derive(Clone, Debug, Serialize)]
pub struct ExtremeDtRow {
    /// Unique label (also the scene's name).
    pub label: String,
    /// The engine run.
    pub engine: EngineId,
    /// Engine time step (s).
    pub dt: f64,
    /// Engine steps taken.
    pub steps: usize,
    /// Impacts of the Newton + Coulomb reference.
    pub reference_impacts: usize,
    /// Engine impacts.
    pub engine_impacts: usize,
    /// Engine impacts paired with reference impacts.
    pub paired: usize,
    /// Reference impacts the engine does not have.
    pub missing: usize,
    /// Engine impacts the reference does not have.
    pub extra: usize,
    /// Worst `|Lambda_N,engine / Lambda_N,ref - 1|` over the paired impacts.
    pub worst_lambda_n_rel: f64,
    /// Worst `|t_engine - t_ref|` over the paired impacts (s).
    pub worst_time_error: f64,
    /// Largest penetration of the exact shape at the engine's pose (m).
    pub max_penetration: f64,
    /// `(E_end - E_0) / E_scale` of the engine.
    pub engine_drift_rel: f64,
    /// The reference's `(E - E_0) / E_scale` at the engine's end time (or the reference's, if earlier).
    pub reference_drift_rel: f64,
    /// Wall time of the engine run (s).
    pub engine_seconds: f64,
    /// The scene file that reproduces the row.
    pub toml: String,
    /// Invariant findings and failed requirements.
    pub findings: Vec<Violation>,
}

impl_row!(ExtremeDtRow, |self| {
    format!(
        "{:<22} dt = {:.0e} s ({} steps, {:.2} s): impacts ref {} / engine {} (paired {}, missing {}, extra {}), \
             // Fixed digits, not `present::number`: a row of the stress report, one case per line, read down its columns.
             worst dLambda_N {:.3e}, worst dt {:.3e} s, penetration {:.3e} m, drift engine {:+.3e} / ref {:+.3e}",
        self.label,
        self.dt,
        self.steps,
        self.engine_seconds,
        self.reference_impacts,
        self.engine_impacts,
        self.paired,
        self.missing,
        self.extra,
        self.worst_lambda_n_rel,
        self.worst_time_error,
        self.max_penetration,
        self.engine_drift_rel,
        self.reference_drift_rel
    )
});

fn disk_file() -> SceneFile {
    let body = scene_text::body(1.0, 0.125, [0.0, 5.5], 0.0, [0.0, 0.0], 0.0, ShapeFile::Circle { radius: 0.5 });
    let mut file =
        scene_text::scene_file("disk", "disk dropped from 5 m, e = 0.8, two bounces", 2.8, [0.0, -9.81], body);
    file.obstacles.push(scene_text::line("floor", [0.0, 0.0], [1.0, 0.0]));
    file.contact = scene_text::contact(ImpactLaw::Newton, FrictionModel::None, 0.8, None);
    file
}

fn paper_file() -> SceneFile {
    toml::from_str(PAPER).expect("the reference paper scene parses")
}

/// One scene file at one engine step.
pub fn extreme_dt_case(engine: EngineId, base: &SceneFile, tag: &str, dt: f64) -> ExtremeDtRow {
    let mut file = base.clone();
    // A scene and file name: a power of ten as `{:.0e}` writes it (`1e-3`).
    file.name = format!("extreme-dt-{engine}-{tag}-{dt:.0e}");
    file.engine.dt = dt;
    // A generated scene's description: the number as the scene file has it (`{:e}`, Rust's shortest round-trip).
    let (toml, scene) = build(&file, &format!("{tag} with engine dt = {dt:e} s"));
    let reference = sides::reference(&scene, None);
    let side = sides::engine(&scene, engine, &reference, &EngineOptions::default());
    let (e, c) = (&side.run, &side.comparison);
    let engine_seconds = e.wall_seconds;
    let findings = check_engine(engine, e);
    let body = &scene.body;
    let energy = |s: &crate::model::BodyState| body.kinetic_energy(s) + body.potential_energy(s, &scene.gravity);
    let e0 = energy(&scene.initial);
    let scale = energy_scale(&scene);
    let t_end = e.final_state.t.min(reference.trajectory.end);
    ExtremeDtRow {
        label: file.name.clone(),
        engine,
        dt,
        steps: e.steps,
        reference_impacts: reference.impacts.len(),
        engine_impacts: e.impacts.len(),
        paired: c.pairs.len(),
        missing: c.missing.len(),
        extra: c.extra.len(),
        worst_lambda_n_rel: c.worst.lambda_n_rel_error,
        worst_time_error: c.worst.time_error,
        max_penetration: e.max_penetration,
        engine_drift_rel: (e.final_state.total_energy - e0) / scale,
        reference_drift_rel: (energy(&reference.trajectory.state_at(t_end)) - e0) / scale,
        engine_seconds,
        toml,
        findings,
    }
}

/// Both scenes at every step in each of `engines`, not yet run.
pub fn cases(engines: &[EngineId]) -> Vec<Box<dyn FnOnce() -> ExtremeDtRow + Send>> {
    let mut c: Vec<Box<dyn FnOnce() -> ExtremeDtRow + Send>> = Vec::new();
    for &engine in engines {
        for (tag, file) in [("disk", disk_file()), ("paper", paper_file())] {
            for dt in STEPS {
                let file = file.clone();
                c.push(Box::new(move || extreme_dt_case(engine, &file, tag, dt)));
            }
        }
    }
    c
}
