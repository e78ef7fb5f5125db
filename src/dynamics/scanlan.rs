//! Scanlan's eighteen flutter derivatives of a 3-DOF section (lateral p, vertical h,
//! torsion a) against reduced velocity, and the self-excited force matrix they define.
//!
//! With q = rho U^2 / 2 and K = B omega / U, for harmonic motion e^{i omega t}:
//! L = q B [K H1 h'/U + K H2 B a'/U + K^2 H3 a + K^2 H4 h/B + K H5 p'/U + K^2 H6 p/B],
//! D and M alike with P and A (M with an extra B). Since K x'/U = i K^2 x / B, the force per
//! unit span is (D, L, M) = (rho B^2 omega^2 / 2) A (p, h, a) with
//!
//! ```text
//! A = [ P4 + iP1      P6 + iP5      B (P3 + iP2)   ]
//!     [ H6 + iH5      H4 + iH1      B (H3 + iH2)   ]
//!     [ B (A6 + iA5)  B (A4 + iA1)  B^2 (A3 + iA2) ]
//! ```
//! (rows D, L, M; columns p, h, a), the derivatives at v_r = U / (f B) = 2 pi / K.

use super::spline::Spline;
use crate::aero::AeroError;
use crate::aero::derivatives::DerivativeTable;
use crate::aero::error::finite_all;
use num_complex::Complex64 as C;

/// The derivatives' names in table order.
pub const NAMES: [&str; 18] = [
    "H1", "H2", "H3", "H4", "H5", "H6", "A1", "A2", "A3", "A4", "A5", "A6", "P1", "P2", "P3", "P4",
    "P5", "P6",
];

/// The place of derivative `name` in [`NAMES`] (the table's column). Callers pass names
/// of [`NAMES`] or of `DerivativeTable::columns`; any other is a bug, and panics.
pub fn column(name: &str) -> usize {
    (NAMES.iter().position(|n| *n == name)).unwrap_or_else(|| panic!("{name} is no derivative"))
}

/// A table of any of the eighteen derivatives; a missing one is zero.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ScanlanTable {
    /// v_r = U / (f B), strictly increasing.
    pub reduced_velocity: Vec<f64>,
    /// Columns in [`NAMES`] order; `None`: zero.
    pub columns: [Option<Vec<f64>>; 18],
}

impl From<&DerivativeTable> for ScanlanTable {
    fn from(t: &DerivativeTable) -> Self {
        let mut columns: [Option<Vec<f64>>; 18] = Default::default();
        for (name, col) in t.columns() {
            columns[column(name)] = Some(col.clone());
        }
        Self {
            reduced_velocity: t.reduced_velocity.clone(),
            columns,
        }
    }
}

impl ScanlanTable {
    /// The 2-DOF table (H1..H4, A1..A4) of this one; the lateral terms are dropped.
    pub fn two_dof(&self) -> DerivativeTable {
        let n = self.reduced_velocity.len();
        let col = |name: &str| {
            self.columns[column(name)]
                .clone()
                .unwrap_or_else(|| vec![0.0; n])
        };
        DerivativeTable {
            reduced_velocity: self.reduced_velocity.clone(),
            H1: col("H1"),
            H2: col("H2"),
            H3: col("H3"),
            H4: col("H4"),
            A1: col("A1"),
            A2: col("A2"),
            A3: col("A3"),
            A4: col("A4"),
        }
    }
}

/// Fewest rows of a usable table.
pub const MIN_ROWS: usize = 4;

/// A validated table, interpolated (natural cubic splines; the end values hold outside).
#[derive(Debug, Clone)]
pub struct ScanlanCurves {
    range: [f64; 2],
    curves: [Option<Spline>; 18],
}

impl ScanlanCurves {
    /// Checks a table (`path` prefixes field names): >= 4 rows, finite values, strictly
    /// increasing positive reduced velocities, every given column as long.
    pub fn new(table: &ScanlanTable, path: &str) -> Result<Self, AeroError> {
        let v = &table.reduced_velocity;
        let n = v.len();
        if n < MIN_ROWS {
            return Err(AeroError::invalid(
                format!("{path}/reduced_velocity"),
                format!("has {n} rows; at least {MIN_ROWS} are needed"),
            ));
        }
        for (i, w) in v.iter().enumerate() {
            if !(w.is_finite() && *w > 0.0) {
                return Err(AeroError::invalid(
                    format!("{path}/reduced_velocity/{i}"),
                    "must be a finite number > 0",
                ));
            }
            if i > 0 && *w <= v[i - 1] {
                return Err(AeroError::invalid(
                    format!("{path}/reduced_velocity/{i}"),
                    "must be strictly increasing",
                ));
            }
        }
        let mut curves: [Option<Spline>; 18] = Default::default();
        for (k, col) in table.columns.iter().enumerate() {
            let Some(col) = col else { continue };
            let name = NAMES[k];
            if col.len() != n {
                return Err(AeroError::invalid(
                    format!("{path}/{name}"),
                    format!("has {} rows but reduced_velocity has {n}", col.len()),
                ));
            }
            finite_all(&format!("{path}/{name}"), col)?;
            curves[k] = Some(Spline::new(v, col));
        }
        Ok(Self {
            range: [v[0], v[n - 1]],
            curves,
        })
    }

    /// The tabulated range of v_r.
    pub fn range(&self) -> [f64; 2] {
        self.range
    }

    /// The eighteen derivatives at `v_r` (held at the end values outside the table).
    pub fn at(&self, v_r: f64) -> [f64; 18] {
        std::array::from_fn(|k| self.curves[k].as_ref().map_or(0.0, |s| s.eval(v_r)))
    }

    /// The matrix A of the module notes at `v_r` for chord `b`, rows (D, L, M), columns
    /// (p, h, a).
    pub fn force_matrix(&self, v_r: f64, b: f64) -> [[C; 3]; 3] {
        let d = self.at(v_r);
        let [
            h1,
            h2,
            h3,
            h4,
            h5,
            h6,
            a1,
            a2,
            a3,
            a4,
            a5,
            a6,
            p1,
            p2,
            p3,
            p4,
            p5,
            p6,
        ] = d;
        [
            [C::new(p4, p1), C::new(p6, p5), b * C::new(p3, p2)],
            [C::new(h6, h5), C::new(h4, h1), b * C::new(h3, h2)],
            [
                b * C::new(a6, a5),
                b * C::new(a4, a1),
                b * b * C::new(a3, a2),
            ],
        ]
    }
}
