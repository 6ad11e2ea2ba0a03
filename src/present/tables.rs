//! Plain-text impact tables for the terminal.

use std::fmt::Write;

use super::number::fixed;
use crate::trace::ImpactRecord;

/// A table's signed column: `+` before a positive number, as `{:+}` writes it, and none before zero.
fn signed(s: String) -> String {
    if s.starts_with('-') || s.bytes().all(|b| b == b'0' || b == b'.') {
        s
    } else {
        format!("+{s}")
    }
}

/// Formats impacts as a fixed-width table, one row per impact.
pub fn impact_table(impacts: &[ImpactRecord]) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "  {:>3} {:>12} {:<16} {:>9} {:>9} {:>10} {:>10} {:>10} {:>10} {:>9} {:>9} {:>11} {:<13}",
        "#", "t [s]", "obstacle", "gNA", "gHA", "LNC", "LHC", "LNE", "LHE", "gNE", "gHE", "dT [J]", "regime"
    );
    let f4 = |x: f64| fixed(x, 4);
    let opt = |v: Option<f64>| v.map_or("-".to_string(), f4);
    for (i, m) in impacts.iter().enumerate() {
        let _ = writeln!(
            s,
            "  {:>3} {:>12} {:<16} {:>9} {:>9} {:>10} {:>10} {:>10} {:>10} {:>9} {:>9} {:>11} {:<13}{}",
            i + 1,
            fixed(m.t, 9),
            truncate(&m.obstacle, 16),
            f4(m.g_na),
            f4(m.g_ha),
            opt(m.lambda_nc),
            opt(m.lambda_hc),
            opt(m.lambda_ne),
            opt(m.lambda_he),
            f4(m.g_ne),
            f4(m.g_he),
            f4(m.delta_energy),
            m.regime,
            if m.notes.is_empty() { String::new() } else { format!("  ! {}", super::notes::joined(&m.notes)) }
        );
    }
    s
}

fn truncate(s: &str, n: usize) -> String {
    // Names come from scene files: control characters are shown escaped, never sent to the terminal.
    let s = &super::text::printable(s);
    if s.chars().count() <= n {
        s.to_string()
    } else {
        s.chars().take(n - 1).collect::<String>() + "~"
    }
}

/// Each engine beside its like-for-like reference.
pub fn side_by_side(r: &crate::sides::RunResult) -> String {
    r.engines.iter().map(|side| engine_beside_reference(r, side)).collect()
}

/// One engine beside its like-for-like reference, one row per paired impact, then the unpaired ones.
fn engine_beside_reference(r: &crate::sides::RunResult, side: &crate::sides::EngineSide) -> String {
    let (engine, cmp) = (&side.run, &side.comparison);
    let reference = &r.reference;
    let mut s = String::new();
    let law = &cmp.reference;
    let _ = writeln!(
        s,
        "  {} ({}) vs reference ({} law, {} friction):",
        side.engine,
        super::words::settings(side.engine, &r.scene),
        law.law.name(),
        law.friction.name()
    );
    let _ = writeln!(
        s,
        "  {:>3} {:<16} {:>11} {:>11} {:>9} {:>10} {:>10} {:>10} {:>10} {:>8} {:>8}",
        "#", "obstacle", "t ref", "t engine", "dt [ms]", "LN ref", "LN eng", "LH ref", "LH eng", "gNE ref", "gNE eng"
    );
    let f4 = |x: f64| fixed(x, 4);
    for (k, p) in cmp.pairs.iter().enumerate() {
        let (a, e) = (&reference.impacts[p.analytic], &engine.impacts[p.engine]);
        let _ = writeln!(
            s,
            "  {:>3} {:<16} {:>11} {:>11} {:>9} {:>10} {:>10} {:>10} {:>10} {:>8} {:>8}",
            k + 1,
            truncate(&a.obstacle, 16),
            fixed(a.t, 6),
            fixed(e.t, 6),
            signed(fixed(1e3 * p.errors.time_error, 3)),
            f4(a.lambda_n),
            f4(e.lambda_n),
            f4(a.lambda_h),
            f4(e.lambda_h),
            f4(a.g_ne),
            f4(e.g_ne)
        );
    }
    for m in &cmp.missing {
        let _ = writeln!(
            s,
            "  missing in the engine: reference impact at t = {:.6} s on '{}'",
            m.t,
            super::text::printable(&m.obstacle)
        );
    }
    for x in &cmp.extra {
        let _ = writeln!(
            s,
            "  extra in the engine: impact at t = {:.6} s on '{}'",
            x.t,
            super::text::printable(&x.obstacle)
        );
    }
    let sh = &engine.shape;
    let _ = writeln!(
        s,
        "  collision shape: {} ({} vertices), area error {:+.3e}, polar-moment error {:+.3e} (relative)",
        sh.kind, sh.vertices, sh.area_error, sh.inertia_error
    );
    let m = &cmp.run;
    let _ = writeln!(
        s,
        "  trajectory: position error max {:.3e} m (rms {:.3e}), angle max {:.3e} rad, diverged {}, \
         penetration max {:.3e} m, energy drift engine {:+.4e} J vs reference {:+.4e} J",
        m.position_error_max,
        m.position_error_rms,
        m.angle_error_max,
        m.divergence_time.map_or("never".to_string(), |t| format!("at {t:.4} s")),
        m.max_penetration,
        m.energy_drift_engine,
        m.energy_drift_reference
    );
    s
}
