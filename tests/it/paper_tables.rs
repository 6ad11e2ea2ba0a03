//! The paper's Tables 2-6 against the impact maps and the two readings of its example.

use std::path::PathBuf;

use impact_xcheck::report::paper::{load_all, PaperTable};
use nalgebra::{Matrix2, Point2, Vector2};

use impact_xcheck::analytic::laws::resolve;
use impact_xcheck::analytic::simulate;
use impact_xcheck::geometry::proximity::contact_frame;
use impact_xcheck::model::BodyState;
use impact_xcheck::model::{ContactLaw, FrictionModel, ImpactLaw};
use impact_xcheck::Scene;

use PaperTable as Table;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn tables() -> Vec<Table> {
    let all = load_all(&root().join("reference/paper")).unwrap();
    all.into_iter().filter(|t| (2..=6).contains(&t.table)).collect()
}

fn scene(name: &str) -> Scene {
    Scene::load(&root().join(format!("reference/scenes/{name}.toml"))).unwrap()
}

/// `A, B, C` implied by three printed first-impact impulses and the printed velocities:
/// Table 2 `Lambda_NC = -g_NA/A`, Table 4 `Lambda_NC = -g_NA/(A - mu B)`, Table 3 the adherence solve.
fn implied_abc(t: &[Table]) -> (f64, f64, f64) {
    let first = |n: u32| &t.iter().find(|x| x.table == n).unwrap().impacts[0];
    let (gn, gh) = (first(2).g_na, first(2).g_ha);
    let a = -gn / first(2).lambda_nc;
    let b = 2.0 * (a + gn / first(4).lambda_nc); // mu = 0.5
    let l = first(3).lambda_nc; // l (A C - B^2) = B gh - C gn
    let c = (b * gh + l * b * b) / (l * a + gn);
    (a, b, c)
}

#[test]
fn impact_maps_reproduce_every_first_impact_impulse() {
    let t = tables();
    let (a, b, c) = implied_abc(&t);
    println!("implied A = {a:.6}, B = {b:.6}, C = {c:.6}");
    // One contact point explains them: B^2 = (A - 1/m)(C - 1/m) within the print's rounding.
    let m = 10.0;
    println!("B^2 = {:.6e}, (A - 1/m)(C - 1/m) = {:.6e}", b * b, (a - 1.0 / m) * (c - 1.0 / m));
    assert!((b * b - (a - 1.0 / m) * (c - 1.0 / m)).abs() < 0.02 * b * b);
    let g = Matrix2::new(a, b, b, c);
    let mut checked = 0;
    for tab in &t {
        let row = &tab.impacts[0];
        let law = ContactLaw { law: tab.law, friction: tab.friction, restitution: 1.0, mu: tab.mu.unwrap_or(0.5) };
        let out = resolve(&law, &g, &Vector2::new(row.g_na, row.g_ha));
        println!(
            "Table {}: Lambda_NC {:.3} (paper {:.2}), Lambda_HC {:.3} (paper {:?})",
            tab.table, out.compression.x, row.lambda_nc, out.compression.y, row.lambda_hc
        );
        assert!((out.compression.x - row.lambda_nc).abs() <= 0.01, "Table {} Lambda_NC", tab.table);
        if let Some(h) = row.lambda_hc {
            assert!((out.compression.y - h).abs() <= 0.01, "Table {} Lambda_HC", tab.table);
            checked += 1;
        }
        checked += 1;
    }
    assert_eq!(checked, 9);
}

