//! Tests of the selection: folds, the nested factors against direct fits, the rule, the
//! probe.
use super::*;
use crate::elm::hidden::Features;
use crate::elm::model::tests::harmonic_inputs;
use crate::elm::model::{FitParams, PathChoice, SolvePath, fit_prepared};

/// 12 records of 50 rows, targets nonlinear in the inputs plus deterministic "noise".
fn records() -> (Mat<f64>, Mat<f64>, Vec<usize>) {
    let x = harmonic_inputs(600);
    let y = Mat::from_fn(600, 2, |i, j| {
        let (a, b) = (x[(i, 0)], x[(i, 1)]);
        let noise = 0.02 * ((i * 7919 + j * 104_729) as f64).sin();
        if j == 0 {
            0.8 * a - 0.4 * b + 0.2 * (a * b).tanh() + noise
        } else {
            (a + 0.3 * b).sin() + noise
        }
    });
    let groups = (0..600).map(|i| i / 50).collect();
    (x, y, groups)
}

fn params() -> SelectionParams {
    SelectionParams {
        neuron_grid: vec![5, 20, 60],
        regularization_grid: vec![0.0, 1e-10, 1e-6, 1e-4, 1e-2, 1e-1, 1.0],
        folds: 4,
        tolerance: 0.01,
        seed: 17,
        train_only: Vec::new(),
        features: Features::Plain,
        criterion: Criterion::Mse,
    }
}

#[test]
fn folds_hold_out_whole_groups_balanced_and_deterministic() {
    let groups: Vec<usize> = (0..1000).map(|i| (i * 13 % 37) + 100).collect();
    let a = assign_folds(&groups, 5, 3, &[]).unwrap();
    assert_eq!(a, assign_folds(&groups, 5, 3, &[]).unwrap());
    for (g, f) in groups.iter().zip(&a) {
        for (g2, f2) in groups.iter().zip(&a) {
            if g == g2 {
                assert_eq!(f, f2, "group {g} split");
            }
        }
    }
    let mut load = [0usize; 5];
    a.iter().for_each(|&f| load[f] += 1);
    // 37 groups of ~27 rows over 5 folds: greedy balance leaves at most one group's
    // size between the fullest and the emptiest fold.
    assert!(
        load.iter().max().unwrap() - load.iter().min().unwrap() <= 28,
        "{load:?}"
    );
    assert_eq!(
        assign_folds(&[1, 1, 2, 2], 3, 0, &[]),
        Err(ElmError::TooFewGroups {
            folds: 3,
            groups: 2
        })
    );
    // Train-only groups get no fold and do not count towards the folds' groups.
    let b = assign_folds(&groups, 5, 3, &[100, 136]).unwrap();
    for (g, f) in groups.iter().zip(&b) {
        assert_eq!(*f == 5, *g == 100 || *g == 136, "group {g} fold {f}");
    }
    assert_eq!(
        assign_folds(&[1, 2, 3, 4], 3, 0, &[1, 4]),
        Err(ElmError::TooFewGroups {
            folds: 3,
            groups: 2
        })
    );
}

#[test]
fn nested_block_selection_equals_direct_fits() {
    nested_equals_direct(params());
    // Train-only groups are in every fold's training rows and in no validation.
    nested_equals_direct(SelectionParams {
        train_only: vec![0, 11],
        ..params()
    });
}

/// The largest relative difference, over every (neurons, lambda) cell and target,
/// between `nested(target, neuron, lambda)` and the mean over folds of
/// `per_fold(k, network)` for the network of fold `k` fitted directly (QR path) on the
/// other folds' rows.
fn worst_against_direct(
    p: &SelectionParams,
    prep: &Prepared,
    folds: &[usize],
    nested: impl Fn(usize, usize, usize) -> f64,
    per_fold: impl Fn(usize, &Elm) -> [f64; 2],
) -> f64 {
    let mut worst: f64 = 0.0;
    for (ni, &n) in p.neuron_grid.iter().enumerate() {
        for (li, &lambda) in p.regularization_grid.iter().enumerate() {
            let mut sum = [0.0; 2];
            for k in 0..p.folds {
                let train: Vec<usize> = (0..folds.len()).filter(|&r| folds[r] != k).collect();
                let fp = FitParams {
                    neurons: n,
                    regularization: lambda,
                    seed: p.seed,
                    features: Features::Plain,
                };
                let qr = PathChoice::Force(SolvePath::Qr);
                let m = fit_prepared(prep, &train, &fp, qr, Control::none(), Par::Seq).unwrap();
                for (s, v) in sum.iter_mut().zip(per_fold(k, &m)) {
                    *s += v;
                }
            }
            for (j, s) in sum.iter().enumerate() {
                let direct = s / p.folds as f64;
                worst = worst.max((nested(j, ni, li) - direct).abs() / direct);
            }
        }
    }
    worst
}

