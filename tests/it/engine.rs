//! Integration tests of the engine side (rapier2d, both precisions): physical quantities, printed before
//! they are asserted.

use std::path::Path;

use impact_xcheck::analytic::ballistic;
use impact_xcheck::engine::{simulate, EngineOptions, EngineRun};
use impact_xcheck::model::EngineId;
use impact_xcheck::scene::Scene;

const PRECISIONS: [&str; 2] = ["f64", "f32"];
/// Unit round-off of `f32`.
const U32: f64 = f32::EPSILON as f64 / 2.0;

fn scene(text: &str) -> Scene {
    Scene::parse(text, Path::new("test.toml")).expect("valid test scene")
}

fn run(sc: &Scene) -> EngineRun {
    simulate(EngineId::Rapier2d, sc, &EngineOptions::default())
}

/// A scene over one floor line through `(0, floor_y)` along `direction`; `body` and `contact` are the bodies
/// of those tables, `engine` TOML lines with their table headers (`[engine.rapier2d]`).
fn floor_scene(duration: f64, body: &str, floor_y: f64, direction: [f64; 2], contact: &str, engine: &str) -> Scene {
    scene(&format!(
        "name = \"test\"\nduration = {duration}\n[body]\n{body}\n[[obstacles]]\nname = \"floor\"\nkind = \"line\"\n\
         point = [0.0, {floor_y}]\ndirection = [{}, {}]\n[contact]\n{contact}\n{engine}\n",
        direction[0], direction[1]
    ))
}

/// The floor of a [`disk_scene`]: the line through `(0, y)` along `direction`.
#[derive(Clone, Copy)]
struct Floor {
    y: f64,
    direction: [f64; 2],
}

/// The floor `y = 0`, along x.
const FLOOR: Floor = Floor { y: 0.0, direction: [1.0, 0.0] };

/// A disk of mass 2 kg, radius 0.5 m, angle 0.3 rad over `floor`.
fn disk_scene(
    precision: &str,
    position: [f64; 2],
    velocity: [f64; 2],
    omega: f64,
    floor: Floor,
    contact: &str,
    duration: f64,
) -> Scene {
    let Floor { y: floor_y, direction } = floor;
    let body = format!(
        "mass = 2.0\ninertia = 0.25\nposition = [{}, {}]\nangle = 0.3\nvelocity = [{}, {}]\n\
         angular_velocity = {omega}\nshape = {{ kind = \"circle\", radius = 0.5 }}",
        position[0], position[1], velocity[0], velocity[1]
    );
    floor_scene(
        duration,
        &body,
        floor_y,
        direction,
        contact,
        &format!("[engine.rapier2d]\nprecision = \"{precision}\""),
    )
}

const FRICTIONLESS: &str = "law = \"newton\"\nfriction = \"none\"\nrestitution = 0.5";

fn paper(precision: &str) -> Scene {
    let text = std::fs::read_to_string("reference/scenes/paper-newton-frictionless.toml").expect("paper scene");
    scene(&format!("{text}\n[engine.rapier2d]\nprecision = \"{precision}\"\n"))
}

/// Free flight, 1 s, never near the floor. rapier integrates with `num_solver_iterations` substeps of
/// `h = dt / iterations` by semi-implicit (symplectic) Euler, `v += g h; x += v h`, whose closed form for
/// constant gravity after `n` substeps (`t = n h`) is
///
/// ```text
/// v_n = v0 + g t,   x_n = x0 + v0 t + g h^2 n (n + 1) / 2 = x0 + v0 t + g t^2 / 2 + g t h / 2,
/// ```
///
/// and its rotation update `q <- normalize(q (1 + i omega h))` turns by `atan(omega h)` per substep:
/// `phi_n = phi0 + n atan(omega h)`. The test compares the engine with these, not with the exact ballistic
/// motion (from which it differs by `g t h / 2` = 0.6 mm at t = 1 s here, printed).
fn free_flight(precision: &str) -> (Scene, EngineRun) {
    let sc = disk_scene(precision, [0.5, 1.0], [3.0, 5.0], 2.0, Floor { y: -50.0, ..FLOOR }, FRICTIONLESS, 1.0);
    let r = simulate(EngineId::Rapier2d, &sc, &EngineOptions { record_samples: true, ..Default::default() });
    assert_eq!(r.steps, 1000);
    assert!(r.impacts.is_empty());
    (sc, r)
}

