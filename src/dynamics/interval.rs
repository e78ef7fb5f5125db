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

pub use multimode::{BandedBridge, BridgeIntervals, StripBands, bridge_intervals};

use super::frequency::{FlutterResult, frequency_domain};
use super::multimode::{Divergence, section_divergence};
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

/// A warning for a flutter point at reduced velocity `v_r` read off a model (`whose`,
/// e.g. `the model's`), when it lies past [`EDGE_POSITION`] in either motion's trained
/// reduced velocities `ranges` (`SectionModel::reduced_velocity_ranges`; the one it is
/// further out in is named).
pub fn edge_warning(v_r: f64, ranges: [[f64; 2]; 2], whose: &str) -> Option<String> {
    let range = (ranges.into_iter())
        .max_by(|a, b| range_position(v_r, *a).total_cmp(&range_position(v_r, *b)))?;
    let xi = range_position(v_r, range);
    if xi <= EDGE_POSITION {
        return None;
    }
    let [lo, hi] = range;
    let place = if xi > 1.0 {
        "beyond"
    } else {
        "near the end of"
    };
    Some(format!(
        "the flutter reduced velocity {v_r:.2} lies {place} {whose} trained range [{lo:.2}, {hi:.2}], where the intervals hold less often (the sampling study: 84 % of such answers held the oracle, 97 % nearer the middle); records past it calibrate the answer"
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

/// The static divergence speed of a section's `table` ([`section_divergence`]) and,
/// with `bands`, its interval `[low, high]`, the same rule as U_cr's (each derivative
/// moved to its band's limits; at the table's largest reduced velocity, where U_div is
/// read, only the stiffness derivatives move it). The interval describes the model's
/// reading; how far a quasi-static reading lies from the static limit is the divergence
/// warning's to say. A warning is added to `warnings` when a band limit leaves no
/// divergence (the interval would be open).
pub fn divergence_with_interval(
    table: &DerivativeTable,
    bands: Option<&Bands>,
    section: &Section,
    s: &Modal,
    warnings: &mut Vec<String>,
) -> Result<(Option<Divergence>, Option<[f64; 2]>), AeroError> {
    let Some(d) = section_divergence(table, section, s)? else {
        return Ok((None, None));
    };
    let Some(bands) = bands else {
        return Ok((Some(d), None));
    };
    let u = d.wind_speed;
    let solve = |moved: &DerivativeTable| {
        Ok(section_divergence(moved, section, s)?.map(|m| [m.wind_speed]))
    };
    match band_offsets(table, bands, [u], solve)? {
        Some([[below, above]]) => Ok((Some(d), Some([u - below, u + above]))),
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
mod tests {
    use super::*;
    use crate::aero::study;

    pub(super) fn case() -> (DerivativeTable, Section, Modal) {
        let v: Vec<f64> = (0..=120).map(|i| 2.0 + 0.12 * f64::from(i)).collect();
        let reference = study::structures()[0].modal("s").unwrap();
        (
            DerivativeTable::flat_plate(&v).unwrap(),
            study::study_section(),
            reference,
        )
    }

    /// The table with every derivative moved by `rel` of its own size.
    pub(super) fn scaled(t: &DerivativeTable, rel: f64) -> DerivativeTable {
        let mut out = DerivativeTable::default();
        for i in 0..t.len() {
            let d = t.row(i);
            let w = d.offset(&d, rel - 1.0);
            out.push(t.reduced_velocity[i], &w);
        }
        out
    }

    #[test]
    fn a_flutter_point_near_an_end_of_either_trained_range_is_named() {
        let ranges = [[2.0, 16.0], [3.0, 15.0]];
        assert_eq!(edge_warning(9.0, ranges, "the model's"), None);
        // 14.5 is at 0.86 of the heave range, 0.92 of the pitch range.
        let w = edge_warning(14.5, ranges, "the model's").unwrap();
        assert!(
            w.contains("near the end of the model's trained range [3.00, 15.00]"),
            "{w}"
        );
        let w = edge_warning(1.5, ranges, "model \"m\"'s").unwrap();
        assert!(
            w.contains("beyond model \"m\"'s trained range [3.00, 15.00]"),
            "{w}"
        );
    }

    /// A point of another method (here the frequency-domain point moved by 8 %, as a time
    /// domain that disagrees) gets the offsets of the model's own frequency-domain point,
    /// spanned to hold that point too, and a warning; a point that agrees gets no warning.
    #[test]
    fn another_methods_point_gets_an_interval_that_spans_the_frequency_domains() {
        let (t, section, s) = case();
        let base = frequency_domain(&t, &section, &s, None).unwrap();
        let (u0, f0) = base.point().unwrap();
        let bands = Bands {
            lower: scaled(&t, 0.99),
            upper: scaled(&t, 1.01),
        };
        let mut same = base.clone();
        let own = intervals(&t, &bands, &section, &s, None, base.point(), &mut same)
            .unwrap()
            .unwrap();
        assert!(same.warnings.is_empty(), "{:?}", same.warnings);
        let [lo0, hi0] = own.critical_wind_speed;
        for k in [1.08, 0.92] {
            let mut other = base.clone();
            other.critical_wind_speed = Some(k * u0);
            other.flutter_frequency = Some(f0);
            let iv = intervals(&t, &bands, &section, &s, None, base.point(), &mut other)
                .unwrap()
                .unwrap();
            let [lo, hi] = iv.critical_wind_speed;
            let (below, above) = (u0 - lo0, hi0 - u0);
            assert_eq!(lo, (k * u0).min(u0) - below);
            assert_eq!(hi, (k * u0).max(u0) + above);
            assert_eq!(iv.flutter_frequency, own.flutter_frequency);
            assert!(
                other.warnings.iter().any(|w| w.contains("span both")),
                "{:?}",
                other.warnings
            );
        }
    }

    /// U_div goes as 1 / sqrt(K^2 A3) at the table's largest reduced velocity (the
    /// torsion row of the static problem; H3 enters only its heave row, which no
    /// eigenvalue sees), so bands of +-4 % on every derivative give [U / sqrt(1.04),
    /// U / sqrt(0.96)]; a limit that turns the moment slope over leaves no divergence.
    #[test]
    fn the_divergence_interval_follows_the_moment_slopes_band() {
        let (t, section, s) = case();
        let mut warnings = Vec::new();
        let none = divergence_with_interval(&t, None, &section, &s, &mut warnings).unwrap();
        let u = none.0.expect("the plate diverges").wind_speed;
        assert_eq!(none.1, None);
        let bands = Bands {
            lower: scaled(&t, 0.96),
            upper: scaled(&t, 1.04),
        };
        let (d, iv) =
            divergence_with_interval(&t, Some(&bands), &section, &s, &mut warnings).unwrap();
        assert_eq!(d.map(|d| d.wind_speed), Some(u));
        let [lo, hi] = iv.expect("an interval");
        let close = |a: f64, b: f64| (a / b - 1.0).abs() < 1e-9;
        assert!(close(lo, u / 1.04f64.sqrt()), "{lo} against {u}");
        assert!(close(hi, u / 0.96f64.sqrt()), "{hi} against {u}");
        assert!(warnings.is_empty(), "{warnings:?}");
        let turned = Bands {
            lower: scaled(&t, -0.5),
            upper: scaled(&t, 1.04),
        };
        let (d, iv) =
            divergence_with_interval(&t, Some(&turned), &section, &s, &mut warnings).unwrap();
        assert!(d.is_some() && iv.is_none());
        assert!(warnings[0].contains("may not diverge"), "{warnings:?}");
    }

    #[test]
    fn bands_of_zero_width_give_the_point_and_wider_bands_a_wider_interval() {
        let (t, section, s) = case();
        let mut r = frequency_domain(&t, &section, &s, None).unwrap();
        let (u, f) = r.point().unwrap();
        let point = Bands {
            lower: t.clone(),
            upper: t.clone(),
        };
        let iv = intervals(&t, &point, &section, &s, None, Some((u, f)), &mut r)
            .unwrap()
            .unwrap();
        assert_eq!(iv.critical_wind_speed, [u, u]);
        assert_eq!(iv.flutter_frequency, [f, f]);
        let mut width = 0.0;
        for rel in [0.01, 0.03] {
            let bands = Bands {
                lower: scaled(&t, 1.0 - rel),
                upper: scaled(&t, 1.0 + rel),
            };
            let iv = intervals(&t, &bands, &section, &s, None, Some((u, f)), &mut r)
                .unwrap()
                .unwrap();
            let [lo, hi] = iv.critical_wind_speed;
            assert!(lo < u && u < hi, "{u} in [{lo}, {hi}]");
            assert!(hi - lo > width, "wider bands, wider interval");
            // Each derivative within a few % moves U_cr by at most a few %.
            assert!(hi - lo < 8.0 * rel * u, "{lo} {hi}");
            width = hi - lo;
        }
    }
}
