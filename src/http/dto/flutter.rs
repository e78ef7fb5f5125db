//! Flutter requests (three forms, each its own type) and the answer.

use super::modal::{DerivativeTableInput, Diagram, DiagramRequest, ModalDto, StaticSlopesDto};
use super::records::SectionDto;
use crate::dynamics::frequency::{FlutterResult, Iteration};
use crate::dynamics::interval::Intervals;
use crate::dynamics::multimode::{Divergence, divergence_warning};
use crate::dynamics::structure::Structure;
use crate::http::error::Problem;
use crate::http::extract::parse_value;
use serde::{Deserialize, Serialize};
use serde_json::Value;
use utoipa::ToSchema;

/// Sectional properties of the 2-DOF structure, per unit span.
#[derive(Debug, Clone, Copy, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
#[schema(as = Structure)]
pub struct StructureDto {
    /// Mass m (kg/m).
    #[schema(exclusive_minimum = 0)]
    pub mass: f64,
    /// Mass moment of inertia I (kg m^2/m).
    #[schema(exclusive_minimum = 0)]
    pub inertia: f64,
    /// Heave natural frequency f_h (Hz).
    #[schema(exclusive_minimum = 0)]
    pub heave_frequency: f64,
    /// Pitch natural frequency f_a (Hz).
    #[schema(exclusive_minimum = 0)]
    pub pitch_frequency: f64,
    /// Damping ratio of both modes (viscous), in [0, 1).
    #[schema(minimum = 0, exclusive_maximum = 1)]
    pub damping_ratio: f64,
    /// Heave damping ratio, overriding `damping_ratio`.
    #[serde(default)]
    #[schema(minimum = 0, exclusive_maximum = 1)]
    pub heave_damping_ratio: Option<f64>,
    /// Pitch damping ratio, overriding `damping_ratio`.
    #[serde(default)]
    #[schema(minimum = 0, exclusive_maximum = 1)]
    pub pitch_damping_ratio: Option<f64>,
}

impl From<StructureDto> for Structure {
    fn from(s: StructureDto) -> Self {
        Structure {
            mass: s.mass,
            inertia: s.inertia,
            heave_frequency: s.heave_frequency,
            pitch_frequency: s.pitch_frequency,
            damping_ratio: s.damping_ratio,
            heave_damping_ratio: s.heave_damping_ratio,
            pitch_damping_ratio: s.pitch_damping_ratio,
        }
    }
}

/// Flutter method.
#[derive(Debug, Clone, Copy, Deserialize, Serialize, Default, PartialEq, Eq, ToSchema)]
#[serde(rename_all = "kebab-case")]
pub enum Method {
    /// The paper's time-domain simulation with the model's forces.
    #[default]
    TimeDomain,
    /// Frequency domain from the derivatives the model extracts.
    FrequencyDomain,
}

/// `POST /models/{id}/flutter`: the model is the one in the path.
#[derive(Debug, Clone, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct ModelFlutterRequest {
    /// The 2-DOF section structure (or give `modal`).
    pub structure: Option<StructureDto>,
    /// The bridge in modal space (or give `structure`): frequency domain only.
    pub modal: Option<ModalDto>,
    /// Method: for `structure`, default time-domain, or frequency-domain when a motion's
    /// records have one amplitude and no `initial_pitch` is given (the method to trust
    /// there; a warning says so); frequency-domain for `modal` (the only one there).
    pub method: Option<Method>,
    /// Wind-speed bracket [lo, hi] (m/s); default from the structure and the model.
    pub wind_speed_range: Option<[f64; 2]>,
    /// Tolerance on U_cr (m/s): of the time-domain search, or of the multimode
    /// refinement (default 0.005).
    pub tolerance: Option<f64>,
    /// A V-f / V-g diagram at these wind speeds (frequency domain).
    pub diagram: Option<DiagramRequest>,
    /// Time domain: the initial pitch displacement (rad) of every run, at most the largest
    /// trained pitch amplitude; default the reference pitch amplitude (listed in the
    /// model's `domain`). Each run starts in the shape of the frequency-domain flutter mode
    /// of the model's derivatives (heave in its ratio and phase to the pitch), or from
    /// pitch alone when the frequency domain finds no flutter. By default a superposed
    /// model's runs read each motion where the frequency domain reads its derivatives, its
    /// reference amplitude, their forces scaled linearly, so both methods answer at the
    /// same amplitudes; given, each motion is read at its own amplitude (the pitch lowered
    /// if the mode's heave would exceed 90 % of the largest trained heave; a motion outside
    /// its trained amplitudes at the nearest). For an amplitude-dependent (non-linear)
    /// section the onset found depends on it: a small one gives the linear onset (see also
    /// `/models/{id}/limit-cycles`).
    pub initial_pitch: Option<f64>,
    /// The section's static coefficients' slopes from a static test: static divergence
    /// is read from them instead of the stiffness derivatives at the largest reduced
    /// velocity (see StaticSlopes). With `modal.sections`, give each section's own.
    pub static_slopes: Option<StaticSlopesDto>,
}

