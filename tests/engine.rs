use std::path::Path;

use impact_xcheck::analytic::flight::ballistic;
use impact_xcheck::engine::{simulate, EngineOptions};
use impact_xcheck::scene::Scene;

fn scene(text: &str) -> Scene {
    Scene::parse(text, Path::new("test.toml")).expect("valid test scene")
}

fn free_flight(precision: &str) -> String {
    format!(
        r#"
name = "free-flight"
duration = 1.0
gravity = [0.0, -9.81]
[body]
mass = 2.0
inertia = 0.25
position = [1.0, 100.0]
angle = 0.3
velocity = [3.0, 5.0]
angular_velocity = 2.0
shape = {{ kind = "circle", radius = 0.5 }}
[[obstacles]]
name = "floor"
kind = "line"
point = [0.0, 0.0]
direction = [1.0, 0.0]
[contact]
law = "newton"
friction = "none"
restitution = 0.5
[engine]
precision = "{precision}"
"#
    )
}

#[test]
fn explore_free_flight() {
    for p in ["f64", "f32"] {
        let sc = scene(&free_flight(p));
        let run = simulate(&sc, &EngineOptions { record_samples: true, ..Default::default() });
        let h = sc.engine.dt;
        for s in run.samples.iter().step_by(250).chain(run.samples.last()) {
            let b = ballistic(&sc.initial, &sc.gravity, s.t);
            println!(
                "{p} t={:.3} dx={:+.3e} dy={:+.3e} dvx={:+.3e} dvy={:+.3e} dphi={:+.3e} dw={:+.3e}  g t h/2 = {:+.3e}",
                s.t,
                s.position[0] - b.position.x,
                s.position[1] - b.position.y,
                s.velocity[0] - b.velocity.x,
                s.velocity[1] - b.velocity.y,
                s.angle - b.angle,
                s.angular_velocity - b.omega,
                sc.gravity.y * s.t * h / 2.0
            );
        }
        println!("{:?} {:?}", run.impacts.len(), run.warnings);
    }
}

fn disk(precision: &str, pos: [f64; 2], vel: [f64; 2], e: f64, friction: &str, duration: f64) -> String {
    format!(
        r#"
name = "disk"
duration = {duration}
gravity = [0.0, -9.81]
[body]
mass = 2.0
inertia = 0.25
position = [{}, {}]
velocity = [{}, {}]
shape = {{ kind = "circle", radius = 0.5 }}
[[obstacles]]
name = "floor"
kind = "line"
point = [0.0, 0.0]
direction = [1.0, 0.0]
[contact]
law = "newton"
{friction}
restitution = {e}
[engine]
precision = "{precision}"
"#,
        pos[0], pos[1], vel[0], vel[1]
    )
}

#[test]
fn explore_drop() {
    for p in ["f64", "f32"] {
        for (v, fr) in [([0.0, 0.0], "friction = \"none\""), ([10.0, -5.0], "friction = \"coulomb\"\nmu = 0.1"), ([3.0, -5.0], "friction = \"coulomb\"\nmu = 0.5")] {
            let sc = scene(&disk(p, [0.0, 1.5], v, 0.5, fr, 0.6));
            let run = simulate(&sc, &EngineOptions::default());
            println!("{p} impacts {} maxpen {:.3e} warnings {:?}", run.impacts.len(), run.max_penetration, run.warnings);
            for (i, d) in run.impacts.iter().zip(&run.impact_details) {
                println!("  t {:.4} pt {:?} gna {:.5} gha {:.5} gne {:.5} ghe {:.5} ratio {:.5} ln {:.5} m(1+e)|gna| {:.5} lh {:.5} mu ln {:.5} dE {:.4} dT {:.4} {} {:?} {:?}",
                    i.t, i.point, i.g_na, i.g_ha, i.g_ne, i.g_he, -i.g_ne / i.g_na, i.lambda_n, 2.0 * 1.5 * i.g_na.abs(), i.lambda_h, 0.0, i.delta_energy, i.delta_energy_velocities, i.regime, i.warnings, d);
            }
        }
    }
}

#[test]
fn explore_paper() {
    for f in ["paper-newton-frictionless", "paper-newton-sliding", "paper-poisson-adherence", "bouncing-disk", "rod-painleve-jam", "falling-rod-friction"] {
        let path = format!("reference/scenes/{f}.toml");
        let base = std::fs::read_to_string(&path).unwrap();
        let an = impact_xcheck::analytic::simulate(&scene(&base));
        println!("== {f}: analytic {} impacts, {}", an.impacts.len(), an.termination.describe());
        for i in an.impacts.iter().take(4) {
            println!("  A t {:.5} {} gna {:.5} gha {:.5} gne {:.5} ghe {:.5} ln {:.5} lh {:.5} {}", i.t, i.obstacle, i.g_na, i.g_ha, i.g_ne, i.g_he, i.lambda_n, i.lambda_h, i.regime);
        }
        for p in ["f64", "f32"] {
            let text = if base.contains("[engine]") { base.replace("[engine]", &format!("[engine]\nprecision = \"{p}\"")) } else { format!("{base}\n[engine]\nprecision = \"{p}\"\n") };
            let sc = scene(&text);
            let t0 = std::time::Instant::now();
            let run = simulate(&sc, &EngineOptions::default());
            println!(" {p}: {} impacts, maxpen {:.3e}, {:?}, shape {:?} ({:?})", run.impacts.len(), run.max_penetration, run.warnings, run.shape, t0.elapsed());
            for (i, d) in run.impacts.iter().zip(&run.impact_details).take(4) {
                println!("  E t {:.5} {} gna {:.5} gha {:.5} gne {:.5} ghe {:.5} ln {:.5} lh {:.5} {} {:?} gap0 {:.2e} pen {:.2e} n {}", i.t, i.obstacle, i.g_na, i.g_ha, i.g_ne, i.g_he, i.lambda_n, i.lambda_h, i.regime, i.warnings, d.gap_start, d.penetration, d.steps);
            }
        }
    }
}

#[test]
fn explore_robust() {
    for p in ["f64", "f32"] {
        for (m, i, vy, w, ccd) in [(1e-9, 1e-10, -5.0, 0.0, false), (1e9, 1e8, -5.0, 0.0, false), (2.0, 0.25, -1e4, 0.0, false), (2.0, 0.25, -1e4, 0.0, true), (2.0, 0.25, -3.0, 5000.0, false), (1e-30, 1e-30, -5.0, 1.0, false)] {
            let text = format!(
                r#"
name = "robust"
duration = 0.5
[body]
mass = {m:e}
inertia = {i:e}
position = [0.0, 2.0]
velocity = [1.0, {vy}]
angular_velocity = {w}
shape = {{ kind = "parabola", p1 = 2.0, p2 = 0.5, half_width = 1.0 }}
[[obstacles]]
name = "floor"
kind = "line"
point = [0.0, 0.0]
direction = [1.0, 0.0]
[contact]
law = "newton"
friction = "coulomb"
mu = 0.3
restitution = 0.5
[engine]
precision = "{p}"
ccd = {ccd}
"#
            );
            let sc = scene(&text);
            let run = simulate(&sc, &EngineOptions::default());
            println!("{p} m {m:e} vy {vy} w {w} ccd {ccd}: {} impacts, maxpen {:.3e}, final {:?} warn {:?}", run.impacts.len(), run.max_penetration, run.final_state.position, run.warnings);
        }
    }
}
