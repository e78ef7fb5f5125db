//! The PostgreSQL store, for several replicas sharing their models and jobs.
//!
//! Models are rows of `model_versions`, one per committed version, never updated: a
//! version is immutable once its transaction commits, so a reader on any replica sees a
//! version whole or not at all. Each commit and delete notifies the channel
//! [`MODELS_CHANNEL`] with the model's id; replicas listen (`http::replicas`) and re-read.
//!
//! Every operation is bounded ([`OP_TIMEOUT`], and the pool's short connect and wait
//! timeouts), so an unreachable database answers [`StoreError::Unavailable`] within a few
//! seconds instead of a pool default's 30.
//!
//! [`ModelStore`] is synchronous because the file store is blocking I/O and the server
//! runs every store call on the blocking pool; this store drives its async client from
//! there with the runtime's handle. Its async methods are for the server's own tasks.

mod errors;
pub mod jobs;
mod migrate;
mod seed;

pub(crate) use errors::bounded;

use super::{LoadReport, ModelStore, Skipped, StoreError, StoredModel, VersionInfo, record};
use deadpool_postgres::{Manager, ManagerConfig, Pool, RecyclingMethod, Runtime};
use sha2::{Digest, Sha256};
use std::future::Future;
use std::time::Duration;
use tokio_postgres::NoTls;

/// Channel notified with a model id on every commit and delete.
pub const MODELS_CHANNEL: &str = "aeroelm_models";
/// Longest one store operation may take, queueing for a connection included.
pub const OP_TIMEOUT: Duration = Duration::from_secs(4);
/// Longest a new connection may take to open.
const CONNECT_TIMEOUT: Duration = Duration::from_secs(2);
/// Longest a caller waits for a pooled connection.
const WAIT_TIMEOUT: Duration = Duration::from_secs(2);

/// A PostgreSQL-backed model store (and the job table's client, [`jobs`]).
#[derive(Clone)]
pub struct PgStore {
    pool: Pool,
    config: tokio_postgres::Config,
    handle: tokio::runtime::Handle,
}

/// The latest version of one model, as replicas compare it with what they hold.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Head {
    /// Its version.
    pub version: u64,
    /// Its commit sequence number (unique over all commits ever).
    pub seq: i64,
}

impl PgStore {
    /// A store on `url` (`postgres://user:password@host:port/db`). Needs a Tokio runtime;
    /// does not connect yet (the database may come up later).
    pub fn new(url: &str, pool_size: usize) -> Result<Self, StoreError> {
        let mut config: tokio_postgres::Config = url
            .parse()
            .map_err(|e| StoreError::Io(format!("database URL: {e}")))?;
        config
            .connect_timeout(CONNECT_TIMEOUT)
            .keepalives_idle(Duration::from_secs(10))
            .application_name("aeroelm");
        let manager = Manager::from_config(
            config.clone(),
            NoTls,
            ManagerConfig {
                recycling_method: RecyclingMethod::Fast,
            },
        );
        let pool = Pool::builder(manager)
            .max_size(pool_size.max(2))
            .wait_timeout(Some(WAIT_TIMEOUT))
            .create_timeout(Some(CONNECT_TIMEOUT))
            .recycle_timeout(Some(CONNECT_TIMEOUT))
            .runtime(Runtime::Tokio1)
            .build()
            .map_err(|e| StoreError::Io(format!("database pool: {e}")))?;
        Ok(Self {
            pool,
            config,
            handle: tokio::runtime::Handle::current(),
        })
    }

    /// The connection settings (for a dedicated listening connection).
    pub fn config(&self) -> &tokio_postgres::Config {
        &self.config
    }

    /// A pooled connection within the pool's timeouts.
    pub(crate) async fn client(&self) -> Result<deadpool_postgres::Object, StoreError> {
        self.pool
            .get()
            .await
            .map_err(|e| StoreError::Unavailable(format!("database: {e}")))
    }

