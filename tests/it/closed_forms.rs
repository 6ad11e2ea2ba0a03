//! Classic impacts with closed-form answers, and invariants of every reference scene.

use std::path::{Path, PathBuf};

use impact_xcheck::analytic::{simulate, simulate_with};
use impact_xcheck::model::{ContactLaw, FrictionModel, ImpactLaw};
use impact_xcheck::trace::Termination;
use impact_xcheck::Scene;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn scene(name: &str) -> Scene {
    Scene::load(&root().join(format!("reference/scenes/{name}.toml"))).unwrap()
}

fn parse(text: &str) -> Scene {
    Scene::parse(text, Path::new("inline.toml")).unwrap()
}

fn all_reference_scenes() -> Vec<Scene> {
    let mut files: Vec<_> = std::fs::read_dir(root().join("reference/scenes"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    files.sort();
    files.iter().map(|f| Scene::load(f).unwrap()).collect()
}

#[test]
fn bouncing_disk_impact_times_and_accumulation_point() {
    let sc = scene("bouncing-disk");
    let e = sc.contact.restitution;
    let g = -sc.gravity.y;
    let h = sc.initial.position.y - 0.5; // radius 0.5, floor at y = 0
    let t1 = (2.0 * h / g).sqrt();
    let run = simulate(&sc);
    assert!(run.impacts.len() >= 30);
    let mut worst: f64 = 0.0;
    let mut exact = t1;
    for (n, imp) in run.impacts.iter().take(30).enumerate() {
        if n > 0 {
            exact += 2.0 * t1 * e.powi(n as i32); // flight after impact n: 2 v_n / g = 2 t1 e^n
        }
        worst = worst.max((imp.t - exact).abs());
        if n < 3 || n == 29 {
            println!("impact {:2}: t = {:.12} s, closed form {:.12} s", n + 1, imp.t, exact);
        }
    }
    println!("worst impact-time error over 30 impacts: {worst:.2e} s");
    assert!(worst < 1e-9);
    let t_inf = t1 * (1.0 + e) / (1.0 - e);
    let [settle] = &run.contact.settlings[..] else { panic!("expected one settling, got {:?}", run.contact.settlings) };
    let (t, ratio) = (settle.t_accumulation, settle.ratio);
    println!("accumulation at {t:.12} s (closed form {t_inf:.12} s), ratio {ratio:.12}");
    assert!((t - t_inf).abs() < 1e-9);
    assert!((ratio - e).abs() < 1e-6);
    // Then it rests on the floor: persistent contact to the end, the normal force carrying its weight.
    let fs = &run.final_state;
    println!("final: y = {:.15}, v = {:?}, termination {:?}", fs.position[1], fs.velocity, run.termination);
    assert!(matches!(run.termination, Termination::Duration { .. }));
    assert!((fs.position[1] - 0.5).abs() < 1e-9 && fs.velocity[1].abs() < 1e-9);
    let last = run.contact.samples.last().expect("samples in persistent contact");
    assert!((last.normal_force - g).abs() < 1e-9, "normal force {}", last.normal_force);
}

#[test]
fn accumulation_is_found_for_several_restitutions() {
    for e in [0.3, 0.5, 0.7, 0.9, 0.95] {
        let text = std::fs::read_to_string(root().join("reference/scenes/bouncing-disk.toml"))
            .unwrap()
            .replace("restitution = 0.8", &format!("restitution = {e}"))
            .replace("duration = 12.0", "duration = 100.0");
        let sc = parse(&text);
        let t1 = (2.0 * 5.0 / 9.81f64).sqrt();
        let run = simulate(&sc);
        let Some(t) = run.contact.settlings.first().map(|s| s.t_accumulation) else {
            panic!("e = {e}: {:?}", run.termination)
        };
        let exact = t1 * (1.0 + e) / (1.0 - e);
        println!("e = {e}: {} impacts, accumulation {t:.9} s vs {exact:.9} s", run.impacts.len());
        assert!((t - exact).abs() < 1e-6);
    }
}

#[test]
fn energy_identity_agrees_with_velocities_on_every_impact() {
    let mut n = 0;
    let mut worst: f64 = 0.0;
    let mut where_ = String::new();
    for sc in all_reference_scenes() {
        for law in ImpactLaw::ALL {
            for friction in FrictionModel::ALL {
                let c = ContactLaw { law, friction, restitution: sc.contact.restitution, mu: 0.5 };
                for imp in simulate_with(&sc, &c).impacts {
                    let scale = imp.delta_energy.abs().max(imp.delta_energy_velocities.abs()).max(1e-3);
                    let rel = (imp.delta_energy - imp.delta_energy_velocities).abs() / scale;
                    if rel > worst {
                        worst = rel;
                        where_ = format!("{} {:?} {:?} at t = {}", sc.name, law, friction, imp.t);
                    }
                    n += 1;
                }
            }
        }
    }
    println!("{n} impacts: worst relative difference of dT (impulse identity vs velocities) {worst:.2e} ({where_})");
    assert!(n > 100);
    assert!(worst < 1e-9);
}

fn first_impact(sc: &Scene, law: ImpactLaw) -> impact_xcheck::trace::ImpactRecord {
    let c = ContactLaw { law, ..sc.contact };
    simulate_with(sc, &c).impacts.into_iter().next().expect("an impact")
}

#[test]
fn laws_coincide_when_b_is_zero_and_differ_on_the_rod() {
    for name in ["disk-oblique-stick", "disk-oblique-slip"] {
        let sc = scene(name);
        let r: Vec<_> = ImpactLaw::ALL.iter().map(|&l| first_impact(&sc, l)).collect();
        println!(
            "{name}: B = {:.3e}; Lambda_N = {:?}",
            r[0].abc.unwrap()[1],
            r.iter().map(|i| i.lambda_n).collect::<Vec<_>>()
        );
        assert!(r[0].abc.unwrap()[1].abs() < 1e-12);
        for i in &r[1..] {
            assert!((i.lambda_n - r[0].lambda_n).abs() < 1e-9 * r[0].lambda_n);
            assert!((i.lambda_h - r[0].lambda_h).abs() < 1e-9 * r[0].lambda_n);
            assert!((i.g_ne - r[0].g_ne).abs() < 1e-9);
        }
    }
    let sc = scene("falling-rod-friction");
    let r: Vec<_> = ImpactLaw::ALL.iter().map(|&l| first_impact(&sc, l)).collect();
    for (l, i) in ImpactLaw::ALL.iter().zip(&r) {
        println!(
            "rod, {l:?}: Lambda_N {:.6}, Lambda_H {:.6}, dT {:+.6} J, {}",
            i.lambda_n, i.lambda_h, i.delta_energy, i.regime
        );
    }
    assert!((r[0].lambda_n - r[1].lambda_n).abs() > 0.05);
    assert!((r[1].lambda_n - r[2].lambda_n).abs() > 0.05);
    assert!((r[0].lambda_n - r[2].lambda_n).abs() > 0.05);
    // Newton's kinematic law with friction gains energy here; Poisson and Stronge dissipate.
    assert!(
        r[0].delta_energy > 0.0
            && r[0].notes.iter().any(|n| matches!(n, impact_xcheck::trace::ImpactNote::EnergyGained { .. }))
    );
    assert!(r[1].delta_energy < 0.0 && r[2].delta_energy < 0.0);
}

#[test]
fn oblique_disk_sticks_or_slips_as_the_closed_form_says() {
    // Disk: A = 1/m, B = 0, C = 1/m + R^2/I = 3/m. Total normal impulse (1 + e) m |gNA| (all laws).
    let sc = scene("disk-oblique-stick");
    let i = first_impact(&sc, sc.contact.law);
    let m = sc.body.mass;
    println!("stick: {i:?}");
    assert_eq!(i.regime, impact_xcheck::model::Regime::SlipStick);
    assert!(i.g_he.abs() < 1e-12, "the contact point stops: gHE = {}", i.g_he);
    assert!((i.lambda_h + m * i.g_ha / 3.0).abs() < 1e-12, "Lambda_H = -gHA / C");
    assert!((i.lambda_n - 1.5 * m * -i.g_na).abs() < 1e-12);

    let sc = scene("disk-oblique-slip");
    let i = first_impact(&sc, sc.contact.law);
    println!("slip: {i:?}");
    assert_eq!(i.regime, impact_xcheck::model::Regime::Slip);
    assert!((i.lambda_h + sc.contact.mu * i.lambda_n).abs() < 1e-12, "Lambda_H = -mu Lambda_N");
    let expected_he = i.g_ha + 3.0 / m * i.lambda_h;
    assert!((i.g_he - expected_he).abs() < 1e-12);
}

#[test]
fn painleve_jam_breaks_assumed_sliding_and_coulomb_resolves_it() {
    let sc = scene("rod-painleve-jam");
    let sliding = simulate_with(&sc, &ContactLaw { friction: FrictionModel::Sliding, ..sc.contact });
    let i = &sliding.impacts[0];
    let [a, b, _] = i.abc.unwrap();
    let s = i.g_ha.signum();
    println!("A - s mu B = {:.4}; assumed sliding: {:?}", a - s * sc.contact.mu * b, i.notes);
    assert!(a - s * sc.contact.mu * b < 0.0);
    assert!(i.notes.iter().any(|n| matches!(n, impact_xcheck::trace::ImpactNote::NegativeNormalImpulse { .. })));
    let coulomb = simulate(&sc);
    let c = &coulomb.impacts[0];
    println!("coulomb: Lambda_NC {:?}, Lambda_HC {:?}, regime {}", c.lambda_nc, c.lambda_hc, c.regime);
    assert_eq!(c.regime, impact_xcheck::model::Regime::SlipStick);
    assert!(c.lambda_nc.unwrap() > 0.0 && c.lambda_ne.unwrap() > 0.0);
    assert!(c.g_ne > 0.0 && c.g_he.abs() < 1e-12);
    assert!(c.notes.is_empty(), "{:?}", c.notes);
}

const FLIGHT: &str = r#"
name = "flight"
duration = DURATION
[body]
mass = 1.0
inertia = 0.1
position = [0.0, 100.0]
velocity = [1.0, 30.0]
angular_velocity = 3.0
shape = { kind = "box", half_extents = [0.5, 0.2] }
[[obstacles]]
name = "wall"
kind = "line"
point = [-50.0, 0.0]
direction = [0.0, 1.0]
[contact]
law = "newton"
friction = "none"
restitution = 1.0
"#;

#[test]
fn free_flight_costs_events_not_time() {
    // A spinning box flying away from a wall: no impact in 1 s or in 100 s.
    let short = simulate(&parse(&FLIGHT.replace("DURATION", "1.0")));
    let long = simulate(&parse(&FLIGHT.replace("DURATION", "100.0")));
    println!("searches: 1 s -> {}, 100 s -> {}", short.stats.searches, long.stats.searches);
    assert!(short.impacts.is_empty() && long.impacts.is_empty());
    assert_eq!(short.stats.searches, long.stats.searches);
    let s = long.trajectory.state_at(100.0);
    assert!((s.position.y - (100.0 + 30.0 * 100.0 - 0.5 * 9.81 * 1e4)).abs() < 1e-9);
}

#[test]
fn rk4_agrees_with_closed_form_up_to_event_detection() {
    let exact = simulate(&scene("paper-fitted-newton-frictionless"));
    for h in [1e-2, 1e-3, 1e-4] {
        let text = std::fs::read_to_string(root().join("reference/scenes/paper-fitted-newton-frictionless.toml"))
            .unwrap()
            + &format!("\n[analytic]\nflight = \"rk4\"\nrk4_step = {h}\n");
        let rk = simulate(&parse(&text));
        assert_eq!(rk.impacts.len(), exact.impacts.len());
        let dt = rk.impacts.iter().zip(&exact.impacts).map(|(a, b)| (a.t - b.t).abs()).fold(0.0, f64::max);
        let dl =
            rk.impacts.iter().zip(&exact.impacts).map(|(a, b)| (a.lambda_n - b.lambda_n).abs()).fold(0.0, f64::max);
        println!(
            "rk4 h = {h:.0e}: {} steps, worst impact-time error {dt:.2e} s, impulse {dl:.2e} N s",
            rk.stats.rk4_steps
        );
        assert!(dt < 1e-9 && dl < 1e-6);
    }
}

#[test]
fn grazing_approach_is_found() {
    // A disk thrown up under g = 1 towards a ceiling: its apex is 0.5 m up, so a ceiling gap of 0.5 m + 1 nm is
    // never touched, and one of 0.5 m - 1 nm is hit with approach speed sqrt(2 g 1e-9) = 4.5e-5 m/s.
    let base = r#"
name = "graze"
duration = 2.0
gravity = [0.0, -1.0]
[body]
mass = 1.0
inertia = 0.5
position = [0.0, 0.0]
velocity = [1.0, 1.0]
shape = { kind = "circle", radius = 1.0 }
[[obstacles]]
name = "ceiling"
kind = "line"
point = [0.0, CEILING]
direction = [1.0, 0.0]
[contact]
law = "newton"
friction = "none"
restitution = 1.0
"#;
    let miss = simulate(&parse(&base.replace("CEILING", "1.500000001")));
    println!("gap 0.5 m + 1 nm: {} impacts", miss.impacts.len());
    assert_eq!(miss.impacts.len(), 0);
    let hit = simulate(&parse(&base.replace("CEILING", "1.499999999")));
    let i = &hit.impacts[0];
    let (d, v0) = (0.5 - 1e-9, 1.0f64);
    let t_exact = v0 - (v0 * v0 - 2.0 * d).sqrt(); // d = v0 t - t^2 / 2
    println!("gap 0.5 m - 1 nm: t = {:.12} (exact {t_exact:.12}), gNA = {:.3e}", i.t, i.g_na);
    assert!((i.t - t_exact).abs() < 1e-9, "a near-double root is located to the precision f64 allows");
    assert!((i.g_na + (2.0f64 * 1e-9).sqrt()).abs() < 1e-8);
    // The same graze by a corner, tracked by bound-stepping: a square standing on a corner (its top corner
    // sqrt(2) above the centre of mass).
    let boxed = base
        .replace(r#"{ kind = "circle", radius = 1.0 }"#, r#"{ kind = "box", half_extents = [1.0, 1.0] }"#)
        .replace("position = [0.0, 0.0]", "position = [0.0, 0.0]\nangle = 0.7853981633974483");
    let ceiling = |d: f64| format!("{:.15}", 0.5 + 2f64.sqrt() + d);
    let hit = simulate(&parse(&boxed.replace("CEILING", &ceiling(-1e-9))));
    println!("corner graze: {:?}", hit.impacts.iter().map(|i| (i.t, i.g_na, i.feature.clone())).collect::<Vec<_>>());
    assert_eq!(hit.impacts.len(), 1);
    assert!((hit.impacts[0].t - t_exact).abs() < 1e-8);
    let miss = simulate(&parse(&boxed.replace("CEILING", &ceiling(1e-9))));
    assert_eq!(miss.impacts.len(), 0);
}

#[test]
fn a_tumbling_parabola_touching_at_its_end_point() {
    // The dome, chord down 0.3 m above a floor, turning: the first contact is an end point of the arc.
    let text = r#"
name = "tumble"
duration = 1.0
[body]
mass = 10.0
inertia = 30.0
position = [0.0, 0.3]
angle = 0.0
angular_velocity = 0.3
shape = { kind = "parabola", p1 = 2.0, p2 = 2.0, half_width = 1.0 }
[[obstacles]]
name = "floor"
kind = "line"
point = [0.0, 0.0]
direction = [1.0, 0.0]
[contact]
law = "newton"
friction = "none"
restitution = 0.5
"#;
    let run = simulate(&parse(text));
    let i = &run.impacts[0];
    println!("{i:?}");
    assert!(matches!(i.feature[..], [impact_xcheck::model::Feature::Vertex(_)]));
    // At the impact the vertex is exactly on the floor.
    assert!(i.point[1].abs() < 1e-11);
}

/// Regression (issue 29): the box landing flat bounces on both corners at once, each bounce with `e` times the
/// last approach speed. Its late bounces (13-21, approach speeds 5e-4 down to 2e-6 m/s) were 1e-9 to 1.3e-8 off
/// in impulse: their times were located to 1e-13 s by bisection on a gap with round-off, which at 2e-6 m/s is
/// 5e-7 of the speed. A corner of a body that does not turn moves on a parabola, so its root is closed-form.
#[test]
fn box_flat_landing_every_bounce_is_e_times_the_last_to_1e_9() {
    let sc = scene("box-flat-landing");
    let (e, g, m) = (sc.contact.restitution, -sc.gravity.y, sc.body.mass);
    let h = sc.initial.position.y - 0.25; // half height 0.25 m, floor at y = 0
    let v1 = (2.0 * g * h).sqrt();
    let run = simulate(&sc);
    assert!(run.impacts.len() >= 21, "{} impacts", run.impacts.len());
    let (mut t, mut worst) = ((2.0 * h / g).sqrt(), [0.0f64; 3]);
    for (k, imp) in run.impacts.iter().take(21).enumerate() {
        // Approach speed v_k = e^(k-1) v_1, impulse (1 + e) m v_k, flight between bounces 2 e v_k / g.
        let v = v1 * e.powi(k as i32);
        if k > 0 {
            t += 2.0 * v / g;
        }
        let errors = [(imp.g_na + v) / v, (imp.lambda_n - (1.0 + e) * m * v) / ((1.0 + e) * m * v), imp.t - t];
        if k == 0 || k >= 12 {
            println!(
                "bounce {:2}: v {v:.3e} m/s, approach {:+.1e}, impulse {:+.1e} (relative), time {:+.1e} s",
                k + 1,
                errors[0],
                errors[1],
                errors[2]
            );
        }
        for (w, x) in worst.iter_mut().zip(errors) {
            *w = w.max(x.abs());
        }
    }
    println!("worst over 21 bounces: approach {:.1e}, impulse {:.1e}, time {:.1e} s", worst[0], worst[1], worst[2]);
    assert!(worst[0] < 1e-9 && worst[1] < 1e-9, "the exact side's stated accuracy: {worst:?}");
    assert!(worst[2] < 1e-12, "impact times to 1e-12 s: {worst:?}");
}
