//! Model persistence: the file format (pure) and the stores behind a small trait.

pub mod format;

use crate::aero::model::SectionModel;
use serde::{Deserialize, Serialize};

/// What one model file holds.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StoredModel {
    /// Model id (`^[A-Za-z0-9][A-Za-z0-9._-]{0,63}$`).
    pub id: String,
    /// 1 for a new id, +1 on every retraining.
    pub version: u64,
    /// RFC 3339 time of training.
    pub created_at: String,
    /// The section model.
    pub model: SectionModel,
}
