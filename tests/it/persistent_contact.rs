//! Persistent contact on the analytic side against closed forms: sliding to rest, an incline that holds or
//! not, a disk that starts rolling, bounces that settle, a box landing flat, and the damper wedged between
//! vibrating platforms. Every motion here with a closed form is held to 1e-9.

use crate::common::reference_scene;
use impact_xcheck::analytic::{simulate, AnalyticRun};
use impact_xcheck::trace::{ContactMode, Termination, TransitionKind};
use impact_xcheck::Scene;

fn transitions(run: &AnalyticRun, kind: TransitionKind) -> Vec<f64> {
    run.contact.transitions.iter().filter(|t| t.kind == kind).map(|t| t.t).collect()
}

fn report(name: &str, run: &AnalyticRun) {
    println!("{name}: {} impacts, {:?}", run.impacts.len(), run.termination);
    for t in &run.contact.transitions {
        println!("  {:>14} on {:<15} at t = {:.12} s", t.kind.name(), t.obstacle, t.t);
    }
    println!(
        "  contact phases {}, steps {}, max error ratio {:.3e}, max drift {:.3e} m, friction work {:?} J",
        run.stats.contact_phases,
        run.stats.contact_steps,
        run.stats.contact_max_error,
        run.stats.contact_max_drift,
        run.contact.friction_work
    );
}

fn assert_close(what: &str, got: f64, exact: f64, tol: f64) {
    println!("  {what}: {got:.12} vs closed form {exact:.12} (error {:.2e}, tolerance {tol:.0e})", got - exact);
    assert!((got - exact).abs() <= tol, "{what}: {got} vs {exact}");
}

#[test]
fn a_box_slides_to_rest_at_v0_over_mu_g() {
    let sc = reference_scene("box-slide-to-rest");
    let run = simulate(&sc);
    report(&sc.name, &run);
    let (v0, mu, g) = (sc.initial.velocity.x, sc.contact.mu, -sc.gravity.y);
    let t_stop = v0 / (mu * g);
    let stops = transitions(&run, TransitionKind::SlipToStick);
    assert_eq!(stops.len(), 1, "one stop");
    assert_close("stop time", stops[0], t_stop, 1e-9);
    assert_close(
        "stopping distance",
        run.final_state.position[0] - sc.initial.position.x,
        v0 * v0 / (2.0 * mu * g),
        1e-9,
    );
    assert_close("friction work", run.contact.total_friction_work(), -0.5 * sc.body.mass * v0 * v0, 1e-9);
    assert_close("time sliding", run.contact.time_sliding(0), t_stop, 1e-9);
    assert_close("final speed", run.final_state.velocity[0], 0.0, 1e-9);
    assert_close("final angle", run.final_state.angle, 0.0, 1e-12);
    // The two corners together carry the weight at every sample.
    let worst = run.contact.samples.iter().map(|s| (s.normal_force - sc.body.mass * g).abs()).fold(0.0, f64::max);
    assert_close("worst normal force error", worst, 0.0, 1e-9);
    assert!(matches!(run.termination, Termination::Duration { .. }));
}

fn incline_angle(sc: &Scene) -> f64 {
    let t = sc.obstacles[0].tangent;
    t.y.atan2(t.x)
}

#[test]
fn a_block_on_an_incline_sticks_when_tan_theta_is_below_mu() {
    let sc = reference_scene("incline-stick");
    let run = simulate(&sc);
    report(&sc.name, &run);
    let (th, m, g) = (incline_angle(&sc), sc.body.mass, -sc.gravity.y);
    assert!(th.tan() <= sc.contact.mu);
    assert_close("displacement", (run.final_state.position[0] - sc.initial.position.x).abs(), 0.0, 1e-12);
    assert_close("time sticking", run.contact.time_sticking(0), sc.duration, 1e-12);
    let last = run.contact.samples.last().unwrap();
    // Friction holds the block up the slope (+ along the line's direction).
    assert_close("friction force", last.tangential_force, m * g * th.sin(), 1e-9);
    assert_close("normal force", last.normal_force, m * g * th.cos(), 1e-9);
}

