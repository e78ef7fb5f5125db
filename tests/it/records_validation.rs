//! Record validation: every fault names the record, the field and the reason.

use crate::common::section;

use aeroelm::aero::AeroError;
use aeroelm::aero::flat_plate::FlatPlateRecords;
use aeroelm::aero::records::{RecordInput, Sampling, Section};
use aeroelm::aero::training::{TrainingOptions, train};
use aeroelm::control::Control;
use faer::Par;
use std::f64::consts::PI;

fn record() -> RecordInput {
    let spec = FlatPlateRecords {
        reduced_velocities: vec![6.0],
        heave_amplitudes: vec![0.5],
        pitch_amplitudes: vec![],
        points_per_cycle: 25,
        cycles: 4,
        ..FlatPlateRecords::default()
    };
    spec.generate().unwrap().remove(0)
}

fn path_of(e: AeroError) -> String {
    match e {
        AeroError::Invalid { path, .. } => path,
        other => panic!("not a validation error: {other:?}"),
    }
}

#[test]
fn each_fault_names_its_field() {
    let s = section();
    type Mutation = Box<dyn Fn(&mut RecordInput)>;
    let cases: Vec<(&str, Mutation)> = vec![
        (
            "records/3/motion",
            Box::new(|r| r.motion = "torsion".into()),
        ),
        ("records/3/wind_speed", Box::new(|r| r.wind_speed = 0.0)),
        (
            "records/3/wind_speed",
            Box::new(|r| r.wind_speed = f64::NAN),
        ),
        ("records/3/dt", Box::new(|r| r.dt = -0.1)),
        (
            "records/3/displacement",
            Box::new(|r| r.displacement.truncate(2)),
        ),
        (
            "records/3/displacement/7",
            Box::new(|r| r.displacement[7] = f64::INFINITY),
        ),
        (
            "records/3/lift",
            Box::new(|r| r.lift.as_mut().unwrap().pop().map(|_| ()).unwrap()),
        ),
        (
            "records/3/moment/0",
            Box::new(|r| r.moment.as_mut().unwrap()[0] = f64::NAN),
        ),
        (
            "records/3/velocity",
            Box::new(|r| r.velocity.as_mut().unwrap().push(0.0)),
        ),
        ("records/3/cl", Box::new(|r| r.cl = Some(vec![0.0; 100]))),
        (
            "records/3/lift",
            Box::new(|r| (r.lift, r.moment) = (None, None)),
        ),
        ("records/3/moment", Box::new(|r| r.moment = None)),
        ("records/3/frequency", Box::new(|r| r.frequency = Some(1e6))),
        (
            "records/3/frequency",
            Box::new(|r| r.frequency = Some(-1.0)),
        ),
    ];
    for (want, mutate) in cases {
        let mut r = record();
        mutate(&mut r);
        assert_eq!(path_of(r.validate(3, &s).unwrap_err()), want);
    }
    let mut flat = record();
    flat.displacement = vec![0.1; 100];
    flat.frequency = None;
    assert_eq!(
        path_of(flat.validate(0, &s).unwrap_err()),
        "records/0/displacement"
    );
}

#[test]
fn section_and_record_set_faults() {
    let good = record();
    for (section, want) in [
        (
            Section {
                width: 0.0,
                ..section()
            },
            "section/width",
        ),
        (
            Section {
                air_density: -1.2,
                ..section()
            },
            "section/air_density",
        ),
    ] {
        let e = train(
            &section,
            std::slice::from_ref(&good),
            &TrainingOptions::default(),
            Control::none(),
            Par::Seq,
        );
        assert_eq!(path_of(e.unwrap_err()), want);
    }
    // Heave records only: the pitch model cannot be trained.
    let e = train(
        &section(),
        &[good.clone(), good],
        &TrainingOptions::default(),
        Control::none(),
        Par::Seq,
    );
    let AeroError::Invalid { path, reason } = e.unwrap_err() else {
        panic!()
    };
    assert_eq!(path, "records");
    assert!(reason.contains("no pitch records"), "{reason}");
    assert_eq!(
        path_of(
            train(
                &section(),
                &[],
                &TrainingOptions::default(),
                Control::none(),
                Par::Seq
            )
            .unwrap_err()
        ),
        "records"
    );
}

#[test]
fn missing_derivatives_and_frequency_are_estimated_accurately() {
    // A clean harmonic at 25 points per cycle without velocity, acceleration, frequency.
    let mut r = record();
    let (v, a, f) = (
        r.velocity.take().unwrap(),
        r.acceleration.take().unwrap(),
        r.frequency.take().unwrap(),
    );
    let valid = r.validate(0, &section()).unwrap();
    let w = 2.0 * PI * f;
    let amp = 0.5;
    let e1 = valid
        .heave
        .velocity
        .iter()
        .zip(&v)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
        / (amp * w);
    let e2 = valid
        .heave
        .acceleration
        .iter()
        .zip(&a)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
        / (amp * w * w);
    assert!(
        e1 <= 1e-3 && e2 <= 1e-3,
        "velocity {e1:e}, acceleration {e2:e} (target 0.1%)"
    );
    assert!(
        (valid.frequency - f).abs() / f < 1e-3,
        "{} vs {f}",
        valid.frequency
    );
}

#[test]
fn sampling_keeps_points_per_cycle_and_skips_start_up() {
    let s = section();
    let mut r = record();
    r.dt /= 4.0; // 100 points per cycle, 4 cycles, by repeating the record's samples
    let valid = RecordInput {
        displacement: (0..400)
            .map(|i| (2.0 * PI * i as f64 / 100.0).sin())
            .collect(),
        velocity: None,
        acceleration: None,
        lift: Some(vec![1.0; 400]),
        moment: Some(vec![1.0; 400]),
        frequency: Some(1.0 / (100.0 * r.dt)),
        ..r
    }
    .validate(0, &s)
    .unwrap();
    let samp = Sampling {
        points_per_cycle: Some(25),
        cycles: Some(2),
        skip_cycles: Some(1),
    };
    let keep = samp.indices(&valid, 0).unwrap();
    assert_eq!(keep.first(), Some(&100));
    assert_eq!(keep.len(), 50);
    assert!(keep.windows(2).all(|w| w[1] - w[0] == 4));
    let too_much = Sampling {
        points_per_cycle: None,
        cycles: None,
        skip_cycles: Some(10),
    };
    assert_eq!(
        path_of(too_much.indices(&valid, 0).unwrap_err()),
        "records/0"
    );
    assert!(
        Sampling {
            points_per_cycle: Some(2),
            ..Sampling::default()
        }
        .validate("training")
        .is_err()
    );
    assert!(
        Sampling {
            cycles: Some(0),
            ..Sampling::default()
        }
        .validate("training")
        .is_err()
    );
}
