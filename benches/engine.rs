//! Engine benchmark, side by side with the numpy reference (scripts/reference).
//!
//! `cargo bench --bench engine` runs: the four-component fit at 48,000 rows per motion
//! type, N_n = 1000, lambda = 1e-3 (Rust, then numpy normal-equation and SVD paths on the
//! same files and the same hidden weights); the selection over 5 folds x 5 neuron counts
//! x 21 lambdas (half decades) against one fit at the largest count; the paper-scale 120,000 x 1,890 fit
//! in a child process that reports its own peak RSS; the default training (selection,
//! ensemble, band calibration) side by side with one fixed 1000-neuron training of the
//! same records at 48,000 and 120,000 rows per motion. `AEROELM_BENCH=fit,select,paper,training`
//! picks parts; `AEROELM_PYTHON` names the interpreter (default python3). The engine
//! parts use plain features, the numpy reference's; the training part the defaults.

use aeroelm::aero::flat_plate::FlatPlateRecords;
use aeroelm::aero::memory::Memory;
use aeroelm::aero::records::{Motion, Record, Sampling};
use aeroelm::aero::training::{Inputs, training_arrays};
use aeroelm::control::Control;
use aeroelm::elm::hidden::Features;
use aeroelm::elm::{self, Dataset, FitParams, PathChoice, SelectionParams, SolvePath};
use faer::{MatRef, Par};
use std::io::Write;

mod common;
use common::{data_dir, peak_rss_mib, python, write_npy};
use std::path::{Path, PathBuf};
use std::time::Instant;

fn records(spec: &FlatPlateRecords) -> Vec<Record> {
    let section = spec.section();
    spec.generate()
        .unwrap()
        .iter()
        .enumerate()
        .map(|(i, r)| r.validate(i, &section).unwrap())
        .collect()
}

/// `v_r` count x amplitudes x (points per cycle * cycles) rows per motion type.
fn spec(n_vr: usize, amps: usize, points: usize, cycles: usize) -> FlatPlateRecords {
    FlatPlateRecords {
        reduced_velocities: (0..n_vr)
            .map(|i| 1.5 + 15.5 * i as f64 / (n_vr - 1) as f64)
            .collect(),
        heave_amplitudes: (0..amps)
            .map(|i| 31.0 * (0.01 + 0.02 * i as f64 / (amps - 1) as f64))
            .collect(),
        pitch_amplitudes: (0..amps)
            .map(|i| (1.0 + 2.0 * i as f64 / (amps - 1) as f64).to_radians())
            .collect(),
        points_per_cycle: points,
        cycles,
        ..FlatPlateRecords::default()
    }
}

/// The default training against one fixed 1000-neuron, lambda 1e-3 training of the same
/// records (issue 11's cost target: at most 10x), at 48,000 rows per motion (8 v_r, 6
/// amplitudes, 10 cycles of 100 points) and 120,000 (25 cycles).
fn bench_training(par: Par) {
    use aeroelm::aero::training::{Choice, TrainingOptions, train};
    println!("## default training vs one fixed 1000-neuron training (both motions)");
    for cycles in [10, 25] {
        let spec = spec(8, 6, 100, cycles);
        let (section, recs) = (spec.section(), spec.generate().unwrap());
        let fixed = TrainingOptions {
            neurons: Choice::Fixed(1000),
            regularization: Choice::Fixed(1e-3),
            ..TrainingOptions::default()
        };
        let t = Instant::now();
        train(&section, &recs, &fixed, Control::none(), par).unwrap();
        let one = t.elapsed().as_secs_f64();
        let t = Instant::now();
        let m = train(
            &section,
            &recs,
            &TrainingOptions::default(),
            Control::none(),
            par,
        )
        .unwrap();
        let default = t.elapsed().as_secs_f64();
        println!(
            "{} rows/motion: fixed 1000 {one:.2} s, default {default:.2} s ({:.1}x; ensemble {}, bands {})",
            m.form.networks()[0].1.rows,
            default / one,
            m.ensemble(),
            m.calibration.is_some()
        );
    }
}

