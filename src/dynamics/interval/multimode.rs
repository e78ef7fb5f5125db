//! Intervals on a bridge's U_cr, f_cr and U_div from its strips' derivative bands.
//!
//! The section's rule ([`super`]): each banded derivative moved to each of its band's
//! limits, the bridge solved again, the moves combined root-sum-square per side. What
//! moves together is one source's derivative: strips that read one model (or one table)
//! carry its errors alike, so its H1 moves on all of them at once; two sources' errors
//! are taken as independent, as two derivatives' are. (Moving each strip on its own
//! would treat one model's error on two spans as two errors that partly cancel, and
//! narrow the interval by up to 1/sqrt(strips).) Strips without bands add no width. A
//! model's moves are widened where the point lies near an end of its trained range, as
//! a section's ([`super::EDGE_INTERVAL_FACTOR`]).

use super::{Intervals, edge_scale, rss_offsets};
use crate::aero::AeroError;
use crate::aero::derivatives::Bands;
use crate::control::Control;
use crate::dynamics::bridge::{StripSpec, assemble};
use crate::dynamics::modal::ModalInput;
use crate::dynamics::multimode::{Divergence, ModeCurve, MultimodeResult};
use crate::dynamics::par_map_counted;
use crate::dynamics::scanlan::{NAMES, column};
use faer::Par;
use std::collections::BTreeSet;

/// A strip's derivative bands and where its errors come from.
#[derive(Debug, Clone, PartialEq)]
pub struct StripBands {
    /// Strips with one source (one model, one table) share its errors: their
    /// derivatives move together.
    pub source: usize,
    /// The 90 % limits of H1..A4, row by row with the strip's table.
    pub bands: Bands,
    /// Limits given on the lateral derivatives (H5, H6, A5, A6, P1..P6) of a table; a
    /// model has none (it is trained on heave and pitch).
    pub lateral: Vec<LateralBand>,
}

/// A given band on one of a table's lateral derivatives.
#[derive(Debug, Clone, PartialEq)]
pub struct LateralBand {
    /// The derivative's place in [`NAMES`] (H5, H6, A5, A6, P1..P6).
    pub column: usize,
    /// Lower limits, row by row with the table.
    pub lower: Vec<f64>,
    /// Upper limits.
    pub upper: Vec<f64>,
}

impl StripBands {
    /// Every banded derivative's limits, by its place in [`NAMES`]: H1..A4 from the bands,
    /// then the lateral ones.
    fn limits(&self) -> impl Iterator<Item = (usize, &Vec<f64>, &Vec<f64>)> {
        let (lo, hi) = (self.bands.lower.columns(), self.bands.upper.columns());
        (lo.into_iter().zip(hi))
            .map(|((name, l), (_, h))| (column(name), l, h))
            .chain(self.lateral.iter().map(|b| (b.column, &b.lower, &b.upper)))
    }
}

/// A bridge as its answer was solved: structure, strips and their bands (one per strip,
/// `None`: no bands), and the search repeated for each move.
#[derive(Debug, Clone, Copy)]
pub struct BandedBridge<'a> {
    /// The modal structure.
    pub structure: &'a ModalInput,
    /// The strips.
    pub specs: &'a [StripSpec],
    /// Each strip's bands.
    pub bands: &'a [Option<StripBands>],
    /// The flutter search's range (m/s; default: up to the tables' reach).
    pub range: Option<[f64; 2]>,
    /// The flutter search's tolerance (m/s).
    pub tolerance: f64,
    /// The answer's diagram wind speeds (m/s), when it has a diagram: each move draws it
    /// too.
    pub diagram: Option<&'a [f64]>,
}

/// A bridge answer's intervals `[low, high]`.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct BridgeIntervals {
    /// U_cr and f_cr; `None` without flutter, or when a band limit leaves none.
    pub flutter: Option<Intervals>,
    /// U_div (m/s); `None` without divergence, or when a band limit leaves none.
    pub divergence: Option<[f64; 2]>,
    /// The diagram's curves, mode by mode; `None` without a diagram.
    pub diagram: Option<Vec<CurveIntervals>>,
}

/// One mode's diagram intervals, per wind speed; `None` where the mode is lost (in the
/// answer, or in a move: the interval would be open).
#[derive(Debug, Clone, PartialEq)]
pub struct CurveIntervals {
    /// f (Hz).
    pub frequency: Vec<Option<[f64; 2]>>,
    /// zeta.
    pub damping_ratio: Vec<Option<[f64; 2]>>,
}

