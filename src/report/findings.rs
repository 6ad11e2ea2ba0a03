//! The findings section: sentences written from the numbers of one run, saying where the engine differs from
//! the like-for-like law and by how much, and where the laws differ among themselves.

use crate::pipeline::RunResult;

fn pct(x: f64) -> String {
    format!("{:+.1} %", 100.0 * x)
}

/// Findings of one scene, most important first.
pub fn findings(r: &RunResult) -> Vec<String> {
    let mut out = Vec::new();
    let sc = &r.scene;
    if let (Some(e), Some(c)) = (&r.engine, &r.comparison) {
        let law = &c.reference;
        out.push(format!(
            "The engine is compared with the exact {} law with {} friction (e = {}, mu = {}), the like-for-like \
             reference for rapier's Newton-type velocity law; {} of {} reference impacts are paired, {} missing, {} extra.",
            law.law.name(),
            law.friction.name(),
            law.restitution,
            law.mu,
            c.pairs.len(),
            r.reference.impacts.iter().filter(|i| i.t <= c.horizon).count(),
            c.missing.len(),
            c.extra.len()
        ));
        if let Some(p) = c.pairs.first() {
            let (a, g) = (&r.reference.impacts[p.analytic], &e.impacts[p.engine]);
            out.push(format!(
                "First impact ({}): the engine's starts {:.3} ms {} the exact time {:.6} s (impacts begin in the step \
                 that ends in contact); normal impulse {} ({:.4} vs {:.4} N s), normal separation velocity {:+.4} m/s.",
                a.obstacle,
                1e3 * p.errors.time_error.abs(),
                if p.errors.time_error <= 0.0 { "before" } else { "after" },
                a.t,
                pct(p.errors.lambda_n_rel_error),
                g.lambda_n,
                a.lambda_n,
                p.errors.g_ne_error
            ));
            if law.mu > 0.0 && a.lambda_h.abs() > 0.05 * a.lambda_n {
                let ratio = g.lambda_h / a.lambda_h;
                let restitution_pass = 1.0 / (1.0 + law.restitution);
                let why = if a.regime == "slip" && (ratio - restitution_pass).abs() < 0.05 {
                    format!(
                        " The exact impact slips throughout, so Coulomb gives -mu Lambda_N; the engine's ratio {:.3} \
                         matches 1/(1+e) = {:.3}: rapier applies restitution in an end-of-step pass without friction, \
                         so only the compression impulse carries friction.",
                        ratio, restitution_pass
                    )
                } else {
                    format!(" The exact impact's regime is {}; the engine/exact ratio is {:.3}.", a.regime, ratio)
                };
                out.push(format!(
                    "Friction impulse of the first impact: engine {:.4} N s, exact {:.4} N s ({}).{}",
                    g.lambda_h,
                    a.lambda_h,
                    pct((g.lambda_h - a.lambda_h) / a.lambda_h),
                    why
                ));
            }
            if a.feature.as_deref().is_some_and(|f| f.contains('+')) {
                let after = e.samples.iter().find(|s| s.t > g.t + 0.01);
                let exact_after = r.reference.trajectory.state_at(a.t + 1e-9);
                if let Some(s) = after {
                    out.push(format!(
                        "Simultaneous contacts ({}): the exact impact leaves the body spinning at {:.2e} rad/s; the \
                         engine, at {:.3} rad/s 10 ms later, with gN'_E/gN'_A = {:.3} instead of {:.3}.",
                        a.feature.as_deref().unwrap_or(""),
                        exact_after.omega,
                        s.angular_velocity,
                        -g.g_ne / g.g_na,
                        -a.g_ne / a.g_na
                    ));
                }
            }
        }
        let m = &c.run;
        out.push(format!(
            "Trajectory: the centre of mass differs by at most {:.3e} m (RMS {:.3e} m), the angle by {:.3e} rad; the \
             runs {}. Largest penetration of the exact shape at the engine's pose: {:.3e} m. Energy change over the \
             run: engine {:+.4e} J, exact {:+.4e} J.",
            m.position_error_max,
            m.position_error_rms,
            m.angle_error_max,
            m.divergence_time
                .map_or("never part by more than 1 cm".into(), |t| format!("part by 1 cm at t = {t:.4} s")),
            m.max_penetration,
            m.energy_drift_engine,
            m.energy_drift_reference
        ));
        if e.shape.vertices > 4 {
            out.push(format!(
                "The engine's collision polygon has {} vertices: area {} and polar moment {} against the exact shape.",
                e.shape.vertices,
                pct(e.shape.area_error),
                pct(e.shape.inertia_error)
            ));
        }
    }
    // How the laws differ on the first impact.
    let firsts: Vec<_> = r.laws.iter().filter_map(|a| a.impacts.first().map(|i| (a, i))).collect();
    if firsts.len() > 1 {
        let (lo, hi) = firsts
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), (_, i)| (l.min(i.lambda_n), h.max(i.lambda_n)));
        let gains: Vec<String> = firsts
            .iter()
            .filter(|(_, i)| i.delta_energy > 1e-9 * i.lambda_n.abs().max(1.0))
            .map(|(a, i)| format!("{}/{} ({:+.4} J)", a.law.law.name(), a.law.friction.name(), i.delta_energy))
            .collect();
        out.push(format!(
            "Across the {} laws and friction models, the first impact's normal impulse ranges from {:.4} to {:.4} N s{}.{}",
            firsts.len(),
            lo,
            hi,
            if hi - lo < 1e-9 * hi.abs().max(1.0) { " (they coincide)" } else { "" },
            if gains.is_empty() { String::new() } else { format!(" Energy gained by: {}.", gains.join(", ")) }
        ));
    }
    let warned: Vec<String> = r.analytic.impacts.iter().flat_map(|i| i.warnings.iter().cloned()).collect();
    if !warned.is_empty() {
        out.push(format!(
            "The scene's own law ({} / {}) is flagged: {}.",
            sc.contact.law.name(),
            sc.contact.friction.name(),
            warned.join("; ")
        ));
    }
    out
}