    /// Applies the migrations not yet applied (see `migrate`).
    pub async fn migrate(&self) -> Result<(), StoreError> {
        bounded(Duration::from_secs(30), async {
            let mut c = self.client().await?;
            migrate::apply(&mut c).await
        })
        .await
    }

    /// Whether the database answers now.
    pub async fn ping(&self) -> Result<(), StoreError> {
        bounded(OP_TIMEOUT, async {
            self.client().await?.simple_query("SELECT 1").await?;
            Ok(())
        })
        .await
    }

    /// The latest version of every model.
    pub async fn heads(&self) -> Result<Vec<(String, Head)>, StoreError> {
        bounded(OP_TIMEOUT, async {
            let rows = self
                .client()
                .await?
                .query(
                    "SELECT DISTINCT ON (id) id, version, seq FROM model_versions \
                     ORDER BY id, version DESC",
                    &[],
                )
                .await?;
            Ok(rows
                .iter()
                .map(|r| {
                    let head = Head {
                        version: r.get::<_, i64>(1) as u64,
                        seq: r.get(2),
                    };
                    (r.get(0), head)
                })
                .collect())
        })
        .await
    }

    /// Version `version` of `id` (the latest when None), with its head; None when absent.
    pub async fn fetch(
        &self,
        id: &str,
        version: Option<u64>,
    ) -> Result<Option<(StoredModel, Head)>, StoreError> {
        let v = version.map_or(-1, |v| v.min(i64::MAX as u64) as i64);
        let row = bounded(OP_TIMEOUT, async {
            Ok(self
                .client()
                .await?
                .query_opt(
                    "SELECT bytes, checksum, version, seq FROM model_versions \
                     WHERE id = $1 AND ($2::bigint < 0 OR version = $2::bigint) \
                     ORDER BY version DESC LIMIT 1",
                    &[&id, &v],
                )
                .await?)
        })
        .await?;
        let Some(row) = row else { return Ok(None) };
        let bytes: Vec<u8> = row.get(0);
        let checksum: String = row.get(1);
        if checksum_of(&bytes) != checksum {
            return Err(StoreError::Io(format!(
                "model {id:?} version {}: stored bytes do not match their checksum",
                row.get::<_, i64>(2)
            )));
        }
        let model = record::decode(&bytes).map_err(|e| StoreError::Io(format!("{id}: {e}")))?;
        let head = Head {
            version: row.get::<_, i64>(2) as u64,
            seq: row.get(3),
        };
        Ok(Some((model, head)))
    }

    async fn put_async(&self, model: &StoredModel) -> Result<(), StoreError> {
        let bytes = record::encode(model).map_err(|e| StoreError::Io(e.to_string()))?;
        let checksum = checksum_of(&bytes);
        let summary = summary_of(model);
        let version = model.version as i64;
        bounded(OP_TIMEOUT, async {
            let mut c = self.client().await?;
            let tx = c.transaction().await?;
            // One writer per id at a time, so that "no newer version exists" holds
            // until this one commits.
            tx.execute("SELECT pg_advisory_xact_lock(hashtext($1))", &[&model.id])
                .await?;
            let inserted = tx
                .execute(
                    "INSERT INTO model_versions (id, version, created_at, checksum, bytes, summary) \
                     SELECT $1, $2, $3, $4, $5, $6 WHERE NOT EXISTS \
                     (SELECT 1 FROM model_versions WHERE id = $1 AND version >= $2)",
                    &[
                        &model.id,
                        &version,
                        &model.created_at,
                        &checksum,
                        &bytes,
                        &summary,
                    ],
                )
                .await?;
            if inserted == 0 {
                return Err(StoreError::Conflict(format!(
                    "model {:?} already has version {} or newer",
                    model.id, model.version
                )));
            }
            tx.execute("SELECT pg_notify($1, $2)", &[&MODELS_CHANNEL, &model.id])
                .await?;
            tx.commit().await?;
            Ok(())
        })
        .await
    }

