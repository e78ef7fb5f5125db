//! Intervals on U_cr and f_cr, and on U_div, from the derivative bands.
//!
//! Each of the eight derivatives is moved to its band's lower and then upper limit (the
//! others at their values) and the frequency-domain flutter point recomputed; the
//! interval's half-widths on each side are the root sum of squares of the moves that
//! push that way. Moving all eight at once to the worst corner would assume the eight
//! errors conspire; treating them as independent is what the sampling study checks
//! (coverage in BENCHMARKS.md). A time-domain U_cr gets the same offsets: the bands
//! describe the model, whichever method solves it. Its interval also spans the frequency-
//! domain point of the same model's derivatives: where the two methods disagree, the
//! model is read at amplitudes where its forces are not those the bands were calibrated
//! at (the reference amplitudes), and that disagreement is model error too.
//! (The time domain's point +- the offsets alone held the oracle in 62 % of the sampling
//! study's cases; BENCHMARKS.md, "Sampling study".)

mod multimode;

pub use multimode::{
    BandedBridge, BridgeIntervals, CurveIntervals, LateralBand, StripBands, bridge_intervals,
};

use super::frequency::{FlutterResult, frequency_domain};
use super::multimode::{Divergence, StaticSlopes, section_divergence};
use super::structure::Modal;
use crate::aero::AeroError;
use crate::aero::calibration::range_position;
use crate::aero::derivatives::{Bands, DerivativeTable};
use crate::aero::records::Section;
use crate::aero::theodorsen::Derivatives;

/// Where a flutter point's intervals hold less often: beyond this position in the
/// trained reduced velocities ([`range_position`], 0 the middle, 1 an end).
///
/// Why: the bands miss most towards the ends of the range, where no held-out group is
/// scored. Over three seeds' noise-free samplings (BENCHMARKS.md, "Intervals on a
/// bridge") the U_cr intervals held the oracle at 290 of 298 flutter points inside 0.9
/// of the range (97 %), and at 52 of 62 beyond it (84 %; 16 of 22 beyond 0.95).
pub const EDGE_POSITION: f64 = 0.9;

/// How much wider an interval is when the point it describes lies past
/// [`EDGE_POSITION`] in a model's trained reduced velocities: its offsets times this.
///
/// Why: there the bands under-cover the model's errors (no held-out group is scored near
/// the ends), and every miss of the sampling study was within 1.5x: the intervals that
/// missed the oracle past 0.9 needed 1.02-1.43x their offsets on seeds 2026 and 2027
/// (the bridge's U_cr, 10 of 62 points, all low) and U_div's, always read at the top of
/// the range, 1.00-1.32x (27 of 180 missed); seed 2028, held out, needed at most 1.17
/// and 1.27x (BENCHMARKS.md, "Intervals on a bridge").
pub const EDGE_INTERVAL_FACTOR: f64 = 1.5;

/// The factor on the offsets of an interval read at reduced velocity `v_r` from
/// `bands`: [`EDGE_INTERVAL_FACTOR`] past [`EDGE_POSITION`] of either trained range, 1
/// elsewhere and for bands given with a table.
pub fn edge_scale(bands: &Bands, v_r: f64) -> f64 {
    match bands.trained.and_then(|ranges| past_edge(v_r, ranges)) {
        Some(_) => EDGE_INTERVAL_FACTOR,
        None => 1.0,
    }
}

/// The range of `ranges` that `v_r` lies furthest out in, and its position there, when
/// that lies past [`EDGE_POSITION`]: the one test behind [`edge_scale`] and
/// [`edge_warning`].
fn past_edge(v_r: f64, ranges: [[f64; 2]; 2]) -> Option<([f64; 2], f64)> {
    (ranges.into_iter())
        .map(|r| (r, range_position(v_r, r)))
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .filter(|(_, xi)| *xi > EDGE_POSITION)
}

