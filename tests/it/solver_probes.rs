//! Scenes that probe the engine's solver the way Box2D's restitution tests do, each against the exact model:
//! the impact at every phase of a step, a flat two-point landing, a slipping disk, the paper's dome.
//! Every test prints the physical quantities before asserting them.

use std::path::{Path, PathBuf};

use impact_xcheck::compare::compare;
use impact_xcheck::engine::{self, EngineOptions};
use impact_xcheck::sides::reference;
use impact_xcheck::Scene;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn parse(text: &str) -> Scene {
    Scene::parse(text, Path::new("probe.toml")).unwrap()
}

fn samples() -> EngineOptions {
    EngineOptions { record_samples: true, ..EngineOptions::default() }
}

const DROP: &str = r#"
name = "drop"
duration = DURATION
[body]
mass = 1.0
inertia = 0.125
position = [0.0, HEIGHT]
velocity = [VX, 0.0]
shape = { kind = "circle", radius = 0.5 }
[[obstacles]]
name = "floor"
kind = "line"
point = [0.0, 0.0]
direction = [1.0, 0.0]
[contact]
law = "newton"
friction = "FRICTION"
restitution = E
mu = 0.3
"#;

fn drop(height: f64, vx: f64, e: f64, friction: &str, duration: f64) -> Scene {
    parse(
        &DROP
            .replace("HEIGHT", &format!("{height:.15}"))
            .replace("VX", &vx.to_string())
            .replace("E", &e.to_string())
            .replace("FRICTION", friction)
            .replace("DURATION", &duration.to_string()),
    )
}

#[test]
fn impact_at_every_phase_of_a_step() {
    // Sweep the exact impact time across one engine step (dt = 1 ms) by shifting the drop height by a
    // fraction of one step of travel at the impact speed (about 4.4 mm for a 1 m drop).
    let (e, dt, h0) = (0.5, 1e-3, 1.5f64);
    let v = (2.0 * 9.81 * (h0 - 0.5)).sqrt();
    let mut rows = Vec::new();
    for k in 0..20 {
        let phase = k as f64 / 20.0;
        let sc = drop(h0 + phase * v * dt, 0.0, e, "none", 0.6);
        let reference = reference(&sc, None);
        let eng = engine::simulate(impact_xcheck::model::EngineId::Rapier2d, &sc, &samples());
        let c = compare(&sc, &reference, &eng);
        let p = &c.pairs[0];
        // Where in its step the exact impact falls: 0 = at a step boundary.
        let in_step = (reference.impacts[0].t / dt).fract();
        rows.push((in_step, p.errors.time_error, p.errors.lambda_n_rel_error, p.errors.g_ne_error));
    }
    println!("phase in step | t_engine - t_exact [ms] | Lambda_N rel error | gNE error [m/s]");
    for r in &rows {
        println!("{:13.3} | {:+23.4} | {:+18.3e} | {:+.4e}", r.0, 1e3 * r.1, r.2, r.3);
    }
    let spread = |f: fn(&(f64, f64, f64, f64)) -> f64| {
        let v: Vec<f64> = rows.iter().map(f).collect();
        v.iter().cloned().fold(f64::NEG_INFINITY, f64::max) - v.iter().cloned().fold(f64::INFINITY, f64::min)
    };
    let (st, sl, sg) = (spread(|r| r.1), spread(|r| r.2), spread(|r| r.3));
    println!("spread over the phases: time {:.3} ms, Lambda_N {:.3e}, gNE {:.3e} m/s", 1e3 * st, sl, sg);
    // The engine's impact starts at the step that ends in contact: never later than the exact time, and no
    // more than one step earlier plus the lead its integrator has gained by then (g t dt_sub / 2 in height, at
    // speed v: ~0.2 ms here).
    for r in &rows {
        assert!(r.1 <= 1e-9 && r.1 >= -1.5 * dt, "time error {} outside [-1.5 dt, 0]", r.1);
    }
    // The outcome itself hardly depends on the phase (measured spreads: Lambda_N ~1e-3, gNE ~5e-3 m/s).
    assert!(sl < 5e-3 && sg < 0.02);
}