#[test]
fn a_block_on_a_steep_incline_slides_at_g_sin_minus_mu_cos() {
    let sc = reference_scene("incline-slide");
    let run = simulate(&sc);
    report(&sc.name, &run);
    let (th, mu, g, m) = (incline_angle(&sc), sc.contact.mu, -sc.gravity.y, sc.body.mass);
    assert!(th.tan() > mu);
    let a = g * (th.sin() - mu * th.cos());
    let d = 0.5 * a * sc.duration * sc.duration;
    let moved = nalgebra::Vector2::new(
        run.final_state.position[0] - sc.initial.position.x,
        run.final_state.position[1] - sc.initial.position.y,
    );
    assert_close("distance down the slope", -moved.dot(&sc.obstacles[0].tangent), d, 1e-9);
    assert_close(
        "speed",
        -nalgebra::Vector2::from(run.final_state.velocity).dot(&sc.obstacles[0].tangent),
        a * sc.duration,
        1e-9,
    );
    assert_close("friction work", run.contact.total_friction_work(), -mu * m * g * th.cos() * d, 1e-9);
    assert_close("time sliding", run.contact.time_sliding(0), sc.duration, 1e-12);
    assert!(run.contact.phases.iter().all(|p| p.mode == ContactMode::SlipNegative));
}

#[test]
fn a_spinning_disk_reaches_pure_rolling_at_the_closed_form_time() {
    let sc = reference_scene("disk-spin-to-roll");
    let run = simulate(&sc);
    report(&sc.name, &run);
    let (v0, w0, r) = (sc.initial.velocity.x, sc.initial.omega, 0.5);
    let (mu, g) = (sc.contact.mu, -sc.gravity.y);
    let kappa = sc.body.inertia / (sc.body.mass * r * r);
    let t_roll = (v0 + r * w0).abs() / (mu * g * (1.0 + 1.0 / kappa));
    let rolls = transitions(&run, TransitionKind::SlipToStick);
    assert_eq!(rolls.len(), 1);
    assert_close("rolling from", rolls[0], t_roll, 1e-9);
    let v = (v0 - kappa * r * w0) / (1.0 + kappa);
    assert_close("rolling speed", run.final_state.velocity[0], v, 1e-9);
    assert_close("rolling spin", run.final_state.angular_velocity, -v / r, 1e-9);
    let ke = |vx: f64, w: f64| 0.5 * sc.body.mass * vx * vx + 0.5 * sc.body.inertia * w * w;
    assert_close(
        "friction work = kinetic energy lost",
        run.contact.total_friction_work(),
        ke(v, -v / r) - ke(v0, w0),
        1e-9,
    );
}

#[test]
fn a_bouncing_disk_settles_at_its_accumulation_point_then_rolls() {
    let sc = reference_scene("disk-bounce-settle");
    let run = simulate(&sc);
    report(&sc.name, &run);
    let (e, mu, g, r) = (sc.contact.restitution, sc.contact.mu, -sc.gravity.y, 0.5);
    let h = sc.initial.position.y - r;
    let t1 = (2.0 * h / g).sqrt();
    let settle = &run.contact.settlings[0];
    assert_close("accumulation point", settle.t_accumulation, t1 * (1.0 + e) / (1.0 - e), 1e-9);
    // Friction in the bounces: every impact slips, taking mu (1 + e) v_k off the slip times (1 + 1/kappa); over all
    // bounces sum (1 + e) v_k = (1 + e) v1 / (1 - e). Persistent contact then stops the rest of the slip.
    let kappa = sc.body.inertia / (sc.body.mass * r * r);
    let v1 = g * t1;
    let slip_left = sc.initial.velocity.x - mu * (1.0 + 1.0 / kappa) * (1.0 + e) * v1 / (1.0 - e);
    let t_roll = t1 * (1.0 + e) / (1.0 - e) + slip_left / (mu * g * (1.0 + 1.0 / kappa));
    let rolls = transitions(&run, TransitionKind::SlipToStick);
    assert_eq!(rolls.len(), 1, "rolls once");
    // The bounces below zeno_speed (1e-7 m/s) are not resolved one by one: persistent contact starts at the last
    // resolved impact, a few 1e-8 s early, with a slip differing by O(mu zeno_speed): 1e-6 s bounds the effect.
    assert_close("rolling from", rolls[0], t_roll, 1e-6);
    let v_roll =
        sc.initial.velocity.x - mu * g * (t_roll - t1 * (1.0 + e) / (1.0 - e)) - mu * (1.0 + e) * v1 / (1.0 - e);
    assert_close("rolling speed", run.final_state.velocity[0], v_roll, 1e-6);
    assert_close("rests on the floor", run.final_state.position[1], r, 1e-9);
}

