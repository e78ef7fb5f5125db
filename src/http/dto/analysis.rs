//! Predictions, derivative tables and comparisons on the wire.

use super::bounds;
use crate::aero::derivatives::{Bands, DerivativeTable, Extraction, FitQuality};
use crate::aero::metrics::Metrics;
use crate::aero::model::{Components, ForceBands, Prediction, PredictionInput};
use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

/// `POST /models/{id}/predict`: motion histories (absent = zero).
#[derive(Debug, Clone, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct PredictionRequest {
    /// Wind speed U (m/s).
    #[schema(schema_with = bounds::wind_speed)]
    pub wind_speed: f64,
    /// Sampling interval (s).
    #[schema(schema_with = bounds::dt)]
    pub dt: f64,
    /// h(t) (m), positive downward.
    #[serde(default)]
    #[schema(schema_with = bounds::optional_history)]
    pub heave: Option<Vec<f64>>,
    /// a(t) (rad), nose-up; same length as heave.
    #[serde(default)]
    #[schema(schema_with = bounds::optional_history)]
    pub pitch: Option<Vec<f64>>,
}

impl From<PredictionRequest> for PredictionInput {
    fn from(r: PredictionRequest) -> Self {
        PredictionInput {
            wind_speed: r.wind_speed,
            dt: r.dt,
            heave: r.heave,
            pitch: r.pitch,
        }
    }
}

/// The four components.
#[derive(Debug, Clone, Serialize, ToSchema)]
pub struct ComponentHistories {
    /// C_L from heave.
    pub cl_h: Vec<f64>,
    /// C_M from heave.
    pub cm_h: Vec<f64>,
    /// C_L from pitch.
    pub cl_a: Vec<f64>,
    /// C_M from pitch.
    pub cm_a: Vec<f64>,
}

/// Forces predicted for a motion history.
#[derive(Debug, Clone, Serialize, ToSchema)]
#[schema(as = Prediction)]
pub struct PredictionDto {
    /// C_L = C_Lh + C_La.
    pub cl: Vec<f64>,
    /// C_M = C_Mh + C_Ma.
    pub cm: Vec<f64>,
    /// L (N/m), positive downward.
    pub lift: Vec<f64>,
    /// M (N m/m), nose-up.
    pub moment: Vec<f64>,
    /// The components.
    pub components: ComponentHistories,
    /// The forces' 90 % half-widths, the same at every sample: `cl` +- `band_half_widths.cl`
    /// holds the section's C_L at 90 % of the samples of a history like the records. From
    /// the errors of networks trained without a record group on that group's records
    /// (their noise included), per moving motion, widened towards the ends of its trained
    /// reduced velocities at the history's dominant one, the two motions combined
    /// root-sum-square. They say nothing beyond the trained motion states (the warnings
    /// say when a history leaves them). Null for a model without force bands (trained
    /// with fixed `neurons` and `regularization`, or stored before 2026-12-25).
    pub band_half_widths: Option<ForceBandsDto>,
    /// Where the motion leaves the training domain.
    pub warnings: Vec<String>,
}

/// A prediction's 90 % half-widths.
#[derive(Debug, Clone, Copy, Serialize, ToSchema)]
#[schema(as = ForceBands)]
pub struct ForceBandsDto {
    /// Of C_L.
    pub cl: f64,
    /// Of C_M.
    pub cm: f64,
    /// Of L (N/m).
    pub lift: f64,
    /// Of M (N m/m).
    pub moment: f64,
}

impl From<ForceBands> for ForceBandsDto {
    fn from(b: ForceBands) -> Self {
        Self {
            cl: b.cl,
            cm: b.cm,
            lift: b.lift,
            moment: b.moment,
        }
    }
}

impl From<Prediction> for PredictionDto {
    fn from(p: Prediction) -> Self {
        let Components {
            cl_h,
            cm_h,
            cl_a,
            cm_a,
        } = p.components;
        Self {
            cl: p.cl,
            cm: p.cm,
            lift: p.lift,
            moment: p.moment,
            components: ComponentHistories {
                cl_h,
                cm_h,
                cl_a,
                cm_a,
            },
            band_half_widths: p.bands.map(ForceBandsDto::from),
            warnings: p.warnings,
        }
    }
}

