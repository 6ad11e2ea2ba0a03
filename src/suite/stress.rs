//! `xcheck stress`: random and targeted scenes through every side, the exact model's invariants checked.

use std::path::PathBuf;

use crate::scene::limits::{MAX_STRESS_CASES, MAX_TIME_BUDGET};
pub use crate::stress::StressConfig;
use crate::stress::{self, StressReport};
use crate::Error;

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
    /// Checks the settings of a run writing into `out`; runs and writes nothing.
    pub fn new(config: StressConfig, out: PathBuf) -> Result<StressPlan, Error> {
        super::check_engines(&config.engines)?;
        if let Some(b) = config.time_budget {
            if !(b > 0.0 && b <= MAX_TIME_BUDGET) {
                return Err(Error::Flag {
                    flag: "--time-budget",
                    expected: format!("a positive number of seconds, at most {MAX_TIME_BUDGET}"),
                    found: crate::present::num(b),
                });
            }
        }
        if config.cases > MAX_STRESS_CASES {
            return Err(Error::Flag {
                flag: "--cases",
                expected: format!("at most {MAX_STRESS_CASES}"),
                found: config.cases.to_string(),
            });
        }
        Ok(StressPlan { config, out })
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
