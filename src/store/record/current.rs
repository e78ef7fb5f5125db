//! Versions 4-11. Version 4: the training facts and each motion's domain at the top,
//! the networks under the form tag (an ensemble per motion, or one on both motions), the
//! bands' calibration of both motions. Version 5: version 4 followed by the networks'
//! hidden features, which every network of a model shares. Version 6 (written for a
//! memoryless model): version 5 followed by each network's selection criterion and
//! derivative-error grids (in the form's network order); versions 4 and 5 load as
//! selected on the forces' MSE. Version 7: version 6 followed by the lag states' poles
//! (written only for a model that has them). Version 8: version 7 followed by each
//! motion's band calibration at its lowest and highest trained amplitudes (written only
//! for a model that has them). Version 9: version 7 followed by version 8's ends if any
//! and each motion's reference amplitude (written only for a model whose reference is
//! not the middle of its trained amplitudes, which older versions take it to be).
//! Version 10: version 9 followed by each motion's force bands (written only for a model
//! that has them: every model trained with a selection since 2026-12-25). Version 11:
//! version 10 followed by each motion's scores behind bands that follow the reduced
//! velocity (written only for a model that has them).

use super::middle;
use super::tags::{CriterionV6, FeaturesV5};
use super::v4::{CalibrationsV4, FileV4, FormV4, networks};
use crate::aero::calibration::{Calibration, LevelScores};
use crate::aero::memory::Memory;
use crate::aero::model::{Calibrations, Form, MotionDomain, SectionModel};
use crate::elm::hidden::Features;
use crate::store::StoredModel;
use crate::store::format::{self, FormatError};
use serde::{Deserialize, Serialize};

/// The newest format version, which [`encode`] writes for a model whose bands follow the
/// reduced velocity (otherwise version 10 for a model with force bands, 9 for a model
/// whose reference amplitudes are not the middle of its trained ones, 8 for a model whose
/// bands are calibrated at the ends of the trained amplitudes, 7 for a model with lag
/// states, 6 for a memoryless one: what earlier releases read).
pub const CURRENT_VERSION: u32 = 11;

#[derive(Serialize, Deserialize)]
struct FileV5 {
    file: FileV4,
    features: FeaturesV5,
}

/// What version 6 adds to a network's selection.
#[derive(Serialize, Deserialize)]
struct SelectionV6 {
    criterion: CriterionV6,
    /// Per target, the probe's (derivative) score grid.
    probe_score: Vec<Option<Vec<Vec<f64>>>>,
}

#[derive(Serialize, Deserialize)]
struct FileV6 {
    file: FileV5,
    /// Per network (the form's order), its selection's version-6 part.
    selections: Vec<Option<SelectionV6>>,
}

#[derive(Serialize, Deserialize)]
struct FileV7 {
    file: FileV6,
    /// The lag states' poles (on K).
    lag_poles: Vec<f64>,
}

/// One motion's calibration at the ends of its trained amplitudes: (amplitude, scales)
/// at the lowest, then at the highest.
type EndsV8 = [(f64, [f64; 4]); 2];

#[derive(Serialize, Deserialize)]
struct FileV8 {
    file: FileV7,
    /// Heave's, then pitch's.
    ends: [EndsV8; 2],
}

#[derive(Serialize, Deserialize)]
struct FileV9 {
    file: FileV7,
    /// As version 8's, absent for a model without them.
    ends: Option<[EndsV8; 2]>,
    /// Heave's (m), then pitch's (rad) reference amplitude.
    reference: [f64; 2],
}

#[derive(Serialize, Deserialize)]
struct FileV10 {
    file: FileV9,
    /// Heave's, then pitch's force half-widths (C_L, C_M), where calibrated.
    force: [Option<[f64; 2]>; 2],
}

/// One level's scores behind a local calibration (version 11).
#[derive(Serialize, Deserialize)]
struct LevelV11 {
    held_out: [f64; 4],
    between: Vec<(f64, [f64; 4])>,
}

