//! Multimode flutter against the IABSE benchmark (knutankv/wawi's test-suite figures, the
//! cases in `fixtures/iabse/`, see its README): the 2-DOF flat plate, the Great Belt 3-DOF
//! section and the full bridge with 12 modes; and cross-checks against the 2-DOF solver.
//!
//! Tolerances: the benchmark's own (its tests' `isclose` tolerances and 0.5 / 1 % on
//! U_cr), and, tighter, the README's independent p-k solver to its printed digits (4
//! significant digits: 1e-4 Hz and 2e-4 in damping ratio, 0.01 m/s on U_cr).

use crate::common::{section, structure};
use aeroelm::aero::derivatives::DerivativeTable;
use aeroelm::aero::theodorsen::flat_plate_derivatives;
use aeroelm::control::Control;
use aeroelm::dynamics::bridge::{Bridge, StripSpec, assemble};
use aeroelm::dynamics::frequency::frequency_domain;
use aeroelm::dynamics::modal::{ModalInput, ModeInput};
use aeroelm::http::dto::{DerivativeTableInput, DiagramRequest, ModalDto, SectionDto};
use serde::Deserialize;

#[derive(Deserialize)]
struct Case {
    section: SectionDto,
    derivatives: DerivativeTableInput,
    modal: ModalDto,
    diagram: DiagramRequest,
}

/// A benchmark case: the bridge and the diagram's wind speeds.
pub fn iabse(name: &str) -> (Bridge, Vec<f64>) {
    let path = format!(
        "{}/tests/it/fixtures/iabse/{name}.json",
        env!("CARGO_MANIFEST_DIR")
    );
    let c: Case = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    let spec = StripSpec::whole(c.derivatives.into(), c.section.into());
    (
        assemble(&c.modal.structure(), &[spec]).unwrap(),
        c.diagram.wind_speeds,
    )
}

fn flutter(b: &Bridge) -> (f64, f64, usize) {
    let r = b
        .system
        .flutter(None, b.reach, 0.005, Control::none())
        .unwrap();
    (
        r.critical_wind_speed.unwrap(),
        r.flutter_frequency.unwrap(),
        r.critical_mode.unwrap(),
    )
}

#[test]
fn iabse_critical_speeds_frequencies_and_modes() {
    // (case, benchmark U_cr, its tolerance, independent solver U_cr and f_cr, mode)
    for (name, bench, tol, u_ind, f_ind, mode) in [
        ("11a", 77.45, 0.005, 77.480, 0.1940, 1),
        ("11c", 72.3, 0.01, 72.211, 0.2049, 2),
        ("2a", 69.8, 0.01, 69.854, 0.2175, 8),
    ] {
        let (b, _) = iabse(name);
        let (u, f, m) = flutter(&b);
        eprintln!("{name}: U_cr {u:.3} m/s, f {f:.4} Hz, mode {m}");
        assert!((u - bench).abs() / bench < tol, "{name}: {u} vs {bench}");
        // The independent solver's digits (0.01 m/s; the refinement is to 0.005 m/s).
        assert!((u - u_ind).abs() < 0.01, "{name}: {u} vs {u_ind}");
        assert!((f - f_ind).abs() < 1e-4, "{name}: {f} vs {f_ind}");
        assert_eq!(m, mode, "{name}");
    }
}

#[test]
fn iabse_torsional_branches_in_wind() {
    // (case, mode, per speed: benchmark f, zeta, test tolerance, independent f, zeta)
    type Row = (f64, f64, f64, f64, f64);
    let cases: [(&str, usize, Vec<Row>); 3] = [
        (
            "11a",
            1,
            vec![
                (0.279, 0.0096, 0.05, 0.2759, 0.0097),
                (0.2691, 0.0189, 0.10, 0.2691, 0.0189),
                (0.2561, 0.0309, 0.10, 0.2560, 0.0312),
                (0.2340, 0.0418, 0.15, 0.2338, 0.0426),
                (0.1994, 0.0148, 0.25, 0.1997, 0.0159),
            ],
        ),
        (
            "11c",
            2,
            vec![
                (0.2488, 0.0429, 0.10, 0.2473, 0.0433),
                (0.2275, 0.0366, 0.15, 0.2259, 0.0366),
                (0.2049, 0.0015, 0.25, 0.2053, 0.0011),
            ],
        ),
        (
            "2a",
            8,
            vec![
                (0.274, 0.008, 0.10, 0.2742, 0.0082),
                (0.267, 0.014, 0.10, 0.2671, 0.0135),
                (0.254, 0.019, 0.10, 0.2547, 0.0192),
                (0.234, 0.015, 0.10, 0.2346, 0.0157),
                (0.220, 0.004, 0.15, 0.2209, 0.0044),
            ],
        ),
    ];
    // math.isclose: |a - b| <= tol * max(|a|, |b|).
    let isclose = |a: f64, b: f64, tol: f64| (a - b).abs() <= tol * a.abs().max(b.abs());
    for (name, mode, rows) in cases {
        let (b, speeds) = iabse(name);
        let d = b.system.diagram(&speeds, Control::none()).unwrap();
        assert_eq!(
            d.len(),
            b.system.modes(),
            "one curve per mode, in request order"
        );
        for (k, (fb, zb, tol, fi, zi)) in rows.into_iter().enumerate() {
            let f = d[mode].frequency[k].unwrap();
            let z = d[mode].damping_ratio[k].unwrap();
            eprintln!("{name} U {}: f {f:.4} zeta {z:.4}", speeds[k]);
            assert!(
                isclose(f, fb, tol) && isclose(z, zb, tol),
                "{name} U {}: {f} {z}",
                speeds[k]
            );
            assert!(
                (f - fi).abs() < 1e-4 && (z - zi).abs() < 2e-4,
                "{name} U {}: {f} {z}",
                speeds[k]
            );
        }
    }
    // 11a's heave branch as wawi lists it (not asserted by the benchmark): 0.0987 Hz and
    // zeta 0.0400 at 15 m/s; modes keep the request's order (mode 0 is heave).
    let (b, speeds) = iabse("11a");
    let d = b.system.diagram(&speeds, Control::none()).unwrap();
    assert!((d[0].frequency[0].unwrap() - 0.0987).abs() < 1e-4);
    assert!((d[0].damping_ratio[0].unwrap() - 0.0400).abs() < 2e-4);
}