    async fn delete_async(&self, id: &str) -> Result<bool, StoreError> {
        bounded(OP_TIMEOUT, async {
            let mut c = self.client().await?;
            let tx = c.transaction().await?;
            tx.execute("SELECT pg_advisory_xact_lock(hashtext($1))", &[&id])
                .await?;
            let n = tx
                .execute("DELETE FROM model_versions WHERE id = $1", &[&id])
                .await?;
            tx.execute("SELECT pg_notify($1, $2)", &[&MODELS_CHANNEL, &id])
                .await?;
            tx.commit().await?;
            Ok(n > 0)
        })
        .await
    }

    async fn versions_async(&self, id: &str) -> Result<Vec<VersionInfo>, StoreError> {
        bounded(OP_TIMEOUT, async {
            let rows = self
                .client()
                .await?
                .query(
                    "SELECT version, created_at, checksum FROM model_versions \
                     WHERE id = $1 ORDER BY version",
                    &[&id],
                )
                .await?;
            Ok(rows
                .iter()
                .map(|r| VersionInfo {
                    version: r.get::<_, i64>(0) as u64,
                    created_at: r.get(1),
                    checksum: r.get(2),
                })
                .collect())
        })
        .await
    }

    async fn load_async(&self) -> LoadReport {
        let mut report = LoadReport::default();
        let heads = match self.heads().await {
            Ok(h) => h,
            Err(e) => {
                report.skipped.push(Skipped {
                    file: "database".into(),
                    reason: e.to_string(),
                });
                return report;
            }
        };
        for (id, head) in heads {
            match self.fetch(&id, Some(head.version)).await {
                Ok(Some((m, _))) => report.models.push(m),
                Ok(None) => {} // deleted meanwhile
                Err(e) => report.skipped.push(Skipped {
                    file: format!("{id} v{}", head.version),
                    reason: e.to_string(),
                }),
            }
        }
        report
    }

    /// Runs `f` to completion from a blocking thread.
    fn block<T>(&self, f: impl Future<Output = T>) -> T {
        self.handle.block_on(f)
    }
}

impl ModelStore for PgStore {
    fn load_all(&self) -> LoadReport {
        self.block(self.load_async())
    }

    fn put(&self, model: &StoredModel) -> Result<(), StoreError> {
        if !super::valid_id(&model.id) {
            return Err(StoreError::InvalidId(model.id.clone()));
        }
        self.block(self.put_async(model))
    }

    fn delete(&self, id: &str) -> Result<bool, StoreError> {
        self.block(self.delete_async(id))
    }

    fn versions(&self, id: &str) -> Result<Option<Vec<VersionInfo>>, StoreError> {
        self.block(self.versions_async(id)).map(Some)
    }

    fn version(&self, id: &str, version: u64) -> Result<Option<StoredModel>, StoreError> {
        Ok(self.block(self.fetch(id, Some(version)))?.map(|(m, _)| m))
    }
}

/// `sha256:<hex>` of a model's bytes.
pub fn checksum_of(bytes: &[u8]) -> String {
    let digest = Sha256::digest(bytes);
    let mut s = String::with_capacity(7 + 64);
    s.push_str("sha256:");
    for b in digest {
        s.push_str(&format!("{b:02x}"));
    }
    s
}

/// What a version row says about its model without decoding it (for people reading
/// the table).
pub(super) fn summary_of(m: &StoredModel) -> serde_json::Value {
    let form = match m.model.form {
        crate::aero::model::Form::Superposed { .. } => "superposed",
        crate::aero::model::Form::Coupled(_) => "coupled",
    };
    serde_json::json!({
        "form": form,
        "seed": m.model.seed,
        "members": m.model.ensemble(),
        "training_seconds": m.model.training_seconds,
    })
}
