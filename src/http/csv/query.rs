//! The query parameters of a CSV train body: the section and the training options a
//! JSON body carries in `section` and `training`.

use crate::http::dto::{
    AutoOr, AutoWord, HiddenFeatures, ModelForm, SectionDto, SelectionCriterion, TrainingDto,
};
use crate::http::error::Problem;
use serde::Deserialize;
use utoipa::IntoParams;

/// Query parameters of a CSV train body.
#[derive(Debug, Clone, Default, PartialEq, Deserialize, IntoParams)]
#[serde(deny_unknown_fields)]
#[into_params(parameter_in = Query)]
pub struct CsvQuery {
    /// Chord width B (m); required with a CSV body.
    pub width: Option<f64>,
    /// Air density rho (kg/m^3); required with a CSV body.
    pub air_density: Option<f64>,
    /// Hidden neurons (1..=5000) or `auto`.
    pub neurons: Option<String>,
    /// Tikhonov lambda (>= 0) or `auto`.
    pub regularization: Option<String>,
    /// Seed of the hidden layer.
    pub seed: Option<u64>,
    /// Cross-validation folds.
    pub folds: Option<usize>,
    /// Points per cycle N_tp to keep.
    pub points_per_cycle: Option<usize>,
    /// Cycles N_c to keep.
    pub cycles: Option<usize>,
    /// Cycles to skip at the start.
    pub skip_cycles: Option<usize>,
    /// Networks per motion differing by seed (1..=32).
    pub ensemble: Option<usize>,
    /// `superposed` or `coupled` (default coupled when any record is coupled).
    pub form: Option<ModelForm>,
    /// `plain` (default) or `homogeneous` hidden features (see the JSON body's
    /// `training.features`).
    pub features: Option<HiddenFeatures>,
    /// What the selection minimises: `both` (default), `forces` or `derivatives` (see
    /// the JSON body's `training.selection_criterion`).
    pub selection_criterion: Option<SelectionCriterion>,
    /// Lag-state poles, comma-separated (see the JSON body's `training.lag_poles`);
    /// empty for none.
    pub lag_poles: Option<String>,
}

impl CsvQuery {
    /// Parses a raw query string; a bad or unknown parameter is named (`/query/<name>`).
    pub fn parse(raw: Option<&str>) -> Result<Self, Problem> {
        let de = serde_urlencoded::Deserializer::new(form_urlencoded::parse(
            raw.unwrap_or("").as_bytes(),
        ));
        serde_path_to_error::deserialize(de).map_err(|e| {
            let name = e.path().to_string();
            let msg = e.into_inner().to_string();
            let name = if name == "." {
                // An unknown parameter: serde names it in the message.
                msg.split('`').nth(1).unwrap_or("").to_string()
            } else {
                name
            };
            Problem::invalid(format!("/query/{name}"), msg)
        })
    }

    /// The section the query names (`width` and `air_density` are required).
    pub(super) fn section(&self) -> Result<SectionDto, Problem> {
        let width = self
            .width
            .ok_or_else(|| Problem::invalid("/query/width", "required for CSV bodies"))?;
        let air_density = self
            .air_density
            .ok_or_else(|| Problem::invalid("/query/air_density", "required for CSV bodies"))?;
        Ok(SectionDto {
            width,
            air_density,
            description: None,
        })
    }

    /// The training options the query gives (the JSON body's `training`).
    pub(super) fn training(&self) -> Result<TrainingDto, Problem> {
        Ok(TrainingDto {
            neurons: auto_or::<usize>(&self.neurons, "neurons")?,
            regularization: auto_or::<f64>(&self.regularization, "regularization")?,
            seed: self.seed,
            folds: self.folds,
            points_per_cycle: self.points_per_cycle,
            cycles: self.cycles,
            skip_cycles: self.skip_cycles,
            ensemble: self.ensemble,
            form: self.form,
            features: self.features,
            selection_criterion: self.selection_criterion,
            lag_poles: match self.lag_poles.as_deref().map(str::trim) {
                Some("") => Some(Vec::new()),
                _ => numbers(&self.lag_poles, "lag_poles")?,
            },
            ..TrainingDto::default()
        })
    }

    /// True when no parameter was given.
    pub fn is_empty(&self) -> bool {
        *self == Self::default()
    }
}

fn auto_or<T: std::str::FromStr>(
    v: &Option<String>,
    name: &str,
) -> Result<Option<AutoOr<T>>, Problem> {
    match v.as_deref() {
        None => Ok(None),
        Some("auto") => Ok(Some(AutoOr::Word(AutoWord::Auto))),
        Some(v) => v.parse::<T>().map(|x| Some(AutoOr::Value(x))).map_err(|_| {
            Problem::invalid(
                format!("/query/{name}"),
                format!("{v:?} is neither a number nor \"auto\""),
            )
        }),
    }
}

/// A comma-separated list of numbers.
fn numbers(v: &Option<String>, name: &str) -> Result<Option<Vec<f64>>, Problem> {
    let Some(v) = v.as_deref() else {
        return Ok(None);
    };
    let list = v.split(',').map(|x| x.trim().parse::<f64>());
    list.collect::<Result<Vec<_>, _>>().map(Some).map_err(|_| {
        Problem::invalid(
            format!("/query/{name}"),
            format!("{v:?} is not a comma-separated list of numbers"),
        )
    })
}
