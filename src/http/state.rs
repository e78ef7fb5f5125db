//! The server's shared state: the models in memory, the store behind them, readiness, the
//! worker pool and the jobs. Store mutations live here so that disk and memory change
//! together.

use super::config::Config;
use super::dto::ModelSummary;
use super::error::Problem;
use super::jobs::Jobs;
use super::metrics::Metrics;
use super::replicas::{ReplicaOptions, Seeds, Shared};
use super::work::Workers;
use crate::aero::model::SectionModel;
use crate::store::pg::{PgStore, checksum_of};
use crate::store::{ModelStore, Skipped, StoreError, StoredModel, VersionInfo, record};
use std::collections::HashMap;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, RwLock};

/// The models in memory. Readers take an `Arc` and keep it for their whole request, so a
/// retraining swapped in meanwhile never shows them a mix of versions.
#[derive(Default)]
pub struct Models {
    map: RwLock<HashMap<String, Arc<StoredModel>>>,
}

impl Models {
    /// The model `id`, or 404.
    pub fn get(&self, id: &str) -> Result<Arc<StoredModel>, Problem> {
        self.map
            .read()
            .expect("lock")
            .get(id)
            .cloned()
            .ok_or_else(|| Problem::not_found("model", id))
    }

    /// Puts (or replaces) a model.
    pub fn put(&self, m: StoredModel) {
        self.map
            .write()
            .expect("lock")
            .insert(m.id.clone(), Arc::new(m));
    }

    /// Puts `m` unless a newer version of its id is held (a replica may have heard of
    /// another replica's later commit while this one was being written).
    pub fn advance(&self, m: StoredModel) {
        let mut map = self.map.write().expect("lock");
        if map.get(&m.id).is_none_or(|held| held.version <= m.version) {
            map.insert(m.id.clone(), Arc::new(m));
        }
    }

    /// Removes a model.
    pub fn remove(&self, id: &str) {
        self.map.write().expect("lock").remove(id);
    }

    /// The ids held.
    pub fn ids(&self) -> Vec<String> {
        self.map.read().expect("lock").keys().cloned().collect()
    }

    /// The version the next training of `id` gets.
    fn next_version(&self, id: &str) -> u64 {
        self.map
            .read()
            .expect("lock")
            .get(id)
            .map_or(1, |m| m.version + 1)
    }

    /// Summaries of every model, by id.
    pub fn summaries(&self) -> Vec<ModelSummary> {
        let mut out: Vec<ModelSummary> = self
            .map
            .read()
            .expect("lock")
            .values()
            .map(|m| ModelSummary::of(m))
            .collect();
        out.sort_by(|a, b| a.id.cmp(&b.id));
        out
    }

    /// How many.
    pub fn len(&self) -> usize {
        self.map.read().expect("lock").len()
    }

    /// None loaded.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// Shared state of the server.
pub struct AppState {
    /// Models in memory.
    pub models: Models,
    store: Arc<dyn ModelStore>,
    /// The configuration.
    pub config: Config,
    ready: AtomicBool,
    skipped: RwLock<Vec<Skipped>>,
    /// The heavy-work pool.
    pub workers: Workers,
    /// Serialises writes of one store (version numbers must not race).
    writes: tokio::sync::Mutex<()>,
    /// Background jobs.
    pub jobs: Jobs,
    /// Request metrics.
    pub metrics: Metrics,
    /// With the database: what replicas share (the job queue, model propagation).
    pub shared: Option<Arc<Shared>>,
}

impl AppState {
    /// State over `store`; not ready until [`AppState::load`].
    pub fn new(store: Arc<dyn ModelStore>, config: Config) -> Arc<Self> {
        Self::build(store, config, None)
    }

    /// State over the database store, shared with other replicas; not ready until
    /// [`AppState::load`], and replicating once [`Shared::start`] runs.
    pub fn replicated(
        db: PgStore,
        config: Config,
        options: ReplicaOptions,
        seeds: Seeds,
    ) -> Arc<Self> {
        let shared = Arc::new(Shared::new(db.clone(), options, seeds));
        Self::build(Arc::new(db), config, Some(shared))
    }

    fn build(store: Arc<dyn ModelStore>, config: Config, shared: Option<Arc<Shared>>) -> Arc<Self> {
        Arc::new(Self {
            shared,
            models: Models::default(),
            store,
            workers: Workers::new(&config),
            config,
            ready: AtomicBool::new(false),
            skipped: RwLock::new(Vec::new()),
            writes: tokio::sync::Mutex::new(()),
            jobs: Jobs::default(),
            metrics: Metrics::default(),
        })
    }

    /// Loads the store (blocking I/O off the async threads) and becomes ready. With the
    /// database: once the schema is migrated and the models read, retrying until then.
    pub async fn load(self: &Arc<Self>) {
        if let Some(shared) = &self.shared {
            shared.load(self).await;
            self.ready.store(true, Ordering::SeqCst);
            return;
        }
        let store = self.store.clone();
        let report = tokio::task::spawn_blocking(move || store.load_all())
            .await
            .unwrap_or_default();
        for s in &report.skipped {
            tracing::warn!(file = %s.file, reason = %s.reason, "model file skipped");
        }
        for m in report.models {
            self.models.put(m);
        }
        *self.skipped.write().expect("lock") = report.skipped;
        self.ready.store(true, Ordering::SeqCst);
    }

