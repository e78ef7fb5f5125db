//! The coupled model form: coupled records validated field by field (JSON and CSV), one
//! network on both motions trained and stored, and on a linear section the same physics
//! as the superposed form (the oracle: the linear Jones-Wagner plate, whose forces under
//! both motions are the sum of each motion's).

use crate::common::section;
use aeroelm::aero::AeroError;
use aeroelm::aero::derivatives::extract;
use aeroelm::aero::flat_plate::FlatPlateRecords;
use aeroelm::aero::model::{Form, PredictionInput};
use aeroelm::aero::nonlinear_plate::NonlinearPlateRecords;
use aeroelm::aero::records::{RecordInput, RecordKind};
use aeroelm::aero::training::{FormChoice, TrainingOptions, train};
use aeroelm::control::Control;
use aeroelm::store::{StoredModel, record};
use faer::Par;
use std::f64::consts::PI;

/// Linear (no saturation) plate records at 8 reduced velocities, 2 cycles of 32 points:
/// single-motion (heave 0.5 and 1.5 m, pitch 1 and 3 degrees) and coupled (heave at half
/// the paper's rule, four phases).
fn linear_records() -> NonlinearPlateRecords {
    NonlinearPlateRecords {
        plate: FlatPlateRecords {
            reduced_velocities: (0..8).map(|i| 2.0 + 2.0 * i as f64).collect(),
            heave_amplitudes: vec![0.5, 1.5],
            pitch_amplitudes: [1.0f64, 3.0].map(f64::to_radians).to_vec(),
            points_per_cycle: 32,
            cycles: 2,
            ..NonlinearPlateRecords::default().plate
        },
        saturation: None,
        ..NonlinearPlateRecords::default()
    }
}

fn coupled_record() -> RecordInput {
    let mut spec = linear_records();
    spec.plate.reduced_velocities = vec![6.0];
    spec.plate.heave_amplitudes = vec![0.5];
    spec.plate.pitch_amplitudes = vec![2f64.to_radians()];
    spec.coupled_phases = vec![1.0];
    let recs = spec.generate().unwrap();
    assert_eq!(recs.len(), 3, "heave, pitch, coupled");
    recs.into_iter().last().unwrap()
}

fn path_of(e: AeroError) -> String {
    match e {
        AeroError::Invalid { path, .. } => path,
        other => panic!("not a validation error: {other:?}"),
    }
}

#[test]
fn coupled_record_faults_name_their_field() {
    let s = section();
    let good = coupled_record().validate(2, &s).unwrap();
    assert_eq!(good.kind, RecordKind::Coupled);
    assert!(good.heave.displacement.iter().any(|h| *h != 0.0));
    type Mutation = Box<dyn Fn(&mut RecordInput)>;
    let cases: Vec<(&str, Mutation)> = vec![
        ("records/2/pitch", Box::new(|r| r.pitch = None)),
        (
            "records/2/heave",
            Box::new(|r| r.heave = Some(vec![0.0; 3])),
        ),
        (
            "records/2/pitch",
            Box::new(|r| r.pitch.as_mut().unwrap().truncate(40)),
        ),
        (
            "records/2/pitch/5",
            Box::new(|r| r.pitch.as_mut().unwrap()[5] = f64::NAN),
        ),
        (
            "records/2/heave_velocity",
            Box::new(|r| r.heave_velocity.as_mut().unwrap().push(0.0)),
        ),
        (
            "records/2/pitch_acceleration/0",
            Box::new(|r| r.pitch_acceleration.as_mut().unwrap()[0] = f64::INFINITY),
        ),
        (
            "records/2/displacement",
            Box::new(|r| r.displacement = vec![0.0; 64]),
        ),
        (
            "records/2/velocity",
            Box::new(|r| r.velocity = Some(vec![])),
        ),
        (
            "records/2/lift",
            Box::new(|r| r.lift.as_mut().unwrap().truncate(10)),
        ),
        (
            "records/2/motion",
            Box::new(|r| {
                r.motion = "pitch".into();
                r.displacement = r.pitch.clone().unwrap();
            }),
        ),
    ];
    for (want, mutate) in cases {
        let mut r = coupled_record();
        mutate(&mut r);
        let got = r.validate(2, &s).map(|_| ()).unwrap_err();
        let msg = got.to_string();
        // A pitch record carrying coupled fields is refused at the first coupled field.
        let want = if want == "records/2/motion" {
            "records/2/heave"
        } else {
            want
        };
        assert_eq!(path_of(got), want, "{msg}");
    }
    // Velocities and accelerations are estimated when absent, the frequency from pitch.
    let mut bare = coupled_record();
    (bare.heave_velocity, bare.heave_acceleration) = (None, None);
    (bare.pitch_velocity, bare.pitch_acceleration, bare.frequency) = (None, None, None);
    let v = bare.validate(0, &s).unwrap();
    assert!(
        (v.frequency / good.frequency - 1.0).abs() < 0.02,
        "{}",
        v.frequency
    );
    let w = 2.0 * PI * good.frequency;
    let amp = good
        .heave
        .displacement
        .iter()
        .fold(0.0f64, |m, x| m.max(x.abs()));
    // Interior samples (the end stencils are one-sided): within 1 % of the peak velocity.
    for i in 8..v.len() - 8 {
        let e = (v.heave.velocity[i] - good.heave.velocity[i]).abs();
        assert!(e < 0.01 * amp * w, "sample {i}: {e}");
    }
}

