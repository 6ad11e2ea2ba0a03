//! Why a run stopped, in words: the one place a [`Termination`] becomes text (terminal lines, pages, the MCAP
//! log, observations). The trace type carries which condition ended the run and its values; the words are here.

use std::fmt;

use crate::trace::{Budget, Termination};

impl fmt::Display for Termination {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Termination::Duration { t } => write!(f, "duration reached at t = {t:.6} s"),
            Termination::Accumulation { t, obstacle, detail, .. } => {
                write!(f, "impacts accumulate on '{obstacle}' at t = {t:.9} s ({detail})")
            }
            Termination::ImpactLimit { t, limit } => write!(f, "impact limit {limit} reached at t = {t:.6} s"),
            Termination::SearchFailed { t, detail } => write!(f, "event search failed at t = {t:.6} s: {detail}"),
            Termination::Inadmissible { t, detail } => write!(f, "stopped at t = {t:.6} s: {detail}"),
            Termination::Painleve { t, detail } => write!(f, "stopped at t = {t:.9} s: {detail}"),
            Termination::BudgetExhausted { t, budget, limit } => {
                write!(f, "budget exhausted at t = {t:.6} s: {limit} {} spent", spent(*budget))
            }
        }
    }
}

/// What a spent budget counts, in words.
fn spent(budget: Budget) -> &'static str {
    match budget {
        Budget::ContactEvaluations => "contact-force evaluations",
        Budget::Events => "events (flight searches and contact phases)",
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Each way a run ends, in the words it had when the trace type wrote them itself.
    #[test]
    fn every_termination_is_worded() {
        let cases = [
            (Termination::Duration { t: 1.0 }, "duration reached at t = 1.000000 s"),
            (
                Termination::Accumulation {
                    t: 0.5,
                    obstacle: "floor".into(),
                    last_impact: 0.4,
                    ratio: 0.5,
                    detail: "why".into(),
                },
                "impacts accumulate on 'floor' at t = 0.500000000 s (why)",
            ),
            (Termination::ImpactLimit { t: 2.0, limit: 10 }, "impact limit 10 reached at t = 2.000000 s"),
            (Termination::SearchFailed { t: 0.25, detail: "d".into() }, "event search failed at t = 0.250000 s: d"),
            (Termination::Inadmissible { t: 0.25, detail: "d".into() }, "stopped at t = 0.250000 s: d"),
            (Termination::Painleve { t: 0.25, detail: "d".into() }, "stopped at t = 0.250000000 s: d"),
            (
                Termination::BudgetExhausted { t: 0.5, budget: Budget::Events, limit: 7 },
                "budget exhausted at t = 0.500000 s: 7 events (flight searches and contact phases) spent",
            ),
            (
                Termination::BudgetExhausted { t: 0.5, budget: Budget::ContactEvaluations, limit: 7 },
                "budget exhausted at t = 0.500000 s: 7 contact-force evaluations spent",
            ),
        ];
        for (t, words) in cases {
            println!("{t:?}: {t}");
            assert_eq!(t.to_string(), words);
        }
    }
}
