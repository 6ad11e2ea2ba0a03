//! Integration tests of the Box2D v3 side (`engine::box2d`): physical quantities measured against exact
//! values and printed before they are asserted (Box2D v3's own test style). Each tolerance says where it comes
//! from; each deviation from exact mechanics names the Box2D source it comes from (boxdd-sys 0.6's vendored
//! Box2D 3.2, commit 56edae79).

use std::path::Path;

use impact_xcheck::analytic;
use impact_xcheck::engine::{simulate, EngineOptions, EngineRun};
use impact_xcheck::model::{EngineId, Regime};
use impact_xcheck::scene::Scene;

use crate::common::reference_scene;

fn scene(text: &str) -> Scene {
    Scene::parse(text, Path::new("test.toml")).expect("valid test scene")
}

fn sampled(sc: &Scene) -> EngineRun {
    simulate(EngineId::Box2d, sc, &EngineOptions { record_samples: true, ..Default::default() })
}

/// A disk of mass 2 kg, inertia 0.25 kg m^2, radius 0.5 m over the floor `y = 0`, with contact law `contact`.
fn disk_scene(position: [f64; 2], velocity: [f64; 2], contact: &str, duration: f64) -> Scene {
    scene(&format!(
        "name = \"test\"\nduration = {duration}\n[body]\nmass = 2.0\ninertia = 0.25\nposition = [{}, {}]\n\
         velocity = [{}, {}]\nshape = {{ kind = \"circle\", radius = 0.5 }}\n[[obstacles]]\nname = \"floor\"\n\
         kind = \"line\"\npoint = [0.0, 0.0]\ndirection = [1.0, 0.0]\n[contact]\n{contact}\n",
        position[0], position[1], velocity[0], velocity[1]
    ))
}

/// The body's velocity and angular velocity after the step that ends the impact window of impact `k`.
fn after_window(r: &EngineRun, dt: f64, k: usize) -> ([f64; 2], f64, f64) {
    let i = &r.impacts[k];
    let last = (i.t / dt).round() as usize + r.impact_details[k].steps - 1;
    let s = &r.samples[last];
    ([s.state.velocity.x, s.state.velocity.y], s.state.omega, s.t)
}

/// An oblique impact of a disk that slips through the whole impact (Poisson's law, Coulomb friction, `e = 0.5`,
/// `mu = 0.1`, approach 5 m/s down and 10 m/s along the floor).
///
/// - Restitution: the disk's normal motion is decoupled from its rotation, so `g_ne = -e g_na` exactly. Box2D
///   applies restitution against the approach velocity at the start of the step (`relativeVelocity`, saved in
///   `b2PrepareContactsTask`), while the exact approach is at the touch inside the step: the two differ by at
///   most one step of gravity, `|g| dt`, so `|g_ne / -g_na - e| <= |g| dt / |g_na|` (2e-3 here).
/// - Friction: the exact sliding impact has `lambda_h = -mu lambda_n` with the whole normal impulse
///   `(1 + e) m |g_na|`. Box2D's friction rows run in the relax iterations only (`useBias == false` in
///   `b2SolveContactsTask`) and the restitution pass that follows solves the normal rows only
///   (`b2ApplyRestitutionTask`, contact_solver.c): friction acts on the compression impulse `m |g_na|` and
///   misses the restitution impulse, so `|lambda_h| = mu m |g_na|` = `mu lambda_n / (1 + e)` (1/1.5 of the
///   exact), to the same one step of gravity (`mu m |g| dt`, and `f32` round-off of the momentum read-out).
#[test]
fn oblique_disk_bounce_keeps_e_and_applies_friction_to_compression_only() {
    let sc = reference_scene("disk-oblique-slip");
    let (m, e, mu, dt, g) = (sc.body.mass, sc.contact.restitution, sc.contact.mu, sc.engine.dt, 9.81);
    let r = sampled(&sc);
    let exact = &analytic::simulate(&sc).impacts[0];
    let i = &r.impacts[0];
    let ratio = i.g_ne / -i.g_na;
    let friction = i.lambda_h.abs() / (mu * m * i.g_na.abs());
    println!(
        "Box2D: t {:.4} s, g_na {:.5}, g_ha {:.5}, g_ne {:.5}, g_he {:.5} m/s, lambda_n {:.5}, lambda_h {:.5} N s, \
         g_ne / -g_na {ratio:.6} (e {e}), |lambda_h| / (mu m |g_na|) {friction:.5}, regime {}\n\
         exact: t {:.4} s, g_na {:.5}, g_ha {:.5}, g_ne {:.5}, g_he {:.5} m/s, lambda_n {:.5}, lambda_h {:.5} N s, \
         |lambda_h| / (mu lambda_n) {:.5}",
        i.t,
        i.g_na,
        i.g_ha,
        i.g_ne,
        i.g_he,
        i.lambda_n,
        i.lambda_h,
        i.regime,
        exact.t,
        exact.g_na,
        exact.g_ha,
        exact.g_ne,
        exact.g_he,
        exact.lambda_n,
        exact.lambda_h,
        exact.lambda_h.abs() / (mu * exact.lambda_n)
    );
    assert_eq!(r.impacts.len(), 1);
    assert!(r.notes.is_empty(), "{:?}", r.notes);
    assert!((i.t - exact.t).abs() <= dt);
    assert!((ratio - e).abs() <= g * dt / i.g_na.abs());
    // Friction opposes the sliding (+x): along the floor's tangent it is negative, as in the exact impact.
    assert!(i.lambda_h < 0.0 && exact.lambda_h < 0.0);
    assert!((friction - 1.0).abs() <= g * dt / i.g_na.abs() + 1e-4);
    assert!((i.lambda_h / exact.lambda_h - 1.0 / (1.0 + e)).abs() < 0.01);
}

