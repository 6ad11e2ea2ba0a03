//! Persistent contact on the engine side (rapier2d), on fixed and moving lines: stop times, distances,
//! friction work, accelerations on an incline, a conveyor, a vibrating platform, and gaps and relative
//! velocities against a moving line. Each test prints what it measured before asserting it.
//!
//! The body is a box of half extents 0.2 x 0.1 m and mass 1 kg (inertia `m (w^2 + h^2) / 12`) resting flat
//! on the line; `g = 9.81`, `dt = 1 ms`, 8 substeps (`h = dt / 8`) unless a scene says otherwise.

use std::path::Path;

use impact_xcheck::engine::{simulate, EngineOptions, EngineRun};
use impact_xcheck::model::EngineId;
use impact_xcheck::scene::Scene;
use impact_xcheck::trace::{ContactHistory, ContactMode, TransitionKind};

const G: f64 = 9.81;
const HX: f64 = 0.2;
const HY: f64 = 0.1;
const DT: f64 = 1e-3;
const PRECISIONS: [&str; 2] = ["f64", "f32"];

fn scene(text: &str) -> Scene {
    Scene::parse(text, Path::new("engine_contact.toml")).expect("valid test scene")
}

fn sampled(sc: &Scene) -> EngineRun {
    simulate(EngineId::Rapier2d, sc, &EngineOptions { record_samples: true, ..Default::default() })
}

/// The box resting flat on the line through the origin at angle `theta` (direction `(cos, sin)`), with
/// velocity `v` along the line, under gravity `(0, -G)`; the line moves with `motion` (a TOML inline table, or
/// empty); `contact` and `engine` are TOML lines.
fn box_scene(duration: f64, theta: f64, v: f64, motion: &str, contact: &str, engine: &str, lift: f64) -> Scene {
    let gravity = [0.0, -G];
    let (c, s) = (theta.cos(), theta.sin());
    // The centre sits at HY + lift along the line's normal (-sin, cos).
    let d = HY + lift;
    let inertia = (4.0 * HX * HX + 4.0 * HY * HY) / 12.0;
    let motion = if motion.is_empty() { String::new() } else { format!("motion = {motion}\n") };
    scene(&format!(
        "name = \"contact\"\nduration = {duration}\ngravity = [{}, {}]\n[body]\nmass = 1.0\ninertia = {inertia:e}\n\
         position = [{:e}, {:e}]\nangle = {theta:e}\nvelocity = [{:e}, {:e}]\n\
         shape = {{ kind = \"box\", half_extents = [{HX}, {HY}] }}\n[[obstacles]]\nname = \"floor\"\nkind = \"line\"\n\
         point = [0.0, 0.0]\ndirection = [{c:e}, {s:e}]\n{motion}[contact]\n{contact}\n[engine.rapier2d]\n{engine}\n",
        gravity[0],
        gravity[1],
        -s * d,
        c * d,
        v * c,
        v * s,
    ))
}

fn coulomb(mu: f64) -> String {
    format!("law = \"newton\"\nfriction = \"coulomb\"\nrestitution = 0.0\nmu = {mu}")
}

/// Time of the first transition of `kind` on obstacle 0.
fn transition(h: &ContactHistory, kind: TransitionKind) -> Option<f64> {
    h.transitions.iter().find(|t| t.obstacle_index == 0 && t.kind == kind).map(|t| t.t)
}

fn describe(h: &ContactHistory) -> String {
    let phases: Vec<String> =
        h.phases.iter().map(|p| format!("{} [{:.4}, {:.4}]", p.mode.name(), p.start, p.end)).collect();
    format!("{} phase(s): {}", h.phases.len(), phases.join(", "))
}

/// Least-squares slope of `(t, y)`.
fn slope(points: &[(f64, f64)]) -> f64 {
    let n = points.len() as f64;
    let (mt, my) = points.iter().fold((0.0, 0.0), |(a, b), (t, y)| (a + t / n, b + y / n));
    let (num, den) = points.iter().fold((0.0, 0.0), |(a, b), (t, y)| (a + (t - mt) * (y - my), b + (t - mt).powi(2)));
    num / den
}

