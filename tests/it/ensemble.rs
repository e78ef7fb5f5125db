//! Ensembles: networks that differ by seed, averaged. On the paper's own sparse flat-plate
//! sampling at a large network and small lambda (where single memoryless seeds are far off
//! between the sampled reduced velocities: the variance the issue measured), the mean of
//! eight seeds is closer to Theodorsen than the typical single seed; and an ensemble
//! survives the model file. (With the default lag pole the single seeds are already within
//! 2.5 % there, and eight of them do not beat the typical one's max: 3.2 %.)

use aeroelm::aero::flat_plate::FlatPlateRecords;
use aeroelm::aero::model::SectionModel;
use aeroelm::aero::records::Sampling;
use aeroelm::aero::study;
use aeroelm::aero::training::{Choice, TrainingOptions, train};
use aeroelm::control::Control;
use aeroelm::store::{StoredModel, record};
use faer::Par;

fn paper_sampling() -> FlatPlateRecords {
    // v_r 2..16 step 2, h = 1 m, alpha = 1 deg, N_tp = 25, N_c = 1.
    FlatPlateRecords {
        reduced_velocities: (1..=8).map(|i| 2.0 * i as f64).collect(),
        heave_amplitudes: vec![1.0],
        pitch_amplitudes: vec![1f64.to_radians()],
        points_per_cycle: 25,
        // The generator writes at least two cycles; training keeps one (N_c = 1).
        cycles: 2,
        ..FlatPlateRecords::default()
    }
}

fn model(seed: u64, ensemble: usize) -> SectionModel {
    let opts = TrainingOptions {
        neurons: Choice::Fixed(210),
        regularization: Choice::Fixed(1e-3),
        seed,
        ensemble,
        sampling: Sampling {
            cycles: Some(1),
            ..Sampling::default()
        },
        lag_poles: Some(Vec::new()),
        ..TrainingOptions::default()
    };
    trained(&opts)
}

/// The paper's sampling trained with `opts`.
fn trained(opts: &TrainingOptions) -> SectionModel {
    let spec = paper_sampling();
    train(
        &spec.section(),
        &spec.generate().unwrap(),
        opts,
        Control::none(),
        Par::Seq,
    )
    .unwrap()
}

/// Each target's (neurons, lambda) of a network.
fn cells_of(fits: &[aeroelm::elm::TargetFit]) -> Vec<(usize, f64)> {
    fits.iter().map(|f| (f.neurons, f.regularization)).collect()
}

/// Median and max transfer-function error against Theodorsen on v_r 2.5..15.5.
fn errors(m: &SectionModel) -> (f64, f64) {
    let v: Vec<f64> = (0..=52).map(|i| 2.5 + 0.25 * i as f64).collect();
    let [median, max] = study::score(m, &v).unwrap().1;
    (median, max)
}

#[test]
fn the_mean_of_eight_seeds_beats_the_typical_single_seed() {
    let mut singles: Vec<(f64, f64)> = (0..8).map(|s| errors(&model(100 + s, 1))).collect();
    let ens = model(100, 8);
    assert_eq!(ens.ensemble(), 8);
    let (med, max) = errors(&ens);
    singles.sort_by(|a, b| a.1.total_cmp(&b.1));
    let single_max = singles[singles.len() / 2].1;
    let mut single_med: Vec<f64> = singles.iter().map(|s| s.0).collect();
    single_med.sort_by(f64::total_cmp);
    let single_med = single_med[single_med.len() / 2];
    eprintln!(
        "210 neurons, lambda 1e-3, paper sampling: ensemble of 8 median {:.2} % max {:.2} %; single seeds median-of-medians {:.2} % median-of-maxima {:.2} %",
        100.0 * med,
        100.0 * max,
        100.0 * single_med,
        100.0 * single_max
    );
    assert!(
        max < single_max,
        "ensemble max {max} vs typical single max {single_max}"
    );
    assert!(
        med < single_med,
        "ensemble median {med} vs typical single median {single_med}"
    );
}

#[test]
fn an_ensemble_survives_the_model_file() {
    let m = model(7, 3);
    assert_eq!(m.ensemble(), 3);
    let pitch = &m.form.networks()[1].1.members;
    assert_ne!(pitch[0], pitch[1], "members differ by seed");
    let stored = StoredModel {
        id: "ens".into(),
        version: 1,
        created_at: "2026-12-15T00:00:00Z".into(),
        model: m,
    };
    let back = record::decode(&record::encode(&stored).unwrap()).unwrap();
    assert_eq!(back, stored);
}

/// After a selection, member k sits on each component's k-th cell by the selection's rule
/// (member 0 on the chosen one), on its own seed.
#[test]
fn members_after_a_selection_take_the_rules_next_cells() {
    let opts = TrainingOptions {
        ensemble: 3,
        neuron_grid: Some(vec![20, 50, 100]),
        sampling: Sampling {
            cycles: Some(1),
            ..Sampling::default()
        },
        ..TrainingOptions::default()
    };
    let m = trained(&opts);
    for (name, n) in m.form.networks() {
        let report = n.selection.as_ref().expect("selected");
        for (k, member) in n.members.iter().enumerate() {
            let cells = aeroelm::elm::select::ranked_cell(report, k);
            for (fit, cell) in member.fits.iter().zip(&cells) {
                // Not thinned (200 rows): the cell's lambda as the selection scored it.
                assert_eq!(
                    (fit.neurons, fit.regularization),
                    (cell.neurons, cell.regularization),
                    "{name} member {k}"
                );
            }
        }
        let chosen: Vec<_> = (report.targets.iter())
            .map(|t| (t.neurons, t.regularization))
            .collect();
        let first = cells_of(&n.members[0].fits);
        assert_eq!(first, chosen, "{name}: member 0 is the selection's choice");
        let second = cells_of(&n.members[1].fits);
        assert_ne!(second, chosen, "{name}: member 1 is on other cells");
        assert_ne!(
            n.members[0].hidden, n.members[1].hidden,
            "{name}: other seed"
        );
    }
}

#[test]
fn records_of_one_amplitude_warn_in_the_time_domain() {
    use aeroelm::dynamics::search::{SearchOptions, time_domain_search};
    let m = model(7, 1);
    let s = crate::common::structure(0.01).modal("structure").unwrap();
    let r =
        time_domain_search(&m, &s, &SearchOptions::default(), Control::none(), Par::Seq).unwrap();
    for motion in ["heave", "pitch"] {
        assert!(
            r.warnings
                .iter()
                .any(|w| w.contains(&format!("the {motion} records have one amplitude"))),
            "{:?}",
            r.warnings
        );
    }
    // A model of several amplitudes (the bundled one) does not warn.
    let b = time_domain_search(
        crate::common::bundled(),
        &s,
        &SearchOptions::default(),
        Control::none(),
        Par::Seq,
    )
    .unwrap();
    assert!(
        !b.warnings.iter().any(|w| w.contains("one amplitude")),
        "{:?}",
        b.warnings
    );
}