/// A warning for a flutter point at reduced velocity `v_r` read off a model (`whose`,
/// e.g. `the model's`), when it lies past [`EDGE_POSITION`] in either motion's trained
/// reduced velocities `ranges` (`SectionModel::reduced_velocity_ranges`; the one it is
/// further out in is named).
pub fn edge_warning(v_r: f64, ranges: [[f64; 2]; 2], whose: &str) -> Option<String> {
    let (range, xi) = past_edge(v_r, ranges)?;
    let [lo, hi] = range;
    let place = if xi > 1.0 {
        "beyond"
    } else {
        "near the end of"
    };
    Some(format!(
        "the flutter reduced velocity {v_r:.2} lies {place} {whose} trained range [{lo:.2}, {hi:.2}], where the bands under-cover the model's errors: the intervals are widened {EDGE_INTERVAL_FACTOR}x (in the sampling study such intervals held the oracle 84 % of the time unwidened, 97 % nearer the middle); records past it calibrate the answer"
    ))
}

/// Intervals `[low, high]` around a flutter point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Intervals {
    /// U_cr (m/s).
    pub critical_wind_speed: [f64; 2],
    /// f_cr (Hz).
    pub flutter_frequency: [f64; 2],
}

/// `d` with derivative `j` (H1..H4, A1..A4) taken from `from`.
fn with(d: &Derivatives, j: usize, from: &Derivatives) -> Derivatives {
    let mut out = *d;
    match j {
        0 => out.H1 = from.H1,
        1 => out.H2 = from.H2,
        2 => out.H3 = from.H3,
        3 => out.H4 = from.H4,
        4 => out.A1 = from.A1,
        5 => out.A2 = from.A2,
        6 => out.A3 = from.A3,
        _ => out.A4 = from.A4,
    }
    out
}

/// Offsets (below, above) of `N` quantities from `x0`, from pairs of moved answers (one
/// derivative at its lower and at its upper limit): per pair the largest move each way,
/// the root sum of squares over the pairs; `None` when a move leaves no answer (the
/// interval would be open).
pub(crate) fn rss_offsets<const N: usize>(
    x0: [f64; N],
    moved: impl IntoIterator<Item = [Option<[f64; N]>; 2]>,
) -> Option<[[f64; 2]; N]> {
    let mut sq = [[0.0f64; 2]; N];
    for pair in moved {
        let mut worst = [[0.0f64; 2]; N];
        for x in pair {
            let x = x?;
            for q in 0..N {
                let d = x[q] - x0[q];
                worst[q][0] = worst[q][0].max(-d);
                worst[q][1] = worst[q][1].max(d);
            }
        }
        for q in 0..N {
            for side in 0..2 {
                sq[q][side] += worst[q][side] * worst[q][side];
            }
        }
    }
    Some(sq.map(|q| q.map(f64::sqrt)))
}

/// Offsets (below, above) of the quantities `solve` reads off a derivative table, from
/// the bands, around `table`'s own `x0` ([`rss_offsets`] of each derivative moved to
/// each limit in turn).
fn band_offsets<const N: usize>(
    table: &DerivativeTable,
    bands: &Bands,
    x0: [f64; N],
    solve: impl Fn(&DerivativeTable) -> Result<Option<[f64; N]>, AeroError>,
) -> Result<Option<[[f64; 2]; N]>, AeroError> {
    let mut pairs = Vec::with_capacity(8);
    for j in 0..8 {
        let mut pair = [None; 2];
        for (slot, bound) in pair.iter_mut().zip([&bands.lower, &bands.upper]) {
            let mut moved = DerivativeTable::default();
            for i in 0..table.len() {
                moved.push(
                    table.reduced_velocity[i],
                    &with(&table.row(i), j, &bound.row(i)),
                );
            }
            *slot = solve(&moved)?;
        }
        pairs.push(pair);
    }
    Ok(rss_offsets(x0, pairs))
}

/// Offsets (below, above) of U_cr and f_cr from the bands, for `table`'s own flutter
/// point `(u0, f0)`; `None` when a band limit leaves no flutter in the range.
fn offsets(
    table: &DerivativeTable,
    bands: &Bands,
    section: &Section,
    s: &Modal,
    range: Option<[f64; 2]>,
    (u0, f0): (f64, f64),
) -> Result<Option<[[f64; 2]; 2]>, AeroError> {
    band_offsets(table, bands, [u0, f0], |moved| {
        let r = frequency_domain(moved, section, s, range)?;
        Ok(r.point().map(|(u, f)| [u, f]))
    })
}

