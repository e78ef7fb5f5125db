//! How the default flat-plate data set was chosen (see `FlatPlateRecords::default`).
//!
//! `cargo run --release --example dataset_study -- VSTEP AMPS NTP CYCLES NMAX [LEXP]`
//! trains with default selection (neuron grid capped at NMAX) on a variant of the
//! default records and prints the transfer-function errors against Theodorsen and the
//! held-out record NRMSE. VSTEP > 0: linear v_r steps over 1.5..17; VSTEP < 0: -VSTEP
//! log-spaced values. LEXP scales the lambda grid's decades (0.5: half decades).
use aeroelm::aero::derivatives::extract;
use aeroelm::aero::flat_plate::FlatPlateRecords;
use aeroelm::aero::training::{TrainingOptions, train};
use aeroelm::control::Control;
use faer::Par;
fn main() {
    let a: Vec<f64> = std::env::args()
        .skip(1)
        .map(|s| s.parse().unwrap())
        .collect();
    let (vstep, namp, ntp, cyc, nmax) = (
        a[0],
        a[1] as usize,
        a[2] as usize,
        a[3] as usize,
        a[4] as usize,
    );
    let mut spec = FlatPlateRecords::default();
    if vstep == 0.0 {
        spec.reduced_velocities = (0..25)
            .map(|i| 1.5 * (5.0f64 / 1.5).powf(i as f64 / 25.0))
            .chain((0..49).map(|i| 5.0 + 0.25 * i as f64))
            .collect();
    } else if vstep > 0.0 {
        let nv = ((17.0 - 1.5) / vstep).round() as usize + 1;
        spec.reduced_velocities = (0..nv).map(|i| 1.5 + vstep * i as f64).collect();
    } else {
        let nv = (-vstep) as usize;
        spec.reduced_velocities = (0..nv)
            .map(|i| 1.5 * (17.0f64 / 1.5).powf(i as f64 / (nv - 1) as f64))
            .collect();
    }
    spec.heave_amplitudes = (0..namp)
        .map(|i| 31.0 * (0.01 + 0.02 * i as f64 / (namp.max(2) - 1) as f64))
        .collect();
    spec.pitch_amplitudes = (0..namp)
        .map(|i| (1.0 + 2.0 * i as f64 / (namp.max(2) - 1) as f64).to_radians())
        .collect();
    spec.points_per_cycle = ntp;
    spec.cycles = cyc;
    let recs = spec.generate().unwrap();
    let opts = TrainingOptions {
        neuron_grid: Some(match nmax {
            1 => vec![1000, 1500, 2000, 2500],
            _ => aeroelm::elm::select::DEFAULT_NEURONS
                .iter()
                .copied()
                .filter(|&n| n <= nmax)
                .collect(),
        }),
        regularization_grid: (a.len() > 5)
            .then(|| (-10..=0).map(|e| 10f64.powf(e as f64 * a[5])).collect()),
        ..TrainingOptions::default()
    };
    let m = train(
        &spec.section(),
        &recs,
        &opts,
        Control::none(),
        Par::rayon(0),
    )
    .unwrap();
    for (_, n) in m.form.networks() {
        for t in &n.selection.as_ref().unwrap().targets {
            print!(
                "n {} l {:e} mse {:.2e}; ",
                t.neurons, t.regularization, t.validation_mse
            );
        }
    }
    let v_r: Vec<f64> = (0..=104).map(|i| 2.5 + 0.125 * i as f64).collect();
    let ex = extract(&m, &v_r, None, None, Control::none()).unwrap();
    let mut errs: Vec<f64> = ex.table.flat_plate_errors().into_iter().flatten().collect();
    errs.sort_by(f64::total_cmp);
    let hold = FlatPlateRecords::held_out();
    let mut worst = [0.0f64; 2];
    for r in hold.generate().unwrap() {
        let input = aeroelm::aero::model::PredictionInput {
            wind_speed: r.wind_speed,
            dt: r.dt,
            heave: (r.motion == "heave").then(|| r.displacement.clone()),
            pitch: (r.motion == "pitch").then(|| r.displacement.clone()),
        };
        let p = m.predict(&input, Par::Seq).unwrap();
        let small = r.displacement.iter().fold(0.0f64, |a, v| a.max(v.abs()))
            < if r.motion == "heave" { 0.6 } else { 0.03 };
        for (got, want) in [
            (&p.lift, r.lift.as_ref().unwrap()),
            (&p.moment, r.moment.as_ref().unwrap()),
        ] {
            let e: f64 = got
                .iter()
                .zip(want)
                .map(|(a, b)| (a - b).powi(2))
                .sum::<f64>();
            let s: f64 = want.iter().map(|b| b * b).sum::<f64>();
            let k = if small { 0 } else { 1 };
            worst[k] = worst[k].max((e / s).sqrt());
        }
    }
    println!(
        "\nholdout worst small-amp {:.4} large-amp {:.4}",
        worst[0], worst[1]
    );
    let st = aeroelm::dynamics::structure::Structure::reference_deck(0.01)
        .modal("s")
        .unwrap();
    let vg: Vec<f64> = (0..=60).map(|i| 2.0 + 0.25 * i as f64).collect();
    let table = extract(&m, &vg, None, None, Control::none()).unwrap().table;
    let fd = aeroelm::dynamics::frequency::frequency_domain(&table, &m.section, &st, None).unwrap();
    println!("FD U_cr {:?} (oracle 79.078)", fd.critical_wind_speed);
    println!(
        "rows {} train {:.1}s median {:.4} max {:.4}",
        m.form.networks()[0].1.rows,
        m.training_seconds,
        errs[errs.len() / 2],
        errs.last().unwrap()
    );
}
