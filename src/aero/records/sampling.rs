//! The paper's sampling options (points per cycle, cycles, skipped start-up cycles),
//! applied to each validated record before training.

use super::Record;
use crate::aero::error::AeroError;

/// The paper's sampling options, applied to each record before training.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Sampling {
    /// Points per cycle N_tp to keep (decimation by a whole stride); all when absent.
    pub points_per_cycle: Option<usize>,
    /// Cycles N_c to keep after the skipped ones; all when absent.
    pub cycles: Option<usize>,
    /// Cycles to skip at the start (CFD start-up transients).
    pub skip_cycles: Option<usize>,
}

impl Sampling {
    /// Checks the values (`path` is the options' location in the request).
    pub fn validate(&self, path: &str) -> Result<(), AeroError> {
        if let Some(n) = self.points_per_cycle
            && !(4..=100_000).contains(&n)
        {
            return Err(AeroError::invalid(
                format!("{path}/points_per_cycle"),
                "must be an integer in 4..=100000",
            ));
        }
        if self.cycles == Some(0) {
            return Err(AeroError::invalid(
                format!("{path}/cycles"),
                "must be an integer >= 1",
            ));
        }
        Ok(())
    }

    /// Indices of the samples of `record` (number `index`) to keep.
    pub fn indices(&self, record: &Record, index: usize) -> Result<Vec<usize>, AeroError> {
        let n = record.len();
        let per_cycle = 1.0 / (record.frequency * record.dt);
        let stride = match self.points_per_cycle {
            Some(p) => ((per_cycle / p as f64).round() as usize).max(1),
            None => 1,
        };
        // The 1e-9 keeps a whole number of samples per cycle from rounding up by one.
        let start =
            (self.skip_cycles.unwrap_or(0) as f64 * per_cycle * (1.0 - 1e-9)).ceil() as usize;
        let end = match self.cycles {
            Some(c) => (start + (c as f64 * per_cycle).round() as usize).min(n),
            None => n,
        };
        let keep: Vec<usize> = (start..end).step_by(stride).collect();
        if keep.len() < 4 {
            return Err(AeroError::invalid(
                format!("records/{index}"),
                format!(
                    "only {} samples remain after skipping {} cycles and keeping {} points per cycle",
                    keep.len(),
                    self.skip_cycles.unwrap_or(0),
                    self.points_per_cycle
                        .map_or("all".to_string(), |p| p.to_string())
                ),
            ));
        }
        Ok(keep)
    }
}
