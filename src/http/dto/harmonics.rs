//! Harmonic content of a record against the model and Scanlan's linear model.

use super::analysis::MetricsDto;
use super::records::RecordDto;
use crate::aero::harmonics::{Candidate, Content, HarmonicComparison};
use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

/// `POST /models/{id}/harmonics`.
#[derive(Debug, Clone, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct HarmonicsRequest {
    /// A forced heave or pitch record of the model's section, with its forces.
    pub record: RecordDto,
    /// Harmonics to report, 1 to 10 (default 5).
    #[schema(minimum = 1, maximum = 10)]
    pub harmonics: Option<usize>,
}

/// Amplitudes of harmonics 1..n.
#[derive(Debug, Clone, Serialize, ToSchema)]
#[schema(as = HarmonicContent)]
pub struct ContentDto {
    /// C_L.
    pub cl: Vec<f64>,
    /// C_M.
    pub cm: Vec<f64>,
}

impl From<Content> for ContentDto {
    fn from(c: Content) -> Self {
        Self { cl: c.cl, cm: c.cm }
    }
}

/// A candidate against the record.
#[derive(Debug, Clone, Serialize, ToSchema)]
#[schema(as = HarmonicCandidate)]
pub struct CandidateDto {
    /// Its harmonic amplitudes.
    pub harmonics: ContentDto,
    /// The seven metrics of its C_L against the record's.
    pub metrics_cl: MetricsDto,
    /// Of its C_M.
    pub metrics_cm: MetricsDto,
    /// RMS error of C_L over the record's RMS.
    pub nrmse_cl: f64,
    /// Of C_M.
    pub nrmse_cm: f64,
    /// Its C_L on the record's samples.
    pub cl: Vec<f64>,
    /// Its C_M.
    pub cm: Vec<f64>,
}

impl From<Candidate> for CandidateDto {
    fn from(c: Candidate) -> Self {
        Self {
            harmonics: c.content.into(),
            metrics_cl: c.metrics_cl.into(),
            metrics_cm: c.metrics_cm.into(),
            nrmse_cl: c.nrmse_cl,
            nrmse_cm: c.nrmse_cm,
            cl: c.cl,
            cm: c.cm,
        }
    }
}

/// The comparison.
#[derive(Debug, Clone, Serialize, ToSchema)]
pub struct HarmonicsResponse {
    /// f (Hz).
    pub frequency: f64,
    /// v_r = U / (f B).
    pub reduced_velocity: f64,
    /// First-harmonic amplitude of the motion (m or rad).
    pub amplitude: f64,
    /// The record's harmonic amplitudes.
    pub record: ContentDto,
    /// The model.
    pub model: CandidateDto,
    /// Scanlan's linear model with the model's derivatives at this v_r and amplitude.
    pub linear: CandidateDto,
    /// The record's C_L and C_M (for plots).
    pub record_cl: Vec<f64>,
    /// See `record_cl`.
    pub record_cm: Vec<f64>,
    /// Sampling interval (s).
    pub dt: f64,
}

impl HarmonicsResponse {
    /// The answer for a comparison of a record's forces `cl`, `cm` sampled at `dt`.
    pub fn new(c: HarmonicComparison, cl: Vec<f64>, cm: Vec<f64>, dt: f64) -> Self {
        Self {
            frequency: c.frequency,
            reduced_velocity: c.reduced_velocity,
            amplitude: c.amplitude,
            record: c.record.into(),
            model: c.model.into(),
            linear: c.linear.into(),
            record_cl: cl,
            record_cm: cm,
            dt,
        }
    }
}
