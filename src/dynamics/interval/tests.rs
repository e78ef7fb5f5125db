//! Tests of the section intervals (`super`), and the case the bridge's tests share.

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

/// Bands of a model whose trained range puts the flutter point (v_r 13.4 here) past
/// 0.9 of it widen the intervals' offsets by EDGE_INTERVAL_FACTOR, with the warning;
/// the same bands given with a table (no trained range) do not. U_div, read at the
/// table's largest v_r (its range's end), is widened alike.
#[test]
fn intervals_near_the_end_of_the_trained_range_are_widened() {
    let (t, section, s) = case();
    let mut given = Bands {
        lower: scaled(&t, 0.99),
        upper: scaled(&t, 1.01),
        trained: None,
    };
    let mut r = frequency_domain(&t, &section, &s, None).unwrap();
    let point = r.point();
    let (u, f) = point.unwrap();
    let plain = intervals(&t, &given, &section, &s, None, point, &mut r)
        .unwrap()
        .unwrap();
    let mut w = Vec::new();
    let plain_div = divergence_with_interval(&t, Some(&given), &section, &s, None, &mut w).unwrap();
    assert!(
        r.warnings.is_empty() && w.is_empty(),
        "{:?} {w:?}",
        r.warnings
    );
    let v_r = u / (f * section.width);
    let hi = t.reduced_velocity[t.len() - 1];
    for (range, widened) in [([2.0, hi], false), ([v_r - 9.0, v_r + 0.3], true)] {
        given.trained = Some([range, [2.0, hi]]);
        let mut r = frequency_domain(&t, &section, &s, None).unwrap();
        let iv = intervals(&t, &given, &section, &s, None, point, &mut r)
            .unwrap()
            .unwrap();
        let k = if widened { EDGE_INTERVAL_FACTOR } else { 1.0 };
        let close = |a: f64, b: f64| (a - b).abs() < 1e-12 * b.abs();
        for (got, was, x) in [
            (iv.critical_wind_speed, plain.critical_wind_speed, u),
            (iv.flutter_frequency, plain.flutter_frequency, f),
        ] {
            assert!(close(got[0], x - k * (x - was[0])), "{got:?} {was:?}");
            assert!(close(got[1], x + k * (was[1] - x)), "{got:?} {was:?}");
        }
        assert_eq!(r.warnings.iter().any(|w| w.contains("widened")), widened);
        let (d, div) =
            divergence_with_interval(&t, Some(&given), &section, &s, None, &mut w).unwrap();
        let (d, [lo, hi], [plo, phi]) = (d.unwrap().wind_speed, div.unwrap(), plain_div.1.unwrap());
        let e = EDGE_INTERVAL_FACTOR;
        assert!(close(lo, d - e * (d - plo)) && close(hi, d + e * (phi - d)));
    }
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
        trained: None,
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
/// U / sqrt(0.96)]; a limit that turns the moment slope over leaves no divergence; a
/// given static moment slope has no interval (the bands are the table's, not its).
#[test]
fn the_divergence_interval_follows_the_moment_slopes_band() {
    let (t, section, s) = case();
    let mut warnings = Vec::new();
    let none = divergence_with_interval(&t, None, &section, &s, None, &mut warnings).unwrap();
    let u = none.0.expect("the plate diverges").wind_speed;
    assert_eq!(none.1, None);
    let bands = Bands {
        lower: scaled(&t, 0.96),
        upper: scaled(&t, 1.04),
        trained: None,
    };
    let (d, iv) =
        divergence_with_interval(&t, Some(&bands), &section, &s, None, &mut warnings).unwrap();
    assert_eq!(d.map(|d| d.wind_speed), Some(u));
    let [lo, hi] = iv.expect("an interval");
    let close = |a: f64, b: f64| (a / b - 1.0).abs() < 1e-9;
    assert!(close(lo, u / 1.04f64.sqrt()), "{lo} against {u}");
    assert!(close(hi, u / 0.96f64.sqrt()), "{hi} against {u}");
    assert!(warnings.is_empty(), "{warnings:?}");
    let turned = Bands {
        lower: scaled(&t, -0.5),
        upper: scaled(&t, 1.04),
        trained: None,
    };
    let (d, iv) =
        divergence_with_interval(&t, Some(&turned), &section, &s, None, &mut warnings).unwrap();
    assert!(d.is_some() && iv.is_none());
    assert!(warnings[0].contains("may not diverge"), "{warnings:?}");
    let given = StaticSlopes::new(1.5, None, None, "static_slopes").unwrap();
    let (d, iv) =
        divergence_with_interval(&t, Some(&bands), &section, &s, Some(given), &mut warnings)
            .unwrap();
    assert!(d.is_some_and(|d| d.reduced_velocity.is_none()) && iv.is_none());
}

#[test]
fn bands_of_zero_width_give_the_point_and_wider_bands_a_wider_interval() {
    let (t, section, s) = case();
    let mut r = frequency_domain(&t, &section, &s, None).unwrap();
    let (u, f) = r.point().unwrap();
    let point = Bands {
        lower: t.clone(),
        upper: t.clone(),
        trained: None,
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
            trained: None,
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