/// Largest deviations `(position, velocity, angle)` from the semi-implicit Euler closed form, and from the
/// exact ballistic motion (position only).
fn flight_errors(sc: &Scene, r: &EngineRun) -> ([f64; 3], f64) {
    let h = sc.engine.dt / sc.engine.own.rapier2d.solver_iterations as f64;
    let mut e = [0.0f64; 3];
    let mut vs_exact = 0.0f64;
    for s in &r.samples {
        let exact = ballistic(&sc.initial, &sc.gravity, s.t);
        let n = (s.t / h).round();
        let x = exact.position + sc.gravity * (s.t * h / 2.0);
        let phi = sc.initial.angle + n * (sc.initial.omega * h).atan();
        let b = s.state;
        e[0] = e[0].max((b.position.x - x.x).hypot(b.position.y - x.y));
        e[1] = e[1].max((b.velocity.x - exact.velocity.x).hypot(b.velocity.y - exact.velocity.y));
        e[2] = e[2].max((b.angle - phi).abs());
        vs_exact = vs_exact.max((b.position.x - exact.position.x).hypot(b.position.y - exact.position.y));
    }
    (e, vs_exact)
}

#[test]
fn free_flight_f64_is_semi_implicit_euler_to_round_off() {
    let (sc, r) = free_flight("f64");
    let ([ex, ev, ephi], vs_exact) = flight_errors(&sc, &r);
    let h = sc.engine.dt / sc.engine.own.rapier2d.solver_iterations as f64;
    println!(
        "f64 free flight: |x - x_euler| {ex:.3e} m, |v - v_exact| {ev:.3e} m/s, |phi - phi_euler| {ephi:.3e} rad; \
         |x - x_exact| {vs_exact:.4e} m (g t h / 2 at t = 1 s: {:.4e} m)",
        9.81 * h / 2.0
    );
    assert!(ex < 1e-9 && ev < 1e-9 && ephi < 1e-9);
    assert!((vs_exact - 9.81 * h / 2.0).abs() < 1e-9);
}

/// In `f32` every substep rounds: with at most `c = 3` roundings per update of `v` and of `x` (the pose goes
/// through the centre of mass), speed at most `V` and coordinates at most `X` along the path, after `n`
/// substeps
///
/// ```text
/// |dv| <= n c u (V + |g| h)
/// |dx| <= c u [n (X + V h) + h n^2 (V + |g| h) / 2] + u (X + 2 V T + |g| T^2)   (the last: rounding the inputs)
/// |dphi| <= n c u + u |omega| T
/// ```
///
/// with `u = 2^-24`: a worst case (all roundings one way); the measured error is printed beside it.
#[test]
fn free_flight_f32_within_the_rounding_bound() {
    let (sc, r) = free_flight("f32");
    let ([ex, ev, ephi], _) = flight_errors(&sc, &r);
    let h = sc.engine.dt / sc.engine.own.rapier2d.solver_iterations as f64;
    let n = r.steps as f64 * sc.engine.own.rapier2d.solver_iterations as f64;
    let t = sc.duration;
    let g = sc.gravity.norm();
    let x_max = r
        .samples
        .iter()
        .flat_map(|s| s.state.position.coords.iter().copied())
        .fold(sc.initial.position.coords.amax(), |a, b| a.max(b.abs()));
    let v_max = r
        .samples
        .iter()
        .map(|s| s.state.velocity.x.hypot(s.state.velocity.y))
        .fold(sc.initial.velocity.norm(), f64::max);
    let c = 3.0;
    let bx = c * U32 * (n * (x_max + v_max * h) + h * n * n * (v_max + g * h) / 2.0)
        + U32 * (x_max + 2.0 * v_max * t + g * t * t);
    let bv = n * c * U32 * (v_max + g * h);
    let bphi = n * c * U32 + U32 * sc.initial.omega.abs() * t;
    println!(
        "f32 free flight ({n} substeps, X {x_max:.2} m, V {v_max:.2} m/s): position {ex:.3e} m (bound {bx:.3e}), \
         velocity {ev:.3e} m/s (bound {bv:.3e}), angle {ephi:.3e} rad (bound {bphi:.3e})"
    );
    assert!(ex <= bx && ev <= bv && ephi <= bphi);
}

