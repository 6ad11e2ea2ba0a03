//! Probe.
use crate::common::reference_scene;
use impact_xcheck::analytic;
use impact_xcheck::engine::{simulate, simulate_box2d, EngineOptions};

#[test]
fn probe() {
    for name in ["paper-newton-frictionless", "box-flat-landing", "disk-oblique-slip", "damper-wedge-vibrating"] {
        let sc = reference_scene(name);
        let t0 = std::time::Instant::now();
        let r = simulate_box2d(&sc, &EngineOptions { record_samples: true, ..Default::default() });
        println!("box2d run {:?}", t0.elapsed());
        let t0 = std::time::Instant::now();
        let _ = simulate(&sc, &EngineOptions { record_samples: true, ..Default::default() });
        println!("rapier run {:?}", t0.elapsed());
        let a = analytic::simulate(&sc);
        let q = simulate(&sc, &EngineOptions::default());
        println!(
            "== {name}: steps {} warnings {:?} shape {:?} maxpen {:.3e}",
            r.steps, r.warnings, r.shape, r.max_penetration
        );
        for (k, i) in r.impacts.iter().enumerate() {
            let d = &r.impact_details[k];
            println!("box2d t {:.4} {} g_na {:.5} g_ha {:.5} g_ne {:.5} g_he {:.5} ln {:.5} lh {:.5} steps {} pen {:.2e} {:?}", i.t, i.obstacle, i.g_na, i.g_ha, i.g_ne, i.g_he, i.lambda_n, i.lambda_h, d.steps, d.penetration, i.warnings);
        }
        for i in q.impacts.iter() {
            println!(
                "rapier t {:.4} {} g_na {:.5} g_ha {:.5} g_ne {:.5} g_he {:.5} ln {:.5} lh {:.5}",
                i.t, i.obstacle, i.g_na, i.g_ha, i.g_ne, i.g_he, i.lambda_n, i.lambda_h
            );
        }
        for i in a.impacts.iter().take(6) {
            println!(
                "exact t {:.4} {} g_na {:.5} g_ha {:.5} g_ne {:.5} g_he {:.5} ln {:.5} lh {:.5}",
                i.t, i.obstacle, i.g_na, i.g_ha, i.g_ne, i.g_he, i.lambda_n, i.lambda_h
            );
        }
        println!("final box2d {:?}\nfinal exact {:?}", r.final_state, a.final_state);
        println!("phases {:?}", r.contact.phases);
    }
}

#[test]
fn probe_first() {
    let mut sc = reference_scene("paper-newton-frictionless");
    sc.duration = 0.341;
    let r = simulate_box2d(&sc, &EngineOptions { record_samples: true, ..Default::default() });
    for s in &r.samples[335..] {
        println!("{:?}", s);
    }
}
