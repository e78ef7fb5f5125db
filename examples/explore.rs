use aeroelm::aero::derivatives::extract;
use aeroelm::aero::flat_plate::FlatPlateRecords;
use aeroelm::aero::model::{TrainingOptions, train};
use aeroelm::aero::theodorsen::flat_plate_derivatives;
use aeroelm::control::Control;
use faer::Par;
use std::f64::consts::PI;
fn main() {
    let a: Vec<f64> = std::env::args().skip(1).map(|s| s.parse().unwrap()).collect();
    let (vstep, namp, ntp, cyc, nmax) = (a[0], a[1] as usize, a[2] as usize, a[3] as usize, a[4] as usize);
    let mut spec = FlatPlateRecords::default();
    let nv = ((17.0 - 1.5) / vstep).round() as usize + 1;
    spec.reduced_velocities = (0..nv).map(|i| 1.5 + vstep * i as f64).collect();
    spec.heave_amplitudes = (0..namp).map(|i| 31.0 * (0.01 + 0.02 * i as f64 / (namp.max(2) - 1) as f64)).collect();
    spec.pitch_amplitudes = (0..namp).map(|i| (1.0 + 2.0 * i as f64 / (namp.max(2) - 1) as f64).to_radians()).collect();
    spec.points_per_cycle = ntp;
    spec.cycles = cyc;
    let recs = spec.generate().unwrap();
    let mut opts = TrainingOptions::default();
    opts.neuron_grid = Some(aeroelm::elm::select::DEFAULT_NEURONS.iter().copied().filter(|&n| n <= nmax).collect());
    if a.len() > 5 { opts.regularization_grid = Some((-10..=0).map(|e| 10f64.powf(e as f64 * a[5])).collect()); }
    let m = train(&spec.section(), &recs, &opts, Control::none(), Par::rayon(0)).unwrap();
    for mm in [&m.heave, &m.pitch] {
        for t in &mm.selection.as_ref().unwrap().targets {
            print!("n {} l {:e} mse {:.2e}; ", t.neurons, t.regularization, t.validation_mse);
        }
    }
    let v_r: Vec<f64> = (0..=26).map(|i| 2.5 + 0.5 * i as f64).collect();
    let ex = extract(&m, &v_r, None, None).unwrap();
    let mut errs = Vec::new();
    for (i, &v) in v_r.iter().enumerate() {
        let kk = 2.0 * PI / v;
        let got = ex.table.row(i).transfer_functions(kk);
        let want = flat_plate_derivatives(v).transfer_functions(kk);
        errs.extend(got.iter().zip(&want).map(|(g, w)| (g - w).norm() / w.norm()));
    }
    errs.sort_by(f64::total_cmp);
    println!("\nrows {} train {:.1}s median {:.4} max {:.4}", m.heave.rows, m.training_seconds, errs[errs.len() / 2], errs.last().unwrap());
}
