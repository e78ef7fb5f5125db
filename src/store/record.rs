//! What a model file holds: serializable counterparts of the domain's model types, one set
//! per format version. The domain types carry no serde; a field added to them changes no
//! file until a record here says how.
//!
//! - Version 1 is the layout the domain types themselves had when it was written (bincode
//!   is not self-describing: the field order *is* the format). It is read, never written,
//!   and must never change.
//! - Version 2 (written now) keeps the section and the training facts at the top, puts
//!   the networks under a `form` tag, so that other model forms (a coupled model of both
//!   motions) extend the enum instead of breaking old readers' layout, and holds an
//!   ensemble of networks per motion (a version-1 file loads as a one-member ensemble).

use super::StoredModel;
use super::format::{self, FormatError};
use crate::aero::model::{MotionDomain, MotionModel, SectionModel};
use crate::aero::records::Section;
use crate::elm::hidden::HiddenLayer;
use crate::elm::scaling::Standardizer;
use crate::elm::select::{SelectionReport, TargetGrid};
use crate::elm::{Elm, SolvePath, TargetFit};
use serde::{Deserialize, Serialize};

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

/// Version 2.
#[derive(Serialize, Deserialize)]
struct FileV2 {
    id: String,
    version: u64,
    created_at: String,
    section: SectionV1,
    seed: u64,
    training_seconds: f64,
    form: FormV2,
}

/// The format version [`encode`] writes.
pub const CURRENT_VERSION: u32 = 2;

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
        form: FormV2::Superposed {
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
        2 => {
            let f: FileV2 = format::decode_payload(payload)?;
            let FormV2::Superposed { heave, pitch } = f.form;
            Ok(StoredModel {
                id: f.id,
                version: f.version,
                created_at: f.created_at,
                model: SectionModel {
                    section: f.section.into(),
                    heave: heave.try_into()?,
                    pitch: pitch.try_into()?,
                    seed: f.seed,
                    training_seconds: f.training_seconds,
                },
            })
        }
        v => Err(FormatError::Version(v)),
    }
}

impl From<&Section> for SectionV1 {
    fn from(s: &Section) -> Self {
        Self {
            width: s.width,
            air_density: s.air_density,
            description: s.description.clone(),
        }
    }
}

impl From<SectionV1> for Section {
    fn from(s: SectionV1) -> Self {
        Self {
            width: s.width,
            air_density: s.air_density,
            description: s.description,
        }
    }
}

impl From<&Standardizer> for StandardizerV1 {
    fn from(s: &Standardizer) -> Self {
        Self {
            mean: s.mean.clone(),
            scale: s.scale.clone(),
        }
    }
}

impl From<StandardizerV1> for Standardizer {
    fn from(s: StandardizerV1) -> Self {
        Self {
            mean: s.mean,
            scale: s.scale,
        }
    }
}

impl From<&TargetFit> for TargetFitV1 {
    fn from(f: &TargetFit) -> Self {
        Self {
            neurons: f.neurons,
            regularization: f.regularization,
            path: match f.path {
                SolvePath::Qr => SolvePathV1::Qr,
                SolvePath::Gram => SolvePathV1::Gram,
            },
            rank: f.rank,
        }
    }
}

impl From<TargetFitV1> for TargetFit {
    fn from(f: TargetFitV1) -> Self {
        Self {
            neurons: f.neurons,
            regularization: f.regularization,
            path: match f.path {
                SolvePathV1::Qr => SolvePath::Qr,
                SolvePathV1::Gram => SolvePath::Gram,
            },
            rank: f.rank,
        }
    }
}

impl From<&Elm> for ElmV1 {
    fn from(e: &Elm) -> Self {
        Self {
            input_scaling: (&e.input_scaling).into(),
            target_scaling: (&e.target_scaling).into(),
            hidden: HiddenLayerV1 {
                inputs: e.hidden.inputs(),
                weights: e.hidden.weights().to_vec(),
                bias: e.hidden.bias().to_vec(),
            },
            beta: e.beta.clone(),
            fits: e.fits.iter().map(TargetFitV1::from).collect(),
        }
    }
}

impl TryFrom<ElmV1> for Elm {
    type Error = FormatError;
    fn try_from(e: ElmV1) -> Result<Self, FormatError> {
        let h = e.hidden;
        let hidden = HiddenLayer::from_parts(h.inputs, h.weights, h.bias)
            .map_err(|m| FormatError::Decode(format!("hidden layer: {m}")))?;
        Ok(Self {
            input_scaling: e.input_scaling.into(),
            target_scaling: e.target_scaling.into(),
            hidden,
            beta: e.beta,
            fits: e.fits.into_iter().map(TargetFit::from).collect(),
        })
    }
}

impl From<&TargetGrid> for TargetGridV1 {
    fn from(t: &TargetGrid) -> Self {
        Self {
            mean_mse: t.mean_mse.clone(),
            std_mse: t.std_mse.clone(),
            neurons: t.neurons,
            regularization: t.regularization,
            validation_mse: t.validation_mse,
        }
    }
}

impl From<TargetGridV1> for TargetGrid {
    fn from(t: TargetGridV1) -> Self {
        Self {
            mean_mse: t.mean_mse,
            std_mse: t.std_mse,
            neurons: t.neurons,
            regularization: t.regularization,
            validation_mse: t.validation_mse,
        }
    }
}

impl From<&SelectionReport> for SelectionV1 {
    fn from(s: &SelectionReport) -> Self {
        Self {
            neuron_grid: s.neuron_grid.clone(),
            regularization_grid: s.regularization_grid.clone(),
            folds: s.folds,
            tolerance: s.tolerance,
            targets: s.targets.iter().map(TargetGridV1::from).collect(),
        }
    }
}

impl From<SelectionV1> for SelectionReport {
    fn from(s: SelectionV1) -> Self {
        Self {
            neuron_grid: s.neuron_grid,
            regularization_grid: s.regularization_grid,
            folds: s.folds,
            tolerance: s.tolerance,
            targets: s.targets.into_iter().map(TargetGrid::from).collect(),
        }
    }
}

impl From<&MotionDomain> for MotionDomainV1 {
    fn from(d: &MotionDomain) -> Self {
        Self {
            reduced_velocity: d.reduced_velocity,
            amplitude: d.amplitude,
            amplitude_nondimensional: d.amplitude_nondimensional,
            feature_min: d.feature_min,
            feature_max: d.feature_max,
            mean_wind_speed: d.mean_wind_speed,
        }
    }
}

impl From<MotionDomainV1> for MotionDomain {
    fn from(d: MotionDomainV1) -> Self {
        Self {
            reduced_velocity: d.reduced_velocity,
            amplitude: d.amplitude,
            amplitude_nondimensional: d.amplitude_nondimensional,
            feature_min: d.feature_min,
            feature_max: d.feature_max,
            mean_wind_speed: d.mean_wind_speed,
        }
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
            rows: m.rows,
        })
    }
}