/// A disk dropped from rest 1 m above the floor, e = 0.5, frictionless: one impact in 0.6 s.
///
/// rapier applies restitution once per new contact, at the end of the step, driving the normal velocity to
/// `-e` times the approach velocity it captured when preparing the step; the detector reads `g_na` at the
/// start of the window and `g_ne` at its end, so the two may differ from rapier's by at most one step of
/// gravity: `|g_ne / -g_na - e| <= |g| dt / |g_na|` (2.2e-3 here). The normal impulse also carries the weight
/// during the window: `lambda_n = m (1 + e) |g_na| + m |g| dt steps`, up to the same one-step ambiguity.
#[test]
fn dropped_disk_bounces_with_its_restitution() {
    for p in PRECISIONS {
        let sc = disk_scene(p, [0.0, 1.5], [0.0, 0.0], 0.0, FLOOR, FRICTIONLESS, 0.6);
        let r = run(&sc);
        let (m, e, dt, g) = (sc.body.mass, sc.contact.restitution, sc.engine.dt, 9.81);
        let i = &r.impacts[0];
        let d = &r.impact_details[0];
        let ratio = i.g_ne / -i.g_na;
        let expected_lambda = m * (1.0 + e) * i.g_na.abs() + m * g * dt * d.steps as f64;
        println!(
            "{p}: {} impact(s); t {:.4} s, g_na {:.5} m/s, g_ne {:.5} m/s, g_ne/-g_na {ratio:.6} (e {e}), lambda_n \
             {:.5} N s vs m(1+e)|g_na| + m g dt steps = {expected_lambda:.5}, {} step(s), gap at start {:.2e} m, \
             penetration {:.2e} m, dE {:.4} J, dT {:.4} J, regime {}",
            r.impacts.len(),
            i.t,
            i.g_na,
            i.g_ne,
            i.lambda_n,
            d.steps,
            d.gap_start,
            d.penetration,
            i.delta_energy,
            i.delta_energy_velocities,
            i.regime
        );
        assert_eq!(r.impacts.len(), 1);
        let fall = (2.0 * 1.0 / g).sqrt();
        assert!((i.t - fall).abs() <= 2.0 * dt, "impact at {} s, free fall ends at {fall} s", i.t);
        assert!((i.g_na + (2.0 * g * 1.0).sqrt()).abs() < 2.0 * g * dt);
        let tol = g * dt / i.g_na.abs();
        assert!((ratio - e).abs() <= tol);
        assert!((i.lambda_n - expected_lambda).abs() <= m * g * dt);
        assert!(i.lambda_h.abs() < 1e-9 * i.lambda_n && i.regime == impact_xcheck::model::Regime::Frictionless);
        // The kinetic energy lost is 1/2 m g_na^2 (1 - e^2), up to the same one step of gravity.
        let lost = 0.5 * m * i.g_na * i.g_na * (1.0 - e * e);
        assert!((i.delta_energy_velocities + lost).abs() <= m * i.g_na.abs() * g * dt * 2.0);
        assert!(d.penetration < 1e-5 && r.max_penetration < 1e-5);
    }
}

/// A disk sliding in +x hits the floor with friction: the friction impulse opposes the sliding, so along the
/// line's tangent it is negative; with the line's direction reversed, both `g_ha` and `lambda_h` flip sign.
/// rapier bounds friction by mu times the normal impulse before restitution, so the impact is reported as
/// "stick" with a warning that the contact still slides (here `|lambda_h| = mu m |g_na|`, not
/// `mu m (1 + e) |g_na|`).
#[test]
fn friction_impulse_opposes_sliding_in_both_precisions() {
    let contact = "law = \"poisson\"\nfriction = \"coulomb\"\nrestitution = 0.5\nmu = 0.1";
    for p in PRECISIONS {
        for dir in [[1.0, 0.0], [-1.0, 0.0]] {
            let sc = disk_scene(p, [0.0, 0.6], [10.0, -5.0], 0.0, Floor { direction: dir, ..FLOOR }, contact, 0.3);
            let r = run(&sc);
            let i = &r.impacts[0];
            println!(
                "{p}, line direction {dir:?}: g_ha {:.4} m/s, lambda_h {:.5} N s, lambda_n {:.5} N s, \
                 |lambda_h| / (mu lambda_n) {:.4}, g_he {:.4} m/s, regime {}, warnings {:?}",
                i.g_ha,
                i.lambda_h,
                i.lambda_n,
                i.lambda_h.abs() / (0.1 * i.lambda_n),
                i.g_he,
                i.regime,
                i.notes
            );
            assert_eq!(r.impacts.len(), 1);
            assert_eq!(i.g_ha.signum(), dir[0]);
            assert_eq!(i.lambda_h.signum(), -dir[0]);
            assert!(i.g_he.abs() < i.g_ha.abs());
            // Coulomb: never more than mu lambda_n; rapier's bound is the pre-restitution part.
            assert!(i.lambda_h.abs() <= 0.1 * i.lambda_n * (1.0 + 1e-6));
            let pre_restitution = sc.body.mass * i.g_na.abs() * 0.1;
            assert!((i.lambda_h.abs() - pre_restitution).abs() < 0.01 * pre_restitution);
        }
    }
}

