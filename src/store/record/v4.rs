//! Version 4's parts, which every later version (4-11) keeps at its start: each
//! motion's domain, the networks under the form tag, the bands' calibration of both
//! motions, and their conversions.

use super::{CalibrationV3, ElmV1, SectionV1, SelectionV1, members, middle};
use crate::aero::model::{MotionDomain, Networks};
use crate::elm::hidden::Features;
use crate::elm::select::SelectionReport;
use crate::store::format::FormatError;
use serde::{Deserialize, Serialize};

#[derive(Serialize, Deserialize)]
pub(super) struct MotionDomainV4 {
    pub(super) reduced_velocity: [f64; 2],
    pub(super) amplitude: [f64; 2],
    pub(super) amplitude_nondimensional: [f64; 2],
    pub(super) mean_wind_speed: f64,
}

/// An ensemble and its training facts.
#[derive(Serialize, Deserialize)]
pub(super) struct NetworksV4 {
    pub(super) members: Vec<ElmV1>,
    pub(super) selection: Option<SelectionV1>,
    pub(super) rows: usize,
    pub(super) feature_min: Vec<f64>,
    pub(super) feature_max: Vec<f64>,
}

#[derive(Serialize, Deserialize)]
pub(super) enum FormV4 {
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
pub(super) struct CalibrationsV4 {
    pub(super) heave: CalibrationV3,
    pub(super) pitch: CalibrationV3,
}

#[derive(Serialize, Deserialize)]
pub(super) struct FileV4 {
    pub(super) id: String,
    pub(super) version: u64,
    pub(super) created_at: String,
    pub(super) section: SectionV1,
    pub(super) seed: u64,
    pub(super) training_seconds: f64,
    pub(super) heave: MotionDomainV4,
    pub(super) pitch: MotionDomainV4,
    pub(super) form: FormV4,
    pub(super) calibration: Option<CalibrationsV4>,
}

/// An ensemble whose networks all take `inputs` inputs and give C_L, C_M.
pub(super) fn networks(
    n: NetworksV4,
    inputs: usize,
    features: Features,
) -> Result<Networks, FormatError> {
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