    /// Marks the server as draining (readiness 503).
    pub fn drain(&self) {
        self.ready.store(false, Ordering::SeqCst);
    }

    /// Ready to serve (loaded, not draining, and the database answering when there is one).
    pub fn is_ready(&self) -> bool {
        self.ready.load(Ordering::SeqCst) && self.unready_reason().is_none()
    }

    /// Why the database makes this replica unready, if it does.
    pub fn unready_reason(&self) -> Option<String> {
        self.shared.as_ref().and_then(|s| s.database_fault())
    }

    /// 503 at once when stored state cannot be written now (the database is down), so a
    /// training is not run only to be lost.
    pub fn writable(&self) -> Result<(), Problem> {
        match self.unready_reason() {
            Some(reason) => Err(Problem::unavailable(reason)),
            None => Ok(()),
        }
    }

    /// Model `id` at `version` (the latest when None): a version other than the one in
    /// memory is read from the store (404 when it keeps no such version).
    pub async fn model_at(
        &self,
        id: &str,
        version: Option<u64>,
    ) -> Result<Arc<StoredModel>, Problem> {
        let latest = self.models.get(id)?;
        let Some(v) = version.filter(|v| *v != latest.version) else {
            return Ok(latest);
        };
        let (store, sid) = (self.store.clone(), id.to_string());
        let found = tokio::task::spawn_blocking(move || store.version(&sid, v)).await??;
        found
            .map(Arc::new)
            .ok_or_else(|| Problem::not_found("model version", &format!("{id} v{v}")))
    }

    /// Every version of `id` the store keeps, oldest first (the file store: the latest).
    pub async fn versions(&self, id: &str) -> Result<Vec<VersionInfo>, Problem> {
        let latest = self.models.get(id)?;
        let (store, sid) = (self.store.clone(), id.to_string());
        let kept = tokio::task::spawn_blocking(move || -> Result<_, StoreError> {
            Ok(match store.versions(&sid)? {
                Some(v) => v,
                None => {
                    let bytes =
                        record::encode(&latest).map_err(|e| StoreError::Io(e.to_string()))?;
                    vec![VersionInfo {
                        version: latest.version,
                        created_at: latest.created_at.clone(),
                        checksum: checksum_of(&bytes),
                    }]
                }
            })
        })
        .await?;
        kept.map_err(Problem::from)
    }

    /// Files (or, with the database, models) the store could not load.
    pub fn skipped(&self) -> Vec<Skipped> {
        match &self.shared {
            Some(shared) => shared.skipped(),
            None => self.skipped.read().expect("lock").clone(),
        }
    }

    /// Stores a trained model as the next version of `id`, then swaps it in; runs to its
    /// end even when the request is dropped (see `to_completion`).
    pub async fn commit(
        self: Arc<Self>,
        id: String,
        model: SectionModel,
    ) -> Result<ModelSummary, Problem> {
        to_completion(async move {
            let _w = self.writes.lock().await;
            let mut stored = StoredModel {
                version: self.models.next_version(&id),
                id,
                created_at: humantime::format_rfc3339_seconds(std::time::SystemTime::now())
                    .to_string(),
                model,
            };
            // Another replica may have committed a newer version this one has not heard
            // of yet: read it, then take the version after it.
            let mut attempts = 0;
            let stored = loop {
                let store = self.store.clone();
                let out = tokio::task::spawn_blocking(move || {
                    let r = store.put(&stored);
                    (stored, r)
                })
                .await?;
                stored = match out {
                    (s, Ok(())) => break s,
                    (s, Err(StoreError::Conflict(_))) if attempts < 3 => s,
                    (_, Err(e)) => return Err(e.into()),
                };
                attempts += 1;
                if let Some(shared) = &self.shared {
                    shared.resync(&self.models).await?;
                }
                stored.version = self.models.next_version(&stored.id).max(stored.version + 1);
            };
            let summary = ModelSummary::of(&stored);
            // Readers hold an Arc of the old model or get the new one: never a mix.
            self.models.advance(stored);
            Ok(summary)
        })
        .await
    }

    /// Deletes `id` from the store, then from memory (404 when absent).
    pub async fn delete(self: Arc<Self>, id: String) -> Result<(), Problem> {
        self.models.get(&id)?;
        to_completion(async move {
            let _w = self.writes.lock().await;
            self.models.get(&id)?;
            let store = self.store.clone();
            let sid = id.clone();
            tokio::task::spawn_blocking(move || store.delete(&sid)).await??;
            self.models.remove(&id);
            Ok(())
        })
        .await
    }
}

/// Runs a store mutation to its end on its own task, even when the request is dropped
/// midway (client gone): the file on disk and the map in memory must agree.
async fn to_completion<T: Send + 'static>(
    work: impl std::future::Future<Output = Result<T, Problem>> + Send + 'static,
) -> Result<T, Problem> {
    tokio::spawn(work)
        .await
        .map_err(|e| Problem::internal(format!("store task failed: {e}")))?
}