/// `POST /flutter` on a stored model.
#[derive(Debug, Clone, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct StoredModelFlutterRequest {
    /// The stored model's id.
    #[schema(pattern = "^[A-Za-z0-9][A-Za-z0-9._-]{0,63}$")]
    pub model: String,
    /// The 2-DOF section structure (or give `modal`).
    pub structure: Option<StructureDto>,
    /// The bridge in modal space (or give `structure`).
    pub modal: Option<ModalDto>,
    /// Method: default as on the model route.
    pub method: Option<Method>,
    /// Wind-speed bracket [lo, hi] (m/s).
    pub wind_speed_range: Option<[f64; 2]>,
    /// Tolerance on U_cr (m/s).
    pub tolerance: Option<f64>,
    /// A V-f / V-g diagram at these wind speeds.
    pub diagram: Option<DiagramRequest>,
    /// Time domain: the initial pitch displacement (rad); see the model route.
    pub initial_pitch: Option<f64>,
    /// The section's static coefficients' slopes from a static test: static divergence
    /// is read from them instead of the stiffness derivatives at the largest reduced
    /// velocity (see StaticSlopes). With `modal.sections`, give each section's own.
    pub static_slopes: Option<StaticSlopesDto>,
}

impl StoredModelFlutterRequest {
    /// The id and the request as if the model were in the path.
    pub fn split(self) -> (String, ModelFlutterRequest) {
        (
            self.model,
            ModelFlutterRequest {
                structure: self.structure,
                modal: self.modal,
                method: self.method,
                wind_speed_range: self.wind_speed_range,
                tolerance: self.tolerance,
                diagram: self.diagram,
                initial_pitch: self.initial_pitch,
                static_slopes: self.static_slopes,
            },
        )
    }
}

/// `POST /flutter` on a derivative table (always frequency domain).
#[derive(Debug, Clone, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct TableFlutterRequest {
    /// The section the table belongs to.
    pub section: SectionDto,
    /// The derivative table (at least 4 rows, increasing v_r; any of the 18).
    pub derivatives: DerivativeTableInput,
    /// The 2-DOF section structure (or give `modal`).
    pub structure: Option<StructureDto>,
    /// The bridge in modal space (or give `structure`).
    pub modal: Option<ModalDto>,
    /// Wind-speed bracket [lo, hi] (m/s).
    pub wind_speed_range: Option<[f64; 2]>,
    /// A V-f / V-g diagram at these wind speeds.
    pub diagram: Option<DiagramRequest>,
    /// The section's static coefficients' slopes from a static test: static divergence
    /// is read from them instead of the stiffness derivatives at the largest reduced
    /// velocity (see StaticSlopes). With `modal.sections`, give each section's own.
    pub static_slopes: Option<StaticSlopesDto>,
}

/// `POST /flutter`: a stored model (`model`) or a derivative table (`section` +
/// `derivatives`). The form is told by its fields; fields of the other form are refused.
#[derive(Debug, Clone, ToSchema)]
#[serde(untagged)]
pub enum FlutterRequest {
    /// On a stored model.
    Model(Box<StoredModelFlutterRequest>),
    /// On a derivative table.
    Table(Box<TableFlutterRequest>),
}

impl FlutterRequest {
    /// Tells the form by its fields and parses it; a field of the other form is refused
    /// by name (422), never ignored.
    pub fn parse(body: Value) -> Result<Self, Problem> {
        let Value::Object(map) = &body else {
            return Err(Problem::invalid("", "must be a JSON object"));
        };
        let has = |k: &str| map.contains_key(k);
        if has("derivatives") || has("section") {
            if has("model") {
                return Err(Problem::invalid(
                    "/model",
                    "give either model or section + derivatives, not both",
                ));
            }
            if let Some(k) = ["method", "tolerance"].into_iter().find(|k| has(k)) {
                return Err(Problem::invalid(
                    format!("/{k}"),
                    "does not apply to a derivative table: its flutter is always found in the frequency domain",
                ));
            }
            return parse_value(body).map(|t| FlutterRequest::Table(Box::new(t)));
        }
        if !has("model") {
            return Err(Problem::invalid(
                "/model",
                "give a model id, or a section and a derivative table",
            ));
        }
        parse_value(body).map(|m| FlutterRequest::Model(Box::new(m)))
    }
}

/// Refuses the fields of `POST /flutter`'s other forms on `POST /models/{id}/flutter`
/// by name, then parses the request.
pub fn parse_model_flutter(body: Value) -> Result<ModelFlutterRequest, Problem> {
    if let Value::Object(map) = &body
        && let Some(k) = ["model", "section", "derivatives"]
            .into_iter()
            .find(|k| map.contains_key(*k))
    {
        return Err(Problem::invalid(
            format!("/{k}"),
            "not allowed here: the model is the one in the path",
        ));
    }
    parse_value(body)
}

