//! Whole bridges in modal space on the wire: modes with shapes, span sections with their
//! own tables or models, and V-f / V-g diagrams.

use super::analysis::{Band, FitR2};
use super::records::SectionDto;
use crate::aero::AeroError;
use crate::aero::derivatives::Limits;
use crate::dynamics::interval::CurveIntervals;
use crate::dynamics::modal::{ModalInput, ModeInput};
use crate::dynamics::multimode::{ModeCurve, StaticSlopes};
use crate::dynamics::scanlan::ScanlanTable;
use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

/// A table of any of Scanlan's eighteen derivatives against reduced velocity (K = 2 pi /
/// v_r); a missing derivative is zero.
#[derive(Debug, Clone, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
#[allow(non_snake_case, missing_docs)]
pub struct DerivativeTableInput {
    /// v_r = U / (f B), strictly increasing, at least 4 rows.
    pub reduced_velocity: Vec<f64>,
    pub H1: Option<Vec<f64>>,
    pub H2: Option<Vec<f64>>,
    pub H3: Option<Vec<f64>>,
    pub H4: Option<Vec<f64>>,
    pub H5: Option<Vec<f64>>,
    pub H6: Option<Vec<f64>>,
    pub A1: Option<Vec<f64>>,
    pub A2: Option<Vec<f64>>,
    pub A3: Option<Vec<f64>>,
    pub A4: Option<Vec<f64>>,
    pub A5: Option<Vec<f64>>,
    pub A6: Option<Vec<f64>>,
    pub P1: Option<Vec<f64>>,
    pub P2: Option<Vec<f64>>,
    pub P3: Option<Vec<f64>>,
    pub P4: Option<Vec<f64>>,
    pub P5: Option<Vec<f64>>,
    pub P6: Option<Vec<f64>>,
    /// Bands of the derivatives, as a model's `/derivatives` answers them for H1..A4
    /// (`{"H1": {"lower": [...], "upper": [...]}, ...}`; a missing one has no width): the
    /// flutter answer (a 2-DOF section, a diagram or a bridge) then has
    /// `critical_wind_speed_interval`, `flutter_frequency_interval` and
    /// `divergence_wind_speed_interval` from them. On a bridge each table's errors move
    /// on its own, a stored model's on every section that reads it, and the lateral
    /// derivatives' bands (H5, H6, A5, A6, P1..P6; a model has none) move too.
    pub bands: Option<TableBands>,
    /// Accepted so that a `/derivatives` answer can be sent as it is; not read.
    pub fit_r2: Option<FitR2>,
    /// Accepted so that a `/derivatives` answer can be sent as it is; not read.
    pub warnings: Option<Vec<String>>,
}

/// Given bands of a table's derivatives; a missing one has no width. H1..A4 act on
/// every answer with bands; the lateral ones (H5, H6, A5, A6, P1..P6) on a bridge's
/// (a 2-DOF section has no lateral motion: checked, not read), each only where the
/// table has that derivative.
#[derive(Debug, Clone, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
#[allow(non_snake_case, missing_docs)]
pub struct TableBands {
    pub H1: Option<Band>,
    pub H2: Option<Band>,
    pub H3: Option<Band>,
    pub H4: Option<Band>,
    pub A1: Option<Band>,
    pub A2: Option<Band>,
    pub A3: Option<Band>,
    pub A4: Option<Band>,
    pub H5: Option<Band>,
    pub H6: Option<Band>,
    pub A5: Option<Band>,
    pub A6: Option<Band>,
    pub P1: Option<Band>,
    pub P2: Option<Band>,
    pub P3: Option<Band>,
    pub P4: Option<Band>,
    pub P5: Option<Band>,
    pub P6: Option<Band>,
}

