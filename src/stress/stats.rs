//! Summary statistics of measured numbers.

use serde::Serialize;

/// Order statistics of a sample (NaNs are not counted).
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct Distribution {
    /// Values counted (NaNs excluded).
    pub count: usize,
    /// Smallest value.
    pub min: f64,
    /// 5th percentile (the sorted value at index `round(0.05 (n - 1))`, from 0).
    pub p05: f64,
    /// Median (the sorted value at index `round(0.5 (n - 1))`, from 0).
    pub median: f64,
    /// 95th percentile (the sorted value at index `round(0.95 (n - 1))`, from 0).
    pub p95: f64,
    /// Largest value.
    pub max: f64,
}

impl Distribution {
    /// The statistics of `values`; all zero when there are none.
    pub fn of(values: impl IntoIterator<Item = f64>) -> Distribution {
        let mut v: Vec<f64> = values.into_iter().filter(|x| !x.is_nan()).collect();
        if v.is_empty() {
            return Distribution::default();
        }
        v.sort_by(f64::total_cmp);
        let q = |p: f64| v[((v.len() - 1) as f64 * p).round() as usize];
        Distribution { count: v.len(), min: v[0], p05: q(0.05), median: q(0.5), p95: q(0.95), max: v[v.len() - 1] }
    }

    /// One line: `min / p5 / median / p95 / max (n)`.
    pub fn describe(&self) -> String {
        if self.count == 0 {
            return "no data".into();
        }
        format!(
            // Fixed digits, not `present::number`: a row of the stress report, one case per line, read down its columns.
            "min {:+.3e}, p5 {:+.3e}, median {:+.3e}, p95 {:+.3e}, max {:+.3e} (n = {})",
            self.min, self.p05, self.median, self.p95, self.max, self.count
        )
    }
}
