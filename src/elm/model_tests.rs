//! Tests of single fits: exact recovery, the filter, the pseudo-inverse, validation,
//! cancellation, seeding and the two solve paths.
use super::*;

/// Rows of a harmonic forced-oscillation-like input (x, x', x'') over several
/// frequencies, the kind of strongly correlated data the ELM is trained on.
pub(crate) fn harmonic_inputs(rows: usize) -> Mat<f64> {
    Mat::from_fn(rows, 3, |i, d| {
        let group = (i / 50) as f64;
        let w = 0.5 + 0.15 * group;
        let t = (i % 50) as f64 * 0.2;
        let a = 1.0 + 0.1 * group;
        match d {
            0 => a * (w * t).sin(),
            1 => a * w * (w * t).cos(),
            _ => -a * w * w * (w * t).sin(),
        }
    })
}

pub(crate) fn nonlinear_targets(x: MatRef<'_, f64>) -> Mat<f64> {
    Mat::from_fn(x.nrows(), 2, |i, j| {
        let (a, b, c) = (x[(i, 0)], x[(i, 1)], x[(i, 2)]);
        if j == 0 {
            0.7 * a - 0.3 * b + 0.1 * (a * c).tanh()
        } else {
            (a + 0.5 * b).sin() + 0.05 * c
        }
    })
}

fn max_abs_diff(a: MatRef<'_, f64>, b: MatRef<'_, f64>) -> f64 {
    let mut m: f64 = 0.0;
    for j in 0..a.ncols() {
        for i in 0..a.nrows() {
            m = m.max((a[(i, j)] - b[(i, j)]).abs());
        }
    }
    m
}

#[test]
fn recovers_a_target_in_the_span_of_h_exactly() {
    let x = harmonic_inputs(400);
    let data0 = Dataset::new(x.as_ref(), x.as_ref().subcols(0, 1), &[]).unwrap();
    let prep = Prepared::new(&data0, Features::Plain);
    let layer = HiddenLayer::random(3, 25, 11, Features::Plain);
    let mut h = Mat::zeros(400, 25);
    layer.activate_into(prep.x.as_ref(), h.as_mut(), Par::Seq);
    // beta0 orthogonal to H^T 1, so that y = H beta0 has zero mean and stays in
    // span(H) after standardisation.
    let mut beta0: Vec<f64> = (0..25)
        .map(|i| ((i * 37 % 11) as f64 - 5.0) / 5.0)
        .collect();
    let g: Vec<f64> = (0..25).map(|j| (0..400).map(|i| h[(i, j)]).sum()).collect();
    let proj = beta0.iter().zip(&g).map(|(a, b)| a * b).sum::<f64>()
        / g.iter().map(|v| v * v).sum::<f64>();
    for (b, gv) in beta0.iter_mut().zip(&g) {
        *b -= proj * gv;
    }
    let y = Mat::from_fn(400, 1, |i, _| (0..25).map(|j| h[(i, j)] * beta0[j]).sum());
    let data = Dataset::new(x.as_ref(), y.as_ref(), &[]).unwrap();
    let p = FitParams {
        neurons: 25,
        regularization: 0.0,
        seed: 11,
        features: Features::Plain,
    };
    let elm = fit(&data, &p, Par::Seq).unwrap();
    assert_eq!(elm.fits[0].path, SolvePath::Qr);
    let pred = elm.predict(x.as_ref(), Par::Seq).unwrap();
    let scale = max_abs_diff(y.as_ref(), Mat::<f64>::zeros(400, 1).as_ref());
    // cond(H) here is ~1e6; a backward-stable least-squares solve recovers a
    // consistent system to about cond * eps relative, so 1e-8 has two digits of margin.
    let err = max_abs_diff(pred.as_ref(), y.as_ref());
    assert!(err <= 1e-8 * scale, "err {err:e} scale {scale:e}");
}

#[test]
fn large_lambda_shrinks_weights_to_zero_monotonically() {
    let x = harmonic_inputs(300);
    let y = nonlinear_targets(x.as_ref());
    let data = Dataset::new(x.as_ref(), y.as_ref(), &[]).unwrap();
    let mut last = f64::INFINITY;
    for lambda in [1e-3, 1e-1, 1e1, 1e3, 1e5, 1e8] {
        let p = FitParams {
            neurons: 40,
            regularization: lambda,
            seed: 3,
            features: Features::Plain,
        };
        let elm = fit_with(
            &data,
            &p,
            PathChoice::Force(SolvePath::Qr),
            Control::none(),
            Par::Seq,
        )
        .unwrap();
        let norm = elm.beta.iter().map(|b| b * b).sum::<f64>().sqrt();
        assert!(
            norm < last,
            "lambda {lambda}: |beta| {norm} not below {last}"
        );
        last = norm;
    }
    // |beta| <= |H^T y~| / lambda^2 <= sqrt(rows * n) * |y~| / lambda^2 ~ 1e-13 at 1e8.
    assert!(last < 1e-12, "{last}");
    // ...and the prediction tends to the target mean.
    let p = FitParams {
        neurons: 40,
        regularization: 1e8,
        seed: 3,
        features: Features::Plain,
    };
    let elm = fit(&data, &p, Par::Seq).unwrap();
    let pred = elm.predict(x.as_ref(), Par::Seq).unwrap();
    for j in 0..2 {
        assert!((pred[(0, j)] - elm.target_scaling.mean[j]).abs() < 1e-10);
    }
}

