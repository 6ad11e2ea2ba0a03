//! `xcheck stress`: random and targeted scenes through every side, the exact model's invariants checked.

use std::path::PathBuf;
use std::time::Duration;

use crate::model::EngineId;
use crate::scene::limits::{MAX_STRESS_CASES, MAX_TIME_BUDGET};
use crate::stress::{self, StressConfig, StressReport};
use crate::Error;

/// What `xcheck stress` was asked for.
#[derive(Clone, Debug)]
pub struct StressSettings {
    /// Seed of the random scenes.
    pub seed: u64,
    /// Random scenes to run.
    pub cases: usize,
    /// Wall-clock budget (s).
    pub time_budget: Option<f64>,
    /// The engines.
    pub engines: Vec<EngineId>,
    /// Skip the engines on the random scenes (the targeted cases still run them).
    pub no_engine: bool,
    /// Skip the targeted cases and the stability map.
    pub random_only: bool,
    /// Output folder.
    pub out: PathBuf,
}

/// A checked stress run.
#[derive(Debug)]
pub struct StressPlan {
    config: StressConfig,
    out: PathBuf,
}

/// What the stress run found and wrote.
#[derive(Debug)]
pub struct StressOutcome {
    /// Every violation and measurement.
    pub report: StressReport,
    /// Files written.
    pub written: Vec<PathBuf>,
}

impl StressPlan {
    /// Checks the flags; runs and writes nothing.
    pub fn new(s: StressSettings) -> Result<StressPlan, Error> {
        super::check_engines(&s.engines)?;
        if let Some(b) = s.time_budget {
            if !(b > 0.0 && b <= MAX_TIME_BUDGET) {
                return Err(Error::Flag {
                    flag: "--time-budget",
                    expected: format!("a positive number of seconds, at most {MAX_TIME_BUDGET}"),
                    found: format!("{b:e}"),
                });
            }
        }
        if s.cases > MAX_STRESS_CASES {
            return Err(Error::Flag {
                flag: "--cases",
                expected: format!("at most {MAX_STRESS_CASES}"),
                found: s.cases.to_string(),
            });
        }
        let config = StressConfig {
            seed: s.seed,
            cases: s.cases,
            time_budget: s.time_budget.map(Duration::from_secs_f64),
            engines: s.engines,
            random_engines: !s.no_engine,
            targeted: !s.random_only,
            stability_map: !s.random_only,
            ..StressConfig::default()
        };
        Ok(StressPlan { config, out: s.out })
    }

    /// Random scenes asked for.
    pub fn cases(&self) -> usize {
        self.config.cases
    }

    /// Runs every case and writes the report, the violating scenes and the stability map.
    pub fn run(self) -> Result<StressOutcome, Error> {
        let report = stress::run(&self.config);
        let written = report.write(&self.out).map_err(|message| Error::Output { path: self.out.clone(), message })?;
        Ok(StressOutcome { report, written })
    }
}