/// (a) A box sliding at `v0 = 2 m/s` on a horizontal line, `mu = 0.3`: Coulomb friction decelerates it at
/// `mu g`, so it stops at `t = v0 / (mu g)` = 0.6796 s after `v0^2 / (2 mu g)` = 0.6796 m, and friction takes
/// all its kinetic energy, `-1/2 m v0^2 = -2 J`.
///
/// Expected engine errors. rapier applies the friction bound `mu lambda_n` on each substep, whose normal
/// impulse carries the weight `m g h`, so the slip velocity falls linearly and reaches zero inside one step;
/// the phase record places the change at the end of the first step that shows `|slip| < stick_speed`, so the
/// reported stop is late by `[0, dt)` (plus `stick_speed / (mu g)` = 0.34 ms when the last slipping step ends
/// just above the threshold). Its distance is that of semi-implicit Euler on substeps, `sum v_n h` with
/// `v_n = v0 - mu g n h`, shorter than the exact one by `v0 h / 2` = 0.125 mm (plus up to one substep's travel
/// at the stop). The trapezoid friction work is exactly the kinetic energy lost (see `engine::contact`), so
/// the friction work is `-1/2 m v0^2` up to round-off: in f64 the soft contact's normal motion and round-off
/// (measured 3.8e-9 relative), in f32 the rounding of 8,000 substep impulses and velocities (measured 9.2e-6;
/// a random walk of `sqrt(8000) u` is 5e-6, the worst case `8000 u` 5e-4).
///
/// Measured (both precisions): stop at 0.68000 s, +0.42 dt after the exact 0.67958 s; distance -1.34e-4 m
/// (f64) and -1.32e-4 m (f32) short. Asserted: the stop within `[0, 1.5 dt]`, the distance short by
/// `(0, v0 h)`, the friction work within 1e-7 (f64) and 1e-4 (f32) relative.
#[test]
fn sliding_box_stops_where_coulomb_says() {
    let (v0, mu) = (2.0, 0.3);
    let t_exact = v0 / (mu * G);
    let d_exact = v0 * v0 / (2.0 * mu * G);
    for p in PRECISIONS {
        let sc = box_scene(1.0, 0.0, v0, "", &coulomb(mu), &format!("precision = \"{p}\""), 0.0);
        let r = sampled(&sc);
        let h = &r.contact;
        let t_stop = transition(h, TransitionKind::SlipToStick).expect("the box stops");
        let distance = r.final_state.position[0] - sc.initial.position.x;
        let work = h.friction_work[0];
        let kinetic = -0.5 * v0 * v0;
        let dt_err = t_stop - t_exact;
        let sample_work = h.samples.last().map(|s| s.friction_work).unwrap_or(0.0);
        println!(
            "{p}: {}; stop at {t_stop:.5} s (exact {t_exact:.5}, error {dt_err:+.3e} s = {:+.3} dt), distance \
             {distance:.6} m (exact {d_exact:.6}, error {:+.3e} m), friction work {work:.6} J (exact {kinetic}, \
             relative error {:+.3e}; last sample {sample_work:.6} J), final speed {:.2e} m/s, {} sample(s), impact \
             at {:?} capped {:?}",
            describe(h),
            dt_err / DT,
            distance - d_exact,
            (work - kinetic) / kinetic.abs(),
            r.final_state.velocity[0].hypot(r.final_state.velocity[1]),
            h.samples.len(),
            r.impacts.first().map(|i| i.t),
            r.impact_details.first().map(|d| d.capped),
        );
        let kinds: Vec<_> = h.transitions.iter().map(|t| t.kind).collect();
        assert_eq!(kinds, [TransitionKind::Close, TransitionKind::SlipToStick]);
        assert_eq!(h.phases[0].mode, ContactMode::SlipPositive);
        // Persistent contact is the detector's capped window, from its first step.
        assert!(r.impact_details[0].capped && h.phases[0].start == r.impacts[0].t && h.phases[0].start == 0.0);
        assert_eq!(h.phases.last().map(|ph| ph.end), Some(1.0));
        assert!((0.0..=1.5 * DT).contains(&dt_err));
        let h_sub = DT / sc.engine.own.rapier2d.solver_iterations as f64;
        assert!(distance < d_exact && distance > d_exact - v0 * h_sub);
        let tol = if p == "f64" { 1e-7 } else { 1e-4 };
        assert!((work - kinetic).abs() < tol * kinetic.abs());
        assert_eq!(sample_work, work);
        // One sample per step of persistent contact, with the weight as normal force.
        assert_eq!(h.samples.len(), r.steps);
        let mid = &h.samples[h.samples.len() / 4];
        assert!((mid.normal_force - G).abs() < 1e-2 * G && (mid.tangential_force + mu * mid.normal_force).abs() < 1e-2);
        // The lean path computes the same phases and work, without samples.
        let lean = simulate(EngineId::Rapier2d, &sc, &EngineOptions::default());
        assert!(lean.contact.samples.is_empty());
        assert_eq!((&lean.contact.phases, &lean.contact.transitions), (&h.phases, &h.transitions));
        assert_eq!(lean.contact.friction_work, h.friction_work);
    }
}

