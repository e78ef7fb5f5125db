//! Unbalanced amplitudes: how the reference amplitude's coverage rule was measured (see
//! `aero::model::reference_amplitude`).
//!
//! `cargo run --release --example unbalanced_study -- NTP LARGE_AT SEED` trains with the
//! default options on flat-plate records at 15 reduced velocities 2-16 (two cycles of
//! NTP points each), heave 0.01 B and pitch 1 degree at every one, heave 0.03 B and
//! pitch 3 degrees only at the reduced velocities of LARGE_AT (comma-separated indices
//! 0-14: spot checks beside the campaign), and prints the reference amplitudes, then the
//! transfer-function errors against Theodorsen (median / max over v_r 2.5-15.5) and the
//! largest frequency-domain U_cr error over the study's three structures, read at the
//! reference, at the small and at the large amplitudes.
use aeroelm::aero::derivatives::{DerivativeTable, extract};
use aeroelm::aero::study::{self, StudyCase};
use aeroelm::aero::training::{TrainingOptions, train};
use aeroelm::control::Control;
use aeroelm::dynamics::frequency::frequency_domain;
use faer::Par;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [n_tp, large_at, seed] = [0, 1, 2].map(|i| args.get(i).expect("NTP LARGE_AT SEED"));
    let n_tp: usize = n_tp.parse().expect("NTP");
    let large_at: Vec<usize> = (large_at.split(','))
        .map(|x| x.parse().expect("LARGE_AT"))
        .collect();
    let section = study::study_section();
    let b = section.width;
    let speeds: Vec<f64> = (2..=16).map(f64::from).collect();
    let case = StudyCase {
        index: 0,
        reduced_velocities: speeds.clone(),
        heave_amplitudes: vec![0.01 * b, 0.03 * b],
        pitch_amplitudes: vec![1f64.to_radians(), 3f64.to_radians()],
        points_per_cycle: n_tp,
        cycles: 2,
        noise: 0.0,
        seed: seed.parse().expect("SEED"),
    };
    // `StudyCase::records` lists each motion's records by reduced velocity, then
    // amplitude: the large amplitude is every second one.
    let records: Vec<_> = (case.records().into_iter().enumerate())
        .filter(|(i, _)| i % 2 == 0 || large_at.contains(&(i % (2 * speeds.len()) / 2)))
        .map(|(_, r)| r)
        .collect();
    let options = TrainingOptions::default();
    let model = train(&section, &records, &options, Control::none(), Par::Seq).expect("training");
    let grid = study::evaluation_grid(case.range());
    let flutter_grid: Vec<f64> = (0..=80).map(|i| 2.0 + 14.0 * f64::from(i) / 80.0).collect();
    let oracle = DerivativeTable::flat_plate(&flutter_grid).expect("oracle");
    print!(
        "N_tp {n_tp}, large amplitudes at v_r {:?}: reference {:.3} m, {:.2} deg |",
        large_at.iter().map(|&i| speeds[i]).collect::<Vec<_>>(),
        model.heave.reference_amplitude,
        model.pitch.reference_amplitude.to_degrees()
    );
    for (name, h, a) in [
        ("reference", None, None),
        ("small", Some(0.01 * b), Some(1f64.to_radians())),
        ("large", Some(0.03 * b), Some(3f64.to_radians())),
    ] {
        let read = |grid: &[f64]| extract(&model, grid, h, a, Control::none()).expect("read");
        let [median, max] = study::tf_error(&read(&grid).table);
        let table = read(&flutter_grid).table;
        let worst = (study::structures().iter())
            .map(|st| {
                let modal = st.modal("structure").expect("structure");
                let u = |t: &DerivativeTable| {
                    let r = frequency_domain(t, &section, &modal, None).expect("flutter");
                    r.critical_wind_speed.unwrap_or(f64::NAN)
                };
                (u(&table) / u(&oracle) - 1.0).abs()
            })
            // A structure without flutter in the model's answer shows as NaN.
            .fold(0.0, |w: f64, e| {
                if w.is_nan() || e.is_nan() {
                    f64::NAN
                } else {
                    w.max(e)
                }
            });
        print!(
            " {name}: TF {:.2} / {:.2} %, U_cr within {:.2} % |",
            100.0 * median,
            100.0 * max,
            100.0 * worst
        );
    }
    println!();
}
