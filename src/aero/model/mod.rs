//! The section model: where each motion was trained, and the networks of its form:
//! superposed (an ensemble per motion, outputs (C_L, C_M): the four components C_Lh, C_Mh,
//! C_La, C_Ma added) or coupled (one ensemble on both motions); prediction for arbitrary
//! motion histories in `predict` (training is in [`super::training`]).

use super::calibration::Calibration;
use super::memory::{MAX_WIDTH, Memory};
use super::records::{Motion, Section};
use crate::elm::hidden::Features;
use crate::elm::{Elm, Scratch, SelectionReport};

mod predict;
mod reference;

pub use predict::{Components, ForceBands, Prediction, PredictionInput};
pub use reference::{RecordLevel, reference_amplitude};

/// Where a motion was trained (the records that move in it): what it may be asked
/// without extrapolating.
#[derive(Debug, Clone, PartialEq)]
pub struct MotionDomain {
    /// Reduced velocities U / (f B) of the records, [lo, hi].
    pub reduced_velocity: [f64; 2],
    /// Amplitudes (m or rad), [lo, hi]: each record's phase-plane amplitude
    /// sqrt(x^2 + (x' / omega)^2) at its largest, the amplitude of a harmonic record.
    pub amplitude: [f64; 2],
    /// Non-dimensional amplitudes (h/B or a), [lo, hi].
    pub amplitude_nondimensional: [f64; 2],
    /// The reference amplitude a_ref (m or rad): the record amplitude nearest the middle of
    /// `amplitude` among those recorded at the most reduced velocities
    /// ([`reference_amplitude`]). Derivatives and flutter answers are read
    /// there by default, and the bands and the selection's derivative probe are
    /// calibrated there.
    pub reference_amplitude: f64,
    /// Mean wind speed of the records (m/s).
    pub mean_wind_speed: f64,
}

impl MotionDomain {
    /// [`MotionDomain::reference_amplitude`] non-dimensional (h/B or a).
    pub fn reference_amplitude_nondimensional(&self) -> f64 {
        match self.amplitude[1] {
            0.0 => self.reference_amplitude,
            hi => self.reference_amplitude * self.amplitude_nondimensional[1] / hi,
        }
    }
}

/// An ensemble of ELMs with one input set (one motion's inputs, or both motions': each
/// its three features and its lag states, [`Memory`]) and targets C_L, C_M, and its
/// training facts.
#[derive(Debug, Clone, PartialEq)]
pub struct Networks {
    /// The networks (at least one): member 0 from the training seed, the others from
    /// [`super::training::member_seed`]. Predictions are their mean.
    pub members: Vec<Elm>,
    /// The cross-validation grid and choice (absent when both hyper-parameters were fixed).
    pub selection: Option<SelectionReport>,
    /// Training rows.
    pub rows: usize,
    /// Per input, the smallest and largest training value.
    pub feature_min: Vec<f64>,
    /// See `feature_min`.
    pub feature_max: Vec<f64>,
}

/// How the networks make the section's forces.
#[derive(Debug, Clone, PartialEq)]
pub enum Form {
    /// One ensemble per motion (inputs the motion's own), forces added: the paper's
    /// four components C_Lh, C_Mh, C_La, C_Ma. Linear in the sense of superposition.
    Superposed {
        /// Heave's networks.
        heave: Networks,
        /// Pitch's networks.
        pitch: Networks,
    },
    /// One ensemble on both motions' inputs: interaction between the motions (a
    /// non-linear section's) is learnt, not assumed away.
    Coupled(Networks),
}

impl Form {
    /// `superposed` or `coupled`.
    pub fn name(&self) -> &'static str {
        match self {
            Form::Superposed { .. } => "superposed",
            Form::Coupled(_) => "coupled",
        }
    }

    /// The ensembles, mutably (superposed: heave's, then pitch's).
    pub fn networks_mut(&mut self) -> Vec<&mut Networks> {
        match self {
            Form::Superposed { heave, pitch } => vec![heave, pitch],
            Form::Coupled(n) => vec![n],
        }
    }

    /// The ensembles with their names (`heave`, `pitch`; or `coupled`).
    pub fn networks(&self) -> Vec<(&'static str, &Networks)> {
        match self {
            Form::Superposed { heave, pitch } => vec![("heave", heave), ("pitch", pitch)],
            Form::Coupled(n) => vec![("coupled", n)],
        }
    }

    /// What the networks' hidden neurons compute; `None` when they differ (no training
    /// makes such a model).
    pub fn features(&self) -> Option<Features> {
        let mut kinds = self
            .networks()
            .into_iter()
            .flat_map(|(_, n)| n.members.iter().map(|e| e.hidden.features()));
        let first = kinds.next()?;
        kinds.all(|f| f == first).then_some(first)
    }
}

/// The derivative bands' calibration of both motions.
#[derive(Debug, Clone, PartialEq)]
pub struct Calibrations {
    /// H1, H4, A1, A4.
    pub heave: Calibration,
    /// H2, H3, A2, A3.
    pub pitch: Calibration,
}

