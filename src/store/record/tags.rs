//! The enum tags of versions 5 and 6 (the hidden features, the selection criterion) and
//! their conversions: a variant's position is its value in the file.

use crate::elm::hidden::Features;
use crate::elm::probe::Criterion;
use serde::{Deserialize, Serialize};

#[derive(Serialize, Deserialize)]
pub(super) enum FeaturesV5 {
    Plain,
    Homogeneous,
}

impl From<Features> for FeaturesV5 {
    fn from(f: Features) -> Self {
        match f {
            Features::Plain => FeaturesV5::Plain,
            Features::Homogeneous => FeaturesV5::Homogeneous,
        }
    }
}

impl From<FeaturesV5> for Features {
    fn from(f: FeaturesV5) -> Self {
        match f {
            FeaturesV5::Plain => Features::Plain,
            FeaturesV5::Homogeneous => Features::Homogeneous,
        }
    }
}

#[derive(Serialize, Deserialize, Clone, Copy)]
pub(super) enum CriterionV6 {
    Mse,
    Probe,
    Sum,
}

impl From<Criterion> for CriterionV6 {
    fn from(c: Criterion) -> Self {
        match c {
            Criterion::Mse => CriterionV6::Mse,
            Criterion::Probe => CriterionV6::Probe,
            Criterion::Sum => CriterionV6::Sum,
        }
    }
}

impl From<CriterionV6> for Criterion {
    fn from(c: CriterionV6) -> Self {
        match c {
            CriterionV6::Mse => Criterion::Mse,
            CriterionV6::Probe => Criterion::Probe,
            CriterionV6::Sum => Criterion::Sum,
        }
    }
}