fn nested_equals_direct(p: SelectionParams) {
    let (x, y, groups) = records();
    let data = Dataset::new(x.as_ref(), y.as_ref(), &groups).unwrap();
    let (elm, report) = select(&data, &p, Control::none(), Par::Seq).unwrap();
    let prep = Prepared::new(&data, p.features);
    let folds = assign_folds(&groups, p.folds, p.seed, &p.train_only).unwrap();
    let nested = |j: usize, ni: usize, li: usize| report.targets[j].mean_mse[ni][li];
    let worst = worst_against_direct(&p, &prep, &folds, nested, |k, m| {
        let held: Vec<usize> = (0..600).filter(|&r| folds[r] == k).collect();
        let xh = Mat::from_fn(held.len(), 3, |i, d| x[(held[i], d)]);
        let pred = m.predict(xh.as_ref(), Par::Seq).unwrap();
        std::array::from_fn(|j| {
            let sd = prep.target_scaling.scale[j];
            let e: f64 = held
                .iter()
                .enumerate()
                .map(|(i, &r)| ((pred[(i, j)] - y[(r, j)]) / sd).powi(2))
                .sum();
            e / held.len() as f64
        })
    });
    assert!(worst <= 1e-9, "worst relative difference {worst:e}");
    // The final model equals a direct fit of each target's choice on all rows.
    let all: Vec<usize> = (0..600).collect();
    let pred = elm.predict(x.as_ref(), Par::Seq).unwrap();
    for (j, g) in report.targets.iter().enumerate() {
        let fp = FitParams {
            neurons: g.neurons,
            regularization: g.regularization,
            seed: p.seed,
            features: Features::Plain,
        };
        let qr = PathChoice::Force(SolvePath::Qr);
        let m = fit_prepared(&prep, &all, &fp, qr, Control::none(), Par::Seq).unwrap();
        let direct = m.predict(x.as_ref(), Par::Seq).unwrap();
        for i in 0..600 {
            let d = (pred[(i, j)] - direct[(i, j)]).abs();
            assert!(
                d <= 1e-9 * prep.target_scaling.scale[j],
                "row {i} target {j}: {d:e}"
            );
        }
        assert_eq!(elm.fits[j].neurons, g.neurons);
    }
}

/// A probe that reads every fold network at ten fixed rows and scores its raw
/// predictions' mean square distance to the targets there.
struct RowsProbe {
    x: Mat<f64>,
    y: Mat<f64>,
}

impl Probe for RowsProbe {
    fn inputs(&self, _held: &[usize]) -> Mat<f64> {
        self.x.clone()
    }
    fn score(&self, _held: &[usize], target: usize, pred: &[f64]) -> Option<f64> {
        let e = pred
            .iter()
            .enumerate()
            .map(|(i, p)| (p - self.y[(i, target)]).powi(2));
        Some(e.sum::<f64>() / pred.len() as f64)
    }
}