/// A disk dropped 8.2 mm onto the floor hits it at 0.40 m/s, below Box2D's default restitution threshold of
/// 1 m/s (`b2DefaultWorldDef`, types.c), under which `b2ApplyRestitutionTask` applies no restitution at all.
/// The adapter sets the threshold to 0, so the disk bounces with the scene's `e`, to the one step of gravity
/// of the first test (`|g| dt / |g_na|` = 2.5e-2 here). (`engine::box2d::world`'s unit test shows the
/// default threshold giving no bounce.)
#[test]
fn slow_bounce_below_the_default_threshold_has_the_scenes_restitution() {
    let contact = "law = \"newton\"\nfriction = \"none\"\nrestitution = 0.5";
    let h = 0.4f64.powi(2) / (2.0 * 9.81);
    let sc = disk_scene([0.0, 0.5 + h], [0.0, 0.0], contact, 0.1);
    let r = sampled(&sc);
    let (e, dt, g) = (sc.contact.restitution, sc.engine.dt, 9.81);
    let i = &r.impacts[0];
    let ratio = i.g_ne / -i.g_na;
    println!(
        "drop {:.2} mm: t {:.4} s (free fall {:.4} s), g_na {:.5} m/s, g_ne {:.5} m/s, g_ne / -g_na {ratio:.5} \
         (e {e}, tolerance {:.2e}), {} impact(s)",
        h * 1e3,
        i.t,
        (2.0 * h / g).sqrt(),
        i.g_na,
        i.g_ne,
        g * dt / i.g_na.abs(),
        r.impacts.len()
    );
    assert!(i.g_na.abs() < 0.5, "the impact must be slower than 1 m/s");
    assert!((ratio - e).abs() <= g * dt / i.g_na.abs());
    assert!(i.regime == Regime::Frictionless && i.lambda_h == 0.0);
}

