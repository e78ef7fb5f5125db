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
//! - Version 3 adds each motion's band calibration; version-2 files load without bands.
//! - Version 4 keeps each motion's domain beside the networks of the form, which is
//!   `Superposed` (an ensemble per motion) or `Coupled` (one ensemble on both motions);
//!   versions 1-3 load as superposed models.
//! - Version 5 is version 4 followed by what the networks' hidden neurons compute
//!   ([`Features`]); versions 1-4 load as plain networks.
//! - Version 6 is version 5 followed by each network's selection criterion and
//!   derivative-error grids; versions 1-5 load as selected on the forces' MSE, without
//!   those grids.
//! - Version 7 is version 6 followed by the poles of the inputs' lag states
//!   ([`crate::aero::memory`]); versions 1-6 load as memoryless. `current` writes
//!   version 6 for a memoryless model (replicas of the previous release read it) and 7
//!   only for a model with lag states.
//! - Version 8 is version 7 followed by each motion's band calibration at its lowest and
//!   highest trained amplitudes; versions 1-7 load calibrated at the middle one only.
//!   `current` writes it only for a model that has them (every model trained with a
//!   selection since 2026-12-21), 6 or 7 otherwise.
//! - Version 9 is version 7 followed by the optional ends of version 8 and each motion's
//!   reference amplitude ([`MotionDomain::reference_amplitude`]); versions 1-8 load with
//!   the middle of the trained amplitudes as the reference, where their bands were
//!   calibrated. `current` writes it only for a model whose reference is not the middle.
//! - Version 10 is version 9 followed by each motion's force bands
//!   ([`Calibration::force`]); versions 1-9 load without them. `current` writes it only
//!   for a model that has them.
//! - Version 11 is version 10 followed by each motion's scores behind bands that follow
//!   the reduced velocity ([`Calibration::local`]); versions 1-10 load with uniform
//!   bands. `current` writes it only for a model that has them (every model trained
//!   with at least 9 held-out groups since 2026-12-25), 10 for one with force bands.

use super::StoredModel;
use super::format::{self, FormatError};
use crate::aero::calibration::Calibration;
use crate::aero::memory::Memory;
use crate::aero::model::{Calibrations, Form, MotionDomain, Networks, SectionModel};
use crate::aero::records::Section;
use crate::elm::hidden::{Features, HiddenLayer};
use crate::elm::scaling::Standardizer;
use crate::elm::select::{SelectionReport, TargetGrid};
use crate::elm::{Elm, SolvePath, TargetFit};
use serde::{Deserialize, Serialize};

mod current;
mod parts;
mod tags;
mod v4;

pub use current::{CURRENT_VERSION, encode};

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
        motions: impl FnOnce(F) -> Result<(OldMotion, OldMotion), FormatError>,
    ) -> Result<StoredModel, FormatError> {
        let (heave, pitch) = motions(self.form)?;
        Ok(StoredModel {
            id: self.id,
            version: self.version,
            created_at: self.created_at,
            model: superposed(
                self.section.into(),
                heave,
                pitch,
                self.seed,
                self.training_seconds,
            ),
        })
    }
}

/// One motion's networks and facts as versions 1-3 kept them together.
struct OldMotion {
    domain: MotionDomain,
    networks: Networks,
    calibration: Option<Calibration>,
}

/// A superposed section model from the two motions of a version 1-3 file.
fn superposed(
    section: Section,
    heave: OldMotion,
    pitch: OldMotion,
    seed: u64,
    training_seconds: f64,
) -> SectionModel {
    let calibration = match (heave.calibration, pitch.calibration) {
        (Some(heave), Some(pitch)) => Some(Calibrations { heave, pitch }),
        _ => None,
    };
    SectionModel {
        section,
        heave: heave.domain,
        pitch: pitch.domain,
        form: Form::Superposed {
            heave: heave.networks,
            pitch: pitch.networks,
        },
        memory: Memory::default(),
        calibration,
        seed,
        training_seconds,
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
                model: superposed(
                    f.model.section.into(),
                    f.model.heave.try_into()?,
                    f.model.pitch.try_into()?,
                    f.model.seed,
                    f.model.training_seconds,
                ),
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
        4..=11 => current::decode(version, payload),
        v => Err(FormatError::Version(v)),
    }
}

/// The members of an ensemble, checked: at least one; their hidden layers compute
/// `features`.
fn members(m: Vec<ElmV1>, features: Features) -> Result<Vec<Elm>, FormatError> {
    if m.is_empty() {
        return Err(FormatError::Decode(
            "a motion model without networks".into(),
        ));
    }
    m.into_iter().map(|e| e.into_elm(features)).collect()
}

/// The reference amplitude of a file from before version 9: the middle of the trained
/// amplitudes `[lo, hi]`, where its bands were calibrated and its derivatives read.
fn middle([lo, hi]: [f64; 2]) -> f64 {
    0.5 * (lo + hi)
}

/// Splits a version-1 domain into the domain and the network's feature bounds.
fn old_motion(
    members: Vec<Elm>,
    d: MotionDomainV1,
    selection: Option<SelectionV1>,
    rows: usize,
    calibration: Option<Calibration>,
) -> OldMotion {
    OldMotion {
        domain: MotionDomain {
            reduced_velocity: d.reduced_velocity,
            amplitude: d.amplitude,
            amplitude_nondimensional: d.amplitude_nondimensional,
            reference_amplitude: middle(d.amplitude),
            mean_wind_speed: d.mean_wind_speed,
        },
        networks: Networks {
            members,
            selection: selection.map(SelectionReport::from),
            rows,
            feature_min: d.feature_min.to_vec(),
            feature_max: d.feature_max.to_vec(),
        },
        calibration,
    }
}

impl TryFrom<MotionV2> for OldMotion {
    type Error = FormatError;
    fn try_from(m: MotionV2) -> Result<Self, FormatError> {
        Ok(old_motion(
            members(m.members, Features::Plain)?,
            m.domain,
            m.selection,
            m.rows,
            None,
        ))
    }
}

impl TryFrom<MotionV1> for OldMotion {
    type Error = FormatError;
    fn try_from(m: MotionV1) -> Result<Self, FormatError> {
        Ok(old_motion(
            vec![m.elm.into_elm(Features::Plain)?],
            m.domain,
            m.selection,
            m.rows,
            None,
        ))
    }
}

impl TryFrom<MotionV3> for OldMotion {
    type Error = FormatError;
    fn try_from(m: MotionV3) -> Result<Self, FormatError> {
        let calibration = m.calibration.map(Calibration::from);
        Ok(OldMotion {
            calibration,
            ..m.motion.try_into()?
        })
    }
}