/// On the paper scene (two inclined platforms, one above the body, one below) every impact satisfies the
/// momentum balance `m (v_E - v_A) = lambda_n n + lambda_h t + m g dt steps`: a check of the signs of the
/// impulse conversion for either order rapier stores the pair in.
#[test]
fn impulses_balance_momentum_on_the_paper_scene() {
    for p in PRECISIONS {
        let sc = paper(p);
        let r = simulate(EngineId::Rapier2d, &sc, &EngineOptions { record_samples: true, ..Default::default() });
        println!("{p}: {} impacts", r.impacts.len());
        assert_eq!(r.impacts.len(), 3);
        let dt = sc.engine.dt;
        for (i, d) in r.impacts.iter().zip(&r.impact_details) {
            let k0 = (i.t / dt).round() as usize; // the window's first step
            let before = if k0 == 0 {
                [sc.initial.velocity.x, sc.initial.velocity.y]
            } else {
                r.samples[k0 - 1].state.velocity.into()
            };
            let after: [f64; 2] = r.samples[k0 + d.steps - 1].state.velocity.into();
            let m = sc.body.mass;
            let tw = dt * d.steps as f64;
            let residual: Vec<f64> = (0..2)
                .map(|j| {
                    m * (after[j] - before[j])
                        - i.lambda_n * i.normal[j]
                        - i.lambda_h * i.tangent[j]
                        - m * sc.gravity[j] * tw
                })
                .collect();
            let scale = i.lambda_n.abs();
            println!(
                "  t {:.3} {}: lambda_n {:.4}, lambda_h {:+.2e}, momentum residual {:.2e} N s ({:.1e} of lambda_n), \
                 {} step(s), penetration {:.2e} m",
                i.t,
                i.obstacle,
                i.lambda_n,
                i.lambda_h,
                residual[0].hypot(residual[1]),
                residual[0].hypot(residual[1]) / scale,
                d.steps,
                d.penetration
            );
            assert!(i.lambda_n > 0.0 && i.g_na < 0.0 && i.g_ne > 0.0);
            let tol = if p == "f64" { 1e-9 } else { 1e-4 };
            assert!(residual[0].hypot(residual[1]) <= tol * scale);
        }
    }
}

/// The paper's dome (p1 = 2, p2 = 2, w = 1) as an inscribed polygon of n arc points. Each of the n - 1
/// chords cuts off a parabolic segment of area `p1 dx^3 / 6` with `dx = 2 w / (n - 1)`, so the relative area
/// error is exactly `-(n - 1) p1 dx^3 / 6 / ((4/3) p1 w^3) = -1 / (n - 1)^2`.
#[test]
fn dome_polygon_area_and_inertia_errors() {
    let mut last = (f64::NEG_INFINITY, f64::NEG_INFINITY);
    for n in [16usize, 64, 256] {
        let text = std::fs::read_to_string("reference/scenes/paper-newton-frictionless.toml")
            .expect("paper scene") // ten steps: the fewest a scene may have; only the shape is read
            .replace("duration = 1.0", "duration = 0.01");
        let sc = scene(&format!("{text}\n[engine]\npolygon_vertices = {n}\n"));
        let rep = run(&sc).shape;
        let expected = -1.0 / ((n - 1) as f64).powi(2);
        println!(
            "{n} vertices: area {:.9} vs exact {:.9}, area error {:.4e} (expected {expected:.4e}), polar-moment \
             error {:.4e}",
            rep.area_engine, rep.area_exact, rep.area_error, rep.inertia_error
        );
        assert_eq!(rep.vertices, n);
        assert_eq!(rep.kind, "parabola");
        assert!((rep.area_error - expected).abs() < 1e-12);
        assert!(rep.area_error < 0.0 && rep.inertia_error < 0.0);
        assert!(rep.area_error > last.0 && rep.inertia_error > last.1);
        last = (rep.area_error, rep.inertia_error);
    }
}

