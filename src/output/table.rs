//! Plain-text impact tables for the terminal.

use std::fmt::Write;

use crate::trace::ImpactRecord;

/// Formats impacts as a fixed-width table, one row per impact.
pub fn impact_table(impacts: &[ImpactRecord]) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "  {:>3} {:>12} {:<16} {:>9} {:>9} {:>10} {:>10} {:>10} {:>10} {:>9} {:>9} {:>11} {:<13}",
        "#", "t [s]", "obstacle", "gNA", "gHA", "LNC", "LHC", "LNE", "LHE", "gNE", "gHE", "dT [J]", "regime"
    );
    let opt = |v: Option<f64>| v.map_or("-".to_string(), |x| format!("{x:.4}"));
    for (i, m) in impacts.iter().enumerate() {
        let _ = writeln!(
            s,
            "  {:>3} {:>12.9} {:<16} {:>9.4} {:>9.4} {:>10} {:>10} {:>10} {:>10} {:>9.4} {:>9.4} {:>11.4} {:<13}{}",
            i + 1,
            m.t,
            truncate(&m.obstacle, 16),
            m.g_na,
            m.g_ha,
            opt(m.lambda_nc),
            opt(m.lambda_hc),
            opt(m.lambda_ne),
            opt(m.lambda_he),
            m.g_ne,
            m.g_he,
            m.delta_energy,
            m.regime,
            if m.warnings.is_empty() { String::new() } else { format!("  ! {}", m.warnings.join("; ")) }
        );
    }
    s
}

fn truncate(s: &str, n: usize) -> String {
    if s.chars().count() <= n {
        s.to_string()
    } else {
        s.chars().take(n - 1).collect::<String>() + "~"
    }
}