/// (b) A box on an incline, `mu = 0.5` (friction angle 26.6 deg). At 20 deg (`tan = 0.36 < mu`) it sticks from
/// the start: no time sliding, contact points still to 1e-9 m/s, and its centre moves less than 0.1 mm in
/// 0.5 s (measured 1.75e-5 m: the friction torque loads the lower corner more, and the box tilts by 1.8e-4 rad
/// into the soft contact). At 35 deg (`tan = 0.70 > mu`) it slides
/// down (against the line's direction) with `a = g (sin - mu cos)` = 1.609 m/s^2; the acceleration is the slope
/// of the slip velocity over the samples (from 20 ms on, past the start of the contact). rapier's friction bound
/// is `mu` times the substep's normal impulse, which carries exactly `m g cos h` once the contact has settled,
/// so the slip velocity falls linearly to round-off: measured 1.5e-10 relative, asserted 1e-6. The friction
/// work is `-mu m g cos` times the distance slid (measured from the centre, which also tilts and sinks by
/// ~1e-5 m into the soft contact): asserted within 1e-3.
#[test]
fn box_on_an_incline_sticks_or_slides() {
    let mu = 0.5;
    for (deg, slides) in [(20.0f64, false), (35.0, true)] {
        let theta = deg.to_radians();
        let sc = box_scene(0.5, theta, 0.0, "", &coulomb(mu), "", 0.0);
        let r = sampled(&sc);
        let h = &r.contact;
        let tangent = [theta.cos(), theta.sin()];
        let moved = (r.final_state.position[0] - sc.initial.position.x) * tangent[0]
            + (r.final_state.position[1] - sc.initial.position.y) * tangent[1];
        let sliding = h.time_sliding(0);
        let pts: Vec<(f64, f64)> = h.samples.iter().filter(|s| s.t > 0.02).map(|s| (s.t, s.slip_velocity)).collect();
        let a = slope(&pts);
        let a_exact = -G * (theta.sin() - mu * theta.cos());
        let max_slip = h.samples.iter().map(|s| s.slip_velocity.abs()).fold(0.0f64, f64::max);
        let acceleration = if slides {
            format!(
                "slip acceleration {a:.5} m/s^2 (exact {a_exact:.5}, relative error {:+.3e})",
                (a - a_exact) / a_exact.abs()
            )
        } else {
            "tan(theta) < mu: no acceleration expected".to_string()
        };
        println!(
            "{deg} deg: {}; time sliding {:.4} s, sticking {:.4} s, max |slip| {max_slip:.3e} m/s, displacement along \
             the line {moved:.4e} m, {acceleration}, friction work {:.3e} J",
            describe(h),
            sliding + 0.0,
            h.time_sticking(0) + 0.0,
            h.friction_work[0],
        );
        if slides {
            assert_eq!(h.phases.len(), 1);
            assert_eq!(h.phases[0].mode, ContactMode::SlipNegative);
            assert!((sliding - 0.5).abs() < 1e-12);
            assert!((a - a_exact).abs() < 1e-6 * a_exact.abs());
            // Friction work = -mu m g cos * distance slid.
            let expected = -mu * G * theta.cos() * moved.abs();
            println!("  friction work {:.6} J, -mu m g cos * distance {expected:.6} J", h.friction_work[0]);
            assert!((h.friction_work[0] - expected).abs() < 1e-3 * expected.abs());
        } else {
            assert!(sliding == 0.0 && h.phases.len() == 1 && h.phases[0].mode == ContactMode::Stick);
            assert!(moved.abs() < 1e-4 && max_slip < 1e-6);
            assert!(h.friction_work[0].abs() < 1e-6);
        }
    }
}

