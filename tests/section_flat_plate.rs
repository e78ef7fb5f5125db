//! The section model against the flat-plate oracle (Theodorsen).

use aeroelm::aero::derivatives::extract;
use aeroelm::aero::flat_plate::FlatPlateRecords;
use aeroelm::aero::model::{SectionModel, TrainingOptions, train};
use aeroelm::aero::theodorsen::flat_plate_derivatives;
use aeroelm::control::Control;
use faer::Par;
use std::f64::consts::PI;
use std::sync::OnceLock;

/// The default flat-plate data set trained with default selection, once per test binary.
fn model() -> &'static SectionModel {
    static MODEL: OnceLock<SectionModel> = OnceLock::new();
    MODEL.get_or_init(|| {
        let spec = FlatPlateRecords::default();
        let records = spec.generate().unwrap();
        train(&spec.section(), &records, &TrainingOptions::default(), Control::none(), Par::rayon(0)).unwrap()
    })
}

#[test]
fn derivatives_match_theodorsen_transfer_functions() {
    let m = model();
    for mm in [&m.heave, &m.pitch] {
        let s = mm.selection.as_ref().unwrap();
        for t in &s.targets {
            eprintln!("chosen n {} lambda {:e} mse {:e}", t.neurons, t.regularization, t.validation_mse);
        }
    }
    eprintln!("training {:.1} s", m.training_seconds);
    let v_r: Vec<f64> = (0..=26).map(|i| 2.5 + 0.5 * i as f64).collect();
    let ex = extract(m, &v_r, None, None).unwrap();
    let mut errs = Vec::new();
    for (i, &v) in v_r.iter().enumerate() {
        let kk = 2.0 * PI / v;
        let got = ex.table.row(i).transfer_functions(kk);
        let want = flat_plate_derivatives(v).transfer_functions(kk);
        let e: Vec<f64> = got.iter().zip(&want).map(|(g, w)| (g - w).norm() / w.norm()).collect();
        eprintln!("v_r {v:5.2}: {:.4} {:.4} {:.4} {:.4}", e[0], e[1], e[2], e[3]);
        errs.extend(e);
    }
    errs.sort_by(f64::total_cmp);
    let median = errs[errs.len() / 2];
    let max = *errs.last().unwrap();
    eprintln!("median {median:.4} max {max:.4}");
    assert!(median <= 0.02 && max <= 0.05, "median {median} max {max}");
}