/// The static divergence speed of a section's `table` ([`section_divergence`]; under
/// the static moment slope where `slopes` gives it) and, with `bands`, its interval
/// `[low, high]`, the same rule as U_cr's (each derivative moved to its band's limits; at
/// the table's largest reduced velocity, where U_div is read, only the stiffness
/// derivatives move it). The interval describes the model's reading; how far a
/// quasi-static reading lies from the static limit is the divergence warning's to say. A
/// given slope has no interval: the bands say nothing of it. A warning is added to
/// `warnings` when a band limit leaves no divergence (the interval would be open).
pub fn divergence_with_interval(
    table: &DerivativeTable,
    bands: Option<&Bands>,
    section: &Section,
    s: &Modal,
    slopes: Option<StaticSlopes>,
    warnings: &mut Vec<String>,
) -> Result<(Option<Divergence>, Option<[f64; 2]>), AeroError> {
    let Some(d) = section_divergence(table, section, s, slopes)? else {
        return Ok((None, None));
    };
    let (Some(bands), Some(v_r)) = (bands, d.reduced_velocity) else {
        return Ok((Some(d), None));
    };
    let u = d.wind_speed;
    let solve = |moved: &DerivativeTable| {
        Ok(section_divergence(moved, section, s, slopes)?.map(|m| [m.wind_speed]))
    };
    match band_offsets(table, bands, [u], solve)? {
        Some([[below, above]]) => {
            let k = edge_scale(bands, v_r);
            Ok((Some(d), Some([u - k * below, u + k * above])))
        }
        None => {
            warnings.push(
                "no divergence interval: within the derivatives' 90 % bands the section may not diverge"
                    .into(),
            );
            Ok((Some(d), None))
        }
    }
}

/// The intervals of a flutter point `result` (either method) of a model whose
/// derivatives on a grid are `table` with `bands`; `fd_point` is the frequency-domain
/// flutter point of `table` ([`FlutterResult::point`]; the caller has solved it, for the
/// answer itself or for a time-domain run's start). Adds a warning and returns `None`
/// when an interval would be open.
pub fn intervals(
    table: &DerivativeTable,
    bands: &Bands,
    section: &Section,
    s: &Modal,
    range: Option<[f64; 2]>,
    fd_point: Option<(f64, f64)>,
    result: &mut FlutterResult,
) -> Result<Option<Intervals>, AeroError> {
    let Some((u, f)) = result.point() else {
        return Ok(None);
    };
    let Some((u0, f0)) = fd_point else {
        result
            .warnings
            .push("no interval: the derivatives show no flutter in the range".into());
        return Ok(None);
    };
    match offsets(table, bands, section, s, range, (u0, f0))? {
        Some([du, df]) => {
            let v_r = u / (f * section.width);
            let k = edge_scale(bands, v_r);
            if let (true, Some(ranges)) = (k > 1.0, bands.trained) {
                result
                    .warnings
                    .extend(edge_warning(v_r, ranges, "the model's"));
            }
            let (du, df) = (du.map(|x| k * x), df.map(|x| k * x));
            let span = |x: f64, x0: f64, d: [f64; 2]| [x.min(x0) - d[0], x.max(x0) + d[1]];
            let outside = |x: f64, x0: f64, d: [f64; 2]| x0 < x - d[0] || x0 > x + d[1];
            if outside(u, u0, du) || outside(f, f0, df) {
                result.warnings.push(format!(
                    "the frequency domain of the model's derivatives puts the flutter point at {u0:.2} m/s and {f0:.4} Hz, outside the bands' offsets around this one: the intervals span both"
                ));
            }
            Ok(Some(Intervals {
                critical_wind_speed: span(u, u0, du),
                flutter_frequency: span(f, f0, df),
            }))
        }
        None => {
            result.warnings.push(
                "no interval: within the derivatives' 90 % bands the section may not flutter in the range"
                    .into(),
            );
            Ok(None)
        }
    }
}

#[cfg(test)]
mod tests;
