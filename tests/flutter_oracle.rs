//! Flutter of the flat plate (Theodorsen) against the reference table.

use aeroelm::aero::derivatives::DerivativeTable;
use aeroelm::aero::records::Section;
use aeroelm::aero::theodorsen::flat_plate_derivatives;
use aeroelm::dynamics::frequency::frequency_domain;
use aeroelm::dynamics::structure::Structure;

fn section() -> Section {
    Section {
        width: 31.0,
        air_density: 1.2,
        description: None,
    }
}

fn structure(zeta: f64) -> Structure {
    Structure {
        mass: 22740.0,
        inertia: 2.47e6,
        heave_frequency: 0.100,
        pitch_frequency: 0.278,
        damping_ratio: zeta,
        heave_damping_ratio: None,
        pitch_damping_ratio: None,
    }
}

fn theodorsen_table() -> DerivativeTable {
    let mut t = DerivativeTable::default();
    for i in 0..=200 {
        let v = 1.0 + 0.1 * i as f64;
        t.push(v, &flat_plate_derivatives(v));
    }
    t
}

#[test]
fn frequency_domain_matches_the_oracle_table_within_0_1_percent() {
    for (zeta, u_cr, f_cr) in [
        (0.0, 77.307, 0.19477),
        (0.003, 77.869, 0.19333),
        (0.01, 79.078, 0.19027),
    ] {
        let s = structure(zeta).modal("structure").unwrap();
        let r = frequency_domain(&theodorsen_table(), &section(), &s, None).unwrap();
        let u = r.critical_wind_speed.unwrap();
        let f = r.flutter_frequency.unwrap();
        eprintln!(
            "zeta {zeta}: U_cr {u:.3} f {f:.5} v_r {:.3}",
            r.reduced_velocity.unwrap()
        );
        assert!((u - u_cr).abs() / u_cr < 1e-3, "zeta {zeta}: {u} vs {u_cr}");
        assert!((f - f_cr).abs() / f_cr < 1e-3, "zeta {zeta}: {f} vs {f_cr}");
    }
}
