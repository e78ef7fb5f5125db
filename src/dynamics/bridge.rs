//! Assembling a whole bridge: the validated modal structure and the strips of girder
//! that carry each derivative table.

use super::modal::{ModalInput, SpanIntegrals};
use super::multimode::{Aeroelastic, StaticSlopes, Strip};
use super::scanlan::{ScanlanCurves, ScanlanTable};
use crate::aero::AeroError;
use crate::aero::error::MAX_WIND_SPEED;
use crate::aero::records::Section;

/// The aerodynamics of one part of the girder, as the request gives it.
#[derive(Debug, Clone, PartialEq)]
pub struct StripSpec {
    /// The span [from, to] (m); None: the whole girder.
    pub span: Option<[f64; 2]>,
    /// Its derivatives.
    pub table: ScanlanTable,
    /// Its cross-section (B, rho).
    pub section: Section,
    /// Where the table sits in the request (for errors), e.g. `derivatives` or
    /// `modal/sections/2/derivatives`.
    pub table_path: String,
    /// Where the span sits in the request, e.g. `modal/sections/2`.
    pub span_path: String,
    /// The section's static coefficients' slopes, when measured.
    pub static_slopes: Option<StaticSlopes>,
}

impl StripSpec {
    /// One table on the whole girder, as a request's top-level `derivatives` on a `modal`
    /// structure names it.
    pub fn whole(table: ScanlanTable, section: Section) -> Self {
        Self {
            span: None,
            table,
            section,
            table_path: "derivatives".into(),
            span_path: "modal".into(),
            static_slopes: None,
        }
    }
}

/// A validated bridge and what to know about it.
#[derive(Debug, Clone)]
pub struct Bridge {
    /// The system to solve.
    pub system: Aeroelastic,
    /// Highest wind speed the tables reach for the highest mode: the default top of a
    /// flutter search (past it every derivative is held at its last value).
    pub reach: f64,
    /// Notes for the answer (uncovered parts of the girder, ...).
    pub warnings: Vec<String>,
}

/// Validates `structure` (at `modal`) and the strips, and integrates each strip's shape
/// products over its span.
pub fn assemble(structure: &ModalInput, strips: &[StripSpec]) -> Result<Bridge, AeroError> {
    let s = structure.validate("modal")?;
    let (x0, x1) = (s.nodes[0], s.nodes[s.nodes.len() - 1]);
    let mut spans: Vec<([f64; 2], &str)> = Vec::new();
    let mut built = Vec::with_capacity(strips.len());
    let mut reach: f64 = 0.0;
    let f_max = s
        .modes
        .iter()
        .map(|m| m.omega / (2.0 * std::f64::consts::PI))
        .fold(0.0, f64::max);
    for spec in strips {
        let [from, to] = spec.span.unwrap_or([x0, x1]);
        if !(from.is_finite() && to.is_finite() && from < to) {
            return Err(AeroError::invalid(
                &spec.span_path,
                format!("[{from}, {to}] is not an increasing span"),
            ));
        }
        if from < x0 || to > x1 {
            return Err(AeroError::invalid(
                &spec.span_path,
                format!("[{from}, {to}] leaves the girder [{x0}, {x1}] of the nodes"),
            ));
        }
        if let Some((_, other)) = spans.iter().find(|(r, _)| from < r[1] && r[0] < to) {
            return Err(AeroError::invalid(
                &spec.span_path,
                format!("[{from}, {to}] overlaps {other}"),
            ));
        }
        spans.push(([from, to], &spec.span_path));
        spec.section
            .validate(&format!("{}/section", spec.span_path))?;
        let curves = ScanlanCurves::new(&spec.table, &spec.table_path)?;
        reach = reach.max(curves.range()[1] * f_max * spec.section.width);
        built.push(Strip {
            curves,
            width: spec.section.width,
            air_density: spec.section.air_density,
            integrals: SpanIntegrals::new(&s, from, to),
            static_slopes: spec.static_slopes,
        });
    }
    let covered: f64 = spans.iter().map(|(r, _)| r[1] - r[0]).sum();
    let mut warnings = Vec::new();
    if covered < (x1 - x0) * (1.0 - 1e-9) {
        warnings.push(format!(
            "the sections cover {covered} m of the {} m girder: the rest carries no wind load",
            x1 - x0
        ));
    }
    Ok(Bridge {
        system: Aeroelastic::new(s, built),
        reach: reach.min(MAX_WIND_SPEED),
        warnings,
    })
}
