//! Tests of the bridge intervals (`super`).

use super::super::tests::{case, scaled};
use super::*;
use crate::dynamics::frequency::frequency_domain;
use crate::dynamics::interval::intervals;
use crate::dynamics::modal::ModalStructure;
use crate::dynamics::multimode::StaticSlopes;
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
        trained: None,
    };
    (modal, specs, bands)
}

/// The bridge's answer and its intervals with each strip's source (`None`: no bands),
/// the bands and the strips edited by `edit` first.
fn solved_with(
    halves: bool,
    sources: &[Option<usize>],
    edit: impl Fn(&mut Bands, &mut [StripSpec]),
) -> (MultimodeResult, BridgeIntervals, Vec<String>) {
    drawn(halves, sources, edit, None)
}

/// [`solved_with`], and a diagram at `speeds` with its intervals.
fn drawn(
    halves: bool,
    sources: &[Option<usize>],
    edit: impl Fn(&mut Bands, &mut [StripSpec]),
    speeds: Option<&[f64]>,
) -> (MultimodeResult, BridgeIntervals, Vec<String>) {
    let (modal, mut specs, mut bands) = bridge(halves);
    edit(&mut bands, &mut specs);
    let bands: Vec<Option<StripBands>> = (sources.iter())
        .map(|s| {
            s.map(|source| StripBands {
                source,
                bands: bands.clone(),
                lateral: Vec::new(),
            })
        })
        .collect();
    let b = BandedBridge {
        structure: &modal,
        specs: &specs,
        bands: &bands,
        range: None,
        tolerance: TOLERANCE,
        diagram: speeds,
    };
    let system = assemble(&modal, &specs).unwrap();
    let result = (system.system)
        .flutter(None, system.reach, TOLERANCE, Control::none())
        .unwrap();
    let divergence = system.system.divergence();
    let curves = speeds.map(|v| system.system.diagram(v, Control::none()).unwrap());
    let mut warnings = Vec::new();
    let iv = bridge_intervals(
        &b,
        (&result, divergence.as_ref(), curves.as_deref()),
        Par::Seq,
        Control::none(),
        &mut warnings,
    )
    .unwrap();
    (result, iv, warnings)
}

/// [`solved_with`] the bands as they are; U_cr for the answer.
fn solved(halves: bool, sources: &[Option<usize>]) -> (f64, BridgeIntervals, Vec<String>) {
    let (result, iv, warnings) = solved_with(halves, sources, |_, _| {});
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
        super::super::divergence_with_interval(&t, Some(&bands), &section, &s, None, &mut w)
            .unwrap();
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
    let (result, iv, warnings) = solved_with(false, &[Some(0)], |b, _| {
        b.upper.H1 = b.lower.H1.iter().map(|h| -h / 0.98).collect();
    });
    assert_eq!(result.critical_mode, Some(1));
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

/// A strip with its static moment slope given reads U_div from it, and its bands no longer
/// move U_div: with one half given the interval comes from the other half's moves
/// (narrower than the whole girder's), with both none.
#[test]
fn given_static_slopes_take_their_strips_out_of_the_divergence_interval() {
    let slopes = StaticSlopes::new(1.5, None, None, "static_slopes").unwrap();
    let given = |k: usize| {
        move |_: &mut Bands, specs: &mut [StripSpec]| specs[k].static_slopes = Some(slopes)
    };
    let width = |iv: &BridgeIntervals| iv.divergence.map(|[lo, hi]| hi - lo);
    let (_, read, _) = solved_with(true, &[Some(0), Some(0)], |_, _| {});
    let (_, one, _) = solved_with(true, &[Some(0), Some(0)], given(0));
    let (_, both, _) = solved_with(true, &[Some(0), Some(0)], |b, specs| {
        given(0)(b, specs);
        given(1)(b, specs);
    });
    let (read, one) = (width(&read).unwrap(), width(&one).unwrap());
    assert!(0.0 < one && one < read, "{one} against {read}");
    assert_eq!(both.divergence, None);
}

/// A diagram's damping interval at U_cr is U_cr's interval seen through the damping's
/// slope there (to first order each move shifts the crossing by its damping change over
/// the slope, and the root sums of squares agree): the critical mode's zeta interval at
/// U_cr holds zero, its offsets are the slope times U_cr's to 2 % (the bands' +-2 % make
/// the second order that small), and every point of every curve lies in its interval.
#[test]
fn a_diagrams_damping_interval_at_u_cr_is_u_crs_interval_through_the_slope() {
    let (u, iv, _) = solved(false, &[Some(0)]);
    let [lo, hi] = iv.flutter.unwrap().critical_wind_speed;
    let du = 0.05;
    let speeds = [u - du, u, u + du];
    let (result, iv, _) = drawn(false, &[Some(0)], |_, _| {}, Some(&speeds));
    let mode = result.critical_mode.unwrap();
    let (modal, specs, _) = bridge(false);
    let curves = (assemble(&modal, &specs).unwrap().system)
        .diagram(&speeds, Control::none())
        .unwrap();
    let z = &curves[mode].damping_ratio;
    let slope = (z[2].unwrap() - z[0].unwrap()) / (2.0 * du);
    assert!(slope < 0.0, "the damping falls through zero: {slope}");
    let diagram = iv.diagram.unwrap();
    let [zlo, zhi] = diagram[mode].damping_ratio[1].unwrap();
    let z0 = z[1].unwrap();
    assert!(
        zlo < 0.0 && 0.0 < zhi && z0.abs() < 1e-4,
        "[{zlo}, {zhi}] around {z0}"
    );
    // A move that lowers U_cr lowers the damping at U_cr: the lower sides correspond.
    let (want_lo, want_hi) = (-slope * (u - lo), -slope * (hi - u));
    assert!(
        ((z0 - zlo) / want_lo - 1.0).abs() < 0.02,
        "{} against {want_lo}",
        z0 - zlo
    );
    assert!(
        ((zhi - z0) / want_hi - 1.0).abs() < 0.02,
        "{} against {want_hi}",
        zhi - z0
    );
    for (c, d) in curves.iter().zip(&diagram) {
        for k in 0..speeds.len() {
            let ([flo, fhi], [dlo, dhi]) = (d.frequency[k].unwrap(), d.damping_ratio[k].unwrap());
            let (f, z) = (c.frequency[k].unwrap(), c.damping_ratio[k].unwrap());
            assert!(flo <= f && f <= fhi && dlo <= z && z <= dhi);
        }
    }
}