#[test]
fn probe_reads_the_fold_networks_and_decides_under_its_criterion() {
    let (x, y, groups) = records();
    let data = Dataset::new(x.as_ref(), y.as_ref(), &groups).unwrap();
    let at: Vec<usize> = (0..10).map(|i| 7 + 59 * i).collect();
    let probe = RowsProbe {
        x: Mat::from_fn(10, 3, |i, d| x[(at[i], d)]),
        y: Mat::from_fn(10, 2, |i, j| y[(at[i], j)]),
    };
    let p = SelectionParams {
        criterion: Criterion::Probe,
        ..params()
    };
    let (_, report) = select_with(&data, &p, Some(&probe), Control::none(), Par::Seq).unwrap();
    let prep = Prepared::new(&data, p.features);
    let folds = assign_folds(&groups, p.folds, p.seed, &p.train_only).unwrap();
    let grid = |j: usize| report.targets[j].probe_score.as_ref().expect("probed");
    let nested = |j: usize, ni: usize, li: usize| grid(j)[ni][li];
    let worst = worst_against_direct(&p, &prep, &folds, nested, |_, m| {
        let pred = m.predict(probe.x.as_ref(), Par::Seq).unwrap();
        std::array::from_fn(|j| {
            let col: Vec<f64> = (0..10).map(|i| pred[(i, j)]).collect();
            probe.score(&[], j, &col).unwrap()
        })
    });
    assert!(worst <= 1e-8, "worst relative difference {worst:e}");
    // The probe's criterion decides: the smallest count with a cell within the
    // tolerance of the best score.
    for g in &report.targets {
        let scores = g.probe_score.as_ref().unwrap();
        let best = scores
            .iter()
            .flatten()
            .copied()
            .fold(f64::INFINITY, f64::min);
        let ni = scores
            .iter()
            .position(|r| r.iter().any(|&v| v <= best * (1.0 + p.tolerance)))
            .unwrap();
        assert_eq!(g.neurons, p.neuron_grid[ni]);
    }
    // Without a probe there is no score, and the MSE decides as before.
    let (_, plain) = select(&data, &p, Control::none(), Par::Seq).unwrap();
    let (_, mse) = select(&data, &params(), Control::none(), Par::Seq).unwrap();
    assert!(plain.targets.iter().all(|g| g.probe_score.is_none()));
    assert_eq!(plain.targets, mse.targets);
}

#[test]
fn rule_takes_the_smallest_equivalent_network_and_is_deterministic() {
    let (x, y, groups) = records();
    let data = Dataset::new(x.as_ref(), y.as_ref(), &groups).unwrap();
    let (a, ra) = select(&data, &params(), Control::none(), Par::Seq).unwrap();
    let (b, rb) = select(&data, &params(), Control::none(), Par::Seq).unwrap();
    assert_eq!(a, b);
    assert_eq!(ra, rb);
    for g in &ra.targets {
        let best = g
            .mean_mse
            .iter()
            .flatten()
            .copied()
            .fold(f64::INFINITY, f64::min);
        assert!(g.validation_mse <= best * 1.01);
        let ni = params()
            .neuron_grid
            .iter()
            .position(|&n| n == g.neurons)
            .unwrap();
        for row in &g.mean_mse[..ni] {
            assert!(
                row.iter().all(|&m| m > best * 1.01),
                "a smaller network was equivalent"
            );
        }
        assert!(
            g.std_mse
                .iter()
                .flatten()
                .all(|s| s.is_finite() && *s >= 0.0)
        );
    }
}

#[test]
fn invalid_selections_are_rejected() {
    let (x, y, groups) = records();
    let data = Dataset::new(x.as_ref(), y.as_ref(), &groups).unwrap();
    let cases = [
        SelectionParams {
            neuron_grid: vec![],
            ..params()
        },
        SelectionParams {
            neuron_grid: vec![0],
            ..params()
        },
        SelectionParams {
            neuron_grid: vec![10_000_000],
            ..params()
        },
        SelectionParams {
            regularization_grid: vec![-1.0],
            ..params()
        },
        SelectionParams {
            regularization_grid: vec![f64::NAN],
            ..params()
        },
        SelectionParams {
            folds: 1,
            ..params()
        },
        SelectionParams {
            folds: 13,
            ..params()
        },
        SelectionParams {
            tolerance: -0.1,
            ..params()
        },
    ];
    for c in cases {
        assert!(
            select(&data, &c, Control::none(), Par::Seq).is_err(),
            "{c:?}"
        );
    }
    let ungrouped = Dataset::new(x.as_ref(), y.as_ref(), &[]).unwrap();
    assert!(select(&ungrouped, &params(), Control::none(), Par::Seq).is_err());
}

#[test]
fn cancellation_stops_a_selection() {
    let (x, y, groups) = records();
    let data = Dataset::new(x.as_ref(), y.as_ref(), &groups).unwrap();
    let flag = std::sync::atomic::AtomicBool::new(true);
    let r = select(
        &data,
        &params(),
        Control::none().with_cancel(&flag),
        Par::Seq,
    );
    assert_eq!(r.err(), Some(ElmError::Cancelled));
}
