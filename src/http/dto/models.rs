//! Model summaries and listings.

use super::records::SectionDto;
use super::selection::Selection;
use crate::aero::calibration::BAND_LEVEL;
use crate::aero::model::{Form, Networks};
use crate::aero::records::Motion;
use crate::aero::theodorsen::Derivatives;
use crate::elm::hidden::Features;
use crate::store::StoredModel;
use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

/// One component (target) of a motion model.
#[derive(Debug, Clone, Serialize, ToSchema)]
pub struct ComponentSummary {
    /// Hidden neurons of the first member.
    pub neurons: usize,
    /// Tikhonov lambda of the first member: the selection's, times sqrt(rows / selection
    /// rows) when the selection saw thinned rows (the same regularisation per row;
    /// `selection` shows the chosen cell).
    pub regularization: f64,
    /// Mean validation MSE of the standardised target at the chosen cell (absent when
    /// not cross-validated).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub validation_mse: Option<f64>,
    /// Every ensemble member's neurons and lambda, the first member's first.
    pub members: Vec<MemberFit>,
}

/// One ensemble member's network of a component.
#[derive(Debug, Clone, Serialize, ToSchema)]
pub struct MemberFit {
    /// Hidden neurons.
    pub neurons: usize,
    /// Tikhonov lambda (as deployed, see [`ComponentSummary::regularization`]).
    pub regularization: f64,
}

/// The four components.
#[derive(Debug, Clone, Serialize, ToSchema)]
pub struct ComponentSummaries {
    /// C_L from heave.
    pub cl_h: ComponentSummary,
    /// C_M from heave.
    pub cm_h: ComponentSummary,
    /// C_L from pitch.
    pub cl_a: ComponentSummary,
    /// C_M from pitch.
    pub cm_a: ComponentSummary,
}

/// Selections per network: each motion's in the superposed form, the one network's in
/// the coupled form (a network whose hyper-parameters were fixed has none).
#[derive(Debug, Clone, Serialize, ToSchema)]
pub struct Selections {
    /// Heave network (superposed).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub heave: Option<Selection>,
    /// Pitch network (superposed).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub pitch: Option<Selection>,
    /// The network on both motions (coupled).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub coupled: Option<Selection>,
}

/// How the networks make the forces.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, ToSchema, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum ModelForm {
    /// One network per motion (inputs its displacement, velocity, acceleration and, with
    /// `lag_poles`, their lag states), forces added: the four components C_Lh, C_Mh,
    /// C_La, C_Ma.
    Superposed,
    /// One network on both motions' inputs: their interaction is learnt.
    Coupled,
}

/// What the hidden neurons compute from the scaled motion inputs z.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, ToSchema, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum HiddenFeatures {
    /// h = sigmoid(z . w + b) on z-scored inputs: the classic ELM (the default).
    Plain,
    /// h = r sigmoid((z / r) . w + r w_r + b), r = |z| / sqrt(d): each neuron sees the
    /// motion's direction and amplitude apart and scales with the amplitude, so a linear
    /// section is fitted as well at small amplitudes (flutter onset) as at large ones.
    /// Off the records' harmonic states (arbitrary motion) it extrapolates badly.
    Homogeneous,
}

impl From<Features> for HiddenFeatures {
    fn from(f: Features) -> Self {
        match f {
            Features::Plain => HiddenFeatures::Plain,
            Features::Homogeneous => HiddenFeatures::Homogeneous,
        }
    }
}

impl From<HiddenFeatures> for Features {
    fn from(f: HiddenFeatures) -> Self {
        match f {
            HiddenFeatures::Plain => Features::Plain,
            HiddenFeatures::Homogeneous => Features::Homogeneous,
        }
    }
}

/// A count per motion (training rows, held-out groups).
#[derive(Debug, Clone, Serialize, ToSchema)]
pub struct Rows {
    /// Heave rows.
    pub heave: usize,
    /// Pitch rows.
    pub pitch: usize,
}

