//! The CI gate: tells agreement with exact mechanics from a known deviation from a regression.
//!
//! - [`agreement`]: what agreement means, one bound per [`Metric`] in the scene's own units
//!   (`reference/agreement.toml`, every bound with its physical reason);
//! - [`deviations`]: where the pinned engine is outside agreement, the value and band recorded by
//!   `xcheck check --accept` and the finding people wrote (`reference/deviations.toml`);
//! - [`verdict`]: each metric judged `agrees`, `known deviation`, `improved`, `new deviation` or `regressed`;
//! - [`accept`]: rewrites the records from fresh measurements, keeping comments and findings;
//! - [`render`]: terminal lines, JUnit XML and Markdown; [`diff`]: two result folders side by side.

pub mod accept;
pub mod agreement;
pub mod deviations;
pub mod diff;
pub mod metric;
pub mod render;
pub mod verdict;

pub use agreement::{Agreement, GateFileError};
pub use deviations::{Deviations, Finding, Record};
pub use metric::{Measurement, Metric, Unit};
pub use verdict::{evaluate, Status, Verdict};

/// The agreement and deviation files together: everything a verdict needs besides the measurement.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Gate {
    /// The agreement bounds (`reference/agreement.toml`).
    pub agreement: Agreement,
    /// The recorded deviations and their findings (`reference/deviations.toml`).
    pub deviations: Deviations,
}

impl Gate {
    /// Loads both files (a deviations file that does not exist has no records).
    pub fn load(agreement: &std::path::Path, deviations: &std::path::Path) -> Result<Gate, GateFileError> {
        Ok(Gate { agreement: Agreement::load(agreement)?, deviations: Deviations::load(deviations)? })
    }

    /// Judges one scene's comparison.
    pub fn evaluate(&self, scene: &str, c: &crate::compare::Comparison) -> Vec<Verdict> {
        verdict::evaluate(scene, c, &self.agreement, &self.deviations)
    }

    /// Records whose finding is not written yet, as `(scene, metric)`.
    pub fn undocumented(&self) -> Vec<(String, Metric)> {
        self.deviations.records.iter().filter(|(_, r)| r.finding.trim().is_empty()).map(|(k, _)| k.clone()).collect()
    }

    /// The finding text of a verdict's record, if it has one.
    pub fn finding_text(&self, v: &Verdict) -> Option<&str> {
        v.finding.as_deref().and_then(|id| self.deviations.findings.get(id)).map(|f| f.text.as_str())
    }
}

/// Every metric's name, for error messages.
pub(crate) fn metric_names() -> String {
    Metric::ALL.iter().map(|m| m.name()).collect::<Vec<_>>().join(", ")
}

/// A number for people: 3 significant digits, scientific outside [1e-3, 1e5); what would print as 0 is 0.
pub fn fmt_num(x: f64) -> String {
    if x.is_nan() {
        return "NaN".into();
    }
    if x.is_infinite() {
        return if x > 0.0 { "inf".into() } else { "-inf".into() };
    }
    let a = x.abs();
    if a < 1e-12 {
        "0".into()
    } else if !(1e-3..1e5).contains(&a) {
        format!("{x:.2e}")
    } else {
        let digits = (2 - a.log10().floor() as i32).max(0) as usize;
        let s = format!("{x:.digits$}");
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        }
    }
}

/// A ratio as a percentage for people ("33.3 %", "1.4 %", "9330 %").
pub fn fmt_pct(x: f64) -> String {
    format!("{} %", fmt_num(100.0 * x))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_print_without_negative_zero_or_noise() {
        for (x, s) in [(0.0, "0"), (-1e-15, "0"), (0.33333, "0.333"), (93.3, "93.3"), (1.5, "1.5"), (2e-5, "2.00e-5")] {
            println!("{x} -> {}", fmt_num(x));
            assert_eq!(fmt_num(x), s);
        }
        assert_eq!(fmt_pct(0.333), "33.3 %");
        assert_eq!(fmt_pct(93.3), "9330 %");
    }
}