#[test]
fn a_box_landing_flat_does_not_spin_and_settles() {
    let sc = reference_scene("box-flat-landing");
    let run = simulate(&sc);
    report(&sc.name, &run);
    let first = &run.impacts[0];
    let e = sc.contact.restitution;
    println!("  first impact: {first:?}");
    let after = run.trajectory.state_at(first.t + 1e-6);
    assert_close("spin after the first landing", after.omega, 0.0, 1e-12);
    assert_close("vy+ / vy-", first.g_ne / first.g_na, -e, 1e-12);
    let t1 = (2.0 * 0.2 / 9.81f64).sqrt();
    assert_close("accumulation point", run.contact.settlings[0].t_accumulation, t1 * (1.0 + e) / (1.0 - e), 1e-9);
    assert_close("rests at y = h", run.final_state.position[1], 0.25, 1e-9);
    assert_close("final spin", run.final_state.angular_velocity, 0.0, 1e-12);
}

#[test]
fn the_wedged_damper_stays_put_without_vibration_and_dissipates_with_it() {
    let sc = reference_scene("damper-wedge-vibrating");
    let text = sc.source_text.replace("amplitude = 0.0005", "amplitude = 0.0");
    let still = Scene::parse(&text, std::path::Path::new("still.toml")).unwrap();
    let run = simulate(&still);
    report("damper, platforms still", &run);
    assert_close("displacement", run.final_state.position[1] - still.initial.position.y, 0.0, 1e-12);
    assert_close("time sticking left", run.contact.time_sticking(0), still.duration, 1e-12);
    let last_l = run.contact.samples.iter().rev().find(|s| s.obstacle_index == 0).unwrap();
    let last_r = run.contact.samples.iter().rev().find(|s| s.obstacle_index == 1).unwrap();
    assert_close("symmetric normal forces", last_l.normal_force - last_r.normal_force, 0.0, 1e-9);

    let run = simulate(&sc);
    report(&sc.name, &run);
    let period = 1.0 / sc.obstacles[1].motion.frequency;
    let per_cycle = run.contact.friction_work_per_cycle(sc.duration, period, 5);
    println!("  friction work per cycle over the last 5 cycles: {per_cycle:.6e} J");
    assert!(matches!(run.termination, Termination::Duration { .. }), "{:?}", run.termination);
    assert!(per_cycle < 0.0, "friction dissipates");
    assert!(run.stats.contact_max_error <= 1.0 && run.stats.contact_max_drift < 1e-9);
}