/// A trained section.
#[derive(Debug, Clone, PartialEq)]
pub struct SectionModel {
    /// The section.
    pub section: Section,
    /// Where heave was trained.
    pub heave: MotionDomain,
    /// Where pitch was trained.
    pub pitch: MotionDomain,
    /// The networks.
    pub form: Form,
    /// The lag states each motion's inputs carry (none: the three features only).
    pub memory: Memory,
    /// The derivative bands' calibration (absent with fixed hyper-parameters and in files
    /// written before bands existed).
    pub calibration: Option<Calibrations>,
    /// Seed used.
    pub seed: u64,
    /// Wall time of training (s).
    pub training_seconds: f64,
}

impl Networks {
    /// (C_L, C_M) for one input vector; allocation-free with a reused scratch.
    #[inline]
    pub fn coefficients(&self, x: &[f64], scratch: &mut Scratch) -> (f64, f64) {
        let (mut cl, mut cm) = (0.0, 0.0);
        let mut out = [0.0; 2];
        for m in &self.members {
            m.predict_one(x, scratch, &mut out);
            cl += out[0];
            cm += out[1];
        }
        let k = self.members.len() as f64;
        (cl / k, cm / k)
    }
}

impl SectionModel {
    /// Where motion `m` was trained.
    pub fn domain(&self, m: Motion) -> &MotionDomain {
        match m {
            Motion::Heave => &self.heave,
            Motion::Pitch => &self.pitch,
        }
    }

    /// Each motion's trained reduced velocities `[heave, pitch]`.
    pub fn reduced_velocity_ranges(&self) -> [[f64; 2]; 2] {
        [self.heave.reduced_velocity, self.pitch.reduced_velocity]
    }

    /// Members per ensemble.
    pub fn ensemble(&self) -> usize {
        self.form.networks()[0].1.members.len()
    }

    /// (C_L, C_M) for the inputs of heave `h` and pitch `a`, each [`Memory::width`] long:
    /// the non-dimensional state (see [`Motion::features`]) and its lag states
    /// ([`Memory::inputs`]); allocation-free with a reused scratch.
    #[inline]
    pub fn coefficients(&self, h: &[f64], a: &[f64], scratch: &mut Scratch) -> (f64, f64) {
        match &self.form {
            Form::Superposed { heave, pitch } => {
                let (l1, m1) = heave.coefficients(h, scratch);
                let (l2, m2) = pitch.coefficients(a, scratch);
                (l1 + l2, m1 + m2)
            }
            Form::Coupled(n) => {
                let w = h.len();
                let mut both = [0.0; 2 * MAX_WIDTH];
                both[..w].copy_from_slice(h);
                both[w..2 * w].copy_from_slice(a);
                n.coefficients(&both[..2 * w], scratch)
            }
        }
    }

    /// Whether each motion's forces come from networks of that motion alone (the
    /// superposed form), so that one motion can be read at another amplitude than the
    /// other ([`SectionModel::coefficients_at_gains`]).
    pub fn reads_motions_apart(&self) -> bool {
        matches!(self.form, Form::Superposed { .. })
    }

    /// (C_L, C_M) as [`SectionModel::coefficients`] with each motion's inputs read at its
    /// gain g, C(g x) / g per motion's networks (a flutter run reading a motion at its
    /// trained amplitude). Gains other than 1 need [`SectionModel::reads_motions_apart`];
    /// a coupled model ignores them.
    #[inline]
    pub fn coefficients_at_gains(
        &self,
        (h, a): (&[f64], &[f64]),
        gains: [f64; 2],
        scratch: &mut Scratch,
    ) -> (f64, f64) {
        let Form::Superposed { heave, pitch } = &self.form else {
            debug_assert_eq!(gains, [1.0; 2], "a coupled model is read as it is");
            return self.coefficients(h, a, scratch);
        };
        if gains == [1.0; 2] {
            return self.coefficients(h, a, scratch);
        }
        let (mut cl, mut cm) = (0.0, 0.0);
        for ((net, x), g) in [heave, pitch].into_iter().zip([h, a]).zip(gains) {
            let mut read = [0.0; MAX_WIDTH];
            for (r, v) in read.iter_mut().zip(x) {
                *r = g * v;
            }
            let (l, m) = net.coefficients(&read[..x.len()], scratch);
            cl += l / g;
            cm += m / g;
        }
        (cl, cm)
    }

    /// (C_L, C_M) for the inputs `x` of motion `m` alone (the other at rest).
    #[inline]
    pub fn single(&self, m: Motion, x: &[f64], scratch: &mut Scratch) -> (f64, f64) {
        let rest = [0.0; MAX_WIDTH];
        let rest = &rest[..x.len()];
        match m {
            Motion::Heave => self.coefficients(x, rest, scratch),
            Motion::Pitch => self.coefficients(rest, x, scratch),
        }
    }
}

impl SectionModel {
    /// The caveat of homogeneous networks, for every answer built from time histories:
    /// they are fitted on the records' states (harmonic motion) and extrapolate badly
    /// off them (measured in BENCHMARKS.md, "Homogeneous features").
    pub fn features_warning(&self) -> Option<String> {
        (self.form.features() == Some(Features::Homogeneous)).then(|| {
            "homogeneous hidden features: forces are fitted for harmonic motion like the records'; \
             under motion of several frequencies or with transients they can be far off \
             (train with plain features for arbitrary motion)"
                .to_string()
        })
    }
}
