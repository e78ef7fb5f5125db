//! A validated training set: standardisable inputs, targets and record groups.

use super::error::ElmError;
use faer::{Mat, MatRef};

/// Rows of inputs and targets with the group (record) each row came from.
///
/// Invariant once built: at least one row, one input and one target column, equal row
/// counts, every value finite, one group id per row.
#[derive(Clone, Copy)]
pub struct Dataset<'a> {
    inputs: MatRef<'a, f64>,
    targets: MatRef<'a, f64>,
    groups: &'a [usize],
}

impl<'a> Dataset<'a> {
    /// Checks and wraps the arrays. `groups` may be empty when no selection is needed
    /// (every row is then its own group).
    pub fn new(
        inputs: MatRef<'a, f64>,
        targets: MatRef<'a, f64>,
        groups: &'a [usize],
    ) -> Result<Self, ElmError> {
        if inputs.nrows() == 0 {
            return Err(ElmError::Empty { what: "inputs" });
        }
        if inputs.ncols() == 0 {
            return Err(ElmError::Empty {
                what: "input columns",
            });
        }
        if targets.ncols() == 0 {
            return Err(ElmError::Empty {
                what: "target columns",
            });
        }
        if targets.nrows() != inputs.nrows() {
            return Err(ElmError::Shape {
                what: "target rows vs input rows",
                expected: inputs.nrows(),
                got: targets.nrows(),
            });
        }
        if !groups.is_empty() && groups.len() != inputs.nrows() {
            return Err(ElmError::Shape {
                what: "group ids vs input rows",
                expected: inputs.nrows(),
                got: groups.len(),
            });
        }
        check_finite("inputs", inputs)?;
        check_finite("targets", targets)?;
        Ok(Self {
            inputs,
            targets,
            groups,
        })
    }

    /// Inputs, rows x inputs.
    pub fn inputs(&self) -> MatRef<'a, f64> {
        self.inputs
    }

    /// Targets, rows x targets.
    pub fn targets(&self) -> MatRef<'a, f64> {
        self.targets
    }

    /// Group id of each row (empty: one group per row).
    pub fn groups(&self) -> &'a [usize] {
        self.groups
    }

    /// Number of rows.
    pub fn rows(&self) -> usize {
        self.inputs.nrows()
    }

    /// Copies of the given rows (inputs, targets, groups), to build a smaller set from:
    /// a thinned selection set, a fold's training rows.
    pub fn take_rows(&self, rows: &[usize]) -> (Mat<f64>, Mat<f64>, Vec<usize>) {
        let (x, y) = (self.inputs, self.targets);
        (
            Mat::from_fn(rows.len(), x.ncols(), |i, j| x[(rows[i], j)]),
            Mat::from_fn(rows.len(), y.ncols(), |i, j| y[(rows[i], j)]),
            if self.groups.is_empty() {
                Vec::new()
            } else {
                rows.iter().map(|&r| self.groups[r]).collect()
            },
        )
    }
}

fn check_finite(what: &'static str, m: MatRef<'_, f64>) -> Result<(), ElmError> {
    for j in 0..m.ncols() {
        for i in 0..m.nrows() {
            if !m[(i, j)].is_finite() {
                return Err(ElmError::NonFinite {
                    what,
                    row: i,
                    col: j,
                });
            }
        }
    }
    Ok(())
}
