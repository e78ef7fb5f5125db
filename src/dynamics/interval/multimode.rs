//! Intervals on a bridge's U_cr, f_cr and U_div from its strips' derivative bands.
//!
//! The section's rule ([`super`]): each banded derivative moved to each of its band's
//! limits, the bridge solved again, the moves combined root-sum-square per side. What
//! moves together is one source's derivative: strips that read one model (or one table)
//! carry its errors alike, so its H1 moves on all of them at once; two sources' errors
//! are taken as independent, as two derivatives' are. (Moving each strip on its own
//! would treat one model's error on two spans as two errors that partly cancel, and
//! narrow the interval by up to 1/sqrt(strips).) Strips without bands add no width.

use super::{Intervals, rss_offsets};
use crate::aero::AeroError;
use crate::aero::derivatives::{Bands, DerivativeTable};
use crate::control::Control;
use crate::dynamics::bridge::{StripSpec, assemble};
use crate::dynamics::modal::ModalInput;
use crate::dynamics::multimode::{Divergence, MultimodeResult};
use crate::dynamics::par_map_counted;
use crate::dynamics::scanlan::NAMES;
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
}

/// A bridge answer's intervals `[low, high]`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BridgeIntervals {
    /// U_cr and f_cr; `None` without flutter, or when a band limit leaves none.
    pub flutter: Option<Intervals>,
    /// U_div (m/s); `None` without divergence, or when a band limit leaves none.
    pub divergence: Option<[f64; 2]>,
}

/// What one move gives: the flutter point (U, f, critical mode) and U_div.
#[derive(Debug, Clone, Copy)]
struct Moved {
    flutter: Option<(f64, f64, usize)>,
    divergence: Option<f64>,
}