/// A table's given bands as the domain reads them.
#[derive(Debug, Clone, Default)]
pub struct GivenLimits {
    /// H1..H4, A1..A4.
    pub two_dof: [Option<Limits>; 8],
    /// The lateral ones given, each with its name.
    pub lateral: Vec<(&'static str, Limits)>,
}

impl From<TableBands> for GivenLimits {
    fn from(b: TableBands) -> Self {
        let limits = |b: Option<Band>| b.map(|b| (b.lower, b.upper));
        let lateral = [
            ("H5", b.H5),
            ("H6", b.H6),
            ("A5", b.A5),
            ("A6", b.A6),
            ("P1", b.P1),
            ("P2", b.P2),
            ("P3", b.P3),
            ("P4", b.P4),
            ("P5", b.P5),
            ("P6", b.P6),
        ];
        Self {
            two_dof: [b.H1, b.H2, b.H3, b.H4, b.A1, b.A2, b.A3, b.A4].map(limits),
            lateral: (lateral.into_iter())
                .filter_map(|(name, b)| Some((name, limits(b)?)))
                .collect(),
        }
    }
}

impl From<DerivativeTableInput> for ScanlanTable {
    fn from(t: DerivativeTableInput) -> Self {
        ScanlanTable {
            reduced_velocity: t.reduced_velocity,
            columns: [
                t.H1, t.H2, t.H3, t.H4, t.H5, t.H6, t.A1, t.A2, t.A3, t.A4, t.A5, t.A6, t.P1, t.P2,
                t.P3, t.P4, t.P5, t.P6,
            ],
        }
    }
}

/// One still-air mode.
#[derive(Debug, Clone, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct ModeDto {
    /// Natural frequency (Hz).
    #[schema(exclusive_minimum = 0)]
    pub frequency: f64,
    /// Viscous damping ratio, in [0, 1).
    #[schema(minimum = 0, exclusive_maximum = 1)]
    pub damping_ratio: f64,
    /// phi^T M phi of the shape as given (1 for mass-normalised shapes).
    #[schema(exclusive_minimum = 0)]
    pub generalized_mass: f64,
    /// Lateral shape p (m) at the nodes, positive downwind; absent: zero.
    pub lateral: Option<Vec<f64>>,
    /// Vertical shape h (m) at the nodes, positive downward; absent: zero.
    pub vertical: Option<Vec<f64>>,
    /// Torsional shape a (rad) at the nodes, nose-up; absent: zero.
    pub torsion: Option<Vec<f64>>,
}

/// A part of the girder with its own aerodynamics: a derivative table (with its section,
/// default the request's) or a stored model.
#[derive(Debug, Clone, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct SpanSectionDto {
    /// Start (m along the girder axis).
    pub from: f64,
    /// End (m), > from.
    pub to: f64,
    /// A stored model whose extracted derivatives act here.
    #[schema(pattern = "^[A-Za-z0-9][A-Za-z0-9._-]{0,63}$")]
    pub model: Option<String>,
    /// A derivative table acting here.
    pub derivatives: Option<DerivativeTableInput>,
    /// The cross-section of `derivatives` (default: the request's `section`, or the
    /// path's model's).
    pub section: Option<SectionDto>,
    /// This part's static coefficients' slopes, when measured (see the request's
    /// `static_slopes`).
    pub static_slopes: Option<StaticSlopesDto>,
}

/// The slopes (per rad, at the deck's mean angle) of a section's static coefficients from
/// a static test, in the API's conventions: C_D = D / (0.5 rho U^2 B), C_L = L / (0.5 rho
/// U^2 B) with lift positive downward, C_M = M / (0.5 rho U^2 B^2) nose-up (Theodorsen's
/// plate about mid-chord: lift -6.283, moment 1.571). Static divergence is then read at
/// the static limit itself, not from the stiffness derivatives at the table's (or
/// model's) largest reduced velocity, which on the plate find it 15 % late at v_r 17. A
/// given moment slope's U_div has no interval (the derivatives' bands say nothing of it:
/// ask again with the slope's own limits).
#[derive(Debug, Clone, Copy, Deserialize, ToSchema)]
#[schema(as = StaticSlopes)]
#[serde(deny_unknown_fields)]
pub struct StaticSlopesDto {
    /// dC_M/da (per rad).
    #[schema(minimum = -1000, maximum = 1000)]
    pub moment: f64,
    /// dC_L/da (per rad); absent: read from the table's H3 at its largest v_r (it acts
    /// only on bridge modes that move vertically where they twist).
    #[schema(minimum = -1000, maximum = 1000)]
    pub lift: Option<f64>,
    /// dC_D/da (per rad); absent: read from the table's P3 at its largest v_r.
    #[schema(minimum = -1000, maximum = 1000)]
    pub drag: Option<f64>,
}

impl StaticSlopesDto {
    /// The validated domain form (`path` names the slopes in errors, e.g.
    /// `static_slopes`).
    pub fn slopes(&self, path: &str) -> Result<StaticSlopes, AeroError> {
        StaticSlopes::new(self.moment, self.lift, self.drag, path)
    }
}

/// The structure in modal space: still-air modes with their shapes at the nodes.
#[derive(Debug, Clone, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct ModalDto {
    /// Node positions along the girder axis (m), strictly increasing, at least two.
    pub nodes: Vec<f64>,
    /// The modes (answers keep this order).
    pub modes: Vec<ModeDto>,
    /// Parts of the span with their own aerodynamics; absent: the request's table or
    /// the path's model acts on the whole girder. Parts not covered carry no wind load.
    pub sections: Option<Vec<SpanSectionDto>>,
}

