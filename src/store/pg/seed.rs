//! Seeding: the models of a replica's folder (the image's bundled ones) imported into
//! the database once per id, ever (the `seeded_models` table), so that a model users
//! deleted stays deleted when a replica restarts with the same folder.

use super::{OP_TIMEOUT, PgStore, bounded, checksum_of, summary_of};
use crate::store::{StoreError, StoredModel, record};

impl PgStore {
    /// Imports `model` (from a models folder) unless its id was ever imported or has
    /// versions; true when imported. Replicas starting at once import it once.
    pub async fn seed(&self, model: &StoredModel) -> Result<bool, StoreError> {
        let bytes = record::encode(model).map_err(|e| StoreError::Io(e.to_string()))?;
        let (checksum, summary) = (checksum_of(&bytes), summary_of(model));
        bounded(OP_TIMEOUT, async {
            let mut c = self.client().await?;
            let tx = c.transaction().await?;
            tx.execute("SELECT pg_advisory_xact_lock(hashtext($1))", &[&model.id])
                .await?;
            let first = tx
                .execute(
                    "INSERT INTO seeded_models (id) VALUES ($1) ON CONFLICT DO NOTHING",
                    &[&model.id],
                )
                .await?;
            let inserted = if first == 1 {
                tx.execute(
                    "INSERT INTO model_versions (id, version, created_at, checksum, bytes, summary) \
                     SELECT $1, $2, $3, $4, $5, $6 WHERE NOT EXISTS \
                     (SELECT 1 FROM model_versions WHERE id = $1)",
                    &[
                        &model.id,
                        &(model.version as i64),
                        &model.created_at,
                        &checksum,
                        &bytes,
                        &summary,
                    ],
                )
                .await?
            } else {
                0
            };
            tx.commit().await?;
            Ok(inserted == 1)
        })
        .await
    }
}
