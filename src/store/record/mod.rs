//! What a model file holds: serializable counterparts of the domain's model types, one set
//! per format version. The domain types carry no serde; a field added to them changes no
//! file until a record here says how.
//!
//! - Version 1 is the layout the domain types themselves had when it was written (bincode
//!   is not self-describing: the field order *is* the format). It is read, never written,
//!   and must never change.
//! - Version 2 keeps the section and the training facts at the top, puts
//!   the networks under a `form` tag, so that other model forms (a coupled model of both
//!   motions) extend the enum instead of breaking old readers' layout, and holds an
//!   ensemble of networks per motion (a version-1 file loads as a one-member ensemble).
//! - Version 3 (written now) adds each motion's band calibration; version-2 files load
//!   without bands.

use super::StoredModel;
use super::format::{self, FormatError};
use crate::aero::calibration::Calibration;
use crate::aero::model::{MotionDomain, MotionModel, SectionModel};
use crate::aero::records::Section;
use crate::elm::hidden::HiddenLayer;
use crate::elm::scaling::Standardizer;
use crate::elm::select::{SelectionReport, TargetGrid};
use crate::elm::{Elm, SolvePath, TargetFit};
use serde::{Deserialize, Serialize};

mod parts;

/// The section of a model file.
#[derive(Serialize, Deserialize)]
struct SectionV1 {
    width: f64,
    air_density: f64,
    description: Option<String>,
}

#[derive(Serialize, Deserialize)]
struct StandardizerV1 {
    mean: Vec<f64>,
    scale: Vec<f64>,
}

#[derive(Serialize, Deserialize)]
struct HiddenLayerV1 {
    inputs: usize,
    weights: Vec<f64>,
    bias: Vec<f64>,
}

#[derive(Serialize, Deserialize)]
enum SolvePathV1 {
    Qr,
    Gram,
}

#[derive(Serialize, Deserialize)]
struct TargetFitV1 {
    neurons: usize,
    regularization: f64,
    path: SolvePathV1,
    rank: Option<usize>,
}

#[derive(Serialize, Deserialize)]
struct ElmV1 {
    input_scaling: StandardizerV1,
    target_scaling: StandardizerV1,
    hidden: HiddenLayerV1,
    beta: Vec<f64>,
    fits: Vec<TargetFitV1>,
}

#[derive(Serialize, Deserialize)]
struct MotionDomainV1 {
    reduced_velocity: [f64; 2],
    amplitude: [f64; 2],
    amplitude_nondimensional: [f64; 2],
    feature_min: [f64; 3],
    feature_max: [f64; 3],
    mean_wind_speed: f64,
}

#[derive(Serialize, Deserialize)]
struct TargetGridV1 {
    mean_mse: Vec<Vec<f64>>,
    std_mse: Vec<Vec<f64>>,
    neurons: usize,
    regularization: f64,
    validation_mse: f64,
}

#[derive(Serialize, Deserialize)]
struct SelectionV1 {
    neuron_grid: Vec<usize>,
    regularization_grid: Vec<f64>,
    folds: usize,
    tolerance: f64,
    targets: Vec<TargetGridV1>,
}

/// One motion's network and training facts (version 1).
#[derive(Serialize, Deserialize)]
struct MotionV1 {
    elm: ElmV1,
    domain: MotionDomainV1,
    selection: Option<SelectionV1>,
    rows: usize,
}

#[derive(Serialize, Deserialize)]
struct SectionModelV1 {
    section: SectionV1,
    heave: MotionV1,
    pitch: MotionV1,
    seed: u64,
    training_seconds: f64,
}

/// Version 1: `StoredModel` as it was serialised.
#[derive(Serialize, Deserialize)]
struct FileV1 {
    id: String,
    version: u64,
    created_at: String,
    model: SectionModelV1,
}

/// One motion's networks (an ensemble, at least one) and training facts (version 2; the
/// sub-records are version 1's).
#[derive(Serialize, Deserialize)]
struct MotionV2 {
    members: Vec<ElmV1>,
    domain: MotionDomainV1,
    selection: Option<SelectionV1>,
    rows: usize,
}

/// The networks of a version-2 file, by model form.
#[derive(Serialize, Deserialize)]
enum FormV2 {
    /// Networks per motion, forces superposed.
    Superposed { heave: MotionV2, pitch: MotionV2 },
}

/// Versions 2 and 3: the training facts at the top, the networks under a form tag (`F`
/// is [`FormV2`] or [`FormV3`]; the field order is the layout of both).
#[derive(Serialize, Deserialize)]
struct FileV2<F> {
    id: String,
    version: u64,
    created_at: String,
    section: SectionV1,
    seed: u64,
    training_seconds: f64,
    form: F,
}