/// What the model may be asked without extrapolating.
#[derive(Debug, Clone, Serialize, ToSchema)]
pub struct TrainingDomain {
    /// Reduced velocities both motions were trained on, [lo, hi].
    pub reduced_velocity: [f64; 2],
    /// Heave amplitudes (m), [lo, hi]: each record's largest sqrt(h^2 + (h' / omega)^2)
    /// at its frequency, which is a harmonic record's amplitude however it is sampled.
    pub heave_amplitude: [f64; 2],
    /// Pitch amplitudes (rad), [lo, hi], read like the heave's.
    pub pitch_amplitude: [f64; 2],
    /// The heave amplitude (m) derivatives and flutter answers are read at by default,
    /// and the bands calibrated at: the record amplitude nearest the middle of
    /// `heave_amplitude` (the larger of two as near) among those recorded at the most
    /// reduced velocities (at least half as many as the best-covered amplitude).
    pub heave_reference_amplitude: f64,
    /// The same of pitch (rad).
    pub pitch_reference_amplitude: f64,
}

/// How the derivative bands were calibrated (see `POST /models/{id}/derivatives`).
#[derive(Debug, Clone, Serialize, ToSchema)]
pub struct BandSummary {
    /// Nominal coverage (0.9).
    pub level: f64,
    /// Record groups (reduced velocities) held out per motion.
    pub held_out_groups: Rows,
    /// Whether both motions had enough groups for the conformal guarantee (else each
    /// band is the largest held-out error).
    pub conformal: bool,
    /// Each derivative's half-width relative to its component's transfer-function
    /// magnitude (C_Lh: H1 and H4, C_Mh: A1 and A4, C_La: H2 and H3, C_Ma: A2 and A3), at
    /// the reference amplitudes. With 9 or more held-out groups a band follows the
    /// reduced velocity (1.2x the largest of the model's own three scores between its
    /// records nearest it, never above the held-out quantile), and this is its width where
    /// those scores are at their 90 % quantile; with fewer it is one width over the
    /// middle 70 % of the trained reduced velocities, and a component's two coefficients
    /// share it. Towards the ends of the range every band widens, to 2x at the ends (1.5x for
    /// one width).
    pub relative_half_width: DerivativeWidths,
    /// The same at each amplitude the bands are calibrated at: the lowest, the reference and
    /// the highest trained ones of both motions (a band asked between two comes from
    /// them); empty for a model stored before they were (its bands are scaled from the
    /// reference's).
    pub by_amplitude: Vec<BandWidthsAt>,
}

/// The bands' relative half-widths calibrated at one amplitude pair.
#[derive(Debug, Clone, Serialize, ToSchema)]
pub struct BandWidthsAt {
    /// Heave amplitude (m).
    pub heave_amplitude: f64,
    /// Pitch amplitude (rad).
    pub pitch_amplitude: f64,
    /// As [`BandSummary::relative_half_width`], at these amplitudes.
    pub relative_half_width: DerivativeWidths,
}

fn widths(heave: [f64; 4], pitch: [f64; 4]) -> DerivativeWidths {
    let mut w = Derivatives::default();
    w.set_motion(Motion::Heave, heave);
    w.set_motion(Motion::Pitch, pitch);
    w.into()
}

/// One number per derivative.
#[derive(Debug, Clone, Serialize, ToSchema)]
#[allow(non_snake_case, missing_docs)]
pub struct DerivativeWidths {
    pub H1: f64,
    pub H2: f64,
    pub H3: f64,
    pub H4: f64,
    pub A1: f64,
    pub A2: f64,
    pub A3: f64,
    pub A4: f64,
}

impl From<Derivatives> for DerivativeWidths {
    fn from(d: Derivatives) -> Self {
        Self {
            H1: d.H1,
            H2: d.H2,
            H3: d.H3,
            H4: d.H4,
            A1: d.A1,
            A2: d.A2,
            A3: d.A3,
            A4: d.A4,
        }
    }
}

/// The model summary of the API.
#[derive(Debug, Clone, Serialize, ToSchema)]
pub struct ModelSummary {
    /// Id.
    pub id: String,
    /// Version: 1 for a new id, +1 on every retraining.
    pub version: u64,
    /// RFC 3339 time of training.
    #[schema(format = DateTime)]
    pub created_at: String,
    /// Section.
    pub section: SectionDto,
    /// The model form.
    pub form: ModelForm,
    /// What the networks' hidden neurons compute (all networks of a model share it).
    pub features: HiddenFeatures,
    /// Poles (on K) of the lag states the networks read beside each motion's state;
    /// empty: a memoryless model.
    pub lag_poles: Vec<f64>,
    /// The four components' networks (in the coupled form one network gives C_L and C_M
    /// of both motions: `cl_h` equals `cl_a`, `cm_h` equals `cm_a`).
    pub components: ComponentSummaries,
    /// Selection grids and choices per motion (absent when nothing was cross-validated).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub selection: Option<Selections>,
    /// Training rows of each motion's network (in the coupled form both count the one
    /// network's rows).
    pub rows: Rows,
    /// Training domain.
    pub domain: TrainingDomain,
    /// Training wall time (s).
    pub training_seconds: f64,
    /// Seed.
    pub seed: u64,
    /// Networks per motion (their mean is the prediction).
    pub ensemble: usize,
    /// The derivative bands' calibration (absent for fixed hyper-parameters and older
    /// model files).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub bands: Option<BandSummary>,
}