/// (c) A conveyor: the line moves along itself at `u = 1 m/s` under a box at rest. The box slips backwards
/// relative to the line (`slip-`), friction accelerates it at `mu g` until it moves with the line at
/// `t = u / (mu g)` = 0.3398 s (`mu = 0.3`), and sticks from then on. Friction dissipates `1/2 m u^2` = 0.5 J
/// in the line's frame (the classic conveyor result: as much as the box gains). Stop time as in (a): late by
/// `[0, 1.5 dt]` (measured +0.21 dt in both precisions); the box's final speed is the line's within the stick
/// threshold (measured 3e-6 m/s f64, 4.6e-5 m/s f32); friction work within 1e-5 (f64, measured 2.8e-7: the
/// residual slip after sticking) and 1e-4 (f32, measured 3.4e-6) relative.
#[test]
fn conveyor_drags_the_box_until_it_sticks() {
    let (u, mu) = (1.0, 0.3);
    let t_exact = u / (mu * G);
    for p in PRECISIONS {
        let motion = format!("{{ velocity = [{u}, 0.0] }}");
        let sc = box_scene(0.6, 0.0, 0.0, &motion, &coulomb(mu), &format!("precision = \"{p}\""), 0.0);
        let r = sampled(&sc);
        let h = &r.contact;
        let t_stick = transition(h, TransitionKind::SlipToStick).expect("the box sticks");
        let err = t_stick - t_exact;
        let vx = r.final_state.velocity[0];
        println!(
            "{p}: {}; slip-to-stick at {t_stick:.5} s (exact {t_exact:.5}, error {err:+.3e} s = {:+.3} dt), final \
             speed {vx:.6} m/s (line {u}), friction work {:.6} J (exact {:.6}, relative error {:+.3e})",
            describe(h),
            err / DT,
            h.friction_work[0],
            -0.5 * u * u,
            (h.friction_work[0] + 0.5 * u * u) / (0.5 * u * u),
        );
        assert_eq!(h.phases[0].mode, ContactMode::SlipNegative);
        assert_eq!(h.phases.len(), 2);
        assert!((0.0..=1.5 * DT).contains(&err));
        assert!((vx - u).abs() < sc.engine.stick_speed);
        let tol = if p == "f64" { 1e-5 } else { 1e-4 };
        assert!((h.friction_work[0] + 0.5 * u * u).abs() < tol * 0.5 * u * u);
    }
}

