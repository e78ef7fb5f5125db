//! Model persistence: the file format (pure) and the stores behind a small trait.
//!
//! The filesystem store is the embedded default (one process, the latest version of each
//! model); the PostgreSQL store ([`pg`]) keeps every version and is shared by replicas.

pub mod format;
pub mod fs;
pub mod pg;
pub mod record;

use crate::aero::model::SectionModel;

/// A stored model: the domain model with its id, version and time (the file layout is
/// [`record`]'s).
#[derive(Debug, Clone, PartialEq)]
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

/// Model ids: `^[A-Za-z0-9][A-Za-z0-9._-]{0,63}$` (so an id is always a safe file name:
/// no separators, no leading dot, no `..` on its own).
pub fn valid_id(id: &str) -> bool {
    let b = id.as_bytes();
    !b.is_empty()
        && b.len() <= 64
        && b[0].is_ascii_alphanumeric()
        && b.iter()
            .all(|c| c.is_ascii_alphanumeric() || matches!(c, b'.' | b'_' | b'-'))
}

/// A store failure.
#[derive(Debug, thiserror::Error, Clone, PartialEq, Eq)]
pub enum StoreError {
    /// The id does not match the id pattern.
    #[error("invalid model id {0:?}")]
    InvalidId(String),
    /// The backing storage failed.
    #[error("storage: {0}")]
    Io(String),
    /// The backing storage cannot be reached now (try again later).
    #[error("storage unavailable: {0}")]
    Unavailable(String),
    /// A newer version was committed meanwhile (by another replica).
    #[error("conflict: {0}")]
    Conflict(String),
}

/// One committed version of a model, as `GET /models/{id}/versions` lists it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct VersionInfo {
    /// The version.
    pub version: u64,
    /// RFC 3339 time of training.
    pub created_at: String,
    /// `sha256:<hex>` of the stored bytes.
    pub checksum: String,
}

/// A file the store could not load, and why.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Skipped {
    /// File (or location) name.
    pub file: String,
    /// Reason.
    pub reason: String,
}

/// What loading found.
#[derive(Debug, Default)]
pub struct LoadReport {
    /// Models that loaded.
    pub models: Vec<StoredModel>,
    /// Files that did not, with reasons.
    pub skipped: Vec<Skipped>,
}

/// Where models live.
pub trait ModelStore: Send + Sync {
    /// Every readable model; unreadable entries are reported, never fatal.
    fn load_all(&self) -> LoadReport;
    /// Writes a model as its version: atomically replaces the file (file store), or
    /// commits a new immutable version, [`StoreError::Conflict`] when that version or a
    /// newer one exists (database store).
    fn put(&self, model: &StoredModel) -> Result<(), StoreError>;
    /// Removes a model (every version); false when it was absent.
    fn delete(&self, id: &str) -> Result<bool, StoreError>;
    /// Every version kept of `id`, oldest first; None: this store keeps only the latest.
    fn versions(&self, _id: &str) -> Result<Option<Vec<VersionInfo>>, StoreError> {
        Ok(None)
    }
    /// Version `version` of `id` when kept.
    fn version(&self, _id: &str, _version: u64) -> Result<Option<StoredModel>, StoreError> {
        Ok(None)
    }
}