/// f32 and f64 on the paper scene: the same impacts, on the same step or the next, with the contact
/// velocities within 1 %; final positions within 1 cm. (The two builds round differently from the first
/// step, and a contact that starts one step apart shifts everything after it.)
#[test]
fn f32_and_f64_agree_on_the_paper_scene() {
    let (a, b) = (run(&paper("f64")), run(&paper("f32")));
    for (x, y) in a.impacts.iter().zip(&b.impacts) {
        println!(
            "t {:.3} / {:.3} on {}: g_na {:.4} / {:.4}, g_ne {:.4} / {:.4}, lambda_n {:.3} / {:.3}",
            x.t, y.t, x.obstacle, x.g_na, y.g_na, x.g_ne, y.g_ne, x.lambda_n, y.lambda_n
        );
    }
    let (fa, fb) = (&a.final_state, &b.final_state);
    let dx = (fa.position[0] - fb.position[0]).hypot(fa.position[1] - fb.position[1]);
    println!("final positions {:?} / {:?}: {dx:.3e} m apart", fa.position, fb.position);
    assert_eq!(a.impacts.len(), b.impacts.len());
    for (x, y) in a.impacts.iter().zip(&b.impacts) {
        assert_eq!(x.obstacle_index, y.obstacle_index);
        assert!((x.t - y.t).abs() <= 0.0011 * 2.0);
        let close = |u: f64, v: f64| (u - v).abs() <= 0.01 * u.abs().max(v.abs());
        assert!(close(x.g_na, y.g_na) && close(x.g_ne, y.g_ne) && close(x.lambda_n, y.lambda_n));
    }
    assert!(dx < 0.01);
}

/// The lean path (no samples; exact gaps only near a line) gives the same impacts and penetration as the
/// sampled path.
#[test]
fn samples_do_not_change_the_result() {
    for p in PRECISIONS {
        let sc = paper(p);
        let lean = run(&sc);
        let full = simulate(EngineId::Rapier2d, &sc, &EngineOptions { record_samples: true, ..Default::default() });
        let deepest = full.samples.iter().flat_map(|s| s.gaps().iter()).fold(0.0f64, |a, g| a.max(-g));
        println!("{p}: max penetration {:.4e} m (lean) / {:.4e} m (from the samples)", lean.max_penetration, deepest);
        assert_eq!(lean.impacts, full.impacts);
        assert_eq!(lean.max_penetration, full.max_penetration);
        assert_eq!(lean.max_penetration, deepest);
        assert!(lean.samples.is_empty() && full.samples.len() == full.steps);
        assert_eq!(
            full.samples.last().map(|s| [s.state.position.x, s.state.position.y]),
            Some(full.final_state.position)
        );
    }
}

/// The test-only overrides reach the engine.
#[test]
fn overrides_change_what_the_engine_is_given() {
    for p in PRECISIONS {
        let sc = disk_scene(p, [0.0, 1.5], [0.0, 0.0], 0.0, FLOOR, FRICTIONLESS, 0.6);
        let r =
            simulate(EngineId::Rapier2d, &sc, &EngineOptions { override_restitution: Some(0.9), ..Default::default() });
        let i = &r.impacts[0];
        println!("{p}: scene e 0.5, engine given 0.9: g_ne / -g_na = {:.5}", i.g_ne / -i.g_na);
        assert!((i.g_ne / -i.g_na - 0.9).abs() < 0.01);
        let sc = disk_scene(p, [0.0, 0.6], [10.0, -5.0], 0.0, FLOOR, FRICTIONLESS, 0.3);
        let r = simulate(EngineId::Rapier2d, &sc, &EngineOptions { override_mu: Some(0.2), ..Default::default() });
        let i = &r.impacts[0];
        println!("{p}: scene frictionless, engine given mu 0.2: lambda_h {:.4} N s, regime {}", i.lambda_h, i.regime);
        assert!(i.lambda_h < -0.1 && i.regime != impact_xcheck::model::Regime::Frictionless);
    }
}