/// (d) A platform vibrating along itself, `d(t) = A sin(2 pi f t + pi/2)` with `A = 1 cm`, `f = 2 Hz`: its
/// acceleration peaks at `A (2 pi f)^2` = 1.58 m/s^2. With `mu = 0.5` (`mu g` = 4.9 m/s^2) the box at rest on it
/// (the line is at rest at t = 0) follows without slipping for 2 s: one stick phase, and the box's position is
/// the platform's within 0.1 mm. With `mu = 0.1` (`mu g` = 0.98 m/s^2 < 1.58) it cannot follow and slips in both
/// directions every cycle; friction then dissipates energy every cycle. Measured: with `mu = 0.5` max |slip|
/// 2.0e-8 m/s, the box within 2.0e-5 m of the platform, friction work 0; with `mu = 0.1` 18 phases (slip+ and
/// slip-, each followed by a stick while the platform's acceleration is below `mu g`), 1.654 s of 2 s sliding,
/// -13.8 mJ per cycle.
#[test]
fn vibrating_platform_carries_or_shakes_the_box() {
    let (amp, f) = (0.01, 2.0);
    let motion =
        format!("{{ axis = [1.0, 0.0], amplitude = {amp}, frequency = {f}, phase = {} }}", std::f64::consts::FRAC_PI_2);
    for (mu, follows) in [(0.5, true), (0.1, false)] {
        let sc = box_scene(2.0, 0.0, 0.0, &motion, &coulomb(mu), "", 0.0);
        let r = sampled(&sc);
        let h = &r.contact;
        let line = &sc.obstacles[0];
        let lag = r
            .samples
            .iter()
            .map(|s| (s.state.position.x - sc.initial.position.x - (line.motion.displacement(s.t).x - amp)).abs())
            .fold(0.0f64, f64::max);
        let max_slip = h.samples.iter().map(|s| s.slip_velocity.abs()).fold(0.0f64, f64::max);
        let reversals = h.transitions.iter().filter(|t| t.kind == TransitionKind::Reversal).count();
        let per_cycle = h.friction_work_per_cycle(2.0, 1.0 / f, 3);
        println!(
            "mu {mu}: {} phase(s), {} transition(s) ({reversals} reversals), time sliding {:.4} s, sticking {:.4} s, \
             max |slip| {max_slip:.3e} m/s, max |x_box - x_line| {lag:.3e} m, friction work {:.5} J ({per_cycle:.5} J \
             per cycle over the last 3)",
            h.phases.len(),
            h.transitions.len(),
            h.time_sliding(0) + 0.0,
            h.time_sticking(0) + 0.0,
            h.friction_work[0],
        );
        if follows {
            assert_eq!(h.phases.len(), 1);
            assert_eq!(h.phases[0].mode, ContactMode::Stick);
            assert!(lag < 1e-4);
            assert!(max_slip < sc.engine.stick_speed);
            // A sticking contact does no work (see `engine::contact` for the pairing of line velocities).
            assert!(h.friction_work[0].abs() < 1e-6);
        } else {
            assert!(h.time_sliding(0) > 0.5, "slips for a good part of every cycle");
            assert!(h.phases.iter().any(|p| p.mode == ContactMode::SlipPositive));
            assert!(h.phases.iter().any(|p| p.mode == ContactMode::SlipNegative));
            assert!(per_cycle < 0.0 && h.friction_work[0] < 0.0);
        }
    }
}