#[test]
fn flat_landing_of_a_box() {
    let sc = Scene::load(&root().join("reference/scenes/box-flat-landing.toml")).unwrap();
    let reference = reference(&sc, None);
    let first = &reference.impacts[0];
    let after = reference.trajectory.state_at(first.t + 1e-6);
    println!(
        "exact: {} contacts' impulse {:.6}, spin after {:.3e} rad/s, gNE/gNA = {:.6}",
        first.features().unwrap(),
        first.lambda_n,
        after.omega,
        -first.g_ne / first.g_na
    );
    assert!(after.omega.abs() < 1e-12, "the symmetric simultaneous impact gives no spin");
    assert!((first.g_ne + sc.contact.restitution * first.g_na).abs() < 1e-12, "vy+ = -e vy-");

    let eng = engine::simulate(impact_xcheck::model::EngineId::Rapier2d, &sc, &samples());
    let i = &eng.impacts[0];
    let w = eng.samples.iter().find(|s| s.t > i.t + 0.01).unwrap();
    println!(
        "engine: impulse {:.6} ({:+.1} %), gNE/gNA = {:.4} (exact {:.4}), spin 10 ms after {:.3e} rad/s",
        i.lambda_n,
        100.0 * (i.lambda_n / first.lambda_n - 1.0),
        -i.g_ne / i.g_na,
        sc.contact.restitution,
        w.state.omega
    );
    // FINDING (measured with rapier 0.36): with two equal contacts sharing the impact rapier returns less than
    // e of the approach speed (0.36 instead of 0.5) and the box leaves spinning (-0.57 rad/s) from the solver's
    // sequential sweep over the two contact points. The bounds guard those measured values.
    assert!(-i.g_ne / i.g_na < sc.contact.restitution);
    assert!(w.state.omega.abs() > 1e-3 && w.state.omega.abs() < 1.0);
}

#[test]
fn a_slipping_bounce_gets_friction_on_its_compression_impulse_only() {
    // FINDING: rapier applies restitution in an end-of-step velocity pass without friction. For a disk that
    // slips throughout (exact: Lambda_H = -mu Lambda_N), the engine gives Lambda_H = -mu Lambda_N / (1 + e).
    for e in [0.0, 0.25, 0.5, 1.0] {
        let sc = drop(0.6, 10.0, e, "coulomb", 0.3);
        let reference = reference(&sc, None);
        let eng = engine::simulate(impact_xcheck::model::EngineId::Rapier2d, &sc, &samples());
        let (r, i) = (&reference.impacts[0], &eng.impacts[0]);
        let ratio = i.lambda_h / (-sc.contact.mu * i.lambda_n);
        println!(
            "e = {e}: exact Lambda_H/(-mu Lambda_N) = {:.4}, engine {ratio:.4}, 1/(1+e) = {:.4}",
            r.lambda_h / (-sc.contact.mu * r.lambda_n),
            1.0 / (1.0 + e)
        );
        assert_eq!(r.regime, impact_xcheck::model::Regime::Slip);
        assert!((ratio - 1.0 / (1.0 + e)).abs() < 0.02);
    }
}

#[test]
fn free_flight_before_the_first_impact_is_symplectic_euler() {
    // Before any contact, the engine's error is its integrator's: semi-implicit Euler under constant gravity
    // trails the exact parabola by g t h / 2 in position, with h the substep: rapier's solver iterations are
    // substeps of dt / solver_iterations.
    let sc = Scene::load(&root().join("reference/scenes/paper-fitted-newton-frictionless.toml")).unwrap();
    let reference = reference(&sc, None);
    let eng = engine::simulate(impact_xcheck::model::EngineId::Rapier2d, &sc, &samples());
    let t1 = reference.impacts[0].t;
    let s = eng.samples.iter().filter(|s| s.t < t1 - 2e-3).last().unwrap();
    let exact = reference.trajectory.state_at(s.t);
    let dy = s.state.position.y - exact.position.y;
    let h = sc.engine.dt / sc.engine.own.rapier2d.solver_iterations as f64;
    let predicted = -9.81 * s.t * h / 2.0;
    println!("t = {:.3} s: engine y - exact y = {dy:.6e} m, g t h / 2 predicts {predicted:.6e} m", s.t);
    assert!((dy - predicted).abs() < 1e-9);
}