/// A box landing flat on its two corners at once (`reference/scenes/box-flat-landing.toml`, `e = 0.5`,
/// `mu = 0.5`): exactly, it bounces straight up with `vy+ = -e vy-` and no spin.
///
/// Box2D's restitution pass visits a manifold's points one after the other, once (`b2ApplyRestitutionTask`;
/// the overflow version says "it is possible to get more accurate restitution by iterating, this only makes a
/// difference if there are two contact points", contact_solver.c). For two points at `x = -a, +a` that must
/// both reach `u = -e v_rel`, with `k = 1/m + a^2/I` and `c = 1/m - a^2/I`: the first point's impulse is
/// `P1 = u / k`, which moves the second by `c P1`, whose impulse is `P2 = u (k - c) / k^2`, leaving
/// `v = (P1 + P2) / m` and `|omega| = |P1 - P2| a / I`: 0.699 m/s and 0.573 rad/s here instead of 0.986 m/s
/// and 0. The compression before it is solved the same way (point after point, one iteration per sub-step)
/// and adds to the spin; with friction the relax iterations also push the turning box sideways. The test
/// measures both landings and bounds them by the one-pass model; the exact answer is printed beside them.
#[test]
fn box_flat_landing_spins_from_the_one_pass_restitution() {
    for friction in ["friction = \"none\"", "friction = \"coulomb\"\nmu = 0.5"] {
        let text = std::fs::read_to_string("reference/scenes/box-flat-landing.toml").expect("box scene");
        let text = text.replace("friction = \"coulomb\"\nrestitution = 0.5\nmu = 0.5", "");
        let sc = scene(&format!("{text}restitution = 0.5\n{friction}\n"));
        let (m, inertia, e, dt, a) = (sc.body.mass, sc.body.inertia, sc.contact.restitution, sc.engine.dt, 0.5);
        let r = sampled(&sc);
        let exact = &analytic::simulate(&sc).impacts[0];
        let i = &r.impacts[0];
        let (v, omega, _) = after_window(&r, dt, 0);
        // The one-pass model, against the approach speed Box2D saw at the start of the step.
        let u = -e * i.g_na;
        let (k, c) = (1.0 / m + a * a / inertia, 1.0 / m - a * a / inertia);
        let (p1, p2) = (u / k, u * (k - c) / (k * k));
        let (v_model, omega_model) = ((p1 + p2) / m, (p1 - p2).abs() * a / inertia);
        println!(
            "{friction:?}: Box2D after the landing: vy {:.5} m/s, vx {:.5} m/s, omega {:.5} rad/s; one-pass \
             model: vy {v_model:.5} m/s, |omega| {omega_model:.5} rad/s; exact: vy {:.5} m/s, omega 0 \
             (g_na {:.5} / {:.5} m/s, lambda_n {:.5} / {:.5} N s, lambda_h {:.5} / {:.5} N s)",
            v[1], v[0], omega, exact.g_ne, i.g_na, exact.g_na, i.lambda_n, exact.lambda_n, i.lambda_h, exact.lambda_h
        );
        // The restitution pass alone gives the model's spin; the compression before it, solved point after
        // point once per sub-step (`b2SolveContactsTask`, one iteration and one relax iteration per sub-step,
        // solver.c `ITERATIONS` / `RELAX_ITERATIONS`), leaves the box turning already and adds up to 20 %.
        assert!(omega.abs() > omega_model && omega.abs() < 1.25 * omega_model);
        assert!(v[1] < v_model && v[1] > 0.9 * v_model);
        if friction.contains("none") {
            assert!(v[0].abs() < 1e-6);
        } else {
            // Friction on the turning box: a sideways velocity the exact impact does not have.
            assert!(v[0].abs() > 0.05 && i.lambda_h.abs() <= 0.5 * i.lambda_n);
        }
        assert!((exact.g_ne - e * exact.g_na.abs()).abs() < 1e-12);
    }
}