/// (e) Gaps and relative velocities are measured against the moving line.
///
/// An elevator: the line moves up at 0.5 m/s under the resting box for 0.4 s (it would be 0.2 m above its
/// start). Every sample's gap is the box's lowest corner minus the line's height at the sample's time, to
/// round-off (measured: exactly), and stays within the engine's resting penetration (< 5 mm, rapier's allowed
/// linear error; measured 1.1e-4 m); against the unmoved line it would have grown to 0.2 m.
///
/// A line moving up at 1 m/s hits a disk (radius 0.1 m, 1 kg) at rest 0.2 m above it, without gravity,
/// `e = 0.5`: the impact's approach velocity is `g_na = -1` relative to the line, its separation velocity
/// `g_ne = +0.5`, so the disk leaves at 1.5 m/s; it happens at 0.2 s (within two steps, as on a fixed line),
/// and its `gap_start` is measured against the line where it is then (a few mm at most, not 0.2 m). (A disk,
/// not the box: a box landing flat on two corners comes off rapier at 0.36 of the approach speed instead of
/// `e`, on a fixed line as on a moving one; see the README's `box-flat-landing`.) The effective restitution
/// is within 1e-3 of `e` (rapier's end-of-step restitution pass, measured on a fixed line as 0.7995 for 0.8).
#[test]
fn gaps_and_velocities_are_relative_to_the_moving_line() {
    let sc = box_scene(0.4, 0.0, 0.0, "{ velocity = [0.0, 0.5] }", &coulomb(0.3), "", 0.0);
    let r = sampled(&sc);
    let line = &sc.obstacles[0];
    let (mut worst, mut deepest) = (0.0f64, 0.0f64);
    for s in &r.samples {
        let reach = HX * s.state.angle.sin().abs() + HY * s.state.angle.cos().abs();
        let expected = s.state.position.y - reach - (line.point.y + line.motion.displacement(s.t).y);
        worst = worst.max((s.gap(0) - expected).abs());
        deepest = deepest.max(-s.gap(0));
    }
    let vy = r.final_state.velocity[1];
    println!(
        "elevator: {} samples, max |gap - (y_low - y_line(t))| {worst:.2e} m, deepest penetration {deepest:.3e} m, \
         final vy {vy:.5} m/s, final y {:.5} m, max penetration {:.3e} m; {}",
        r.samples.len(),
        r.final_state.position[1],
        r.max_penetration,
        describe(&r.contact)
    );
    assert!(worst < 1e-12);
    assert!(deepest < 5e-3 && r.max_penetration == deepest);
    assert!((vy - 0.5).abs() < 1e-3);
    assert!((r.final_state.position[1] - (HY + 0.2)).abs() < 5e-3);

    let contact = "law = \"newton\"\nfriction = \"none\"\nrestitution = 0.5";
    for p in PRECISIONS {
        let sc = scene(&format!(
            "name = \"hit\"\nduration = 0.3\ngravity = [0.0, 0.0]\n[body]\nmass = 1.0\ninertia = 0.005\n\
             position = [0.0, 0.3]\nshape = {{ kind = \"circle\", radius = 0.1 }}\n[[obstacles]]\nname = \"floor\"\n\
             kind = \"line\"\npoint = [0.0, 0.0]\ndirection = [1.0, 0.0]\nmotion = {{ velocity = [0.0, 1.0] }}\n\
             [contact]\n{contact}\n[engine.rapier2d]\nprecision = \"{p}\"\n"
        ));
        let r = sampled(&sc);
        let i = &r.impacts[0];
        let d = &r.impact_details[0];
        println!(
            "{p}: disk hit by the line: {} impact(s); t {:.4} s, g_na {:.5}, g_ne {:.5} m/s (e {:.5}), body vy \
             after {:.5} m/s, gap at start {:.3e} m, {} step(s), lambda_n {:.5} N s; g_na + 1 = {:.2e} m/s",
            r.impacts.len(),
            i.t,
            i.g_na,
            i.g_ne,
            i.g_ne / -i.g_na,
            r.final_state.velocity[1],
            d.gap_start,
            d.steps,
            i.lambda_n,
            i.g_na + 1.0,
        );
        assert_eq!(r.impacts.len(), 1);
        assert!((i.t - 0.2).abs() <= 2.0 * DT);
        // f32: the line's chord velocity is a difference of rounded positions (~1.5e-8 m at 0.2 m) over 1 ms.
        assert!((i.g_na + 1.0).abs() < if p == "f64" { 1e-9 } else { 1e-4 });
        assert!((i.g_ne / -i.g_na - 0.5).abs() < 1e-3);
        assert!((r.final_state.velocity[1] - 1.5).abs() < 1e-3);
        assert!(d.gap_start.abs() < 5e-3);
        // Momentum: the impulse is m times the change of the body's velocity, 1.5 N s.
        assert!((i.lambda_n - 1.5).abs() < 1e-3);
    }
}

/// Moving-line contacts are as stiff as fixed-line ones. rapier gives a contact with a kinematic body
/// `contact_softness` (30 Hz by default) where a fixed one gets `static_contact_softness` (60 Hz); the
/// harness sets the former to the latter when a line moves (`engine::world`). A frictionless box dropped from
/// 5 cm onto a fixed line and onto a line sliding along itself at 1 m/s (which a frictionless box cannot
/// feel) then sinks and recovers identically: the same gaps at every step, to round-off (measured: 0, deepest
/// penetration 8.65e-5 m on both; with rapier's kinematic default it sinks to 1.57e-4 m and the gaps differ by
/// up to 7.0e-5 m).
#[test]
fn moving_line_contacts_are_as_stiff_as_fixed_ones() {
    let contact = "law = \"newton\"\nfriction = \"none\"\nrestitution = 0.0";
    let fixed = sampled(&box_scene(0.3, 0.0, 0.0, "", contact, "", 0.05));
    let moving = sampled(&box_scene(0.3, 0.0, 0.0, "{ velocity = [1.0, 0.0] }", contact, "", 0.05));
    let diff =
        fixed.samples.iter().zip(&moving.samples).map(|(a, b)| (a.gap(0) - b.gap(0)).abs()).fold(0.0f64, f64::max);
    println!(
        "deepest penetration: fixed {:.4e} m, moving {:.4e} m; largest gap difference over {} steps {diff:.2e} m",
        fixed.max_penetration,
        moving.max_penetration,
        fixed.samples.len()
    );
    assert!(fixed.max_penetration > 1e-5, "the landing penetrates");
    assert!(diff < 1e-9);
}