/// `POST /models/{id}/derivatives`.
#[derive(Debug, Clone, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct DerivativesRequest {
    /// Reduced velocities v_r = U / (f B).
    #[schema(schema_with = bounds::reduced_velocities)]
    pub reduced_velocities: Vec<f64>,
    /// Heave amplitude (m), in [1e-6 B, B]; default: the model's reference amplitude (the
    /// trained one nearest the middle of the range among those recorded at the most
    /// reduced velocities).
    pub heave_amplitude: Option<f64>,
    /// Pitch amplitude (rad), in [1e-6, 0.5]; default: the model's reference amplitude.
    pub pitch_amplitude: Option<f64>,
    /// A reference to answer beside the model's table (and draw in the SVG plot).
    pub reference: Option<Reference>,
    /// Amplitude-dependent derivatives: a table per pair, in `by_amplitude` (1 to 20;
    /// not with `heave_amplitude` or `pitch_amplitude`). A non-linear section's
    /// derivatives change with the amplitude; a linear one's do not.
    pub amplitudes: Option<Vec<AmplitudeDto>>,
}

/// One amplitude pair; a missing one is the model's reference amplitude of that motion.
#[derive(Debug, Clone, Copy, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
#[schema(as = Amplitudes)]
pub struct AmplitudeDto {
    /// Heave amplitude (m), in [1e-6 B, B].
    pub heave: Option<f64>,
    /// Pitch amplitude (rad), in [1e-6, 0.5].
    pub pitch: Option<f64>,
}

/// The derivatives at one amplitude pair.
#[derive(Debug, Clone, Serialize, ToSchema)]
pub struct AmplitudeTable {
    /// Heave amplitude used (m).
    pub heave_amplitude: f64,
    /// Pitch amplitude used (rad).
    pub pitch_amplitude: f64,
    /// The table, flattened.
    #[serde(flatten)]
    pub table: DerivativeTableDto,
    /// Fit quality.
    pub fit_r2: FitR2,
    /// 90 % bands at this amplitude, when the model has them.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub bands: Option<DerivativeBands>,
}

impl From<Extraction> for AmplitudeTable {
    fn from(e: Extraction) -> Self {
        Self {
            heave_amplitude: e.heave_amplitude,
            pitch_amplitude: e.pitch_amplitude,
            bands: e.bands.as_ref().map(Into::into),
            table: e.table.into(),
            fit_r2: e.fit_r2.into(),
        }
    }
}

/// Reference derivatives.
#[derive(Debug, Clone, Copy, Deserialize, ToSchema)]
#[serde(rename_all = "kebab-case")]
pub enum Reference {
    /// The flat plate (Theodorsen).
    FlatPlate,
}

/// `POST /reference/flat-plate/derivatives`.
#[derive(Debug, Clone, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct FlatPlateDerivativesRequest {
    /// Reduced velocities v_r = U / (f B).
    #[schema(schema_with = bounds::reduced_velocities)]
    pub reduced_velocities: Vec<f64>,
}

/// Scanlan's derivatives H1*..A4* against reduced velocity (K = 2 pi / v_r), as answered
/// (requests take [`super::DerivativeTableInput`], any of the eighteen).
#[derive(Debug, Clone, PartialEq, Serialize, ToSchema)]
#[schema(as = DerivativeTable)]
#[allow(non_snake_case)]
pub struct DerivativeTableDto {
    /// v_r = U / (f B).
    pub reduced_velocity: Vec<f64>,
    /// H1*.
    pub H1: Vec<f64>,
    /// H2*.
    pub H2: Vec<f64>,
    /// H3*.
    pub H3: Vec<f64>,
    /// H4*.
    pub H4: Vec<f64>,
    /// A1*.
    pub A1: Vec<f64>,
    /// A2*.
    pub A2: Vec<f64>,
    /// A3*.
    pub A3: Vec<f64>,
    /// A4*.
    pub A4: Vec<f64>,
}

impl From<DerivativeTable> for DerivativeTableDto {
    fn from(t: DerivativeTable) -> Self {
        DerivativeTableDto {
            reduced_velocity: t.reduced_velocity,
            H1: t.H1,
            H2: t.H2,
            H3: t.H3,
            H4: t.H4,
            A1: t.A1,
            A2: t.A2,
            A3: t.A3,
            A4: t.A4,
        }
    }
}

/// R^2 of each least-squares fit, per reduced velocity.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct FitR2 {
    /// C_Lh fit (H1, H4).
    pub lift_heave: Vec<f64>,
    /// C_Mh fit (A1, A4).
    pub moment_heave: Vec<f64>,
    /// C_La fit (H2, H3).
    pub lift_pitch: Vec<f64>,
    /// C_Ma fit (A2, A3).
    pub moment_pitch: Vec<f64>,
}

