//! Versions 4 and 5. Version 4: the training facts and each motion's domain at the top,
//! the networks under the form tag (an ensemble per motion, or one on both motions), the
//! bands' calibration of both motions. Version 5, written now: version 4 followed by the
//! networks' hidden features, which every network of a model shares.

use super::{CalibrationV3, ElmV1, SectionV1, SelectionV1, members};
use crate::aero::model::{Calibrations, Form, MotionDomain, Networks, SectionModel};
use crate::elm::hidden::Features;
use crate::elm::select::SelectionReport;
use crate::store::StoredModel;
use crate::store::format::{self, FormatError};
use serde::{Deserialize, Serialize};

/// The format version [`encode`] writes.
pub const CURRENT_VERSION: u32 = 5;

#[derive(Serialize, Deserialize)]
enum FeaturesV5 {
    Plain,
    Homogeneous,
}

impl From<Features> for FeaturesV5 {
    fn from(f: Features) -> Self {
        match f {
            Features::Plain => FeaturesV5::Plain,
            Features::Homogeneous => FeaturesV5::Homogeneous,
        }
    }
}

impl From<FeaturesV5> for Features {
    fn from(f: FeaturesV5) -> Self {
        match f {
            FeaturesV5::Plain => Features::Plain,
            FeaturesV5::Homogeneous => Features::Homogeneous,
        }
    }
}

#[derive(Serialize, Deserialize)]
struct FileV5 {
    file: FileV4,
    features: FeaturesV5,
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
    /// One ensemble on both motions (six inputs).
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
    format::encode(CURRENT_VERSION, &FileV5 { file, features })
}

/// A version-4 or version-5 payload.
pub(super) fn decode(version: u32, payload: &[u8]) -> Result<StoredModel, FormatError> {
    let (f, features) = match version {
        4 => (format::decode_payload::<FileV4>(payload)?, Features::Plain),
        _ => {
            let v5: FileV5 = format::decode_payload(payload)?;
            (v5.file, v5.features.into())
        }
    };
    let form = match f.form {
        FormV4::Superposed { heave, pitch } => Form::Superposed {
            heave: networks(heave, 3, features)?,
            pitch: networks(pitch, 3, features)?,
        },
        FormV4::Coupled(n) => Form::Coupled(networks(n, 6, features)?),
    };
    Ok(StoredModel {
        id: f.id,
        version: f.version,
        created_at: f.created_at,
        model: SectionModel {
            section: f.section.into(),
            heave: f.heave.into(),
            pitch: f.pitch.into(),
            form,
            calibration: f.calibration.map(|c| Calibrations {
                heave: c.heave.into(),
                pitch: c.pitch.into(),
            }),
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
            mean_wind_speed: d.mean_wind_speed,
        }
    }
}