#[test]
fn the_paper_closed_forms_as_corrected_match_the_maps() {
    // Sections 4.1-4.2.4 written out literally (typos fixed as in reference/README.md), for a G with B != 0.
    let (a, b, c) = (0.108638, 0.020204, 0.147009);
    let g = Matrix2::new(a, b, b, c);
    let (gna, gha, e, mu) = (-6.93, 6.56, 0.8, 0.5);
    let run = |law, friction| resolve(&ContactLaw { law, friction, restitution: e, mu }, &g, &Vector2::new(gna, gha));
    // 4.1: Lambda_NC = -gNA/A; Newton and Poisson coincide without friction.
    for law in [ImpactLaw::Newton, ImpactLaw::Poisson, ImpactLaw::Stronge] {
        let o = run(law, FrictionModel::None);
        assert!((o.compression.x + gna / a).abs() < 1e-12);
        assert!((o.velocity_e.x + e * gna).abs() < 1e-12, "{law:?}: gNE = -e gNA");
    }
    // 4.2.1: adherence, Newton.
    let det = c * a - b * b;
    let lnc = (b * gha - c * gna) / det;
    let lhc = -(a * lnc + gna) / b;
    let o = run(ImpactLaw::Newton, FrictionModel::Adherence);
    assert!((o.compression.x - lnc).abs() < 1e-10 && (o.compression.y - lhc).abs() < 1e-10);
    assert!((o.velocity_e.x + e * gna).abs() < 1e-12 && o.velocity_e.y.abs() < 1e-12);
    // 4.2.3: adherence, Poisson: Lambda_NE = e Lambda_NC, Lambda_HE = -B Lambda_NE / C (eq. (20)).
    let o = run(ImpactLaw::Poisson, FrictionModel::Adherence);
    assert!((o.expansion.x - e * lnc).abs() < 1e-10);
    assert!((o.expansion.y + b * o.expansion.x / c).abs() < 1e-10);
    assert!((o.velocity_e.x - (a * o.expansion.x + b * o.expansion.y)).abs() < 1e-10);
    // 4.2.2: sliding, Newton: Lambda_NC = -gNA/(A - mu B), Lambda_NE = -e gNA/(A - mu B).
    let o = run(ImpactLaw::Newton, FrictionModel::Sliding);
    let k = a - mu * b;
    assert!((o.compression.x + gna / k).abs() < 1e-10);
    assert!((o.compression.y + mu * o.compression.x).abs() < 1e-12);
    assert!((o.velocity_c.y - (b * o.compression.x + c * o.compression.y + gha)).abs() < 1e-12);
    assert!((o.expansion.x + e * gna / k).abs() < 1e-10);
    // 4.2.4: sliding, Poisson: Lambda_NE = e Lambda_NC -- identical to Newton's under constant slip.
    let p = run(ImpactLaw::Poisson, FrictionModel::Sliding);
    assert!((p.expansion.x - e * p.compression.x).abs() < 1e-12);
    assert!((p.expansion.x - o.expansion.x).abs() < 1e-10);
    println!("Newton-sliding and Poisson-sliding: Lambda_NE {} vs {}", o.expansion.x, p.expansion.x);
}

/// Corrected eq. (9)-(10) for the dome and the line y = a x + b with the body below it, `q = (x, y, phi)`.
fn paper_gap_and_directions(p1: f64, p2: f64, a: f64, b: f64, s: &BodyState) -> (f64, [f64; 3], [f64; 3]) {
    let (sn, cs) = s.angle.sin_cos();
    let k = (1.0 + a * a).sqrt();
    let sigma = (sn - a * cs) / (2.0 * p1 * (a * sn + cs)); // tangency, eq. (1)-(2)
    let y_b = p2 - p1 * sigma * sigma;
    let gap = (b - s.position.y + a * s.position.x + sigma * (a * cs - sn) - y_b * (a * sn + cs)) / k;
    let w_n = [a / k, -1.0 / k, (-sigma * (a * sn + cs) - y_b * (a * cs - sn)) / k];
    let w_h = [1.0 / k, a / k, (sigma * (a * cs - sn) - y_b * (a * sn + cs)) / k];
    // The printed omega_N phi entry, valid at the tangent point:
    let printed = (1.0 / (2.0 * p1) + p1 * sigma * sigma - p2) * (a * cs - sn) / k;
    assert!((printed - w_n[2]).abs() < 1e-12, "printed omega_N phi entry {printed} vs {}", w_n[2]);
    (gap, w_n, w_h)
}