/// The paper's scene (`reference/scenes/paper-newton-frictionless.toml`: the parabolic dome between two
/// inclined platforms, Newton's law, `e = 1`, no friction) in Box2D against the exact side: impact times and
/// the body's velocity after each impact, compared at the end of the engine's impact window with the exact
/// motion at that same instant (so that the flight between the exact impact and the window's end is not
/// counted as an error).
///
/// What the errors are and where they come from (all printed):
/// - the 64-point dome is a fan of 63 triangles and one 4-gon (every vertex kept, see `engine::box2d::shape`);
///   its area error is `-1/(n-1)^2` = -2.5e-4 as the inscribed polygon's in rapier;
/// - impact times: Box2D's speculative contact acts in the step in which the gap would close (`s > 0`:
///   `bias = s / h`, `b2SolveContactsTask`), so an engine impact starts at the step containing the exact one,
///   up to a step early (1 ms): the first impact is within one step;
/// - the first impact's manifold holds the touching vertex and its neighbour 3 cm away, 0.5 mm higher, within
///   Box2D's speculative distance (`B2_SPECULATIVE_DISTANCE`, 2 cm, constants.h): both get a normal impulse
///   and both get restitution in one pass (`b2ApplyRestitutionTask`), which leaves the contact with an
///   effective `e` of about 0.966 instead of 1 (the box test's one-pass artefact on two nearby points);
/// - everything after an impact inherits its error, and the trajectory diverges (a chaotic billiard): the
///   second and third impacts are compared with looser, printed bounds.
#[test]
fn paper_dome_scene_against_the_exact_side() {
    let sc = reference_scene("paper-newton-frictionless");
    let dt = sc.engine.dt;
    let r = sampled(&sc);
    let exact = analytic::simulate(&sc);
    println!(
        "shape: {} vertices, area error {:.3e}, polar-moment error {:.3e}; notes {:?}; max penetration {:.2e} m",
        r.shape.vertices, r.shape.area_error, r.shape.inertia_error, r.notes, r.max_penetration
    );
    assert_eq!(r.shape.vertices, 64);
    assert!((r.shape.area_error + 1.0 / 63f64.powi(2)).abs() < 1e-5, "f32 vertices");
    assert!(r.notes.is_empty());
    assert_eq!(r.impacts.len(), exact.impacts.len());
    let mut errors = Vec::new();
    for (k, (i, x)) in r.impacts.iter().zip(&exact.impacts).enumerate() {
        let (v, omega, t_end) = after_window(&r, dt, k);
        let s = exact.trajectory.state_at(t_end);
        let dv = (v[0] - s.velocity.x).hypot(v[1] - s.velocity.y);
        let e_eff = i.g_ne / -i.g_na;
        println!(
            "impact {k} on {}: t {:.4} s / exact {:.4} s ({:+.2} ms); after the window (t {t_end:.3} s): v \
             ({:.4}, {:.4}) / ({:.4}, {:.4}) m/s, |dv| {dv:.4} m/s ({:.2} %), omega {:.4} / {:.4} rad/s; g_na \
             {:.4} / {:.4}, g_ne {:.4} / {:.4} m/s (e_eff {e_eff:.5}); lambda_n {:.3} / {:.3} N s, lambda_h \
             {:.1e}, {} step(s)",
            i.obstacle,
            i.t,
            x.t,
            (i.t - x.t) * 1e3,
            v[0],
            v[1],
            s.velocity.x,
            s.velocity.y,
            100.0 * dv / s.velocity.norm(),
            omega,
            s.omega,
            i.g_na,
            x.g_na,
            i.g_ne,
            x.g_ne,
            i.lambda_n,
            x.lambda_n,
            i.lambda_h,
            r.impact_details[k].steps
        );
        assert_eq!(i.obstacle_index, x.obstacle_index);
        // Frictionless: Box2D applies no tangential impulse; what is left is the f32 segment normal's tilt
        // against the line's (~1e-8 rad).
        assert!(i.lambda_h.abs() < 1e-6 * i.lambda_n);
        errors.push(((i.t - x.t).abs(), dv / s.velocity.norm(), (omega - s.omega).abs(), e_eff));
    }
    // First impact: the step containing it (speculative contact), the velocity within the e_eff deficit
    // (3.4 % of the normal velocity, which is a part of |v|), the spin from the same impulse.
    let (dt0, dv0, dw0, e0) = errors[0];
    assert!(dt0 <= dt);
    assert!((e0 - 0.966).abs() < 0.01, "e_eff {e0}");
    assert!(dv0 < 0.03 && dw0 < 0.5);
    // Second and third: inherited errors; times within 20 ms, velocities within 10 %.
    for &(dtk, dvk, _, ek) in &errors[1..] {
        assert!(dtk < 0.02 && dvk < 0.1 && (ek - 1.0).abs() < 0.01);
    }
}

/// The test-only restitution override reaches Box2D: the dropped disk bounces with the overridden `e`.
#[test]
fn wrong_restitution_changes_the_result() {
    let contact = "law = \"newton\"\nfriction = \"none\"\nrestitution = 0.5";
    let sc = disk_scene([0.0, 1.5], [0.0, 0.0], contact, 0.6);
    let right = sampled(&sc);
    let wrong =
        simulate(EngineId::Box2d, &sc, &EngineOptions { override_restitution: Some(0.9), ..Default::default() });
    let (a, b) = (&right.impacts[0], &wrong.impacts[0]);
    println!(
        "scene e 0.5: g_ne / -g_na {:.5}; Box2D given 0.9: {:.5}; final heights {:.4} / {:.4} m",
        a.g_ne / -a.g_na,
        b.g_ne / -b.g_na,
        right.final_state.position[1],
        wrong.final_state.position[1]
    );
    let tol = 9.81 * sc.engine.dt / a.g_na.abs();
    assert!((a.g_ne / -a.g_na - 0.5).abs() <= tol);
    assert!((b.g_ne / -b.g_na - 0.9).abs() <= tol);
    assert!(wrong.final_state.position[1] > right.final_state.position[1] + 0.1);
}

