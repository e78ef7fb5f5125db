//! Harmonic content of a record against the model and Scanlan's linear model.

use super::analysis::MetricsDto;
use super::records::RecordDto;
use crate::aero::harmonics::{Candidate, Content, HarmonicComparison};
use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

/// `POST /models/{id}/harmonics`: a record, or a forced motion (exactly one).
#[derive(Debug, Clone, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct HarmonicsRequest {
    /// A forced heave or pitch record of the model's section, with its forces.
    pub record: Option<RecordDto>,
    /// Or a forced harmonic motion (then there is nothing to score against).
    pub motion: Option<ForcedMotionDto>,
    /// Harmonics to report, 1 to 10 (default 5).
    #[schema(minimum = 1, maximum = 10)]
    pub harmonics: Option<usize>,
}

/// A forced harmonic motion x = amplitude sin(2 pi f t).
#[derive(Debug, Clone, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct ForcedMotionDto {
    /// `heave` or `pitch`.
    pub motion: String,
    /// Amplitude (m for heave, in [1e-6 B, B]; rad for pitch, in [1e-6, 0.5]).
    pub amplitude: f64,
    /// v_r = U / (f B).
    pub reduced_velocity: f64,
    /// U (m/s); default the model's training wind speed.
    pub wind_speed: Option<f64>,
    /// Samples per cycle, 8 to 10,000 (default 64).
    pub points_per_cycle: Option<usize>,
    /// Cycles, 1 to 100 (default 2).
    pub cycles: Option<usize>,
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
    /// The seven metrics of its C_L against the record's (absent for a forced motion).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub metrics_cl: Option<MetricsDto>,
    /// Of its C_M.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub metrics_cm: Option<MetricsDto>,
    /// RMS error of C_L over the record's RMS.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub nrmse_cl: Option<f64>,
    /// Of C_M.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub nrmse_cm: Option<f64>,
    /// Its C_L on the record's samples.
    pub cl: Vec<f64>,
    /// Its C_M.
    pub cm: Vec<f64>,
}

impl From<Candidate> for CandidateDto {
    fn from(c: Candidate) -> Self {
        Self {
            harmonics: c.content.into(),
            metrics_cl: c.scores.as_ref().map(|s| s.metrics_cl.into()),
            metrics_cm: c.scores.as_ref().map(|s| s.metrics_cm.into()),
            nrmse_cl: c.scores.as_ref().map(|s| s.nrmse_cl),
            nrmse_cm: c.scores.as_ref().map(|s| s.nrmse_cm),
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
    /// First-harmonic amplitude of the motion (m or rad; pitch's for a coupled record).
    pub amplitude: f64,
    /// The record's harmonic amplitudes (absent for a forced motion).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub record: Option<ContentDto>,
    /// The model.
    pub model: CandidateDto,
    /// Scanlan's linear model with the model's derivatives at this v_r and amplitude.
    pub linear: CandidateDto,
    /// The record's C_L and C_M (for plots; absent for a forced motion).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub record_cl: Option<Vec<f64>>,
    /// See `record_cl`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub record_cm: Option<Vec<f64>>,
    /// Sampling interval (s).
    pub dt: f64,
}

impl HarmonicsResponse {
    /// The answer for a comparison (of a record's forces `cl`, `cm`, when there is one)
    /// sampled at `dt`.
    pub fn new(c: HarmonicComparison, cl: Option<Vec<f64>>, cm: Option<Vec<f64>>, dt: f64) -> Self {
        Self {
            frequency: c.frequency,
            reduced_velocity: c.reduced_velocity,
            amplitude: c.amplitude,
            record: c.record.map(Into::into),
            model: c.model.into(),
            linear: c.linear.into(),
            record_cl: cl,
            record_cm: cm,
            dt,
        }
    }
}