impl From<FitQuality> for FitR2 {
    fn from(q: FitQuality) -> Self {
        Self {
            lift_heave: q.lift_heave,
            moment_heave: q.moment_heave,
            lift_pitch: q.lift_pitch,
            moment_pitch: q.moment_pitch,
        }
    }
}

/// One derivative's band: lower and upper limits, row by row with the table.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct Band {
    /// Lower limits.
    pub lower: Vec<f64>,
    /// Upper limits.
    pub upper: Vec<f64>,
}

/// The 90 % bands of the eight derivatives, calibrated on held-out record groups.
#[derive(Debug, Clone, Serialize, ToSchema)]
#[allow(non_snake_case, missing_docs)]
pub struct DerivativeBands {
    pub H1: Band,
    pub H2: Band,
    pub H3: Band,
    pub H4: Band,
    pub A1: Band,
    pub A2: Band,
    pub A3: Band,
    pub A4: Band,
}

impl From<&Bands> for DerivativeBands {
    fn from(b: &Bands) -> Self {
        let band = |lower: &Vec<f64>, upper: &Vec<f64>| Band {
            lower: lower.clone(),
            upper: upper.clone(),
        };
        let (l, u) = (&b.lower, &b.upper);
        Self {
            H1: band(&l.H1, &u.H1),
            H2: band(&l.H2, &u.H2),
            H3: band(&l.H3, &u.H3),
            H4: band(&l.H4, &u.H4),
            A1: band(&l.A1, &u.A1),
            A2: band(&l.A2, &u.A2),
            A3: band(&l.A3, &u.A3),
            A4: band(&l.A4, &u.A4),
        }
    }
}

/// A derivative table with its fit quality and warnings (JSON; CSV on `Accept: text/csv`).
#[derive(Debug, Clone, Serialize, ToSchema)]
pub struct DerivativesResponse {
    /// The table, flattened into the response.
    #[serde(flatten)]
    pub table: DerivativeTableDto,
    /// Fit quality (extracted tables only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fit_r2: Option<FitR2>,
    /// 90 % bands (models trained with a selection; absent for fixed hyper-parameters,
    /// older model files and reference tables).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub bands: Option<DerivativeBands>,
    /// The reference table asked for (`"reference": "flat-plate"`), on the same reduced
    /// velocities.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reference: Option<DerivativeTableDto>,
    /// A table per requested amplitude pair (`amplitudes`), in order; the top-level
    /// table is then the first pair's.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub by_amplitude: Option<Vec<AmplitudeTable>>,
    /// Warnings.
    pub warnings: Vec<String>,
}

/// `POST /compare`.
#[derive(Debug, Clone, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct CompareRequest {
    /// Reference series (16 to 10,000 samples).
    #[schema(schema_with = bounds::history)]
    pub reference: Vec<f64>,
    /// Candidate series, same length.
    #[schema(schema_with = bounds::history)]
    pub candidate: Vec<f64>,
    /// Sampling interval (s).
    #[schema(schema_with = bounds::dt)]
    pub dt: f64,
    /// T_phase (s) of the phase metric; default: the reference's dominant period.
    pub phase_time_scale: Option<f64>,
}

/// Kavrakov-Kareem-Morgenthal comparison metrics, each in [0, 1] (1: identical).
#[derive(Debug, Clone, Serialize, ToSchema)]
#[schema(as = Metrics)]
pub struct MetricsDto {
    /// exp(-|rms1 - rms2| / rms1).
    pub rms: f64,
    /// exp(-|max|x1| - max|x2|| / max|x1|).
    pub peak: f64,
    /// exp(-|tau*| / T_phase).
    pub phase: f64,
    /// Pearson correlation.
    pub correlation: f64,
    /// max(1 - SSE / SST, 0).
    pub r2: f64,
    /// Morlet wavelet metric.
    pub wavelet: f64,
    /// Magnitude after DTW alignment.
    pub magnitude: f64,
}

impl From<Metrics> for MetricsDto {
    fn from(m: Metrics) -> Self {
        Self {
            rms: m.rms,
            peak: m.peak,
            phase: m.phase,
            correlation: m.correlation,
            r2: m.r2,
            wavelet: m.wavelet,
            magnitude: m.magnitude,
        }
    }
}