/// Two runs of the same scene give bitwise the same result (one worker, no threads: Box2D is deterministic).
#[test]
fn runs_are_bitwise_repeatable() {
    let sc = reference_scene("paper-newton-frictionless");
    let (a, b) = (sampled(&sc), sampled(&sc));
    println!("final states {:?} / {:?}", a.final_state.position, b.final_state.position);
    assert_eq!(a.impacts, b.impacts);
    assert_eq!(a.samples, b.samples);
}

/// The read-out's tangential impulse comes from the body's momentum (Box2D keeps only the last sub-step's
/// friction impulse): on a sliding box the friction force is `mu` times the normal force to `f32` round-off
/// (1.4e-4 measured),
/// step after step, the normal force is `m g`, and the friction work over the slide is the kinetic energy
/// lost, `m v0^2 / 2` (to 2 %: the box's last, sticking steps and the trapezoid rule).
#[test]
fn sliding_box_friction_force_and_work() {
    let sc = reference_scene("box-slide-to-rest");
    let r = sampled(&sc);
    let (m, mu, g) = (sc.body.mass, sc.contact.mu, 9.81);
    let v0 = sc.initial.velocity.norm();
    let samples: Vec<_> = r.contact.samples.iter().filter(|s| s.slip_velocity.abs() > 0.05).collect();
    // Coulomb against the step's own normal force (the first step's is short of m g: the box starts exactly
    // in touch and the soft contact takes it up), and the normal force against m g after that.
    let worst =
        samples.iter().map(|s| (s.tangential_force.abs() / (mu * s.normal_force) - 1.0).abs()).fold(0.0, f64::max);
    let weight = samples[1..].iter().map(|s| (s.normal_force / (m * g) - 1.0).abs()).fold(0.0, f64::max);
    let work = r.contact.friction_work[0];
    println!(
        "{} sliding samples: worst |lambda_H / (mu lambda_N) - 1| {worst:.2e}, |lambda_N / (m g) - 1| {weight:.2e} \
         after the first step; friction work {work:.5} J vs -m v0^2 / 2 \
         = {:.5} J; phases {:?}; notes {:?}",
        samples.len(),
        -0.5 * m * v0 * v0,
        r.contact.phases.iter().map(|p| (p.mode, p.start, p.end)).collect::<Vec<_>>(),
        r.notes
    );
    assert!(samples.len() > 10);
    // The tangential impulse is m (v1 - v0): f32 velocities near 2 m/s carry 2.4e-7 m/s of round-off per
    // operation, some ten operations per step, against mu g dt = 2.9e-3 m/s of friction per step: ~1e-3.
    assert!(worst < 1e-3 && weight < 1e-3);
    assert!((work + 0.5 * m * v0 * v0).abs() < 0.02 * 0.5 * m * v0 * v0);
}

/// The verdict line of `engine` under scene `name` in `xcheck check`'s output (the scene line, then one line per
/// engine, indented).
fn verdict<'a>(stdout: &'a str, name: &str, engine: &str) -> &'a str {
    let mut lines = stdout.lines().skip_while(|l| !l.starts_with(&format!("{name} ")));
    lines.next().unwrap_or_else(|| panic!("no scene line for {name}"));
    lines
        .take_while(|l| l.starts_with(' '))
        .find(|l| l.trim_start().starts_with(engine))
        .unwrap_or_else(|| panic!("no {engine} line under {name}"))
}