fn run_numpy(dir: &Path, path: &str) -> Option<serde_json::Value> {
    let script =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("scripts/reference/elm_reference.py");
    let out = std::process::Command::new(python())
        .arg(script)
        .arg(dir)
        .args(["--path", path, "--lam", "1e-3"])
        .output()
        .ok()?;
    if !out.status.success() {
        eprintln!(
            "numpy reference failed: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        return None;
    }
    serde_json::from_slice(&out.stdout).ok()
}

fn bench_fit(par: Par) {
    let spec = spec(32, 3, 50, 10);
    let recs = records(&spec);
    let section = spec.section();
    let dir = data_dir();
    let p = FitParams {
        neurons: 1000,
        regularization: 1e-3,
        seed: 1,
        features: Features::Plain,
    };
    let mut arrays = Vec::new();
    for m in Motion::ALL {
        let a = training_arrays(
            &section,
            &recs,
            Inputs::Single(m),
            &Sampling::default(),
            &Memory::default(),
        )
        .unwrap();
        let (x, y, g) = (a.inputs, a.targets, a.groups);
        let layer = elm::hidden::HiddenLayer::random(3, p.neurons, p.seed, p.features);
        write_npy(&dir.join(format!("{}_x.npy", m.name())), x.as_ref());
        write_npy(&dir.join(format!("{}_y.npy", m.name())), y.as_ref());
        write_npy(
            &dir.join(format!("{}_w.npy", m.name())),
            MatRef::from_row_major_slice(layer.weights(), 3, p.neurons),
        );
        write_npy(
            &dir.join(format!("{}_b.npy", m.name())),
            MatRef::from_row_major_slice(layer.bias(), 1, p.neurons),
        );
        arrays.push((x, y, g));
    }
    let rows = arrays[0].0.nrows();
    let fit_all = |choice: PathChoice| {
        let t = Instant::now();
        let models: Vec<_> = arrays
            .iter()
            .map(|(x, y, _)| {
                elm::fit_with(
                    &Dataset::new(x.as_ref(), y.as_ref(), &[]).unwrap(),
                    &p,
                    choice,
                    Control::none(),
                    par,
                )
                .unwrap()
            })
            .collect();
        (t.elapsed().as_secs_f64(), models)
    };
    let _ = fit_all(PathChoice::Auto);
    let runs: Vec<_> = (0..3).map(|_| fit_all(PathChoice::Auto)).collect();
    let rust = runs.iter().map(|r| r.0).fold(f64::INFINITY, f64::min);
    let models = &runs[0].1;
    let path = models[0].fits[0].path;
    let (rust_qr, _) = fit_all(PathChoice::Force(SolvePath::Qr));
    println!("## fit: 4 components, {rows} rows per motion type, N_n = 1000, lambda = 1e-3");
    println!(
        "rust (auto path: {path:?}, best of 3): {rust:.2} s; rust forced QR path: {rust_qr:.2} s"
    );
    for path in ["normal", "svd"] {
        let Some(v) = run_numpy(&dir, path) else {
            println!("numpy {path}: skipped (needs `pip install numpy`)");
            continue;
        };
        let secs = v["seconds"].as_f64().unwrap();
        // Agreement: the first five fitted values of each component, Rust vs numpy.
        let mut worst: f64 = 0.0;
        for (c, comp) in v["components"].as_array().unwrap().iter().enumerate() {
            let (m, j) = (c / 2, c % 2);
            let x5 = arrays[m].0.as_ref().subrows(0, 5).to_owned();
            let pred = models[m].predict(x5.as_ref(), Par::Seq).unwrap();
            let sd = models[m].target_scaling.scale[j];
            for (i, f) in comp["fitted"].as_array().unwrap().iter().enumerate() {
                worst = worst.max((pred[(i, j)] - f.as_f64().unwrap()).abs() / sd);
            }
        }
        println!(
            "numpy {path} (numpy {}): {secs:.2} s; rust / numpy = {:.3}; max |rust - numpy| / sd(target) = {worst:.1e}",
            v["numpy"].as_str().unwrap_or("?"),
            rust / secs
        );
    }
}

fn bench_select(par: Par) {
    let spec = spec(32, 3, 50, 10);
    let recs = records(&spec);
    let a = training_arrays(
        &spec.section(),
        &recs,
        Inputs::Single(Motion::Heave),
        &Sampling::default(),
        &Memory::default(),
    )
    .unwrap();
    let (x, y, g) = (a.inputs, a.targets, a.groups);
    let data = Dataset::new(x.as_ref(), y.as_ref(), &g).unwrap();
    let p = FitParams {
        neurons: 1000,
        regularization: 1e-3,
        seed: 1,
        features: Features::Plain,
    };
    let t = Instant::now();
    elm::fit(&data, &p, par).unwrap();
    let fit_auto = t.elapsed().as_secs_f64();
    let t = Instant::now();
    elm::fit_with(
        &data,
        &p,
        PathChoice::Force(SolvePath::Qr),
        Control::none(),
        par,
    )
    .unwrap();
    let fit_qr = t.elapsed().as_secs_f64();
    let sp = SelectionParams {
        neuron_grid: vec![200, 400, 600, 800, 1000],
        regularization_grid: elm::select::default_regularization_grid(),
        folds: 5,
        tolerance: 0.01,
        seed: 1,
        train_only: Vec::new(),
        features: Features::Plain,
        criterion: elm::probe::Criterion::Mse,
    };
    let t = Instant::now();
    let (_, report) = elm::select(&data, &sp, Control::none(), par).unwrap();
    let sel = t.elapsed().as_secs_f64();
    println!(
        "## selection: {} rows (heave, 2 targets), 5 folds x 5 counts (200..1000) x {} lambdas",
        x.nrows(),
        sp.regularization_grid.len()
    );
    println!(
        "selection {sel:.2} s; one fit at 1000: auto (Gram) {fit_auto:.2} s, QR/SVD {fit_qr:.2} s; ratio {:.2} vs Gram fit, {:.2} vs QR fit",
        sel / fit_auto,
        sel / fit_qr
    );
    for t in &report.targets {
        println!(
            "  chose n = {}, lambda = {:e}, validation MSE {:.3e}",
            t.neurons, t.regularization, t.validation_mse
        );
    }
}

fn paper_scale_child(par: Par) {
    // 40 v_r x 3 amplitudes x 1000 samples = 120,000 rows per motion type.
    let spec = spec(40, 3, 100, 10);
    let recs = records(&spec);
    let a = training_arrays(
        &spec.section(),
        &recs,
        Inputs::Single(Motion::Heave),
        &Sampling::default(),
        &Memory::default(),
    )
    .unwrap();
    let (x, y) = (a.inputs, a.targets);
    drop(recs);
    let data = Dataset::new(x.as_ref(), y.as_ref(), &[]).unwrap();
    let before = peak_rss_mib();
    for (label, lambda) in [
        ("lambda 1e-3 (QR path at this size)", 1e-3),
        ("lambda 1e-2 (Gram path)", 1e-2),
    ] {
        let p = FitParams {
            neurons: 1890,
            regularization: lambda,
            seed: 1,
            features: Features::Plain,
        };
        let t = Instant::now();
        let m = elm::fit(&data, &p, par).unwrap();
        println!(
            "paper-scale {} x 1890, {label}: {:.1} s, path {:?}, peak RSS {:.0} MiB (data alone {before:.0} MiB)",
            x.nrows(),
            t.elapsed().as_secs_f64(),
            m.fits[0].path,
            peak_rss_mib()
        );
    }
}

fn main() {
    let par = Par::rayon(0);
    if std::env::args().any(|a| a == "--paper-scale-child") {
        paper_scale_child(par);
        return;
    }
    let parts =
        std::env::var("AEROELM_BENCH").unwrap_or_else(|_| "fit,select,paper,training".into());
    println!("# aeroelm engine bench ({} threads)", par.degree());
    if parts.contains("fit") {
        bench_fit(par);
    }
    if parts.contains("select") {
        bench_select(par);
    }
    if parts.contains("training") {
        bench_training(par);
    }
    if parts.contains("paper") {
        println!("## paper scale (child process, its own peak RSS)");
        let out = std::process::Command::new(std::env::current_exe().unwrap())
            .arg("--paper-scale-child")
            .output()
            .unwrap();
        std::io::stdout().write_all(&out.stdout).unwrap();
    }
}