fn component(n: &Networks, j: usize) -> ComponentSummary {
    let fit = &n.members[0].fits[j];
    ComponentSummary {
        neurons: fit.neurons,
        regularization: fit.regularization,
        validation_mse: n.selection.as_ref().map(|s| s.targets[j].validation_mse),
        members: (n.members.iter())
            .map(|m| MemberFit {
                neurons: m.fits[j].neurons,
                regularization: m.fits[j].regularization,
            })
            .collect(),
    }
}

impl ModelSummary {
    /// Summarises a stored model.
    pub fn of(m: &StoredModel) -> Self {
        let sm = &m.model;
        let (h, p) = (&sm.heave, &sm.pitch);
        let (form, nh, np) = match &sm.form {
            Form::Superposed { heave, pitch } => (ModelForm::Superposed, heave, pitch),
            Form::Coupled(n) => (ModelForm::Coupled, n, n),
        };
        let selection = match &sm.form {
            Form::Superposed { heave, pitch } => Selections {
                heave: heave.selection.as_ref().map(Selection::from),
                pitch: pitch.selection.as_ref().map(Selection::from),
                coupled: None,
            },
            Form::Coupled(n) => Selections {
                heave: None,
                pitch: None,
                coupled: n.selection.as_ref().map(Selection::from),
            },
        };
        let any = selection.heave.is_some() || selection.pitch.is_some();
        Self {
            id: m.id.clone(),
            version: m.version,
            created_at: m.created_at.clone(),
            section: SectionDto::from(&sm.section),
            form,
            features: nh.members[0].hidden.features().into(),
            lag_poles: sm.memory.poles().to_vec(),
            components: ComponentSummaries {
                cl_h: component(nh, 0),
                cm_h: component(nh, 1),
                cl_a: component(np, 0),
                cm_a: component(np, 1),
            },
            selection: (any || selection.coupled.is_some()).then_some(selection),
            rows: Rows {
                heave: nh.rows,
                pitch: np.rows,
            },
            domain: TrainingDomain {
                reduced_velocity: [
                    h.reduced_velocity[0].max(p.reduced_velocity[0]),
                    h.reduced_velocity[1].min(p.reduced_velocity[1]),
                ],
                heave_amplitude: h.amplitude,
                pitch_amplitude: p.amplitude,
                heave_reference_amplitude: h.reference_amplitude,
                pitch_reference_amplitude: p.reference_amplitude,
            },
            training_seconds: sm.training_seconds,
            seed: sm.seed,
            ensemble: sm.ensemble(),
            bands: sm.calibration.as_ref().map(|c| {
                let (ch, cp) = (&c.heave, &c.pitch);
                BandSummary {
                    level: BAND_LEVEL,
                    held_out_groups: Rows {
                        heave: ch.groups,
                        pitch: cp.groups,
                    },
                    conformal: ch.is_conformal() && cp.is_conformal(),
                    relative_half_width: widths(ch.scale, cp.scale),
                    by_amplitude: match (ch.ends, cp.ends) {
                        (Some([hl, hh]), Some([pl, ph])) => {
                            let reference = ((ch.amplitude, ch.scale), (cp.amplitude, cp.scale));
                            [(hl, pl), reference, (hh, ph)]
                                .map(|((h, hs), (a, ps))| BandWidthsAt {
                                    heave_amplitude: h,
                                    pitch_amplitude: a,
                                    relative_half_width: widths(hs, ps),
                                })
                                .into()
                        }
                        _ => Vec::new(),
                    },
                }
            }),
        }
    }
}

/// `GET /models`.
#[derive(Debug, Serialize, ToSchema)]
pub struct ModelList {
    /// Summaries, by id.
    pub models: Vec<ModelSummary>,
}