#[test]
fn a_superposed_model_refuses_coupled_records() {
    let spec = linear_records();
    let recs = spec.generate().unwrap();
    let opts = TrainingOptions {
        form: Some(FormChoice::Superposed),
        ..TrainingOptions::default()
    };
    let e = train(
        &spec.plate.section(),
        &recs,
        &opts,
        Control::none(),
        Par::Seq,
    )
    .unwrap_err();
    assert_eq!(path_of(e), "training/form");
}

/// On the linear plate the coupled network predicts a held-out coupled record (within
/// 12 % NRMSE; printed beside the superposed form's on the same single-motion records), the
/// derivatives follow the plate's within 10 % of Theodorsen (Jones' C(k) is within
/// 2-3 %; the rest is the network on 8 v_r x 2 amplitudes), and the model survives its
/// file bit for bit. The record's NRMSE, measured with the default lag state: 8.8 % lift,
/// 11.4 % moment (without lag states, the coupled default until 2026-12-21: 6.7 %, 6.5 %;
/// the superposed form, exact in structure for a linear section: 1.1 %). Four coupled
/// phases of one amplitude pair per v_r span the wider inputs thinly; the lag state is
/// kept for what it gives a coupled model where it is needed, the onset (this set: time
/// domain -0.9 % against -3.5 % without; BENCHMARKS.md, "The coupled form's default").
#[test]
fn the_coupled_form_learns_a_linear_section_and_survives_its_file() {
    let spec = linear_records();
    let recs = spec.generate().unwrap();
    let sec = spec.plate.section();
    let m = train(
        &sec,
        &recs,
        &TrainingOptions::default(),
        Control::none(),
        Par::rayon(0),
    )
    .unwrap();
    let Form::Coupled(net) = &m.form else {
        panic!("coupled records make a coupled model by default");
    };
    // Six instantaneous inputs and the default pole's two lag states per motion.
    assert_eq!(net.feature_min.len(), 10);
    assert!(
        m.calibration.is_some(),
        "bands from the single-motion records"
    );
    let v_r: Vec<f64> = vec![4.0, 8.0, 12.0];
    let e = extract(&m, &v_r, None, None, Control::none()).unwrap();
    for (i, errs) in e.table.flat_plate_errors().iter().enumerate() {
        for (k, err) in errs.iter().enumerate() {
            assert!(*err < 0.1, "v_r {} transfer function {k}: {err}", v_r[i]);
        }
    }
    // A held-out coupled record between the records (v_r 9, pitch 2 degrees, heave at
    // half the rule leading by 60 degrees) against the plate's own forces, for this model
    // and for the superposed form trained on the single-motion records alone.
    let mut held = spec.clone();
    held.plate.reduced_velocities = vec![9.0];
    held.plate.pitch_amplitudes = vec![2f64.to_radians()];
    held.coupled_phases = vec![PI / 3.0];
    let truth = held.generate().unwrap().pop().unwrap();
    assert_eq!(truth.motion, "coupled");
    let input = PredictionInput {
        wind_speed: truth.wind_speed,
        dt: truth.dt,
        heave: truth.heave.clone(),
        pitch: truth.pitch.clone(),
    };
    let single: Vec<_> = recs
        .iter()
        .filter(|r| r.motion != "coupled")
        .cloned()
        .collect();
    let opts = TrainingOptions {
        form: Some(FormChoice::Superposed),
        ..TrainingOptions::default()
    };
    let sup = train(&sec, &single, &opts, Control::none(), Par::rayon(0)).unwrap();
    let nrmse = |got: &[f64], want: &[f64]| {
        let rms = (want.iter().map(|v| v * v).sum::<f64>() / want.len() as f64).sqrt();
        let e = got
            .iter()
            .zip(want)
            .map(|(g, w)| (g - w).powi(2))
            .sum::<f64>();
        (e / want.len() as f64).sqrt() / rms
    };
    let both = m.predict(&input, Par::Seq).unwrap();
    let other = sup.predict(&input, Par::Seq).unwrap();
    for (name, c, s_, want) in [
        (
            "lift",
            &both.lift,
            &other.lift,
            truth.lift.as_ref().unwrap(),
        ),
        (
            "moment",
            &both.moment,
            &other.moment,
            truth.moment.as_ref().unwrap(),
        ),
    ] {
        let (ec, es) = (nrmse(c, want), nrmse(s_, want));
        eprintln!("held-out coupled record, {name}: NRMSE coupled {ec:.4}, superposed {es:.4}");
        assert!(ec < 0.12, "{name}: coupled NRMSE {ec}");
    }
    let stored = StoredModel {
        id: "coupled".into(),
        version: 1,
        created_at: "2026-12-15T00:00:00Z".into(),
        model: m,
    };
    let bytes = record::encode(&stored).unwrap();
    let back = record::decode(&bytes).unwrap();
    assert_eq!(back, stored);
    let again = back.model.predict(&input, Par::Seq).unwrap();
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&again.lift), bits(&both.lift));
}