#[test]
fn geometry_matches_the_corrected_equations_9_and_10() {
    let sc = scene("paper-newton-frictionless");
    let line = &sc.obstacles[0];
    let (a, b) = (2.5, 5.1942);
    let mut worst: f64 = 0.0;
    for i in 0..40 {
        let phi = -0.6 + 0.03 * i as f64;
        let st = BodyState {
            position: Point2::new(5.0 - 0.01 * i as f64, 8.0 - 0.02 * i as f64),
            angle: phi,
            velocity: Vector2::zeros(),
            omega: 0.0,
        };
        let (feature, frame) = contact_frame(&sc.body.shape, &st, line);
        if feature != impact_xcheck::model::Feature::Arc {
            continue;
        }
        let (gap, w_n, w_h) = paper_gap_and_directions(2.0, 2.0, a, b, &st);
        let (wn, wh) = (frame.w_n(), frame.w_h());
        let err = std::iter::once((frame.gap - gap).abs())
            .chain((0..3).map(|k| (wn[k] - w_n[k]).abs()))
            .chain((0..3).map(|k| (wh[k] - w_h[k]).abs()))
            .fold(0.0, f64::max);
        worst = worst.max(err);
    }
    println!("largest difference between geometry and corrected eq. (9)-(10): {worst:.2e}");
    assert!(worst < 1e-12);
}

#[test]
fn first_impact_time_and_velocities_match_every_table_in_both_readings() {
    for tab in tables() {
        for name in [&tab.scene, &tab.fitted_scene] {
            let run = simulate(&scene(name));
            let (i, p) = (&run.impacts[0], &tab.impacts[0]);
            println!("{name}: t {:.4} ({}), gNA {:.4} ({}), gHA {:.4} ({})", i.t, p.t, i.g_na, p.g_na, i.g_ha, p.g_ha);
            assert_eq!(i.obstacle, p.obstacle);
            assert!((i.t - p.t).abs() <= 0.01);
            assert!((i.g_na - p.g_na).abs() <= 0.01);
            assert!((i.g_ha - p.g_ha).abs() <= 0.01);
        }
    }
}

#[test]
fn fitted_reading_comes_close_to_table_2() {
    let tab = tables().into_iter().find(|t| t.table == 2).unwrap();
    let run = simulate(&scene(&tab.fitted_scene));
    assert_eq!(run.impacts.len(), 3, "Table 2 has three impacts in 1 s");
    let mut worst: f64 = 0.0;
    for (k, (i, p)) in run.impacts.iter().zip(&tab.impacts).enumerate() {
        assert_eq!(i.obstacle, p.obstacle, "impact {}", k + 1);
        let rel = |ours: f64, paper: f64| (ours - paper) / paper.abs();
        let d = [
            ("t", i.t, p.t),
            ("gNA", i.g_na, p.g_na),
            ("gHA", i.g_ha, p.g_ha),
            ("LNC", i.lambda_nc.unwrap(), p.lambda_nc),
        ];
        for (what, ours, paper) in d {
            println!(
                "impact {}: {what:>3} ours {ours:9.4} paper {paper:8.2}  deviation {:+6.2} %",
                k + 1,
                100.0 * rel(ours, paper)
            );
            worst = worst.max(rel(ours, paper).abs());
        }
    }
    println!("worst deviation {:.2} %", 100.0 * worst);
    // The fitted reading is about 1-5 % off on the later impacts (reference/README.md); 6 % bounds it.
    assert!(worst < 0.06);
}

#[test]
fn the_printed_reading_gives_the_printed_dome_effective_mass() {
    // reference/README.md: the printed dome touches at (-0.625, 1.219) with A, B, C = 0.1270, 0.0310, 0.1356.
    let run = simulate(&scene("paper-newton-frictionless"));
    let abc = run.impacts[0].abc.unwrap();
    println!("as printed: A, B, C = {abc:?}, Lambda_NC = {:?}", run.impacts[0].lambda_nc);
    assert!((abc[0] - 0.1270).abs() < 5e-4 && (abc[1] - 0.0310).abs() < 5e-4 && (abc[2] - 0.1356).abs() < 5e-4);
    assert!((run.impacts[0].lambda_nc.unwrap() - 54.60).abs() < 0.01);
}