/// One evaluated wind speed of a flutter search.
#[derive(Debug, Clone, Serialize, ToSchema)]
#[schema(as = Iteration)]
pub struct IterationDto {
    /// U (m/s).
    pub wind_speed: f64,
    /// Growth rate sigma (1/s) of the least stable mode.
    pub growth_rate: f64,
    /// Its frequency (Hz), when measured.
    pub frequency: Option<f64>,
    /// sigma < 0.
    pub stable: bool,
}

impl From<Iteration> for IterationDto {
    fn from(i: Iteration) -> Self {
        Self {
            wind_speed: i.wind_speed,
            growth_rate: i.growth_rate,
            frequency: i.frequency,
            stable: i.stable,
        }
    }
}

/// A flutter answer.
#[derive(Debug, Clone, Serialize, ToSchema)]
pub struct FlutterResponse {
    /// U_cr (m/s); null when there is no flutter in the range.
    pub critical_wind_speed: Option<f64>,
    /// Flutter frequency (Hz).
    pub flutter_frequency: Option<f64>,
    /// v_r = U_cr / (f_cr B).
    pub reduced_velocity: Option<f64>,
    /// The evaluated points.
    pub iterations: Vec<IterationDto>,
    /// Explanations (no flutter in range, extrapolation, ...).
    pub warnings: Vec<String>,
    /// Method used.
    pub method: Method,
    /// `[low, high]` of U_cr (m/s) from the derivatives' 90 % bands (a model's, or a
    /// table's given `bands`; a section or a bridge: absent when no derivatives have
    /// bands or an interval would be open: see `warnings`). Each banded derivative moved
    /// to each limit, the flutter point recomputed, the moves' root sum of squares per
    /// side; on a bridge a model's (or a table's) derivative moves on every section that
    /// reads it. A model's offsets are widened 1.5x when the flutter point lies past 0.9
    /// of its trained reduced velocities (0 the middle, 1 an end), where its bands
    /// under-cover (see `warnings`); a table's given bands are read as given. A
    /// time-domain interval also spans the frequency-domain point of the same model's
    /// derivatives.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub critical_wind_speed_interval: Option<[f64; 2]>,
    /// `[low, high]` of the flutter frequency (Hz), as `critical_wind_speed_interval`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub flutter_frequency_interval: Option<[f64; 2]>,
    /// U_div (m/s): the static divergence speed, where the wind's stiffness cancels the
    /// structure's (no oscillation: the flutter search does not see it); null when the
    /// derivatives make none. From the slopes a static rotation changes (K^2 A3, K^2 H3,
    /// K^2 P3; a static translation changes no force) read at the table's largest reduced
    /// velocity as quasi-static: the static limit can lie lower (on Theodorsen's plate a
    /// reading at v_r 17 is 15 % above it, at v_r 60 5 %), or from the request's
    /// `static_slopes` where given (the static limit itself). A warning says when it may
    /// come before flutter.
    pub divergence_wind_speed: Option<f64>,
    /// U_div's interval `[low, high]` (m/s) from the derivatives' 90 % bands, by
    /// `critical_wind_speed_interval`'s rule (any answer with bands; read at the top of
    /// a model's trained range, so a model's is always widened 1.5x). It bounds the
    /// model's quasi-static reading; the static limit can lie below it (see
    /// `divergence_wind_speed`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub divergence_wind_speed_interval: Option<[f64; 2]>,
    /// The mode that goes unstable (multimode answers; index in the request's modes).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub critical_mode: Option<usize>,
    /// The V-f / V-g diagram, when asked for.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub diagram: Option<Diagram>,
    /// Wall time (s).
    pub seconds: f64,
}

impl FlutterResponse {
    /// The answer for a domain result.
    pub fn new(r: FlutterResult, method: Method, seconds: f64) -> Self {
        Self {
            critical_wind_speed: r.critical_wind_speed,
            flutter_frequency: r.flutter_frequency,
            reduced_velocity: r.reduced_velocity,
            iterations: r.iterations.into_iter().map(IterationDto::from).collect(),
            warnings: r.warnings,
            method,
            critical_wind_speed_interval: None,
            flutter_frequency_interval: None,
            divergence_wind_speed: None,
            divergence_wind_speed_interval: None,
            critical_mode: None,
            diagram: None,
            seconds,
        }
    }

    /// Sets both intervals (none: absent).
    pub fn set_intervals(&mut self, iv: Option<Intervals>) {
        self.critical_wind_speed_interval = iv.map(|i| i.critical_wind_speed);
        self.flutter_frequency_interval = iv.map(|i| i.flutter_frequency);
    }

    /// Sets the divergence speed and its interval (none: absent), with a warning when it
    /// may come before flutter ([`divergence_warning`]).
    pub fn set_divergence(&mut self, d: Option<Divergence>, interval: Option<[f64; 2]>) {
        self.divergence_wind_speed = d.map(|d| d.wind_speed);
        self.divergence_wind_speed_interval = interval;
        let warning = d.and_then(|d| divergence_warning(&d, self.critical_wind_speed));
        self.warnings.extend(warning);
    }
}