#[derive(Serialize, Deserialize)]
struct FileV11 {
    file: FileV10,
    /// Heave's, then pitch's scores per level (lowest, reference, highest), where the
    /// bands follow the reduced velocity.
    local: [Option<[LevelV11; 3]>; 2],
}

/// Puts a version-6 file's selection parts back into the decoded networks.
fn restore(form: &mut Form, selections: Vec<Option<SelectionV6>>) -> Result<(), FormatError> {
    let mut networks = form.networks_mut();
    if selections.len() != networks.len() {
        return Err(FormatError::Decode(format!(
            "{} selection records for {} networks",
            selections.len(),
            networks.len()
        )));
    }
    for (n, extra) in networks.iter_mut().zip(selections) {
        match (n.selection.as_mut(), extra) {
            (Some(report), Some(extra)) if extra.probe_score.len() == report.targets.len() => {
                report.criterion = extra.criterion.into();
                for (t, score) in report.targets.iter_mut().zip(extra.probe_score) {
                    t.probe_score = score;
                }
            }
            (None, None) => {}
            _ => {
                return Err(FormatError::Decode(
                    "a network's selection and its version-6 record disagree".into(),
                ));
            }
        }
    }
    Ok(())
}

/// A complete file image of `m` in the current version.
pub fn encode(m: &StoredModel) -> Result<Vec<u8>, FormatError> {
    let sm = &m.model;
    let features = sm.form.features().ok_or_else(|| {
        FormatError::Encode("the networks of one model must share their hidden features".into())
    })?;
    let form = match &sm.form {
        Form::Superposed { heave, pitch } => FormV4::Superposed {
            heave: heave.into(),
            pitch: pitch.into(),
        },
        Form::Coupled(n) => FormV4::Coupled(n.into()),
    };
    let file = FileV4 {
        id: m.id.clone(),
        version: m.version,
        created_at: m.created_at.clone(),
        section: (&sm.section).into(),
        seed: sm.seed,
        training_seconds: sm.training_seconds,
        heave: (&sm.heave).into(),
        pitch: (&sm.pitch).into(),
        form,
        calibration: sm.calibration.as_ref().map(|c| CalibrationsV4 {
            heave: (&c.heave).into(),
            pitch: (&c.pitch).into(),
        }),
    };
    let features = features.into();
    let selections = sm
        .form
        .networks()
        .into_iter()
        .map(|(_, n)| {
            n.selection.as_ref().map(|s| SelectionV6 {
                criterion: s.criterion.into(),
                probe_score: s.targets.iter().map(|t| t.probe_score.clone()).collect(),
            })
        })
        .collect();
    let file = FileV6 {
        file: FileV5 { file, features },
        selections,
    };
    let ends = (sm.calibration.as_ref()).and_then(|c| Some([c.heave.ends?, c.pitch.ends?]));
    let reference = [&sm.heave, &sm.pitch].map(|d| d.reference_amplitude);
    let file = FileV7 {
        file,
        lag_poles: sm.memory.poles().to_vec(),
    };
    let force = (sm.calibration.as_ref()).map_or([None; 2], |c| [c.heave.force, c.pitch.force]);
    let local = (sm.calibration.as_ref()).map_or([None, None], |c| {
        [&c.heave, &c.pitch].map(|c| {
            (c.local.as_deref()).map(|levels| {
                levels.clone().map(|l| LevelV11 {
                    held_out: l.held_out,
                    between: l.between,
                })
            })
        })
    });
    if force != [None; 2] || local.iter().any(Option::is_some) {
        let file = FileV9 {
            file,
            ends,
            reference,
        };
        let file = FileV10 { file, force };
        if local.iter().all(Option::is_none) {
            return format::encode(10, &file);
        }
        return format::encode(CURRENT_VERSION, &FileV11 { file, local });
    }
    if reference != [&sm.heave, &sm.pitch].map(|d| middle(d.amplitude)) {
        let file = FileV9 {
            file,
            ends,
            reference,
        };
        return format::encode(9, &file);
    }
    match (file.lag_poles.is_empty(), ends) {
        (true, None) => format::encode(6, &file.file),
        (false, None) => format::encode(7, &file),
        (_, Some(ends)) => format::encode(8, &FileV8 { file, ends }),
    }
}