#[test]
fn lambda_zero_is_the_pseudo_inverse_solution() {
    // Under-determined: 30 rows, 60 neurons -> the minimum-norm solution H^+ y~,
    // computed here independently from faer's SVD of the explicit H.
    let x = harmonic_inputs(30);
    let y = nonlinear_targets(x.as_ref());
    let data = Dataset::new(x.as_ref(), y.as_ref(), &[]).unwrap();
    let p = FitParams {
        neurons: 60,
        regularization: 0.0,
        seed: 5,
        features: Features::Plain,
    };
    let elm = fit(&data, &p, Par::Seq).unwrap();
    let prep = Prepared::new(&data, Features::Plain);
    let mut h = Mat::zeros(30, 60);
    elm.hidden
        .activate_into(prep.x.as_ref(), h.as_mut(), Par::Seq);
    let svd = h.thin_svd().unwrap();
    let cond = svd.S()[0] / svd.S()[29];
    let pinv = svd.pseudoinverse();
    let expect = &pinv * &prep.y;
    let got = MatRef::from_column_major_slice(&elm.beta, 60, 2);
    let scale = max_abs_diff(expect.as_ref(), Mat::<f64>::zeros(60, 2).as_ref());
    let err = max_abs_diff(got, expect.as_ref());
    assert_eq!(elm.fits[0].rank, Some(30));
    // Both are backward-stable SVD solutions of the same full-row-rank system, so they
    // agree to about cond(H) * eps relative; 10x that is the tolerance.
    let tol = 10.0 * cond * f64::EPSILON;
    assert!(
        err <= tol * scale,
        "err {err:e} scale {scale:e} cond {cond:e}"
    );
    assert!(
        tol < 1e-4,
        "the comparison must stay meaningful: cond {cond:e}"
    );
}

#[test]
fn shapes_and_non_finite_values_are_rejected() {
    let x = harmonic_inputs(10);
    let y = nonlinear_targets(x.as_ref());
    assert!(matches!(
        Dataset::new(x.as_ref(), y.as_ref().subrows(0, 9), &[]),
        Err(ElmError::Shape { .. })
    ));
    assert!(matches!(
        Dataset::new(x.as_ref(), y.as_ref(), &[0, 1]),
        Err(ElmError::Shape { .. })
    ));
    assert!(matches!(
        Dataset::new(x.as_ref().subrows(0, 0), y.as_ref().subrows(0, 0), &[]),
        Err(ElmError::Empty { .. })
    ));
    let mut bad = x.clone();
    bad[(4, 2)] = f64::NAN;
    assert_eq!(
        Dataset::new(bad.as_ref(), y.as_ref(), &[]).err(),
        Some(ElmError::NonFinite {
            what: "inputs",
            row: 4,
            col: 2
        })
    );
    bad[(4, 2)] = f64::INFINITY;
    assert!(Dataset::new(bad.as_ref(), y.as_ref(), &[]).is_err());
    let data = Dataset::new(x.as_ref(), y.as_ref(), &[]).unwrap();
    for (n, l) in [
        (0, 0.1),
        (5001, 0.1),
        (10, -1.0),
        (10, f64::NAN),
        (10, f64::INFINITY),
    ] {
        let p = FitParams {
            neurons: n,
            regularization: l,
            seed: 0,
            features: Features::Plain,
        };
        assert!(matches!(
            fit(&data, &p, Par::Seq),
            Err(ElmError::OutOfRange { .. })
        ));
    }
    let elm = fit(
        &data,
        &FitParams {
            neurons: 5,
            regularization: 0.1,
            seed: 0,
            features: Features::Plain,
        },
        Par::Seq,
    )
    .unwrap();
    assert!(elm.predict(x.as_ref().subcols(0, 2), Par::Seq).is_err());
}

#[test]
fn a_set_cancellation_flag_stops_a_fit_on_either_path() {
    let x = harmonic_inputs(300);
    let y = nonlinear_targets(x.as_ref());
    let data = Dataset::new(x.as_ref(), y.as_ref(), &[]).unwrap();
    let p = FitParams {
        neurons: 40,
        regularization: 0.1,
        seed: 1,
        features: Features::Plain,
    };
    let flag = std::sync::atomic::AtomicBool::new(true);
    for path in [SolvePath::Qr, SolvePath::Gram] {
        let ctl = Control::none().with_cancel(&flag);
        let r = fit_with(&data, &p, PathChoice::Force(path), ctl, Par::Seq);
        assert!(matches!(r, Err(ElmError::Cancelled)), "{path:?}");
    }
}