fn theodorsen() -> DerivativeTable {
    let mut t = DerivativeTable::default();
    for i in 0..=200 {
        let v = 1.0 + 0.1 * i as f64;
        t.push(v, &flat_plate_derivatives(v));
    }
    t
}

#[test]
fn the_two_dof_section_agrees_with_the_quartic_solver() {
    // Two independent algorithms on the same table: the 2-DOF determinant (a quartic per
    // v_r) and the multimode p-k solver on the section as two uniform modes.
    let table = theodorsen();
    for zeta in [0.003, 0.01] {
        let s = structure(zeta).modal("structure").unwrap();
        let quartic = frequency_domain(&table, &section(), &s, None).unwrap();
        let bridge = assemble_modal(&(&s).into(), &table);
        let (u, f, m) = flutter(&bridge);
        let (uq, fq) = (
            quartic.critical_wind_speed.unwrap(),
            quartic.flutter_frequency.unwrap(),
        );
        assert!((u - uq).abs() < 0.02, "zeta {zeta}: {u} vs {uq}");
        assert!((f - fq).abs() / fq < 1e-4, "zeta {zeta}: {f} vs {fq}");
        assert_eq!(m, 1, "the torsional mode flutters");
    }
}

fn assemble_modal(s: &aeroelm::dynamics::modal::ModalStructure, table: &DerivativeTable) -> Bridge {
    assemble(
        &ModalInput::from(s),
        &[StripSpec::whole(table.into(), section())],
    )
    .unwrap()
}

#[test]
fn a_thirty_mode_girder_on_five_hundred_nodes_flutters_as_its_fundamental_pair() {
    // A simply supported girder of span L with the reference section: modes sin(k pi x / L)
    // in heave (f_h k^2) and torsion (f_a k), generalised masses m L / 2 and I L / 2. The
    // shapes are orthogonal on the uniform grid (the trapezoid sums are exact), so only
    // pairs of the same k couple, and the lowest pair flutters at the section's speed.
    let (l, nodes) = (1000.0, 501);
    let x: Vec<f64> = (0..nodes)
        .map(|i| l * i as f64 / (nodes - 1) as f64)
        .collect();
    let st = structure(0.01);
    let mut modes = Vec::new();
    for k in 1..=15 {
        let sine: Vec<f64> = x
            .iter()
            .map(|x| (k as f64 * std::f64::consts::PI * x / l).sin())
            .collect();
        let zero = vec![0.0; nodes];
        modes.push(ModeInput {
            frequency: st.heave_frequency * (k * k) as f64,
            damping_ratio: 0.01,
            generalized_mass: st.mass * l / 2.0,
            lateral: Some(zero.clone()),
            vertical: Some(sine.clone()),
            torsion: Some(zero.clone()),
        });
        modes.push(ModeInput {
            frequency: st.pitch_frequency * k as f64,
            damping_ratio: 0.01,
            generalized_mass: st.inertia * l / 2.0,
            lateral: None,
            vertical: None,
            torsion: Some(sine),
        });
    }
    let input = ModalInput { nodes: x, modes };
    let b = assemble(
        &input,
        &[StripSpec::whole((&theodorsen()).into(), section())],
    )
    .unwrap();
    assert_eq!(b.system.modes(), 30);
    let t = std::time::Instant::now();
    let (u, f, m) = flutter(&b);
    eprintln!(
        "30 modes x 501 nodes: U_cr {u:.3} f {f:.4} mode {m} ({:.2} s)",
        t.elapsed().as_secs_f64()
    );
    let s = st.modal("structure").unwrap();
    let quartic = frequency_domain(&theodorsen(), &section(), &s, None).unwrap();
    assert!(
        (u - quartic.critical_wind_speed.unwrap()).abs() < 0.02,
        "{u}"
    );
    assert_eq!(m, 1, "the first torsion mode");
}