/// A version-4 to 11 payload.
pub(super) fn decode(version: u32, payload: &[u8]) -> Result<StoredModel, FormatError> {
    let (mut reference, mut force, mut local) = (None, [None; 2], [None, None]);
    let (v7, ends) = match version {
        4 => {
            let file = format::decode_payload::<FileV4>(payload)?;
            let features = FeaturesV5::Plain;
            ((FileV5 { file, features }, None, Vec::new()), None)
        }
        5 => (
            (format::decode_payload::<FileV5>(payload)?, None, Vec::new()),
            None,
        ),
        6 => {
            let v6: FileV6 = format::decode_payload(payload)?;
            ((v6.file, Some(v6.selections), Vec::new()), None)
        }
        7 => {
            let v7: FileV7 = format::decode_payload(payload)?;
            ((v7.file.file, Some(v7.file.selections), v7.lag_poles), None)
        }
        8 => {
            let v8: FileV8 = format::decode_payload(payload)?;
            let v7 = v8.file;
            let parts = (v7.file.file, Some(v7.file.selections), v7.lag_poles);
            (parts, Some(v8.ends))
        }
        _ => {
            let v9: FileV9 = match version {
                9 => format::decode_payload(payload)?,
                10 => {
                    let v10: FileV10 = format::decode_payload(payload)?;
                    force = v10.force;
                    v10.file
                }
                _ => {
                    let v11: FileV11 = format::decode_payload(payload)?;
                    local = v11.local;
                    force = v11.file.force;
                    v11.file.file
                }
            };
            reference = Some(v9.reference);
            let v7 = v9.file;
            let parts = (v7.file.file, Some(v7.file.selections), v7.lag_poles);
            (parts, v9.ends)
        }
    };
    let (v5, selections, poles) = v7;
    let memory = Memory::new(poles).map_err(|e| FormatError::Decode(e.to_string()))?;
    let (f, features) = (v5.file, Features::from(v5.features));
    let (mut heave, mut pitch): (MotionDomain, MotionDomain) = (f.heave.into(), f.pitch.into());
    if let Some([h, p]) = reference {
        (heave.reference_amplitude, pitch.reference_amplitude) = (h, p);
    }
    let w = memory.width();
    let mut form = match f.form {
        FormV4::Superposed { heave, pitch } => Form::Superposed {
            heave: networks(heave, w, features)?,
            pitch: networks(pitch, w, features)?,
        },
        FormV4::Coupled(n) => Form::Coupled(networks(n, 2 * w, features)?),
    };
    if let Some(selections) = selections {
        restore(&mut form, selections)?;
    }
    Ok(StoredModel {
        id: f.id,
        version: f.version,
        created_at: f.created_at,
        model: SectionModel {
            section: f.section.into(),
            heave,
            pitch,
            form,
            memory,
            calibration: match (f.calibration, ends) {
                (Some(c), ends) => {
                    let (mut heave, mut pitch): (Calibration, Calibration) =
                        (c.heave.into(), c.pitch.into());
                    (heave.ends, pitch.ends) = (ends.map(|e| e[0]), ends.map(|e| e[1]));
                    [heave.force, pitch.force] = force;
                    [heave.local, pitch.local] = local.map(|l| {
                        l.map(|levels| {
                            Box::new(levels.map(|l| LevelScores {
                                held_out: l.held_out,
                                between: l.between,
                            }))
                        })
                    });
                    Some(Calibrations { heave, pitch })
                }
                (None, None) if force == [None; 2] && local.iter().all(Option::is_none) => None,
                _ => {
                    return Err(FormatError::Decode(
                        "band calibration ends, force bands or local scores without a band calibration"
                            .into(),
                    ));
                }
            },
            seed: f.seed,
            training_seconds: f.training_seconds,
        },
    })
}