/// The intervals of a bridge's answer `result` and divergence `divergence`, from the
/// strips' bands (none when no strip has any); the moves run on `par`'s threads and
/// report `ctl`'s progress. Warnings go to `warnings`: an interval left open, strips that
/// add no width, and a critical mode that changes within the bands.
pub fn bridge_intervals(
    b: &BandedBridge<'_>,
    (result, divergence): (&MultimodeResult, Option<&Divergence>),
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
        .flat_map(|&s| (0..8).map(move |j| (s, j)))
        .filter(|&(s, j)| {
            b.bands
                .iter()
                .flatten()
                .any(|x| x.source == s && column(&x.bands.lower, j) != column(&x.bands.upper, j))
        })
        .collect();
    let solved = par_map_counted(par, &moves, ctl, |&(source, j), ctl| {
        Ok([
            solve(b, source, j, false, ctl)?,
            solve(b, source, j, true, ctl)?,
        ])
    });
    let solved = solved.into_iter().collect::<Result<Vec<_>, AeroError>>()?;
    let mut out = BridgeIntervals::default();
    if let (Some(u), Some(f), Some(mode)) = (
        result.critical_wind_speed,
        result.flutter_frequency,
        result.critical_mode,
    ) {
        let pairs = solved
            .iter()
            .map(|p| p.map(|m| m.flutter.map(|(u, f, _)| [u, f])));
        out.flutter = match rss_offsets([u, f], pairs) {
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
    if let Some(d) = divergence {
        let pairs = solved.iter().map(|p| p.map(|m| m.divergence.map(|u| [u])));
        out.divergence = match rss_offsets([d.wind_speed], pairs) {
            Some([[below, above]]) => Some([d.wind_speed - below, d.wind_speed + above]),
            None => {
                warnings.push("no divergence interval: within the derivatives' 90 % bands the bridge may not diverge".into());
                None
            }
        };
    }
    Ok(out)
}

/// Column `j` (H1..H4, A1..A4) of `t`.
fn column(t: &DerivativeTable, j: usize) -> &Vec<f64> {
    t.columns()[j].1
}

/// The bridge with derivative `j` of every strip of `source` at its lower (or `upper`)
/// limit, solved as the answer was.
fn solve(
    b: &BandedBridge<'_>,
    source: usize,
    j: usize,
    upper: bool,
    ctl: Control<'_>,
) -> Result<Moved, AeroError> {
    let (name, _) = DerivativeTable::default().columns()[j];
    let k = NAMES
        .iter()
        .position(|n| *n == name)
        .expect("H1..A4 are named");
    let specs: Vec<StripSpec> = (b.specs.iter().zip(b.bands))
        .map(|(spec, bands)| {
            let mut spec = spec.clone();
            if let Some(x) = bands.as_ref().filter(|x| x.source == source) {
                let limit = if upper {
                    &x.bands.upper
                } else {
                    &x.bands.lower
                };
                spec.table.columns[k] = Some(column(limit, j).clone());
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
    })
}

#[cfg(test)]
mod tests {
    use super::super::tests::{case, scaled};
    use super::*;
    use crate::dynamics::frequency::frequency_domain;
    use crate::dynamics::interval::intervals;
    use crate::dynamics::modal::ModalStructure;
    use crate::dynamics::scanlan::ScanlanTable;

    /// Tight enough that the bisection's rounding (a few 1e-5 m/s) is far below the
    /// offsets compared (tenths of a m/s).
    const TOLERANCE: f64 = 1e-5;

    /// The 2-DOF case as a bridge: its two uniform modes over the unit span, one strip
    /// or the span's halves (span paths `half/0`, `half/1`), with +-2 % bands.
    fn bridge(halves: bool) -> (ModalInput, Vec<StripSpec>, Bands) {
        let (t, section, s) = case();
        let modal = ModalInput::from(&ModalStructure::from(&s));
        let whole = StripSpec::whole(ScanlanTable::from(&t), section);
        let specs = if halves {
            [[0.0, 0.5], [0.5, 1.0]]
                .into_iter()
                .enumerate()
                .map(|(k, span)| StripSpec {
                    span: Some(span),
                    span_path: format!("half/{k}"),
                    ..whole.clone()
                })
                .collect()
        } else {
            vec![whole]
        };
        let bands = Bands {
            lower: scaled(&t, 0.98),
            upper: scaled(&t, 1.02),
        };
        (modal, specs, bands)
    }

    /// The bridge's answer and its intervals with each strip's source (`None`: no bands).
    fn solved(halves: bool, sources: &[Option<usize>]) -> (f64, BridgeIntervals, Vec<String>) {
        let (modal, specs, bands) = bridge(halves);
        let bands: Vec<Option<StripBands>> = (sources.iter())
            .map(|s| {
                s.map(|source| StripBands {
                    source,
                    bands: bands.clone(),
                })
            })
            .collect();
        let b = BandedBridge {
            structure: &modal,
            specs: &specs,
            bands: &bands,
            range: None,
            tolerance: TOLERANCE,
        };
        let system = assemble(&modal, &specs).unwrap();
        let result = (system.system)
            .flutter(None, system.reach, TOLERANCE, Control::none())
            .unwrap();
        let divergence = system.system.divergence();
        let mut warnings = Vec::new();
        let iv = bridge_intervals(
            &b,
            (&result, divergence.as_ref()),
            Par::Seq,
            Control::none(),
            &mut warnings,
        )
        .unwrap();
        (result.critical_wind_speed.unwrap(), iv, warnings)
    }

    /// The section's own intervals (the 2-DOF determinant) and the bridge's (p-k on its
    /// two modes) come from the same moves of the same derivatives: they agree to the
    /// two solvers' difference (here under 1e-7 relative; 1e-5 leaves room for either
    /// solver's stopping rule and is a thousandth of the half-widths, 1 % of U_cr).
    #[test]
    fn a_section_as_a_bridge_gets_the_sections_intervals() {
        let (t, section, s) = case();
        let bands = bridge(false).2;
        let mut r = frequency_domain(&t, &section, &s, None).unwrap();
        let point = r.point();
        let own = intervals(&t, &bands, &section, &s, None, point, &mut r)
            .unwrap()
            .unwrap();
        let (u, iv, warnings) = solved(false, &[Some(0)]);
        let iv_flutter = iv.flutter.unwrap();
        assert!(warnings.is_empty(), "{warnings:?}");
        for (a, b) in iv_flutter
            .critical_wind_speed
            .iter()
            .zip(own.critical_wind_speed)
        {
            assert!((a / b - 1.0).abs() < 1e-5, "{a} against {b} (U_cr {u})");
        }
        for (a, b) in iv_flutter
            .flutter_frequency
            .iter()
            .zip(own.flutter_frequency)
        {
            assert!((a / b - 1.0).abs() < 1e-5, "{a} against {b}");
        }
        let mut w = Vec::new();
        let (_, div) =
            super::super::divergence_with_interval(&t, Some(&bands), &section, &s, &mut w).unwrap();
        let [lo, hi] = iv.divergence.unwrap();
        let [dlo, dhi] = div.unwrap();
        assert!((lo / dlo - 1.0).abs() < 1e-9 && (hi / dhi - 1.0).abs() < 1e-9);
    }

    /// Two halves of one source move together: the whole girder's interval. Two sources'
    /// moves are independent: each half carries half the girder's load, so to first order
    /// each moves U_cr half as far, and their root sum of squares is 1/sqrt(2) of the
    /// whole's offsets (to the bands' non-linearity: 0.2 % at +-2 %; 1 % allowed).
    #[test]
    fn one_sources_strips_move_together_and_two_sources_add_in_quadrature() {
        let (u, whole, _) = solved(false, &[Some(0)]);
        let (u_shared, shared, _) = solved(true, &[Some(0), Some(0)]);
        let (_, apart, _) = solved(true, &[Some(0), Some(1)]);
        assert!((u_shared - u).abs() < 1e-4, "{u_shared} against {u}");
        let half_widths = |iv: &BridgeIntervals| {
            let [lo, hi] = iv.flutter.unwrap().critical_wind_speed;
            [u - lo, hi - u]
        };
        let (w, s, a) = (
            half_widths(&whole),
            half_widths(&shared),
            half_widths(&apart),
        );
        for side in 0..2 {
            assert!(w[side] > 0.1, "{w:?}");
            assert!(
                (s[side] / w[side] - 1.0).abs() < 1e-3,
                "{s:?} against {w:?}"
            );
            let ratio = a[side] / w[side];
            assert!(
                (ratio * 2f64.sqrt() - 1.0).abs() < 0.01,
                "{ratio} (side {side})"
            );
        }
    }

    /// A band that lets another mode go first is named: H1's upper limit at minus H1
    /// turns the heave mode's aerodynamic damping negative, so heave (mode 0) crosses
    /// before the torsion mode (1) that flutters on the table itself.
    #[test]
    fn a_band_that_lets_another_mode_flutter_first_is_named() {
        let (modal, specs, mut bands) = bridge(false);
        bands.upper.H1 = bands.lower.H1.iter().map(|h| -h / 0.98).collect();
        let bands = [Some(StripBands { source: 0, bands })];
        let b = BandedBridge {
            structure: &modal,
            specs: &specs,
            bands: &bands,
            range: None,
            tolerance: TOLERANCE,
        };
        let system = assemble(&modal, &specs).unwrap();
        let result = (system.system)
            .flutter(None, system.reach, TOLERANCE, Control::none())
            .unwrap();
        assert_eq!(result.critical_mode, Some(1));
        let mut warnings = Vec::new();
        let iv = bridge_intervals(
            &b,
            (&result, None),
            Par::Seq,
            Control::none(),
            &mut warnings,
        )
        .unwrap();
        assert!(
            warnings
                .iter()
                .any(|w| w.contains("mode 0 can flutter first instead of mode 1")),
            "{warnings:?}"
        );
        let [lo, _] = iv.flutter.unwrap().critical_wind_speed;
        assert!(lo < 0.5 * result.critical_wind_speed.unwrap(), "{lo}");
    }

    /// A strip without bands adds no width and is named; without any bands there is no
    /// interval.
    #[test]
    fn strips_without_bands_add_no_width_and_are_named() {
        let (_, apart, _) = solved(true, &[Some(0), Some(1)]);
        let (u, one, warnings) = solved(true, &[Some(0), None]);
        assert!(
            warnings
                .iter()
                .any(|w| w.starts_with("no bands on half/1:")),
            "{warnings:?}"
        );
        let [lo, hi] = one.flutter.unwrap().critical_wind_speed;
        let [alo, ahi] = apart.flutter.unwrap().critical_wind_speed;
        assert!(lo < u && hi > u);
        assert!(alo < lo && ahi > hi, "[{lo}, {hi}] inside [{alo}, {ahi}]");
        let (_, none, warnings) = solved(true, &[None, None]);
        assert_eq!(none, BridgeIntervals::default());
        assert!(warnings.is_empty(), "{warnings:?}");
    }
}