#[test]
fn invalid_modal_structures_name_the_field() {
    use aeroelm::aero::AeroError;
    let good = || ModalInput {
        nodes: vec![0.0, 10.0, 20.0],
        modes: vec![ModeInput {
            frequency: 0.2,
            damping_ratio: 0.01,
            generalized_mass: 1.0,
            lateral: None,
            vertical: Some(vec![0.0, 1.0, 0.0]),
            torsion: None,
        }],
    };
    type Mutation = fn(&mut ModalInput);
    let cases: [(Mutation, &str); 9] = [
        (|m| m.nodes = vec![0.0], "modal/nodes"),
        (|m| m.nodes[2] = 5.0, "modal/nodes/2"),
        (|m| m.nodes[1] = f64::NAN, "modal/nodes/1"),
        (|m| m.modes.clear(), "modal/modes"),
        (|m| m.modes[0].frequency = 0.0, "modal/modes/0/frequency"),
        (
            |m| m.modes[0].damping_ratio = 1.0,
            "modal/modes/0/damping_ratio",
        ),
        (
            |m| m.modes[0].vertical = Some(vec![1.0]),
            "modal/modes/0/vertical",
        ),
        (
            |m| m.modes[0].torsion = Some(vec![0.0, f64::INFINITY, 0.0]),
            "modal/modes/0/torsion/1",
        ),
        (
            |m| m.modes[0].vertical = Some(vec![0.0; 3]),
            "modal/modes/0",
        ),
    ];
    let spec = || StripSpec::whole((&theodorsen()).into(), section());
    assert!(assemble(&good(), &[spec()]).is_ok());
    for (mutate, want) in cases {
        let mut m = good();
        mutate(&mut m);
        match assemble(&m, &[spec()]) {
            Err(AeroError::Invalid { path, .. }) => assert_eq!(path, want),
            other => panic!("{want}: {other:?}"),
        }
    }
    // Spans: inside the girder, increasing, not overlapping.
    let span = |from: f64, to: f64, k: usize| StripSpec {
        span: Some([from, to]),
        span_path: format!("modal/sections/{k}"),
        ..spec()
    };
    for (strips, want) in [
        (vec![span(5.0, 2.0, 0)], "modal/sections/0"),
        (vec![span(-1.0, 5.0, 0)], "modal/sections/0"),
        (
            vec![span(0.0, 12.0, 0), span(10.0, 20.0, 1)],
            "modal/sections/1",
        ),
    ] {
        match assemble(&good(), &strips) {
            Err(AeroError::Invalid { path, .. }) => assert_eq!(path, want),
            other => panic!("{want}: {other:?}"),
        }
    }
    let partial = assemble(&good(), &[span(0.0, 10.0, 0)]).unwrap();
    assert!(
        partial.warnings[0].contains("no wind load"),
        "{:?}",
        partial.warnings
    );
}

#[test]
fn the_full_bridge_diagram_on_a_one_metre_grid_has_no_branch_swaps() {
    let (b, _) = iabse("2a");
    let speeds: Vec<f64> = (1..=69).map(f64::from).collect();
    let d = b.system.diagram(&speeds, Control::none()).unwrap();
    for (i, m) in d.iter().enumerate() {
        let f: Vec<f64> = m
            .frequency
            .iter()
            .map(|v| v.expect("no 2a mode is lost"))
            .collect();
        for k in 1..f.len() {
            // The fastest branch (torsion) falls ~0.003 Hz per m/s; a swap jumps by the
            // spacing of two modes (>= 0.01 Hz here).
            assert!(
                (f[k] - f[k - 1]).abs() < 0.005,
                "mode {i} at {} m/s: {} -> {}",
                speeds[k],
                f[k - 1],
                f[k]
            );
        }
    }
    // No two modes ever sit on the same eigenvalue.
    for (k, u) in speeds.iter().enumerate() {
        for i in 0..d.len() {
            for j in i + 1..d.len() {
                let same = (d[i].frequency[k].unwrap() - d[j].frequency[k].unwrap()).abs() < 1e-9
                    && (d[i].damping_ratio[k].unwrap() - d[j].damping_ratio[k].unwrap()).abs()
                        < 1e-9;
                assert!(!same, "modes {i} and {j} coincide at {u} m/s");
            }
        }
    }
    // The critical mode's damping crosses zero between 69 and 70 m/s (U_cr 69.854).
    assert!(d[8].damping_ratio[68].unwrap() > 0.0);
}