#[test]
fn a_rod_sliding_foot_first_with_high_friction_is_a_painleve_case() {
    // A rod at 30 deg resting on its lower end, sliding towards that end with mu = 3: A = 3.25, B = -1.299 (m = 1,
    // I = 1/12, L = 1), so A - s mu B = -0.647 < 0 with gravity pressing the end in. No contact state is
    // admissible (open needs gN'' >= 0; slip needs lambda_N < 0): the run must stop and say so.
    let text = r#"
name = "rod-painleve-slide"
duration = 0.5
[body]
mass = 1.0
inertia = 0.0833333333333333
position = [0.0, 0.25433012701892216]
angle = 0.5235987755982988
velocity = [-1.0, 0.0]
shape = { kind = "box", half_extents = [0.5, 0.005] }
[[obstacles]]
name = "floor"
kind = "line"
point = [0.0, 0.0]
direction = [1.0, 0.0]
[contact]
law = "newton"
friction = "coulomb"
restitution = 0.0
mu = 3.0
"#;
    let sc = Scene::parse(text, std::path::Path::new("rod.toml")).unwrap();
    let run = simulate(&sc);
    report(&sc.name, &run);
    let Termination::Painleve { t, detail } = &run.termination else {
        panic!("expected a Painleve stop, got {:?}", run.termination)
    };
    println!("  {detail}");
    assert!(*t < 1e-12 && detail.contains("inconsistency"));
    // With mu = 0.5 (A - s mu B > 0) the same rod slides and falls, no Painleve case.
    let sc = Scene::parse(&text.replace("mu = 3.0", "mu = 0.5"), std::path::Path::new("rod.toml")).unwrap();
    let run = simulate(&sc);
    report("rod, mu = 0.5", &run);
    assert!(!matches!(run.termination, Termination::Painleve { .. }), "{:?}", run.termination);
}

/// Friction work of the wedged damper (both platforms) in each whole cycle of the vibrating platform, and on
/// each platform over the run.
fn damper_cycle_work(run: &AnalyticRun, sc: &Scene) -> (Vec<f64>, Vec<f64>) {
    let period = 1.0 / sc.obstacles[1].motion.frequency;
    let cycles = (sc.duration / period + 1e-9).floor() as usize;
    let per_cycle = (1..=cycles).map(|k| run.contact.friction_work_per_cycle(k as f64 * period, period, 1)).collect();
    (per_cycle, run.contact.friction_work.clone())
}

/// The wedged damper's friction work in each of its 15 cycles (both platforms, J) and on each platform over the
/// run, as computed by the general (DMatrix + SVD) contact solver at commit d578ffa, before the fixed-size one.
const DAMPER_CYCLE_WORK_D578FFA: [f64; 15] = [
    -1.477809153994393e-1,
    -7.939406818724942e-2,
    -8.116294240817742e-2,
    -8.30479972368331e-2,
    -8.49094715661054e-2,
    -8.674641631674829e-2,
    -8.855787618599731e-2,
    -9.034374795007927e-2,
    -9.210301359942763e-2,
    -9.38350115449722e-2,
    -9.554027759656769e-2,
    -9.72175802312849e-2,
    -9.886649110644186e-2,
    -1.004880412395273e-1,
    -1.020808420361612e-1,
];
const DAMPER_PLATFORM_WORK_D578FFA: [f64; 2] = [-0.7927193055313088, -0.6293553870737036];

#[test]
fn the_wedged_damper_dissipates_what_the_general_solver_gave_in_every_cycle() {
    // A regression check of the contact solver's fast path: the same stick-slip history to 1e-6 J per cycle.
    let sc = reference_scene("damper-wedge-vibrating");
    let run = simulate(&sc);
    let (per_cycle, per_platform) = damper_cycle_work(&run, &sc);
    assert_eq!(per_cycle.len(), DAMPER_CYCLE_WORK_D578FFA.len());
    for (k, (w, w0)) in per_cycle.iter().zip(DAMPER_CYCLE_WORK_D578FFA).enumerate() {
        println!("  cycle {:>2}: {w:.15e} J, recorded {w0:.15e} J, difference {:.2e} J", k + 1, w - w0);
        assert!((w - w0).abs() <= 1e-6, "cycle {}: {w} J against {w0} J", k + 1);
    }
    for (i, (w, w0)) in per_platform.iter().zip(DAMPER_PLATFORM_WORK_D578FFA).enumerate() {
        println!("  platform {i}: {w:.15e} J, recorded {w0:.15e} J, difference {:.2e} J", w - w0);
        assert!((w - w0).abs() <= 1e-6, "platform {i}: {w} J against {w0} J");
    }
}

