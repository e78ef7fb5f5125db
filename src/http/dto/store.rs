//! What the store holds: a model's committed versions, and a replica's readiness (with
//! the files it could not load).

use crate::store::Skipped;
use serde::Serialize;
use utoipa::ToSchema;

/// `GET /models/{id}/versions`.
#[derive(Debug, Serialize, ToSchema)]
pub struct ModelVersions {
    /// Every committed version the store keeps, oldest first (the file store keeps
    /// only the latest).
    pub versions: Vec<VersionDto>,
}

/// One committed version of a model.
#[derive(Debug, Serialize, ToSchema)]
pub struct VersionDto {
    /// The version (`?version=N` on the analysis routes).
    #[schema(minimum = 1)]
    pub version: u64,
    /// RFC 3339 time of training.
    #[schema(format = DateTime)]
    pub created_at: String,
    /// `sha256:<hex>` of the stored model bytes.
    pub checksum: String,
}

impl From<crate::store::VersionInfo> for VersionDto {
    fn from(v: crate::store::VersionInfo) -> Self {
        Self {
            version: v.version,
            created_at: v.created_at,
            checksum: v.checksum,
        }
    }
}

/// A model file the store could not load.
#[derive(Debug, Clone, Serialize, ToSchema)]
pub struct SkippedFile {
    /// File (or location) name.
    pub file: String,
    /// Why.
    pub reason: String,
}

impl From<Skipped> for SkippedFile {
    fn from(s: Skipped) -> Self {
        Self {
            file: s.file,
            reason: s.reason,
        }
    }
}

/// `GET /health/ready`.
#[derive(Debug, Serialize, ToSchema)]
pub struct Readiness {
    /// Loaded and not draining.
    pub ready: bool,
    /// Models in memory.
    pub models: usize,
    /// Files skipped at load, with reasons.
    pub skipped: Vec<SkippedFile>,
    /// Why the replica is not ready although loaded (the database store unreachable).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reason: Option<String>,
}