impl ModalDto {
    /// The unchecked domain form of the structure (the sections are resolved apart).
    pub fn structure(&self) -> ModalInput {
        ModalInput {
            nodes: self.nodes.clone(),
            modes: self
                .modes
                .iter()
                .map(|m| ModeInput {
                    frequency: m.frequency,
                    damping_ratio: m.damping_ratio,
                    generalized_mass: m.generalized_mass,
                    lateral: m.lateral.clone(),
                    vertical: m.vertical.clone(),
                    torsion: m.torsion.clone(),
                })
                .collect(),
        }
    }
}

/// Which V-f / V-g diagram to compute.
#[derive(Debug, Clone, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct DiagramRequest {
    /// Wind speeds (m/s), strictly increasing, in [0, 1000], at most 2,000.
    pub wind_speeds: Vec<f64>,
}

/// One mode's curves; null where the mode is lost (overdamped, or diverging statically).
#[derive(Debug, Clone, Serialize, ToSchema)]
pub struct ModeCurveDto {
    /// Frequency (Hz) per wind speed.
    pub frequency: Vec<Option<f64>>,
    /// Damping ratio per wind speed.
    pub damping_ratio: Vec<Option<f64>>,
    /// `[low, high]` of the frequency per wind speed from the derivatives' 90 % bands,
    /// by `critical_wind_speed_interval`'s rule (each banded derivative moved to each
    /// limit, the diagram drawn again, the moves' root sum of squares per side); null
    /// where the mode is lost in the answer or in a move. Absent without bands.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub frequency_interval: Option<Vec<Option<[f64; 2]>>>,
    /// `[low, high]` of the damping ratio per wind speed, as `frequency_interval`: where
    /// it straddles zero the mode may be unstable within the bands.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub damping_ratio_interval: Option<Vec<Option<[f64; 2]>>>,
}

/// Every mode's frequency and damping ratio against wind speed, in the request's order.
#[derive(Debug, Clone, Serialize, ToSchema)]
pub struct Diagram {
    /// The wind speeds (m/s).
    pub wind_speeds: Vec<f64>,
    /// Per mode.
    pub modes: Vec<ModeCurveDto>,
}

impl Diagram {
    /// The answer for the domain's curves and, with bands, their intervals.
    pub fn new(
        wind_speeds: Vec<f64>,
        curves: Vec<ModeCurve>,
        intervals: Option<Vec<CurveIntervals>>,
    ) -> Self {
        let mut intervals = intervals.map(Vec::into_iter);
        let modes = curves.into_iter().map(|c| {
            let iv = intervals.as_mut().and_then(Iterator::next);
            ModeCurveDto {
                frequency: c.frequency,
                damping_ratio: c.damping_ratio,
                frequency_interval: iv.as_ref().map(|iv| iv.frequency.clone()),
                damping_ratio_interval: iv.map(|iv| iv.damping_ratio),
            }
        });
        Self {
            wind_speeds,
            modes: modes.collect(),
        }
    }

    /// CSV: `wind_speed`, then `mode<i>_frequency,mode<i>_damping_ratio` per mode (empty
    /// where lost).
    pub fn csv(&self) -> String {
        let mut out = String::from("wind_speed");
        for (i, m) in self.modes.iter().enumerate() {
            out.push_str(&format!(",mode{i}_frequency,mode{i}_damping_ratio"));
            if m.frequency_interval.is_some() {
                out.push_str(&format!(
                    ",mode{i}_frequency_low,mode{i}_frequency_high,mode{i}_damping_ratio_low,mode{i}_damping_ratio_high"
                ));
            }
        }
        out.push('\n');
        let cell = |v: Option<f64>| v.map_or(String::new(), |x| x.to_string());
        for (k, u) in self.wind_speeds.iter().enumerate() {
            out.push_str(&format!("{u}"));
            for m in &self.modes {
                for v in [m.frequency[k], m.damping_ratio[k]] {
                    out.push(',');
                    out.push_str(&cell(v));
                }
                let ivs = [&m.frequency_interval, &m.damping_ratio_interval];
                for iv in ivs.into_iter().flatten() {
                    for side in 0..2 {
                        out.push(',');
                        out.push_str(&cell(iv[k].map(|x| x[side])));
                    }
                }
            }
            out.push('\n');
        }
        out
    }
}
