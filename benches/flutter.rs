//! Flutter benchmark: the whole time-domain search on a 1000-neuron-per-motion model
//! against ONE simulation of the numpy reference (scripts/reference/flutter_reference.py)
//! of the same scheme and length (40 heave periods, 100 steps per pitch period).
//! `cargo bench --bench flutter`.

use aeroelm::aero::flat_plate::FlatPlateRecords;
use aeroelm::aero::model::SectionModel;
use aeroelm::aero::training::{Choice, TrainingOptions, train};
use aeroelm::control::Control;
use aeroelm::dynamics::search::{SearchOptions, time_domain_search};
use aeroelm::dynamics::start::initial_state;
use aeroelm::dynamics::structure::Structure;
use aeroelm::dynamics::time_domain::{SimulationOptions, simulate};
use faer::{MatRef, Par};
use std::path::PathBuf;
use std::time::Instant;

mod common;
use common::{data_dir, peak_rss_mib, python, write_npy};

fn export(model: &SectionModel, st: &Structure, dir: &std::path::Path) {
    // The numpy reference implements the superposed form (the bundled model's).
    for (name, mm) in model.form.networks() {
        let e = &mm.members[0];
        let n = e.hidden.neurons();
        write_npy(
            &dir.join(format!("model_{name}_w.npy")),
            MatRef::from_row_major_slice(e.hidden.weights(), 3, n),
        );
        write_npy(
            &dir.join(format!("model_{name}_b.npy")),
            MatRef::from_row_major_slice(e.hidden.bias(), 1, n),
        );
        write_npy(
            &dir.join(format!("model_{name}_beta.npy")),
            MatRef::from_column_major_slice(&e.beta, n, 2),
        );
        let xs: Vec<f64> = e
            .input_scaling
            .mean
            .iter()
            .chain(&e.input_scaling.scale)
            .copied()
            .collect();
        let ys: Vec<f64> = e
            .target_scaling
            .mean
            .iter()
            .chain(&e.target_scaling.scale)
            .copied()
            .collect();
        write_npy(
            &dir.join(format!("model_{name}_xs.npy")),
            MatRef::from_row_major_slice(&xs, 2, 3),
        );
        write_npy(
            &dir.join(format!("model_{name}_ys.npy")),
            MatRef::from_row_major_slice(&ys, 2, 2),
        );
    }
    let json = serde_json::json!({
        "width": model.section.width, "air_density": model.section.air_density,
        "mass": st.mass, "inertia": st.inertia, "heave_frequency": st.heave_frequency,
        "pitch_frequency": st.pitch_frequency, "damping_ratio": st.damping_ratio,
        "heave_amplitude_max": model.heave.amplitude[1],
        "pitch_amplitude_max": model.pitch.amplitude[1],
        // The Rust runs' start (pitch alone, the reference pitch amplitude),
        // so that both simulate the same motion.
        "initial_pitch": initial_state(model, &SimulationOptions::default()).displacement[1],
    });
    std::fs::write(dir.join("structure.json"), json.to_string()).unwrap();
}

fn main() {
    let par = Par::rayon(0);
    let spec = FlatPlateRecords::default();
    let opts = TrainingOptions {
        neurons: Choice::Fixed(1000),
        regularization: Choice::Fixed(1e-2),
        ..TrainingOptions::default()
    };
    let model = train(
        &spec.section(),
        &spec.generate().unwrap(),
        &opts,
        Control::none(),
        par,
    )
    .unwrap();
    let st = Structure::reference_deck(0.01);
    let modal = st.modal("structure").unwrap();
    let dir = data_dir();
    export(&model, &st, &dir);
    println!(
        "# flutter bench: flat plate, 1000 neurons per motion type, zeta 1% ({} threads)",
        par.degree()
    );
    let mut best = f64::INFINITY;
    let mut result = None;
    for _ in 0..3 {
        let t = Instant::now();
        let r = time_domain_search(
            &model,
            &modal,
            &SearchOptions::default(),
            Control::none(),
            par,
        )
        .unwrap();
        best = best.min(t.elapsed().as_secs_f64());
        result = Some(r);
    }
    let r = result.unwrap();
    println!(
        "rust whole search (best of 3): {best:.3} s, {} simulations, U_cr {:.3} m/s, f {:.5} Hz",
        r.iterations.len(),
        r.critical_wind_speed.unwrap_or(f64::NAN),
        r.flutter_frequency.unwrap_or(f64::NAN)
    );
    let u = 78.0;
    let t = Instant::now();
    let full = simulate(
        &model,
        &modal,
        u,
        &SimulationOptions {
            early_stop: false,
            ..SimulationOptions::default()
        },
    );
    println!(
        "rust one full simulation at {u} m/s ({} steps): {:.3} s, growth {:.5}/s",
        full.steps,
        t.elapsed().as_secs_f64(),
        full.growth_rate
    );
    println!(
        "rust peak RSS of the bench process: {:.0} MiB",
        peak_rss_mib()
    );
    let script =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("scripts/reference/flutter_reference.py");
    match std::process::Command::new(python())
        .arg(script)
        .arg(&dir)
        .args(["--wind-speed", &u.to_string()])
        .output()
    {
        Ok(out) if out.status.success() => {
            let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
            let secs = v["seconds"].as_f64().unwrap();
            println!(
                "numpy one simulation at {u} m/s ({} steps, {} force evaluations): {secs:.3} s, growth {:.5}/s",
                v["steps"],
                v["evaluations"],
                v["growth_rate"].as_f64().unwrap_or(f64::NAN)
            );
            println!(
                "rust whole search / numpy one simulation = {:.3} (target <= 0.5)",
                best / secs
            );
        }
        Ok(out) => println!(
            "numpy reference failed: {}",
            String::from_utf8_lossy(&out.stderr)
        ),
        Err(e) => println!("numpy reference skipped: {e}"),
    }
}
