//! Bands that come with a table (a wind-tunnel table's uncertainty, or a model's
//! `/derivatives` answer sent back as it is), checked against the table they bound.

use super::{Bands, DerivativeTable};
use crate::aero::error::{AeroError, finite_all};

/// One derivative's limits as given: (lower, upper), row by row with the table.
pub type Limits = (Vec<f64>, Vec<f64>);

impl Bands {
    /// The bands `limits` (H1..H4, A1..A4; a missing one has no width) of `table`, each
    /// limit as long as the table, finite, and on its side of the value; `path` prefixes
    /// the field names (e.g. `derivatives/bands`).
    pub fn given(
        table: &DerivativeTable,
        limits: [Option<Limits>; 8],
        path: &str,
    ) -> Result<Self, AeroError> {
        let (mut lower, mut upper) = (table.clone(), table.clone());
        for (k, ((name, value), given)) in table.columns().into_iter().zip(limits).enumerate() {
            let Some((lo, hi)) = given else { continue };
            check_limits(value, (&lo, &hi), &format!("{path}/{name}"))?;
            set(&mut lower, k, lo);
            set(&mut upper, k, hi);
        }
        Ok(Self {
            lower,
            upper,
            trained: None,
        })
    }
}

/// Checks one derivative's limits `(lo, hi)` against its `value`s: as long, finite, each
/// on its side; `path` names the derivative in errors (e.g. `derivatives/bands/P1`).
pub fn check_limits(
    value: &[f64],
    (lo, hi): (&[f64], &[f64]),
    path: &str,
) -> Result<(), AeroError> {
    let name = path.rsplit('/').next().unwrap_or(path);
    for (side, limit, sign) in [("lower", lo, -1.0), ("upper", hi, 1.0)] {
        let at = format!("{path}/{side}");
        if limit.len() != value.len() {
            return Err(AeroError::invalid(
                &at,
                format!("has {} rows but the table has {}", limit.len(), value.len()),
            ));
        }
        finite_all(&at, limit)?;
        if let Some(i) = (0..limit.len()).find(|&i| sign * (limit[i] - value[i]) < 0.0) {
            return Err(AeroError::invalid(
                format!("{at}/{i}"),
                format!(
                    "{} lies on the wrong side of the table's {name}, {}",
                    limit[i], value[i]
                ),
            ));
        }
    }
    Ok(())
}

/// Replaces column `k` (H1..H4, A1..A4) of `t`.
fn set(t: &mut DerivativeTable, k: usize, column: Vec<f64>) {
    let slot = match k {
        0 => &mut t.H1,
        1 => &mut t.H2,
        2 => &mut t.H3,
        3 => &mut t.H4,
        4 => &mut t.A1,
        5 => &mut t.A2,
        6 => &mut t.A3,
        _ => &mut t.A4,
    };
    *slot = column;
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_missing_band_has_no_width_and_a_bad_limit_is_named() {
        let table = DerivativeTable::flat_plate(&[4.0, 6.0, 8.0, 10.0]).unwrap();
        let h1 = table.H1.clone();
        let around = (
            h1.iter().map(|x| x - 0.1).collect(),
            h1.iter().map(|x| x + 0.2).collect(),
        );
        let mut limits: [Option<Limits>; 8] = Default::default();
        limits[0] = Some(around);
        let b = Bands::given(&table, limits.clone(), "derivatives/bands").unwrap();
        assert!((b.upper.H1[2] - (h1[2] + 0.2)).abs() < 1e-15);
        assert_eq!((&b.lower.A3, &b.upper.A3), (&table.A3, &table.A3));
        if let Some((lo, _)) = &mut limits[0] {
            lo[1] = f64::NAN;
        }
        let e = Bands::given(&table, limits, "derivatives/bands").unwrap_err();
        assert!(e.to_string().contains("derivatives/bands/H1/lower"), "{e}");
    }
}
