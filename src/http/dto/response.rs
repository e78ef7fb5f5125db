//! Response histories and bifurcation diagrams: requests and answers.

use super::flutter::StructureDto;
use crate::dynamics::cycle_bands::{CycleIntervals, cycle_intervals};
use crate::dynamics::describing::AmplitudeFlutter;
use crate::dynamics::diagram::CycleRow;
use crate::dynamics::response::{LimitCycle, Response};
use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

/// Initial displacements, at rest.
#[derive(Debug, Clone, Copy, Deserialize, Serialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct InitialDto {
    /// h (m).
    pub heave: f64,
    /// a (rad).
    pub pitch: f64,
}

/// `POST /models/{id}/response`.
#[derive(Debug, Clone, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct ResponseRequest {
    /// The 2-DOF structure.
    pub structure: StructureDto,
    /// U (m/s).
    #[schema(exclusive_minimum = 0)]
    pub wind_speed: f64,
    /// Simulated time (s).
    #[schema(exclusive_minimum = 0)]
    pub duration: f64,
    /// Initial displacements (inside the trained amplitudes).
    pub initial: InitialDto,
    /// Time step (s); default T_a / 100.
    pub dt: Option<f64>,
    /// Keep every n-th step (default 1).
    #[schema(minimum = 1)]
    pub every: Option<usize>,
}

/// A limit cycle.
#[derive(Debug, Clone, Serialize, ToSchema)]
#[schema(as = LimitCycle)]
pub struct LimitCycleDto {
    /// Heave amplitude (m).
    pub heave_amplitude: f64,
    /// `[low, high]` (m) around `heave_amplitude`, at the pitch interval's ratios. Null
    /// where that is.
    pub heave_amplitude_interval: Option<[f64; 2]>,
    /// Pitch amplitude (rad).
    pub pitch_amplitude: f64,
    /// `[low, high]` (rad) around `pitch_amplitude` from the derivatives' 90 % bands, as
    /// a bifurcation diagram's rows have it (`pitch_amplitude` times the describing
    /// function's interval over its estimate at this speed). Null without bands, or
    /// where the bands allow amplitudes beyond the trained ones.
    pub pitch_amplitude_interval: Option<[f64; 2]>,
    /// Frequency (Hz).
    pub frequency: Option<f64>,
}

impl LimitCycleDto {
    /// A cycle and its intervals `[pitch, heave]`.
    fn new(c: LimitCycle, [pitch, heave]: CycleIntervals) -> Self {
        Self {
            heave_amplitude: c.heave_amplitude,
            heave_amplitude_interval: heave,
            pitch_amplitude: c.pitch_amplitude,
            pitch_amplitude_interval: pitch,
            frequency: c.frequency,
        }
    }
}

/// A response history.
#[derive(Debug, Clone, Serialize, ToSchema)]
pub struct ResponseDto {
    /// Time (s).
    pub time: Vec<f64>,
    /// h (m).
    pub heave: Vec<f64>,
    /// a (rad).
    pub pitch: Vec<f64>,
    /// Lift (N/m, down).
    pub lift: Vec<f64>,
    /// Moment (N m/m, nose-up).
    pub moment: Vec<f64>,
    /// Growth rate (1/s) of the energy envelope over the run's second half.
    pub growth_rate: f64,
    /// Frequency (Hz) of the mode that dominates the end of the run (a matrix-pencil fit
    /// of both motions over the second half), as the flutter search's simulations report.
    pub frequency: Option<f64>,
    /// The limit cycle the run settled on (the last two fifths' pitch peaks within 1 %),
    /// or null.
    pub limit_cycle: Option<LimitCycleDto>,
    /// The mean displacements the run settled on without oscillating (a static
    /// divergence, or a mean force): then there is no limit cycle. Absent otherwise.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub static_deflection: Option<StaticDeflection>,
    /// Explanations (left the trained amplitudes, still growing, ...).
    pub warnings: Vec<String>,
}

/// Displacements of a static equilibrium.
#[derive(Debug, Clone, Copy, Serialize, ToSchema)]
pub struct StaticDeflection {
    /// h (m).
    pub heave: f64,
    /// a (rad).
    pub pitch: f64,
}

impl ResponseDto {
    /// A response and its limit cycle's intervals `[pitch, heave]`
    /// ([`crate::dynamics::cycle_bands::response_bands`]).
    pub fn new(r: Response, intervals: CycleIntervals) -> Self {
        Self {
            time: r.time,
            heave: r.heave,
            pitch: r.pitch,
            lift: r.lift,
            moment: r.moment,
            growth_rate: r.growth_rate,
            frequency: r.frequency,
            limit_cycle: r.limit_cycle.map(|c| LimitCycleDto::new(c, intervals)),
            static_deflection: (r.static_deflection)
                .map(|[heave, pitch]| StaticDeflection { heave, pitch }),
            warnings: r.warnings,
        }
    }
}