#[test]
fn same_seed_same_model() {
    let x = harmonic_inputs(200);
    let y = nonlinear_targets(x.as_ref());
    let data = Dataset::new(x.as_ref(), y.as_ref(), &[]).unwrap();
    let p = FitParams {
        neurons: 30,
        regularization: 1e-3,
        seed: 9,
        features: Features::Plain,
    };
    let a = fit(&data, &p, Par::Seq).unwrap();
    assert_eq!(a, fit(&data, &p, Par::Seq).unwrap());
    assert_ne!(
        a.hidden,
        fit(&data, &FitParams { seed: 10, ..p }, Par::Seq)
            .unwrap()
            .hidden
    );
    // The single-sample path equals the batch path.
    let batch = a.predict(x.as_ref(), Par::Seq).unwrap();
    let mut scratch = Scratch::default();
    let mut out = [0.0; 2];
    for i in [0, 99, 199] {
        a.predict_one(&[x[(i, 0)], x[(i, 1)], x[(i, 2)]], &mut scratch, &mut out);
        assert!((out[0] - batch[(i, 0)]).abs() < 1e-12 && (out[1] - batch[(i, 1)]).abs() < 1e-12);
    }
}

#[test]
fn gram_and_qr_agree_where_gram_is_chosen() {
    // At the switch itself (lambda^2 = GRAM_SAFETY * eps * rows * n), the worst place
    // for the Gram path, on ill-conditioned harmonic data. Measured differences there
    // are 0.5-1.2e-4 of the target's standard deviation (and fall as 1/lambda^2
    // above it); the tolerance, 1e-3 of the standard deviation, is what the switch
    // promises: far below any forced-vibration or CFD measurement's repeatability.
    for &(rows, n) in &[(2000usize, 100usize), (4000, 300)] {
        let x = harmonic_inputs(rows);
        let y = nonlinear_targets(x.as_ref());
        let data = Dataset::new(x.as_ref(), y.as_ref(), &[]).unwrap();
        let lambda = (GRAM_SAFETY * f64::EPSILON * rows as f64 * n as f64).sqrt() * (1.0 + 1e-12);
        let p = FitParams {
            neurons: n,
            regularization: lambda,
            seed: 1,
            features: Features::Plain,
        };
        let auto = fit(&data, &p, Par::rayon(2)).unwrap();
        assert_eq!(auto.fits[0].path, SolvePath::Gram);
        let below = FitParams {
            regularization: lambda * 0.99,
            ..p
        };
        assert_eq!(
            fit(&data, &below, Par::rayon(2)).unwrap().fits[0].path,
            SolvePath::Qr
        );
        let q = fit_with(
            &data,
            &p,
            PathChoice::Force(SolvePath::Qr),
            Control::none(),
            Par::rayon(2),
        )
        .unwrap();
        let pa = auto.predict(x.as_ref(), Par::Seq).unwrap();
        let pq = q.predict(x.as_ref(), Par::Seq).unwrap();
        for j in 0..2 {
            let d = max_abs_diff(pa.as_ref().subcols(j, 1), pq.as_ref().subcols(j, 1));
            let sd = auto.target_scaling.scale[j];
            assert!(
                d <= 1e-3 * sd,
                "rows {rows} n {n} target {j}: diff {d:e}, sd {sd}"
            );
        }
    }
}

#[test]
fn every_compiled_version_of_the_single_sample_path_gives_the_same_bits() {
    // The dispatched path (AVX-512 where the CPU has it, see `predict_one`) against
    // its body compiled here for the build's target: equal bits, not a tolerance,
    // since a response is reproducible only if every CPU computes the same forces.
    // (On a CPU without the AVX-512 set both are the same code, and this passes there
    // by construction.) 203 neurons: a tail after the eight-lane chunks.
    let x = harmonic_inputs(200);
    let y = nonlinear_targets(x.as_ref());
    let data = Dataset::new(x.as_ref(), y.as_ref(), &[]).unwrap();
    for features in [Features::Plain, Features::Homogeneous] {
        let p = FitParams {
            neurons: 203,
            regularization: 1e-3,
            seed: 4,
            features,
        };
        let elm = fit(&data, &p, Par::Seq).unwrap();
        let (mut s1, mut s2) = (Scratch::default(), Scratch::default());
        for i in 0..200 {
            // Beyond the records too: saturated and clamped sigmoids.
            let k = 1.0 + (i % 7) as f64 * 40.0;
            let row = [k * x[(i, 0)], x[(i, 1)], -k * x[(i, 2)]];
            let (mut a, mut b) = ([0.0; 2], [0.0; 2]);
            elm.predict_one(&row, &mut s1, &mut a);
            predict_one_body(&elm, &row, &mut s2, &mut b);
            assert_eq!(
                a.map(f64::to_bits),
                b.map(f64::to_bits),
                "{features:?} row {i}"
            );
        }
    }
}
