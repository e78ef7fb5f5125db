//! Conversions between the domain types and the sub-records every version shares (the
//! version-1 layouts of the section, the networks, the domain and the selection).

use super::*;
use crate::elm::probe::Criterion;

impl From<&Section> for SectionV1 {
    fn from(s: &Section) -> Self {
        Self {
            width: s.width,
            air_density: s.air_density,
            description: s.description.clone(),
        }
    }
}

impl From<SectionV1> for Section {
    fn from(s: SectionV1) -> Self {
        Self {
            width: s.width,
            air_density: s.air_density,
            description: s.description,
        }
    }
}

impl From<&Standardizer> for StandardizerV1 {
    fn from(s: &Standardizer) -> Self {
        Self {
            mean: s.mean.clone(),
            scale: s.scale.clone(),
        }
    }
}

impl From<StandardizerV1> for Standardizer {
    fn from(s: StandardizerV1) -> Self {
        Self {
            mean: s.mean,
            scale: s.scale,
        }
    }
}

impl From<&TargetFit> for TargetFitV1 {
    fn from(f: &TargetFit) -> Self {
        Self {
            neurons: f.neurons,
            regularization: f.regularization,
            path: match f.path {
                SolvePath::Qr => SolvePathV1::Qr,
                SolvePath::Gram => SolvePathV1::Gram,
            },
            rank: f.rank,
        }
    }
}

impl From<TargetFitV1> for TargetFit {
    fn from(f: TargetFitV1) -> Self {
        Self {
            neurons: f.neurons,
            regularization: f.regularization,
            path: match f.path {
                SolvePathV1::Qr => SolvePath::Qr,
                SolvePathV1::Gram => SolvePath::Gram,
            },
            rank: f.rank,
        }
    }
}

impl From<&Elm> for ElmV1 {
    fn from(e: &Elm) -> Self {
        Self {
            input_scaling: (&e.input_scaling).into(),
            target_scaling: (&e.target_scaling).into(),
            hidden: HiddenLayerV1 {
                inputs: e.hidden.inputs(),
                weights: e.hidden.weights().to_vec(),
                bias: e.hidden.bias().to_vec(),
            },
            beta: e.beta.clone(),
            fits: e.fits.iter().map(TargetFitV1::from).collect(),
        }
    }
}

impl ElmV1 {
    /// The network, its hidden layer computing `features` (the file's; plain before
    /// version 5).
    pub(super) fn into_elm(self, features: Features) -> Result<Elm, FormatError> {
        let h = self.hidden;
        let hidden = HiddenLayer::from_parts(h.inputs, features, h.weights, h.bias)
            .map_err(|m| FormatError::Decode(format!("hidden layer: {m}")))?;
        Ok(Elm {
            input_scaling: self.input_scaling.into(),
            target_scaling: self.target_scaling.into(),
            hidden,
            beta: self.beta,
            fits: self.fits.into_iter().map(TargetFit::from).collect(),
        })
    }
}

impl From<&TargetGrid> for TargetGridV1 {
    fn from(t: &TargetGrid) -> Self {
        Self {
            mean_mse: t.mean_mse.clone(),
            std_mse: t.std_mse.clone(),
            neurons: t.neurons,
            regularization: t.regularization,
            validation_mse: t.validation_mse,
        }
    }
}

impl From<TargetGridV1> for TargetGrid {
    fn from(t: TargetGridV1) -> Self {
        Self {
            mean_mse: t.mean_mse,
            std_mse: t.std_mse,
            neurons: t.neurons,
            regularization: t.regularization,
            validation_mse: t.validation_mse,
            probe_score: None,
        }
    }
}

impl From<&SelectionReport> for SelectionV1 {
    fn from(s: &SelectionReport) -> Self {
        Self {
            neuron_grid: s.neuron_grid.clone(),
            regularization_grid: s.regularization_grid.clone(),
            folds: s.folds,
            tolerance: s.tolerance,
            targets: s.targets.iter().map(TargetGridV1::from).collect(),
        }
    }
}

impl From<SelectionV1> for SelectionReport {
    fn from(s: SelectionV1) -> Self {
        Self {
            neuron_grid: s.neuron_grid,
            regularization_grid: s.regularization_grid,
            folds: s.folds,
            tolerance: s.tolerance,
            // Versions 1-5: every selection minimised the forces' MSE.
            criterion: Criterion::Mse,
            targets: s.targets.into_iter().map(TargetGrid::from).collect(),
        }
    }
}

impl From<&Calibration> for CalibrationV3 {
    fn from(c: &Calibration) -> Self {
        Self {
            scale: c.scale,
            groups: c.groups,
            amplitude: c.amplitude,
        }
    }
}

impl From<CalibrationV3> for Calibration {
    fn from(c: CalibrationV3) -> Self {
        Self {
            scale: c.scale,
            groups: c.groups,
            amplitude: c.amplitude,
            // Versions 1-7: calibrated at the middle amplitude only.
            ends: None,
            // Versions 1-9: no force bands.
            force: None,
            // Versions 1-10: uniform bands over the reduced velocities.
            local: None,
        }
    }
}
