//! The filesystem model store: atomic replacement, damaged files skipped with a reason,
//! temporary files never loaded, ids that cannot escape the folder.

use crate::common::bundled;
use aeroelm::store::fs::FsStore;
use aeroelm::store::{ModelStore, StoreError, StoredModel, valid_id};

fn scratch(name: &str) -> std::path::PathBuf {
    let d = crate::common::scratch_path(&format!("store-{name}"));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn stored(id: &str, version: u64) -> StoredModel {
    StoredModel {
        id: id.into(),
        version,
        created_at: "2026-12-13T00:00:00Z".into(),
        model: bundled().clone(),
    }
}

#[test]
fn put_load_replace_delete() {
    let dir = scratch("cycle");
    let store = FsStore::open(&dir).unwrap();
    store.put(&stored("deck-a", 1)).unwrap();
    store.put(&stored("deck-b", 1)).unwrap();
    store.put(&stored("deck-a", 2)).unwrap();
    let report = store.load_all();
    assert!(report.skipped.is_empty(), "{:?}", report.skipped);
    let mut got: Vec<(String, u64)> = report
        .models
        .iter()
        .map(|m| (m.id.clone(), m.version))
        .collect();
    got.sort();
    assert_eq!(got, vec![("deck-a".into(), 2), ("deck-b".into(), 1)]);
    assert_eq!(report.models[0].model, *bundled());
    assert!(store.delete("deck-b").unwrap());
    assert!(!store.delete("deck-b").unwrap());
    assert_eq!(store.load_all().models.len(), 1);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn damaged_and_temporary_files_are_skipped_never_fatal() {
    let dir = scratch("damage");
    let store = FsStore::open(&dir).unwrap();
    store.put(&stored("good", 1)).unwrap();
    let good = std::fs::read(dir.join("good.aeroelm")).unwrap();
    std::fs::write(dir.join("truncated.aeroelm"), &good[..good.len() / 2]).unwrap();
    let mut flipped = good.clone();
    let k = flipped.len() - 100;
    flipped[k] ^= 0xff;
    std::fs::write(dir.join("corrupt.aeroelm"), &flipped).unwrap();
    std::fs::write(dir.join("garbage.aeroelm"), b"not a model").unwrap();
    std::fs::write(dir.join("renamed.aeroelm"), &good).unwrap();
    std::fs::write(dir.join(".good.123.0.tmp"), &good).unwrap();
    std::fs::write(dir.join("notes.txt"), b"ignored").unwrap();
    let report = store.load_all();
    assert_eq!(report.models.len(), 1);
    assert_eq!(report.models[0].id, "good");
    let mut reasons: Vec<(String, String)> = report
        .skipped
        .iter()
        .map(|s| (s.file.clone(), s.reason.clone()))
        .collect();
    reasons.sort();
    assert_eq!(reasons.len(), 4, "{reasons:?}");
    assert!(
        reasons[0].0 == "corrupt.aeroelm" && reasons[0].1.contains("checksum"),
        "{reasons:?}"
    );
    assert!(
        reasons[1].1.contains("magic") || reasons[1].1.contains("truncated"),
        "{reasons:?}"
    );
    assert!(
        reasons[2].0 == "renamed.aeroelm" && reasons[2].1.contains("holds model"),
        "{reasons:?}"
    );
    assert!(
        reasons[3].0 == "truncated.aeroelm" && reasons[3].1.contains("truncated"),
        "{reasons:?}"
    );
    assert!(
        !dir.join(".good.123.0.tmp").exists(),
        "stale temporary files are cleaned up"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn ids_cannot_escape_the_folder() {
    for bad in [
        "",
        "..",
        "../x",
        "a/b",
        "a%2Fb",
        "a\0b",
        ".hidden",
        "-x",
        &"x".repeat(65),
        &"y".repeat(300),
    ] {
        assert!(!valid_id(bad), "{bad:?}");
    }
    for good in ["a", "flat-plate", "Deck_2.v3", &"z".repeat(64)] {
        assert!(valid_id(good), "{good:?}");
    }
    let dir = scratch("ids");
    let store = FsStore::open(&dir).unwrap();
    assert_eq!(
        store.put(&stored("../evil", 1)),
        Err(StoreError::InvalidId("../evil".into()))
    );
    assert!(store.delete("../evil").is_err());
    let _ = std::fs::remove_dir_all(&dir);
}

/// Files of every older format version load into the same model (the version-1 and
/// version-2 fixtures hold the same networks; neither has bands) and round-trip through
/// the current version, answering bit for bit.
#[test]
fn older_format_versions_still_load_and_answer_bit_for_bit() {
    use aeroelm::aero::model::PredictionInput;
    use aeroelm::elm::hidden::Features;
    use aeroelm::elm::probe::Criterion;
    use aeroelm::store::{format, record};
    let fixture = |name: &str| {
        std::fs::read(format!(
            "{}/tests/it/fixtures/{name}",
            env!("CARGO_MANIFEST_DIR")
        ))
        .unwrap()
    };
    let (v1, v2) = (
        fixture("flat-plate.v1.aeroelm"),
        fixture("flat-plate.v2.aeroelm"),
    );
    assert_eq!(format::open(&v1).unwrap().0, 1);
    assert_eq!(format::open(&v2).unwrap().0, 2);
    let old = record::decode(&v1).unwrap();
    assert_eq!(old, record::decode(&v2).unwrap());
    assert!(old.model.calibration.is_none());
    // A memoryless model is written as version 6, which the previous release reads.
    let current = record::encode(&old).unwrap();
    assert_eq!(format::open(&current).unwrap().0, 6);
    let new = record::decode(&current).unwrap();
    assert_eq!(old, new);
    // The bundled model before lag states were its default (memoryless, version 6) still
    // loads and round-trips; today's (one lag pole) is written in version 7. Both carry
    // their bands.
    let v6 = fixture("flat-plate.v6.aeroelm");
    assert_eq!(format::open(&v6).unwrap().0, 6);
    let v6 = record::decode(&v6).unwrap();
    assert!(v6.model.memory.poles().is_empty() && v6.model.calibration.is_some());
    assert_eq!(record::decode(&record::encode(&v6).unwrap()).unwrap(), v6);
    // Today's bundled model has bands that follow the reduced velocity (version 11);
    // the bundled model before them (version 10, with force bands and uniform bands)
    // loads without them, round-trips as version 10, and is today's model otherwise:
    // the same training, and the same uniform scales (what a summary reports).
    let today = std::fs::read(crate::common::BUNDLED_FILE).unwrap();
    assert_eq!(format::open(&today).unwrap().0, 11);
    let today = record::decode(&today).unwrap();
    let c = today.model.calibration.as_ref().expect("bands");
    assert!(c.heave.force.is_some() && c.pitch.force.is_some());
    assert!(c.heave.local.is_some() && c.pitch.local.is_some());
    let v10 = record::decode(&fixture("flat-plate.v10.aeroelm")).unwrap();
    let again = record::encode(&v10).unwrap();
    assert_eq!(format::open(&again).unwrap().0, 10);
    assert_eq!(record::decode(&again).unwrap(), v10);
    let mut uniform = today.model.clone();
    let c = uniform.calibration.as_mut().unwrap();
    (c.heave.local, c.pitch.local) = (None, None);
    assert_eq!(uniform, v10.model);
    // The bundled model before force bands (version 8, also trained before the lag
    // states' filter was exact for a cubic between samples, so other networks) loads
    // without them and round-trips as version 8.
    let bundled = fixture("flat-plate.v8.aeroelm");
    assert_eq!(format::open(&bundled).unwrap().0, 8);
    let bundled = record::decode(&bundled).unwrap();
    assert_eq!(bundled.model.memory.poles(), &[0.45]);
    let c = bundled.model.calibration.as_ref().expect("bands");
    assert!(c.heave.force.is_none() && c.pitch.force.is_none());
    let again = record::encode(&bundled).unwrap();
    assert_eq!(format::open(&again).unwrap().0, 8);
    assert_eq!(record::decode(&again).unwrap(), bundled);
    // Version 8's bands are calibrated at the ends of the trained amplitudes too.
    // The bundled model of version 7, the same training before they were, loads
    // without them, round-trips as version 7, and has today's networks exactly and
    // middle calibration to rounding: the ends add to a training and change nothing
    // else. (To rounding since 2026-12-21: the derivatives' harmonic fit reads one cycle
    // of its periodic inputs where it read four copies of it: 2e-14 to 1.3e-13 relative.)
    // Version 7's scales are the held-out quantiles; since 2026-12-22 the deployed
    // ensemble's scores between the records may cap them, which narrows heave's H1 by
    // 0.2 % and nothing else.
    let v7 = fixture("flat-plate.v7.aeroelm");
    assert_eq!(format::open(&v7).unwrap().0, 7);
    let v7 = record::decode(&v7).unwrap();
    let again = record::encode(&v7).unwrap();
    assert_eq!(format::open(&again).unwrap().0, 7);
    assert_eq!(record::decode(&again).unwrap(), v7);
    assert_eq!(v7.model.form, bundled.model.form);
    let before = v7.model.calibration.clone().expect("v7 bands");
    let today = bundled.model.calibration.clone().expect("bands");
    let mut narrowed = 0;
    for (b, t) in [(before.heave, today.heave), (before.pitch, today.pitch)] {
        assert!(b.ends.is_none() && t.ends.is_some());
        assert_eq!((b.groups, b.amplitude), (t.groups, t.amplitude));
        for (x, y) in b.scale.iter().zip(t.scale) {
            let same = (x / y - 1.0).abs() < 1e-12;
            let capped = !same && y < *x && y > 0.99 * x;
            narrowed += usize::from(capped);
            assert!(same || capped, "{:?} vs {:?}", b.scale, t.scale);
        }
    }
    assert_eq!(narrowed, 1, "only heave's H1 is capped");
    // The bundled model's selections minimised the forces' and the derivatives' errors
    // together, and the file keeps the derivative grids.
    let selections = bundled.model.form.networks();
    for (_, n) in &selections {
        let s = n.selection.as_ref().expect("selected");
        assert_eq!(s.criterion, Criterion::Sum);
        assert!(s.targets.iter().all(|t| t.probe_score.is_some()));
    }
    // Version 4 (the bundled file before the hidden features were recorded) loads as
    // plain networks, round-trips through the current version, and answers as version
    // 5 (the bundled file before the selection criterion was recorded) does: same seeds,
    // records and selection, so the same networks up to the last bits of the training
    // arithmetic (fused multiply-adds since 2026-12-17). Both load as selected on the
    // forces' MSE. (The v4 bands are older: pooled per component.)
    let v4 = fixture("flat-plate.v4.aeroelm");
    assert_eq!(format::open(&v4).unwrap().0, 4);
    let v4 = record::decode(&v4).unwrap();
    assert_eq!(v4.model.form.features(), Some(Features::Plain));
    assert!(v4.model.calibration.is_some());
    assert_eq!(record::decode(&record::encode(&v4).unwrap()).unwrap(), v4);
    let v5 = fixture("flat-plate.v5.aeroelm");
    assert_eq!(format::open(&v5).unwrap().0, 5);
    let v5 = record::decode(&v5).unwrap();
    assert_eq!(record::decode(&record::encode(&v5).unwrap()).unwrap(), v5);
    for m in [&v4, &v5] {
        for (_, n) in m.model.form.networks() {
            let s = n.selection.as_ref().expect("selected");
            assert_eq!(s.criterion, Criterion::Mse);
            assert!(s.targets.iter().all(|t| t.probe_score.is_none()));
        }
    }
    let input = PredictionInput {
        wind_speed: 40.0,
        dt: 0.2,
        heave: Some((0..64).map(|i| 0.5 * (i as f64 * 0.3).sin()).collect()),
        pitch: Some((0..64).map(|i| 0.02 * (i as f64 * 0.3).cos()).collect()),
    };
    let (a, b) = (
        old.model.predict(&input, faer::Par::Seq).unwrap(),
        new.model.predict(&input, faer::Par::Seq).unwrap(),
    );
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&a.lift), bits(&b.lift));
    assert_eq!(bits(&a.moment), bits(&b.moment));
    let (p4, pb) = (
        v4.model.predict(&input, faer::Par::Seq).unwrap(),
        v5.model.predict(&input, faer::Par::Seq).unwrap(),
    );
    // Rounding differences pass through the filtered SVD solve of ~1500 neurons; measured
    // 8e-14 of the largest force (lift). 1e-11 leaves two orders of magnitude and is far
    // below any physical difference.
    for (x, y) in [(&p4.lift, &pb.lift), (&p4.moment, &pb.moment)] {
        let scale = y.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let diff = x
            .iter()
            .zip(y)
            .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
        assert!(
            diff <= 1e-11 * scale,
            "v4 and v5 differ by {diff:e} of {scale:e}"
        );
    }
}

/// The hidden features are part of the file: homogeneous networks come back homogeneous,
/// and a model whose networks disagree is refused instead of written half-true.
#[test]
fn hidden_features_round_trip_and_mixed_ones_are_refused() {
    use aeroelm::elm::hidden::{Features, HiddenLayer};
    use aeroelm::store::format::FormatError;
    use aeroelm::store::record;
    let mut m = stored("deck", 1);
    let redraw = |e: &mut aeroelm::elm::Elm| {
        let n = e.hidden.neurons();
        e.hidden = HiddenLayer::random(e.inputs(), n, 3, Features::Homogeneous);
    };
    let mut nets = m.model.form.networks_mut();
    nets[0].members.iter_mut().for_each(redraw);
    let err = record::encode(&m).unwrap_err();
    assert!(matches!(err, FormatError::Encode(_)), "{err}");
    nets = m.model.form.networks_mut();
    nets[1].members.iter_mut().for_each(redraw);
    let back = record::decode(&record::encode(&m).unwrap()).unwrap();
    assert_eq!(back, m);
    assert_eq!(back.model.form.features(), Some(Features::Homogeneous));
}

/// A reference amplitude off the middle of the trained ones (the record amplitude nearest
/// it, set at training) is kept in version 9, with or without bands, and
/// is where derivatives are read by default; at the middle a model keeps its older
/// version (the bundled model without its force bands: evenly spaced amplitudes,
/// version 8). Force bands are kept in version 10, whatever the reference, and scores
/// behind bands that follow the reduced velocity in version 11.
#[test]
fn a_reference_amplitude_off_the_middle_is_kept_in_version_9() {
    use aeroelm::aero::derivatives::extract;
    use aeroelm::control::Control;
    use aeroelm::store::{format, record};
    let mut m = stored("deck", 1);
    assert_eq!(format::open(&record::encode(&m).unwrap()).unwrap().0, 11);
    let c = m.model.calibration.as_mut().unwrap();
    c.heave.local = None;
    let bytes = record::encode(&m).unwrap();
    assert_eq!(
        format::open(&bytes).unwrap().0,
        11,
        "pitch's scores are kept"
    );
    assert_eq!(record::decode(&bytes).unwrap(), m);
    let c = m.model.calibration.as_mut().unwrap();
    c.pitch.local = None;
    assert_eq!(format::open(&record::encode(&m).unwrap()).unwrap().0, 10);
    let c = m.model.calibration.as_mut().unwrap();
    (c.heave.force, c.pitch.force) = (None, Some([0.01, 0.002]));
    let bytes = record::encode(&m).unwrap();
    assert_eq!(format::open(&bytes).unwrap().0, 10);
    assert_eq!(record::decode(&bytes).unwrap(), m);
    let c = m.model.calibration.as_mut().unwrap();
    c.pitch.force = None;
    assert_eq!(format::open(&record::encode(&m).unwrap()).unwrap().0, 8);
    let [lo, hi] = m.model.pitch.amplitude;
    assert_eq!(m.model.pitch.reference_amplitude, 0.5 * (lo + hi));
    m.model.pitch.reference_amplitude = hi;
    let bytes = record::encode(&m).unwrap();
    assert_eq!(format::open(&bytes).unwrap().0, 9);
    assert_eq!(record::decode(&bytes).unwrap(), m);
    let ex = extract(&m.model, &[8.0], None, None, Control::none()).unwrap();
    assert_eq!(ex.pitch_amplitude, hi);
    assert_eq!(ex.heave_amplitude, m.model.heave.reference_amplitude);
    m.model.calibration = None;
    let bytes = record::encode(&m).unwrap();
    assert_eq!(format::open(&bytes).unwrap().0, 9);
    assert_eq!(record::decode(&bytes).unwrap(), m);
}

/// The committed bundled model is what `aeroelm build-default-models` makes today, byte
/// for byte: a change to training, calibration or the file format that forgets to
/// regenerate it fails here (its bands once went stale that way for a day).
#[test]
fn the_bundled_file_is_what_the_build_makes() {
    use aeroelm::store::record;
    let built = record::encode(&aeroelm::bundled::build_flat_plate()).unwrap();
    let committed = std::fs::read(crate::common::BUNDLED_FILE).unwrap();
    assert!(
        built == committed,
        "models/flat-plate.aeroelm is stale: run `cargo run --release -- build-default-models`"
    );
}