/// `POST /models/{id}/limit-cycles`.
#[derive(Debug, Clone, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct LimitCyclesRequest {
    /// The 2-DOF structure.
    pub structure: StructureDto,
    /// Wind speeds (m/s), 1 to 50 (at most 4 million integration steps in all).
    #[schema(min_items = 1, max_items = 50)]
    pub wind_speeds: Vec<f64>,
    /// Initial displacements; default a quarter of the largest trained pitch amplitude.
    pub initial: Option<InitialDto>,
    /// Simulated time per speed (s); default 2,000.
    pub duration: Option<f64>,
}

/// One row of the bifurcation diagram.
#[derive(Debug, Clone, Serialize, ToSchema)]
#[schema(as = LimitCycleRow)]
pub struct CycleRowDto {
    /// U (m/s).
    pub wind_speed: f64,
    /// Steady pitch amplitude (rad): 0 below onset, null when it did not settle.
    pub pitch_amplitude: Option<f64>,
    /// `[low, high]` (rad) around `pitch_amplitude` from the derivatives' 90 % bands:
    /// `pitch_amplitude` times the describing function's interval over its estimate
    /// (the two move alike with the derivatives; the estimate's own bias against the
    /// time domain cancels in the ratio). Null where either is.
    pub pitch_amplitude_interval: Option<[f64; 2]>,
    /// Steady heave amplitude (m), as `pitch_amplitude`.
    pub heave_amplitude: Option<f64>,
    /// `[low, high]` (m) around `heave_amplitude` at the pitch interval's ratios (the
    /// flutter mode's heave goes with its pitch). Null at rest, and where the pitch
    /// interval is.
    pub heave_amplitude_interval: Option<[f64; 2]>,
    /// Frequency (Hz).
    pub frequency: Option<f64>,
    /// Settled (on a limit cycle or at rest).
    pub converged: bool,
    /// The describing-function estimate of the pitch amplitude (rad), a cross-check: 0
    /// below its onset, null where U_cr(a) does not cross this speed.
    pub describing_function_pitch_amplitude: Option<f64>,
    /// The pitch amplitudes `[low, high]` (rad) the derivatives' 90 % bands allow in that
    /// estimate (each end of the U_cr intervals of `describing_function` inverted; low 0:
    /// the section may be at rest). Null without bands, or when the bands allow
    /// amplitudes beyond the trained ones. Near the onset it is wide: the amplitude grows
    /// as the square root of the distance from it.
    pub describing_function_pitch_interval: Option<[f64; 2]>,
}

impl CycleRowDto {
    /// A row and its describing-function estimate (amplitude, interval).
    pub fn new(r: CycleRow, (describing, interval): (Option<f64>, Option<[f64; 2]>)) -> Self {
        let [pitch_interval, heave_interval] =
            cycle_intervals((r.pitch_amplitude, r.heave_amplitude), describing, interval);
        Self {
            wind_speed: r.wind_speed,
            pitch_amplitude: r.pitch_amplitude,
            pitch_amplitude_interval: pitch_interval,
            heave_amplitude: r.heave_amplitude,
            heave_amplitude_interval: heave_interval,
            frequency: r.frequency,
            converged: r.converged,
            describing_function_pitch_amplitude: describing,
            describing_function_pitch_interval: interval,
        }
    }
}

/// U_cr of the model's derivatives at one pitch amplitude.
#[derive(Debug, Clone, Serialize, ToSchema)]
#[schema(as = AmplitudeFlutter)]
pub struct AmplitudeFlutterDto {
    /// Pitch amplitude (rad).
    pub pitch_amplitude: f64,
    /// U_cr (m/s), null when no flutter in range.
    pub critical_wind_speed: Option<f64>,
    /// U_cr's interval `[low, high]` (m/s) from the derivatives' 90 % bands at this
    /// amplitude; null without bands, or when within them the section may not flutter
    /// in the range.
    pub critical_wind_speed_interval: Option<[f64; 2]>,
}

impl From<AmplitudeFlutter> for AmplitudeFlutterDto {
    fn from(a: AmplitudeFlutter) -> Self {
        Self {
            pitch_amplitude: a.pitch_amplitude,
            critical_wind_speed: a.critical_wind_speed,
            critical_wind_speed_interval: a.interval,
        }
    }
}

/// The bifurcation diagram.
#[derive(Debug, Clone, Serialize, ToSchema)]
pub struct LimitCyclesResponse {
    /// One row per requested speed, in order.
    pub limit_cycles: Vec<CycleRowDto>,
    /// The describing-function estimate: U_cr of the derivatives at pitch amplitudes
    /// over the trained range (the rows' `describing_function_pitch_amplitude` inverts it).
    pub describing_function: Vec<AmplitudeFlutterDto>,
    /// Speeds that did not settle, and why.
    pub warnings: Vec<String>,
}