/// A disk released in contact with the floor stays there: one impact whose window is capped at
/// `max_impact_steps`, then no other.
#[test]
fn persistent_contact_is_one_capped_window() {
    let body = "mass = 2.0\ninertia = 0.25\nposition = [0.0, 0.5]\nshape = { kind = \"circle\", radius = 0.5 }";
    let contact = "law = \"newton\"\nfriction = \"none\"\nrestitution = 0.0";
    let sc = floor_scene(0.2, body, 0.0, [1.0, 0.0], contact, "[engine]\nmax_impact_steps = 20");
    let r = run(&sc);
    println!(
        "{} impact(s): {:?} {:?}; final y {:.6} m",
        r.impacts.len(),
        r.impact_details,
        r.impacts.first().map(|i| &i.notes),
        r.final_state.position[1]
    );
    assert_eq!(r.impacts.len(), 1);
    assert!(r.impact_details[0].capped && r.impact_details[0].steps == 20);
    assert!(matches!(r.impacts[0].notes[0], impact_xcheck::trace::ImpactNote::WindowCapped { steps: 20 }));
    // 20 steps of weight.
    assert!((r.impacts[0].lambda_n - 2.0 * 9.81 * 0.02).abs() < 1e-3);
    assert!((r.final_state.position[1] - 0.5).abs() < 1e-3);
}

/// Extreme but valid scenes (at the edges of `scene::limits`) run to the end without panics or NaN. A body moving 10 m per step reaches deep
/// into the half-space before the contact acts (rapier's CCD does not sweep half-spaces): reported, not hidden.
#[test]
fn extreme_scenes_stay_finite() {
    for p in PRECISIONS {
        for (mass, inertia, vy, omega) in [
            (1e-9, 1e-10, -5.0, 0.0),
            (1e9, 1e8, -5.0, 0.0),
            (2.0, 0.25, -1e4, 0.0),
            (2.0, 0.25, -3.0, 5e3),
            (1e-9, 1e-10, -5.0, 1.0),
        ] {
            let body = format!(
                "mass = {mass:e}\ninertia = {inertia:e}\nposition = [0.0, 2.0]\nvelocity = [1.0, {vy}]\n\
                 angular_velocity = {omega}\nshape = {{ kind = \"parabola\", p1 = 2.0, p2 = 0.5, half_width = 1.0 }}"
            );
            let contact = "law = \"newton\"\nfriction = \"coulomb\"\nmu = 0.3\nrestitution = 0.5";
            let sc =
                floor_scene(0.5, &body, 0.0, [1.0, 0.0], contact, &format!("[engine.rapier2d]\nprecision = \"{p}\""));
            let r = run(&sc);
            let f = &r.final_state;
            println!(
                "{p} m {mass:e} kg, v_y {vy} m/s, omega {omega} rad/s: {} impacts, max penetration {:.3e} m, final \
                 {:?}, run warnings {:?}, first impact warnings {:?}",
                r.impacts.len(),
                r.max_penetration,
                f.position,
                r.notes,
                r.impacts.first().map(|i| &i.notes)
            );
            let numbers = [f.position[0], f.position[1], f.angle, f.velocity[0], f.velocity[1], f.total_energy];
            assert!(numbers.iter().all(|x| x.is_finite()));
            assert!(r
                .impacts
                .iter()
                .all(|i| [i.g_na, i.g_ne, i.lambda_n, i.lambda_h, i.delta_energy].iter().all(|x| x.is_finite())));
            assert!(r.max_penetration.is_finite());
            if vy < -1e3 {
                assert!(r.impacts[0]
                    .notes
                    .iter()
                    .any(|n| matches!(n, impact_xcheck::trace::ImpactNote::Penetrated { .. })));
            }
        }
    }
}

/// `static_contact_natural_frequency` reaches rapier: a softer contact lets a disk resting on the floor sink
/// deeper (the soft constraint's static deflection grows as the frequency falls).
#[test]
fn contact_softness_reaches_the_engine() {
    let body = "mass = 2.0\ninertia = 0.25\nposition = [0.0, 0.5]\nshape = { kind = \"circle\", radius = 0.5 }";
    let contact = "law = \"newton\"\nfriction = \"none\"\nrestitution = 0.0";
    let sink = |hz: f64| {
        let engine = format!("[engine.rapier2d]\nstatic_contact_natural_frequency = {hz}");
        run(&floor_scene(0.5, body, 0.0, [1.0, 0.0], contact, &engine)).max_penetration
    };
    let (stiff, default, soft) = (sink(240.0), sink(60.0), sink(5.0));
    println!("penetration of a resting disk: 240 Hz {stiff:.3e} m, 60 Hz {default:.3e} m, 5 Hz {soft:.3e} m");
    assert!(stiff < default && default < soft);
}