/// Regression (issue 29): the two scenes whose Box2D assertions ended the whole process with SIGILL (exit 132, no
/// output for any scene) run in one `xcheck check` process with bouncing-disk: Box2D is `engine failed` on both,
/// with the reason, while rapier and bouncing-disk are judged; the exit is 1 for the failures, not a signal.
#[test]
fn crash_scenes_fail_box2d_alone_and_the_process_goes_on() {
    use std::os::unix::process::ExitStatusExt;
    let (slide, vibrating) = ("box2d-incline-slide-50s-segment-beyond-f32", "box2d-box-at-line-vibrating-10khz");
    let out = crate::common::xcheck(&[
        "check",
        &format!("tests/regressions/{slide}.toml"),
        &format!("tests/regressions/{vibrating}.toml"),
        "reference/scenes/bouncing-disk.toml",
    ]);
    assert_eq!(out.status.signal(), None, "no signal");
    assert_eq!(out.status.code(), Some(1), "exit 1: the engine failures are to act on");
    let stdout = String::from_utf8_lossy(&out.stdout);
    for (scene, reach) in [(slide, "12263 m along line 'incline'"), (vibrating, "1.26e5 m along line 'tilted'")] {
        let b = verdict(&stdout, scene, "box2d");
        assert!(b.contains("engine failed") && b.contains("not run: the body can get"), "{b}");
        assert!(b.contains(reach) && b.contains("the engine holds a line as a segment"), "{b}");
        let r = verdict(&stdout, scene, "rapier2d");
        assert!(!r.contains("engine failed") && r.contains("impact"), "rapier is judged: {r}");
    }
    for engine in ["rapier2d", "box2d"] {
        let b = verdict(&stdout, "bouncing-disk", engine);
        assert!(b.contains("known deviation"), "bouncing-disk judged as before: {b}");
    }
    assert!(stdout.contains("2 engine failed"), "the two Box2D runs, and nothing else, failed");
}

/// Regression (issue 29): a disk at rest 1e6 m above its floor never moved in Box2D (f32 positions 0.0625 m apart
/// there, gravity's first step 1e-5 m) and read as "time sticking"; it is `engine failed` with the reason. Far
/// along the floor instead (x = 1e6 m) a disk at rest is stepped right (nothing moves along x, and adding zero is
/// exact), while one rolling at 3 m/s (3 mm a step, lost) is refused.
#[test]
fn far_disks_are_refused_for_box2d_where_f32_cannot_step_them() {
    let dir = tempfile::tempdir().unwrap();
    let disk = |name: &str, position: [f64; 2], velocity: [f64; 2]| {
        let path = dir.path().join(format!("{name}.toml"));
        let text = format!(
            "name = \"{name}\"\nduration = 1.0\n[body]\nmass = 2.0\ninertia = 0.25\nposition = [{:?}, {:?}]\n\
             velocity = [{:?}, {:?}]\nshape = {{ kind = \"circle\", radius = 0.5 }}\n[[obstacles]]\nname = \"floor\"\n\
             kind = \"line\"\npoint = [0.0, 0.0]\ndirection = [1.0, 0.0]\n[contact]\nlaw = \"newton\"\n\
             friction = \"coulomb\"\nmu = 0.3\nrestitution = 0.5\n",
            position[0], position[1], velocity[0], velocity[1]
        );
        std::fs::write(&path, text).unwrap();
        path.to_str().unwrap().to_string()
    };
    let high = disk("disk-high", [0.0, 1e6], [0.0, 0.0]);
    let along = disk("disk-far-along", [1e6, 0.5], [0.0, 0.0]);
    let rolling = disk("disk-far-rolling", [1e6, 0.5], [3.0, 0.0]);
    let out = crate::common::xcheck(&["check", "--engines", "box2d", &high, &along, &rolling]);
    assert_eq!(out.status.code(), Some(1), "the refusals fail the gate");
    let stdout = String::from_utf8_lossy(&out.stdout);
    let b = verdict(&stdout, "disk-high", "box2d");
    assert!(b.contains("engine failed") && b.contains("(y = 1.00e6 m) f32 positions are 0.0625 m apart"), "{b}");
    assert!(!b.contains("time sticking"), "{b}");
    let b = verdict(&stdout, "disk-far-along", "box2d");
    assert!(b.contains("agrees"), "at rest far along the floor: stepped right: {b}");
    let b = verdict(&stdout, "disk-far-rolling", "box2d");
    assert!(b.contains("engine failed") && b.contains("rounds to 0 m every step: it would be 3 m off"), "{b}");
}
