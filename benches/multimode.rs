//! Multimode flutter benchmark: the IABSE Great Belt full bridge (12 modes, 71 nodes) and
//! a 30-mode, 501-node girder. Flutter speed and a 60-speed V-f / V-g diagram, against
//! the numpy reference of the same algorithm (scripts/reference/multimode_reference.py,
//! a full eigendecomposition per p-k iteration). `cargo bench --bench multimode`.

use aeroelm::aero::records::Section;
use aeroelm::control::Control;
use aeroelm::dynamics::bridge::{Bridge, StripSpec, assemble};
use aeroelm::http::dto::{DerivativeTableInput, ModalDto, SectionDto};
use std::time::Instant;

/// The Python interpreter (AEROELM_PYTHON, default python3), as the other benches.
fn python() -> String {
    std::env::var("AEROELM_PYTHON").unwrap_or_else(|_| "python3".into())
}

#[derive(serde::Deserialize)]
struct Case {
    section: SectionDto,
    derivatives: DerivativeTableInput,
    modal: ModalDto,
}

const FIXTURE: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/tests/it/fixtures/iabse/2a.json"
);

/// A simply supported 1 km girder, 501 nodes, 15 vertical and 15 torsional sine modes,
/// the flat plate's derivatives (Theodorsen).
fn girder() -> Bridge {
    use aeroelm::aero::derivatives::DerivativeTable;
    use aeroelm::aero::theodorsen::flat_plate_derivatives;
    use aeroelm::dynamics::modal::{ModalInput, ModeInput};
    let (l, nodes) = (1000.0, 501);
    let x: Vec<f64> = (0..nodes)
        .map(|i| l * i as f64 / (nodes - 1) as f64)
        .collect();
    let mut modes = Vec::new();
    for k in 1..=15 {
        let sine: Vec<f64> = x
            .iter()
            .map(|x| (k as f64 * std::f64::consts::PI * x / l).sin())
            .collect();
        for (f, mass, vertical) in [
            (0.1 * (k * k) as f64, 22740.0, true),
            (0.278 * k as f64, 2.47e6, false),
        ] {
            modes.push(ModeInput {
                frequency: f,
                damping_ratio: 0.01,
                generalized_mass: mass * l / 2.0,
                lateral: None,
                vertical: vertical.then(|| sine.clone()),
                torsion: (!vertical).then(|| sine.clone()),
            });
        }
    }
    let mut t = DerivativeTable::default();
    for i in 0..=200 {
        let v = 1.0 + 0.1 * i as f64;
        t.push(v, &flat_plate_derivatives(v));
    }
    let section = Section {
        width: 31.0,
        air_density: 1.2,
        description: None,
    };
    assemble(
        &ModalInput { nodes: x, modes },
        &[StripSpec::whole((&t).into(), section)],
    )
    .unwrap()
}

fn bridge() -> Bridge {
    let c: Case = serde_json::from_str(&std::fs::read_to_string(FIXTURE).unwrap()).unwrap();
    let spec = StripSpec::whole(c.derivatives.into(), Section::from(c.section));
    assemble(&c.modal.structure(), &[spec]).unwrap()
}

/// Median of `runs` timings (s) of `f`, and its last value.
fn timed<T>(runs: usize, mut f: impl FnMut() -> T) -> (f64, T) {
    let mut times = Vec::with_capacity(runs);
    let mut last = None;
    for _ in 0..runs {
        let t = Instant::now();
        last = Some(f());
        times.push(t.elapsed().as_secs_f64());
    }
    times.sort_by(f64::total_cmp);
    (times[runs / 2], last.unwrap())
}

fn main() {
    let t = Instant::now();
    let b = bridge();
    let assemble_s = t.elapsed().as_secs_f64();
    let (flutter_s, r) = timed(21, || {
        b.system
            .flutter(None, b.reach, 0.005, Control::none())
            .unwrap()
    });
    let speeds: Vec<f64> = (1..=60).map(f64::from).collect();
    let (diagram_s, _) = timed(11, || b.system.diagram(&speeds, Control::none()).unwrap());
    println!(
        "2a (12 modes, 71 nodes): U_cr {:.3} m/s, f {:.4} Hz, mode {:?}; assemble {:.4} s, flutter {:.4} s, 60-speed diagram {:.4} s (medians)",
        r.critical_wind_speed.unwrap(),
        r.flutter_frequency.unwrap(),
        r.critical_mode,
        assemble_s,
        flutter_s,
        diagram_s
    );
    let t = Instant::now();
    let g = girder();
    let assemble_s = t.elapsed().as_secs_f64();
    let (flutter_s, r) = timed(5, || {
        g.system
            .flutter(None, g.reach, 0.005, Control::none())
            .unwrap()
    });
    println!(
        "girder (30 modes, 501 nodes): U_cr {:.3} m/s, mode {:?}; assemble {:.4} s, flutter {:.4} s",
        r.critical_wind_speed.unwrap(),
        r.critical_mode,
        assemble_s,
        flutter_s
    );
    match std::process::Command::new(python())
        .arg(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/scripts/reference/multimode_reference.py"
        ))
        .arg(FIXTURE)
        .output()
    {
        Ok(out) if out.status.success() => {
            println!(
                "numpy reference: {}",
                String::from_utf8_lossy(&out.stdout).trim()
            );
        }
        Ok(out) => println!(
            "numpy reference failed (pip install numpy): {}",
            String::from_utf8_lossy(&out.stderr).trim()
        ),
        Err(e) => println!("numpy reference not run: {e}"),
    }
}