impl<F> FileV2<F> {
    /// The stored model, with the two motion models of the form.
    fn into_stored(
        self,
        motions: impl FnOnce(F) -> Result<(MotionModel, MotionModel), FormatError>,
    ) -> Result<StoredModel, FormatError> {
        let (heave, pitch) = motions(self.form)?;
        Ok(StoredModel {
            id: self.id,
            version: self.version,
            created_at: self.created_at,
            model: SectionModel {
                section: self.section.into(),
                heave,
                pitch,
                seed: self.seed,
                training_seconds: self.training_seconds,
            },
        })
    }
}
/// The band calibration of one motion (version 3).
#[derive(Serialize, Deserialize)]
struct CalibrationV3 {
    scale: [f64; 4],
    groups: usize,
    amplitude: f64,
}

/// One motion (version 3): version 2's and the calibration.
#[derive(Serialize, Deserialize)]
struct MotionV3 {
    motion: MotionV2,
    calibration: Option<CalibrationV3>,
}

/// The networks of a version-3 file, by model form.
#[derive(Serialize, Deserialize)]
enum FormV3 {
    /// Networks per motion, forces superposed.
    Superposed { heave: MotionV3, pitch: MotionV3 },
}

/// The format version [`encode`] writes.
pub const CURRENT_VERSION: u32 = 3;

/// A complete file image of `m` in the current version.
pub fn encode(m: &StoredModel) -> Result<Vec<u8>, FormatError> {
    let sm = &m.model;
    let file = FileV2 {
        id: m.id.clone(),
        version: m.version,
        created_at: m.created_at.clone(),
        section: (&sm.section).into(),
        seed: sm.seed,
        training_seconds: sm.training_seconds,
        form: FormV3::Superposed {
            heave: (&sm.heave).into(),
            pitch: (&sm.pitch).into(),
        },
    };
    format::encode(CURRENT_VERSION, &file)
}

/// Reads a file image of any supported version.
pub fn decode(bytes: &[u8]) -> Result<StoredModel, FormatError> {
    let (version, payload) = format::open(bytes)?;
    match version {
        1 => {
            let f: FileV1 = format::decode_payload(payload)?;
            Ok(StoredModel {
                id: f.id,
                version: f.version,
                created_at: f.created_at,
                model: SectionModel {
                    section: f.model.section.into(),
                    heave: f.model.heave.try_into()?,
                    pitch: f.model.pitch.try_into()?,
                    seed: f.model.seed,
                    training_seconds: f.model.training_seconds,
                },
            })
        }
        2 => format::decode_payload::<FileV2<FormV2>>(payload)?.into_stored(|form| {
            let FormV2::Superposed { heave, pitch } = form;
            Ok((heave.try_into()?, pitch.try_into()?))
        }),
        3 => format::decode_payload::<FileV2<FormV3>>(payload)?.into_stored(|form| {
            let FormV3::Superposed { heave, pitch } = form;
            Ok((heave.try_into()?, pitch.try_into()?))
        }),
        v => Err(FormatError::Version(v)),
    }
}

impl From<&MotionModel> for MotionV2 {
    fn from(m: &MotionModel) -> Self {
        Self {
            members: m.members.iter().map(ElmV1::from).collect(),
            domain: (&m.domain).into(),
            selection: m.selection.as_ref().map(SelectionV1::from),
            rows: m.rows,
        }
    }
}

impl TryFrom<MotionV2> for MotionModel {
    type Error = FormatError;
    fn try_from(m: MotionV2) -> Result<Self, FormatError> {
        if m.members.is_empty() {
            return Err(FormatError::Decode(
                "a motion model without networks".into(),
            ));
        }
        Ok(Self {
            members: m
                .members
                .into_iter()
                .map(Elm::try_from)
                .collect::<Result<_, _>>()?,
            domain: m.domain.into(),
            selection: m.selection.map(SelectionReport::from),
            calibration: None,
            rows: m.rows,
        })
    }
}

impl TryFrom<MotionV1> for MotionModel {
    type Error = FormatError;
    fn try_from(m: MotionV1) -> Result<Self, FormatError> {
        Ok(Self {
            members: vec![m.elm.try_into()?],
            domain: m.domain.into(),
            selection: m.selection.map(SelectionReport::from),
            calibration: None,
            rows: m.rows,
        })
    }
}

impl From<&MotionModel> for MotionV3 {
    fn from(m: &MotionModel) -> Self {
        Self {
            motion: m.into(),
            calibration: m.calibration.as_ref().map(|c| CalibrationV3 {
                scale: c.scale,
                groups: c.groups,
                amplitude: c.amplitude,
            }),
        }
    }
}

impl TryFrom<MotionV3> for MotionModel {
    type Error = FormatError;
    fn try_from(m: MotionV3) -> Result<Self, FormatError> {
        let calibration = m.calibration.map(|c| Calibration {
            scale: c.scale,
            groups: c.groups,
            amplitude: c.amplitude,
        });
        Ok(Self {
            calibration,
            ..m.motion.try_into()?
        })
    }
}
