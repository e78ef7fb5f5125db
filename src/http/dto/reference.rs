//! Requests of the reference record generators (`/reference/flat-plate/records`,
//! `/reference/nonlinear-plate/records`) and the train body they answer.

use super::records::{RecordDto, SectionDto};
use crate::aero::flat_plate::FlatPlateRecords;
use crate::aero::nonlinear_plate::NonlinearPlateRecords;
use crate::http::error::Problem;
use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

/// A train body without options, as the record generator answers it.
#[derive(Debug, Clone, Serialize, ToSchema)]
pub struct GeneratedRecords {
    /// The section.
    pub section: SectionDto,
    /// The records.
    pub records: Vec<RecordDto>,
}

/// `POST /reference/flat-plate/records`: every field optional (defaults: the bundled
/// model's training set).
#[derive(Debug, Clone, Deserialize, Default, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct FlatPlateRecordsRequest {
    /// B (m).
    pub width: Option<f64>,
    /// rho (kg/m^3).
    pub air_density: Option<f64>,
    /// U (m/s) of every record.
    pub wind_speed: Option<f64>,
    /// Reduced velocities v_r = U / (f B).
    pub reduced_velocities: Option<Vec<f64>>,
    /// Heave amplitudes (m).
    pub heave_amplitudes: Option<Vec<f64>>,
    /// Pitch amplitudes (rad).
    pub pitch_amplitudes: Option<Vec<f64>>,
    /// Samples per cycle.
    pub points_per_cycle: Option<usize>,
    /// Cycles per record.
    pub cycles: Option<usize>,
}

impl From<FlatPlateRecordsRequest> for FlatPlateRecords {
    fn from(r: FlatPlateRecordsRequest) -> Self {
        let d = FlatPlateRecords::default();
        FlatPlateRecords {
            width: r.width.unwrap_or(d.width),
            air_density: r.air_density.unwrap_or(d.air_density),
            wind_speed: r.wind_speed.unwrap_or(d.wind_speed),
            reduced_velocities: r.reduced_velocities.unwrap_or(d.reduced_velocities),
            heave_amplitudes: r.heave_amplitudes.unwrap_or(d.heave_amplitudes),
            pitch_amplitudes: r.pitch_amplitudes.unwrap_or(d.pitch_amplitudes),
            points_per_cycle: r.points_per_cycle.unwrap_or(d.points_per_cycle),
            cycles: r.cycles.unwrap_or(d.cycles),
        }
    }
}

/// `POST /reference/nonlinear-plate/records`: the flat plate's options (every field
/// optional) and the saturation. Defaults: ten reduced velocities 2..15.5, pitch
/// amplitudes 0.5-12 degrees, heave amplitudes by the paper's rule
/// h = tan(a) U / (2 pi f), 40 points per cycle, 2 cycles, a_s = 6 degrees.
#[derive(Debug, Clone, Deserialize, Default, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct NonlinearPlateRecordsRequest {
    /// B (m).
    pub width: Option<f64>,
    /// rho (kg/m^3).
    pub air_density: Option<f64>,
    /// U (m/s) of every record.
    pub wind_speed: Option<f64>,
    /// Reduced velocities v_r = U / (f B).
    pub reduced_velocities: Option<Vec<f64>>,
    /// Heave amplitudes (m); default by the paper's rule from the pitch amplitudes.
    pub heave_amplitudes: Option<Vec<f64>>,
    /// Pitch amplitudes (rad).
    pub pitch_amplitudes: Option<Vec<f64>>,
    /// Samples per cycle.
    pub points_per_cycle: Option<usize>,
    /// Cycles per record.
    pub cycles: Option<usize>,
    /// Saturation angle a_s (rad) of the circulatory input, in (0, pi/2].
    pub saturation_angle: Option<f64>,
    /// `true`: no saturation (the linear Jones-Wagner plate); not with `saturation_angle`.
    pub linear: Option<bool>,
    /// Phases (rad) by which heave leads pitch in the coupled records (default 0, pi/2,
    /// pi, 3 pi/2; empty: no coupled records).
    pub coupled_phases: Option<Vec<f64>>,
    /// Heave amplitudes of the coupled records as fractions of the paper's rule for their
    /// pitch amplitude (default 0.5).
    pub coupled_heave_ratios: Option<Vec<f64>>,
}

impl NonlinearPlateRecordsRequest {
    /// The generator's options.
    pub fn spec(self) -> Result<NonlinearPlateRecords, Problem> {
        let d = NonlinearPlateRecords::default();
        let saturation = match (self.linear, self.saturation_angle) {
            (Some(true), Some(_)) => {
                return Err(Problem::invalid(
                    "/linear",
                    "give linear: true or a saturation_angle, not both",
                ));
            }
            (Some(true), None) => None,
            (_, Some(a)) => Some(a),
            (_, None) => d.saturation,
        };
        let plate = FlatPlateRecordsRequest {
            width: self.width,
            air_density: self.air_density,
            wind_speed: self.wind_speed,
            reduced_velocities: self.reduced_velocities.or(Some(d.plate.reduced_velocities)),
            heave_amplitudes: self.heave_amplitudes.or(Some(Vec::new())),
            pitch_amplitudes: self.pitch_amplitudes.or(Some(d.plate.pitch_amplitudes)),
            points_per_cycle: self.points_per_cycle.or(Some(d.plate.points_per_cycle)),
            cycles: self.cycles.or(Some(d.plate.cycles)),
        };
        Ok(NonlinearPlateRecords {
            plate: plate.into(),
            saturation,
            coupled_phases: self.coupled_phases.unwrap_or(d.coupled_phases),
            coupled_heave_ratios: self.coupled_heave_ratios.unwrap_or(d.coupled_heave_ratios),
        })
    }
}