/// A CSV body may mix record kinds: each row reads the motion columns of its record's
/// kind (the others may be empty), and a coupled record without the columns is refused
/// with its line.
#[test]
fn csv_bodies_carry_coupled_records() {
    use aeroelm::http::csv::{CsvQuery, parse};
    let q = CsvQuery::parse(Some("width=31&air_density=1.2&form=coupled")).unwrap();
    let text = "record,motion,wind_speed,time,displacement,heave,pitch,pitch_velocity,cl,cm\n\
                h1,heave,40,0,0.1,,,,0.5,0.1\n\
                h1,heave,40,0.1,0.2,,,,0.6,0.2\n\
                c1,coupled,40,0,,0.3,0.01,0.5,0.7,0.3\n\
                c1,coupled,40,0.1,,0.4,0.02,0.6,0.8,0.4\n";
    let req = parse(text.as_bytes(), &q).unwrap();
    assert_eq!(req.records.len(), 2);
    let (h, c) = (&req.records[0], &req.records[1]);
    assert_eq!(h.displacement.as_deref(), Some(&[0.1, 0.2][..]));
    assert!(h.heave.is_none() && h.pitch.is_none());
    assert!(c.displacement.is_none());
    assert_eq!(c.heave.as_deref(), Some(&[0.3, 0.4][..]));
    assert_eq!(c.pitch.as_deref(), Some(&[0.01, 0.02][..]));
    assert_eq!(c.pitch_velocity.as_deref(), Some(&[0.5, 0.6][..]));
    assert!(c.heave_velocity.is_none());
    assert!((c.dt - 0.1).abs() < 1e-12);
    assert!(matches!(
        req.training.form,
        Some(aeroelm::http::dto::ModelForm::Coupled)
    ));
    let single_only = "record,motion,wind_speed,time,displacement,cl,cm\n\
                       c1,coupled,40,0,0.1,0.5,0.1\n";
    let p = parse(single_only.as_bytes(), &q).unwrap_err();
    assert!(
        p.detail.contains("CSV line 2") && p.detail.contains("heave and pitch columns"),
        "{}",
        p.detail
    );
    let coupled_only = "record,motion,wind_speed,time,heave,pitch,cl,cm\n\
                        h1,heave,40,0,0.1,0.1,0.5,0.1\n";
    let p = parse(coupled_only.as_bytes(), &q).unwrap_err();
    assert!(p.detail.contains("displacement column"), "{}", p.detail);
}
