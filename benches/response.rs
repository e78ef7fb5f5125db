//! Response benchmark (issue 12's speed targets): one 2,000 s response at T_a / 100 with
//! every step kept, and a 10-speed bifurcation diagram, on 1000-neuron models of the
//! non-linear plate (a_s = 10 degrees, the default records), both forms: superposed (two
//! 1000-neuron networks) and coupled (one on both motions' inputs), each network the
//! default ensemble's two members. Fixed cells (1000 neurons,
//! lambda 0.3, the coupled selection's choice) so that the timing does not depend on the
//! selection. Also the model's force evaluations per step of the integration, and its
//! growth rates at the default iteration tolerance against a 1e-12 one, and the
//! describing function that gives both answers' limit cycles their intervals.
//! `cargo bench --bench response`.

use aeroelm::aero::model::SectionModel;
use aeroelm::aero::nonlinear_plate::NonlinearPlateRecords;
use aeroelm::aero::training::{Choice, FormChoice, TrainingOptions, train};
use aeroelm::control::Control;
use aeroelm::dynamics::describing::flutter_by_amplitude;
use aeroelm::dynamics::diagram::limit_cycles;
use aeroelm::dynamics::integrator::Integrator;
use aeroelm::dynamics::response::{ResponseOptions, respond};
use aeroelm::dynamics::start::Start;
use aeroelm::dynamics::structure::{Modal, Structure};
use aeroelm::dynamics::time_domain::{SimulationOptions, default_dt, simulate};
use faer::Par;
use std::time::Instant;

/// Force evaluations per step over `steps` steps of the bare integration at `u`.
fn evaluations_per_step(model: &SectionModel, s: &Modal, u: f64, steps: usize) -> f64 {
    let dt = default_dt(s);
    let opts = SimulationOptions::default();
    let mut it = Integrator::new(model, s, u, dt, &Start::at([0.0, 0.01], [0.0; 2]), &opts);
    let start = it.evaluations;
    for _ in 0..steps {
        it.step();
    }
    (it.evaluations - start) as f64 / steps as f64
}

fn main() {
    let par = Par::rayon(0);
    let spec = NonlinearPlateRecords {
        saturation: Some(10f64.to_radians()),
        coupled_heave_ratios: vec![0.5],
        ..NonlinearPlateRecords::default()
    };
    let s = Structure::reference_deck(0.005).modal("structure").unwrap();
    let plate = spec.section();
    let onset = plate.linear_onset(&s, 50.0, 100.0, 1e-4).unwrap();
    let records = spec.generate().unwrap();
    println!(
        "# response bench: non-linear plate a_s 10 deg, onset {onset:.3} m/s, {} threads",
        par.degree()
    );
    for (name, form) in [
        ("superposed", FormChoice::Superposed),
        ("coupled", FormChoice::Coupled),
    ] {
        let recs: Vec<_> = match form {
            FormChoice::Superposed => (records.iter())
                .filter(|r| r.motion != "coupled")
                .cloned()
                .collect(),
            FormChoice::Coupled => records.clone(),
        };
        let opts = TrainingOptions {
            form: Some(form),
            neurons: Choice::Fixed(1000),
            regularization: Choice::Fixed(0.3),
            ..TrainingOptions::default()
        };
        let model = train(&plate.section, &recs, &opts, Control::none(), par).unwrap();
        let u = 1.03 * onset;
        let run = ResponseOptions {
            wind_speed: u,
            duration: 2000.0,
            initial: [0.0, 0.01],
            dt: None,
            every: 1,
        };
        let mut best = f64::INFINITY;
        let mut cycle = None;
        for _ in 0..3 {
            let t = Instant::now();
            let r = respond(&model, &s, &run, Control::none()).unwrap();
            best = best.min(t.elapsed().as_secs_f64());
            cycle = r.limit_cycle;
        }
        let per_step = [0.9, 1.03].map(|k| evaluations_per_step(&model, &s, k * onset, 20_000));
        // The iteration's accuracy: growth rates of whole runs (no early stop) at the
        // default tolerance against a 1e-12 one, below, near and above the onset.
        for k in [0.9, 0.97, 1.0, 1.03] {
            let u = k * onset;
            let run = |tolerance: f64| {
                let opts = SimulationOptions {
                    early_stop: false,
                    tolerance,
                    max_iterations: 200,
                    ..SimulationOptions::default()
                };
                simulate(&model, &s, u, &opts)
            };
            let (d, r) = (run(SimulationOptions::default().tolerance), run(1e-12));
            println!(
                "  {name} at {u:.2} m/s: growth rate {:.6e} 1/s ({:.6e} at 1e-12: {:.1e} relative), f {:.6} Hz ({:.6})",
                d.growth_rate,
                r.growth_rate,
                (d.growth_rate / r.growth_rate - 1.0).abs(),
                d.frequency.unwrap_or(f64::NAN),
                r.frequency.unwrap_or(f64::NAN)
            );
        }
        let speeds: Vec<f64> = (0..10).map(|i| 74.0 + 1.5 * i as f64).collect();
        let t = Instant::now();
        limit_cycles(
            &model,
            &s,
            &speeds,
            [0.0, 0.01],
            2000.0,
            par,
            Control::none(),
        )
        .unwrap();
        let diagram = t.elapsed().as_secs_f64();
        // The describing function both answers add for their limit cycles' intervals.
        let t = Instant::now();
        flutter_by_amplitude(&model, &s, par, Control::none()).unwrap();
        let describing = t.elapsed().as_secs_f64();
        println!(
            "{name}: one 2,000 s response at {u:.2} m/s (best of 3) {best:.3} s (target <= 1 s); \
             limit cycle {:?}; force evaluations per step {:.2} at 0.9 U_cr, {:.2} at 1.03 U_cr; \
             10-speed diagram {diagram:.2} s (target <= 10 s); describing function \
             (the intervals) {describing:.2} s",
            cycle.map(|c| (c.pitch_amplitude.to_degrees(), c.heave_amplitude)),
            per_step[0],
            per_step[1]
        );
    }
}