/// The laws table: a frictionless variant is frictionless in persistent contact too (the sliding box slides the
/// whole run and does no friction work), and every variant equals its own run made alone.
#[test]
fn every_law_variant_is_its_own_run_and_frictionless_means_frictionless_in_contact() {
    use impact_xcheck::model::{ContactLaw, FrictionModel};
    for name in ["box-slide-to-rest", "disk-bounce-settle"] {
        let sc = reference_scene(name);
        let options = impact_xcheck::RunOptions { all_laws: true, ..impact_xcheck::RunOptions::analytic_only() };
        let r = impact_xcheck::run_scene(&sc, &options);
        assert_eq!(r.laws.len(), 12);
        for run in &r.laws {
            let alone = impact_xcheck::analytic::simulate_with(&sc, &ContactLaw { ..run.law });
            let w = run.contact.total_friction_work();
            println!(
                "{name} {:?}/{:?}: friction work {w:.6} J, {} impacts",
                run.law.law,
                run.law.friction,
                run.impacts.len()
            );
            assert_eq!(run.impacts.len(), alone.impacts.len());
            assert_eq!(w.to_bits(), alone.contact.total_friction_work().to_bits(), "{:?}", run.law);
            if run.law.friction == FrictionModel::None {
                assert_eq!(w, 0.0, "frictionless in persistent contact");
            }
        }
    }
}

/// Regression (issue 24): `bouncing-disk` with a sideways gravity of 1e5 m/s^2 and friction took 111 s and
/// 5.6 GB, almost all in the laws table's adherence variants (900,000 integrator steps each). Every exact run
/// has a work budget: the adherence run ends where it spends it, as `budget-exhausted`, with what it resolved;
/// the scene's own (Coulomb) run stays within it and reaches the scene's end.
#[test]
fn a_run_that_spends_its_budget_ends_as_budget_exhausted() {
    use impact_xcheck::analytic::simulate_with;
    use impact_xcheck::model::{ContactLaw, FrictionModel};
    use impact_xcheck::scene::limits::MAX_CONTACT_EVALUATIONS;
    use impact_xcheck::trace::Budget;
    let text = std::fs::read_to_string(crate::common::root().join("reference/scenes/bouncing-disk.toml")).unwrap();
    let text = text
        .replace("gravity = [0.0, -9.81]", "gravity = [1e5, -9.81]")
        .replace("friction = \"none\"", "friction = \"coulomb\"")
        .replace("restitution = 0.8", "restitution = 0.5\nmu = 0.3");
    let scene = Scene::parse(&text, std::path::Path::new("sideways-gravity.toml")).unwrap();
    let own = simulate(&scene);
    let adherence = simulate_with(&scene, &ContactLaw { friction: FrictionModel::Adherence, ..scene.contact });
    for (what, run) in [("coulomb", &own), ("adherence", &adherence)] {
        println!(
            "{what}: {} ({} impacts, {} contact steps, {} evaluations)",
            run.termination,
            run.impacts.len(),
            run.stats.contact_steps,
            run.stats.contact_evaluations
        );
    }
    assert!(matches!(own.termination, Termination::Duration { .. }), "{:?}", own.termination);
    assert!(own.stats.contact_evaluations < MAX_CONTACT_EVALUATIONS);
    let Termination::BudgetExhausted { t, budget, limit } = adherence.termination else {
        panic!("expected budget-exhausted, found {:?}", adherence.termination)
    };
    assert_eq!((budget, limit), (Budget::ContactEvaluations, MAX_CONTACT_EVALUATIONS));
    assert!(t < scene.duration && t > 0.0, "{t}");
    // Checked before each step's attempt: the overshoot is at most one attempt's evaluations and an event's.
    let spent = adherence.stats.contact_evaluations;
    assert!((MAX_CONTACT_EVALUATIONS..MAX_CONTACT_EVALUATIONS + 100).contains(&spent), "{spent}");
    assert_eq!(adherence.final_state.t, t, "the run's state is where it stopped");
    assert!(!adherence.termination.is_physical_end() && own.termination.is_physical_end());
}
