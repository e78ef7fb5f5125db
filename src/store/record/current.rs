//! Versions 4-9. Version 4: the training facts and each motion's domain at the top,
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
//! that has them: every model trained with a selection since 2026-12-25).

use super::tags::{CriterionV6, FeaturesV5};
use super::{CalibrationV3, ElmV1, SectionV1, SelectionV1, members, middle};
use crate::aero::calibration::Calibration;
use crate::aero::memory::Memory;
use crate::aero::model::{Calibrations, Form, MotionDomain, Networks, SectionModel};
use crate::elm::hidden::Features;
use crate::elm::select::SelectionReport;
use crate::store::StoredModel;
use crate::store::format::{self, FormatError};
use serde::{Deserialize, Serialize};

/// The newest format version, which [`encode`] writes for a model with force bands
/// (otherwise version 9 for a model whose reference amplitudes are not the middle of its
/// trained ones, 8 for a model whose bands are calibrated at the ends of the trained
/// amplitudes, 7 for a model with lag states, 6 for a memoryless one: what earlier
/// releases read).
pub const CURRENT_VERSION: u32 = 10;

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

#[derive(Serialize, Deserialize)]
struct MotionDomainV4 {
    reduced_velocity: [f64; 2],
    amplitude: [f64; 2],
    amplitude_nondimensional: [f64; 2],
    mean_wind_speed: f64,
}

/// An ensemble and its training facts.
#[derive(Serialize, Deserialize)]
struct NetworksV4 {
    members: Vec<ElmV1>,
    selection: Option<SelectionV1>,
    rows: usize,
    feature_min: Vec<f64>,
    feature_max: Vec<f64>,
}

#[derive(Serialize, Deserialize)]
enum FormV4 {
    /// An ensemble per motion (three inputs each), forces added.
    Superposed {
        heave: NetworksV4,
        pitch: NetworksV4,
    },
    /// One ensemble on both motions (both motions' inputs, each three features and its lag
    /// states).
    Coupled(NetworksV4),
}

#[derive(Serialize, Deserialize)]
struct CalibrationsV4 {
    heave: CalibrationV3,
    pitch: CalibrationV3,
}

#[derive(Serialize, Deserialize)]
struct FileV4 {
    id: String,
    version: u64,
    created_at: String,
    section: SectionV1,
    seed: u64,
    training_seconds: f64,
    heave: MotionDomainV4,
    pitch: MotionDomainV4,
    form: FormV4,
    calibration: Option<CalibrationsV4>,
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
    if force != [None; 2] {
        let file = FileV9 {
            file,
            ends,
            reference,
        };
        return format::encode(CURRENT_VERSION, &FileV10 { file, force });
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

/// A version-4 to 10 payload.
pub(super) fn decode(version: u32, payload: &[u8]) -> Result<StoredModel, FormatError> {
    let (mut reference, mut force) = (None, [None; 2]);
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
            let v9: FileV9 = if version == 9 {
                format::decode_payload(payload)?
            } else {
                let v10: FileV10 = format::decode_payload(payload)?;
                force = v10.force;
                v10.file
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
                    Some(Calibrations { heave, pitch })
                }
                (None, None) if force == [None; 2] => None,
                _ => {
                    return Err(FormatError::Decode(
                        "band calibration ends or force bands without a band calibration".into(),
                    ));
                }
            },
            seed: f.seed,
            training_seconds: f.training_seconds,
        },
    })
}

/// An ensemble whose networks all take `inputs` inputs and give C_L, C_M.
fn networks(n: NetworksV4, inputs: usize, features: Features) -> Result<Networks, FormatError> {
    let members = members(n.members, features)?;
    let shaped = |e: &crate::elm::Elm| e.inputs() == inputs && e.targets() == 2;
    if !members.iter().all(shaped) || n.feature_min.len() != inputs || n.feature_max.len() != inputs
    {
        return Err(FormatError::Decode(format!(
            "an ensemble of this form takes {inputs} inputs and gives C_L, C_M"
        )));
    }
    Ok(Networks {
        members,
        selection: n.selection.map(SelectionReport::from),
        rows: n.rows,
        feature_min: n.feature_min,
        feature_max: n.feature_max,
    })
}

impl From<&Networks> for NetworksV4 {
    fn from(n: &Networks) -> Self {
        Self {
            members: n.members.iter().map(ElmV1::from).collect(),
            selection: n.selection.as_ref().map(SelectionV1::from),
            rows: n.rows,
            feature_min: n.feature_min.clone(),
            feature_max: n.feature_max.clone(),
        }
    }
}

impl From<&MotionDomain> for MotionDomainV4 {
    fn from(d: &MotionDomain) -> Self {
        Self {
            reduced_velocity: d.reduced_velocity,
            amplitude: d.amplitude,
            amplitude_nondimensional: d.amplitude_nondimensional,
            mean_wind_speed: d.mean_wind_speed,
        }
    }
}

impl From<MotionDomainV4> for MotionDomain {
    fn from(d: MotionDomainV4) -> Self {
        Self {
            reduced_velocity: d.reduced_velocity,
            amplitude: d.amplitude,
            amplitude_nondimensional: d.amplitude_nondimensional,
            // Versions 4-8 read at the middle; `decode` sets a version-9 file's own.
            reference_amplitude: middle(d.amplitude),
            mean_wind_speed: d.mean_wind_speed,
        }
    }
}