/// What one move gives: the flutter point (U, f, critical mode), U_div and the diagram's
/// curves (when asked).
#[derive(Debug, Clone)]
struct Moved {
    flutter: Option<(f64, f64, usize)>,
    divergence: Option<f64>,
    curves: Option<Vec<ModeCurve>>,
}

/// The intervals of a bridge's answer `result`, divergence `divergence` and diagram
/// `curves` (at `b.diagram`'s wind speeds), from the strips' bands (none when no strip has
/// any); the moves run on `par`'s threads and report `ctl`'s progress. Warnings go to
/// `warnings`: an interval left open, strips that add no width, and a critical mode that
/// changes within the bands.
pub fn bridge_intervals(
    b: &BandedBridge<'_>,
    (result, divergence, curves): (&MultimodeResult, Option<&Divergence>, Option<&[ModeCurve]>),
    par: Par,
    ctl: Control<'_>,
    warnings: &mut Vec<String>,
) -> Result<BridgeIntervals, AeroError> {
    if b.bands.iter().all(Option::is_none) {
        return Ok(BridgeIntervals::default());
    }
    let unbanded: Vec<&str> = (b.specs.iter().zip(b.bands))
        .filter(|(_, bands)| bands.is_none())
        .map(|(s, _)| s.span_path.as_str())
        .collect();
    if !unbanded.is_empty() {
        warnings.push(format!(
            "no bands on {}: their derivatives add no width to the intervals",
            unbanded.join(", ")
        ));
    }
    let sources: BTreeSet<usize> = b.bands.iter().flatten().map(|s| s.source).collect();
    // A derivative no strip of a source bands wide moves nothing: not solved.
    let moves: Vec<(usize, usize)> = (sources.iter())
        .flat_map(|&s| (0..NAMES.len()).map(move |k| (s, k)))
        .filter(|&(s, k)| {
            (b.bands.iter().flatten().filter(|x| x.source == s))
                .flat_map(StripBands::limits)
                .any(|(column, lo, hi)| column == k && lo != hi)
        })
        .collect();
    let solved = par_map_counted(par, &moves, ctl, |&(source, k), ctl| {
        Ok([
            solve(b, source, k, false, ctl)?,
            solve(b, source, k, true, ctl)?,
        ])
    });
    let solved = solved.into_iter().collect::<Result<Vec<_>, AeroError>>()?;
    let mut out = BridgeIntervals::default();
    if let (Some(u), Some(f), Some(mode)) = (
        result.critical_wind_speed,
        result.flutter_frequency,
        result.critical_mode,
    ) {
        let read = |m: &Moved| m.flutter.map(|(mu, mf, _)| [mu, mf]);
        let at = |width: f64| u / (f * width);
        out.flutter = match moved_offsets(b, (&solved, &moves), [u, f], at, read) {
            Some([du, df]) => Some(Intervals {
                critical_wind_speed: [u - du[0], u + du[1]],
                flutter_frequency: [f - df[0], f + df[1]],
            }),
            None => {
                warnings.push("no interval: within the derivatives' 90 % bands the bridge may not flutter in the range".into());
                None
            }
        };
        let others: BTreeSet<usize> = (solved.iter().flatten())
            .filter_map(|m| m.flutter.map(|(_, _, k)| k))
            .filter(|&k| k != mode)
            .collect();
        if !others.is_empty() {
            let names: Vec<String> = others.iter().map(usize::to_string).collect();
            warnings.push(format!(
                "within the derivatives' 90 % bands mode {} can flutter first instead of mode {mode}: which mode goes unstable is itself uncertain, and f_cr's interval spans their frequencies",
                names.join(", ")
            ));
        }
    }
    // Where every strip's static moment slope is given, the bands say nothing of U_div.
    if let Some((d, v_r)) = divergence.and_then(|d| Some((d, d.reduced_velocity?))) {
        let u = d.wind_speed;
        let read = |m: &Moved| m.divergence.map(|mu| [mu]);
        out.divergence = match moved_offsets(b, (&solved, &moves), [u], |_| v_r, read) {
            Some([[below, above]]) => Some([d.wind_speed - below, d.wind_speed + above]),
            None => {
                warnings.push("no divergence interval: within the derivatives' 90 % bands the bridge may not diverge".into());
                None
            }
        };
    }
    if let (Some(curves), Some(speeds)) = (curves, b.diagram) {
        let modes = curves.iter().enumerate();
        let drawn = modes.map(|(i, c)| curve_intervals(b, (&solved, &moves), (i, c), speeds));
        out.diagram = Some(drawn.collect());
    }
    Ok(out)
}

/// Mode `i`'s diagram intervals around its curve `c` at `speeds`, from the moves' curves
/// (each point's offsets by the rule of U_cr's, widened at the point's reduced velocity
/// as a flutter point there would be).
fn curve_intervals(
    b: &BandedBridge<'_>,
    (solved, moves): (&[[Moved; 2]], &[(usize, usize)]),
    (i, c): (usize, &ModeCurve),
    speeds: &[f64],
) -> CurveIntervals {
    let mut out = CurveIntervals {
        frequency: Vec::with_capacity(speeds.len()),
        damping_ratio: Vec::with_capacity(speeds.len()),
    };
    for (k, &u) in speeds.iter().enumerate() {
        let point = (c.frequency[k].zip(c.damping_ratio[k])).and_then(|(f, z)| {
            let read = |m: &Moved| {
                let moved = m.curves.as_ref()?.get(i)?;
                let (mf, mz) = moved.frequency[k].zip(moved.damping_ratio[k])?;
                Some([mf, mz])
            };
            let at = |width: f64| u / (f * width);
            let [df, dz] = moved_offsets(b, (solved, moves), [f, z], at, read)?;
            Some(([f - df[0], f + df[1]], [z - dz[0], z + dz[1]]))
        });
        out.frequency.push(point.map(|p| p.0));
        out.damping_ratio.push(point.map(|p| p.1));
    }
    out
}

/// Offsets (below, above) of the `N` quantities `x0` from the moves (`solved`, one pair
/// per entry of `moves`): each move's reading (`read`; `None` leaves the interval open)
/// with its offset from `x0` widened by its source's [`source_scale`] at the reduced
/// velocity `v_r` gives for a chord, root-sum-square per side ([`rss_offsets`]). The one
/// rule behind every interval of a bridge answer.
fn moved_offsets<const N: usize>(
    b: &BandedBridge<'_>,
    (solved, moves): (&[[Moved; 2]], &[(usize, usize)]),
    x0: [f64; N],
    v_r: impl Fn(f64) -> f64,
    read: impl Fn(&Moved) -> Option<[f64; N]>,
) -> Option<[[f64; 2]; N]> {
    let pairs = solved.iter().zip(moves).map(|(p, &(source, _))| {
        let k = source_scale(b, source, &v_r);
        p.each_ref()
            .map(|m| read(m).map(|x| std::array::from_fn(|q| x0[q] + k * (x[q] - x0[q]))))
    });
    rss_offsets(x0, pairs)
}

/// The factor on `source`'s moves ([`super::edge_scale`] of its bands at the reduced
/// velocity `v_r` gives for its strips' chord).
fn source_scale(b: &BandedBridge<'_>, source: usize, v_r: impl Fn(f64) -> f64) -> f64 {
    (b.specs.iter().zip(b.bands))
        .filter_map(|(spec, x)| x.as_ref().filter(|x| x.source == source).map(|x| (spec, x)))
        .map(|(spec, x)| edge_scale(&x.bands, v_r(spec.section.width)))
        .fold(1.0, f64::max)
}

/// The bridge with derivative `k` (its place in [`NAMES`]) of every strip of `source` at
/// its lower (or `upper`) limit, solved as the answer was.
fn solve(
    b: &BandedBridge<'_>,
    source: usize,
    k: usize,
    upper: bool,
    ctl: Control<'_>,
) -> Result<Moved, AeroError> {
    let specs: Vec<StripSpec> = (b.specs.iter().zip(b.bands))
        .map(|(spec, bands)| {
            let mut spec = spec.clone();
            let limit = (bands.iter().filter(|x| x.source == source))
                .flat_map(StripBands::limits)
                .find(|(column, _, _)| *column == k);
            if let Some((_, lo, hi)) = limit {
                spec.table.columns[k] = Some(if upper { hi } else { lo }.clone());
            }
            spec
        })
        .collect();
    let bridge = assemble(b.structure, &specs)?;
    let r = bridge
        .system
        .flutter(b.range, bridge.reach, b.tolerance, ctl)?;
    Ok(Moved {
        flutter: match (r.critical_wind_speed, r.flutter_frequency, r.critical_mode) {
            (Some(u), Some(f), Some(k)) => Some((u, f, k)),
            _ => None,
        },
        divergence: bridge.system.divergence().map(|d| d.wind_speed),
        curves: match b.diagram {
            Some(speeds) => Some(bridge.system.diagram(speeds, ctl)?),
            None => None,
        },
    })
}

#[cfg(test)]
#[path = "multimode_tests.rs"]
mod tests;
