//! Several replicas on one database: what they share and how each learns of it.
//!
//! - Models: a commit or delete notifies [`MODELS_CHANNEL`]; every replica listens
//!   (`listen`) and re-syncs: it compares the database's latest versions with what it
//!   holds (by commit sequence number) and reads the changed ones. A tick every `TICK`
//!   does the same, healing any missed notification; that query is also the database
//!   health check that readiness reports.
//! - Jobs (`queue`): submitted to the shared table by any replica, taken by whichever
//!   has a free worker, run as the request that arrived, renewed by heartbeats.
//!
//! Invariant: this replica's in-memory models only ever move to what the database holds
//! (a re-sync reads the committed rows); re-syncs are serialised, so an older read never
//! replaces a newer one.

mod listen;
mod queue;

use super::jobs::Job;
use super::state::{AppState, Models};
use crate::store::pg::{Head, MODELS_CHANNEL, PgStore};
use crate::store::{Skipped, StoreError};
use axum::Router;
use std::collections::HashMap;
use std::sync::{Arc, Mutex, RwLock};
use std::time::{Duration, Instant};
use tokio::sync::Notify;

/// How often a replica re-syncs its models, checks the database, and reaps dead jobs.
const TICK: Duration = Duration::from_secs(1);

/// Settings of a replica.
#[derive(Debug, Clone)]
pub struct ReplicaOptions {
    /// This replica's name in the job table (`owner`): host name and process id.
    pub replica: String,
    /// A running job whose owner has not heartbeated for this long is failed.
    pub heartbeat_timeout: Duration,
    /// How long finished jobs stay visible.
    pub job_retention: Duration,
}

/// Models a replica brings in its folder (the image's bundled ones), imported into the
/// database once per id, ever (see `PgStore::seed`).
pub type Seeds = Vec<crate::store::StoredModel>;

/// What this replica shares with the others, and its view of them.
pub struct Shared {
    db: PgStore,
    options: ReplicaOptions,
    /// Why the database is unusable now (None: it answered the last check).
    fault: RwLock<Option<String>>,
    /// Commit sequence number of each model held; its lock serialises re-syncs.
    seen: tokio::sync::Mutex<HashMap<String, i64>>,
    /// Jobs of the shared queue running here.
    running: Mutex<HashMap<String, Arc<Job>>>,
    /// Woken when a job is queued.
    wake: Notify,
    seeds: Seeds,
    /// Models whose latest version is unreadable (by id).
    skipped: RwLock<Vec<Skipped>>,
    /// Since when the database has answered without a break.
    reachable_since: Mutex<Option<Instant>>,
}

impl Shared {
    /// The shared state of a replica on `db`.
    pub fn new(db: PgStore, options: ReplicaOptions, seeds: Seeds) -> Self {
        Self {
            seeds,
            skipped: RwLock::new(Vec::new()),
            reachable_since: Mutex::new(None),
            db,
            options,
            fault: RwLock::new(Some("the database has not been reached yet".into())),
            seen: tokio::sync::Mutex::new(HashMap::new()),
            running: Mutex::new(HashMap::new()),
            wake: Notify::new(),
        }
    }

    /// Why the database is unusable now, if it is.
    pub fn database_fault(&self) -> Option<String> {
        self.fault.read().expect("lock").clone()
    }

    fn set_fault(&self, fault: Option<String>) {
        let mut f = self.fault.write().expect("lock");
        match (&*f, &fault) {
            (None, Some(e)) => tracing::warn!(error = %e, "database unavailable: not ready"),
            (Some(_), None) => {
                tracing::info!("database reachable: ready");
                *self.reachable_since.lock().expect("lock") = Some(Instant::now());
            }
            _ => {}
        }
        *f = fault;
    }

    /// Whether this replica has reached the database for a whole heartbeat timeout: only
    /// then is a stale heartbeat evidence of a dead owner rather than of the outage this
    /// replica (and the owner) just came back from.
    fn may_reap(&self) -> bool {
        self.fault.read().expect("lock").is_none()
            && (self.reachable_since.lock().expect("lock"))
                .is_some_and(|t| t.elapsed() >= self.options.heartbeat_timeout)
    }

    /// Migrates the schema, imports the seeds, and reads every model, retrying until the
    /// database answers.
    pub(super) async fn load(&self, st: &AppState) {
        loop {
            let out = async {
                self.db.migrate().await?;
                for m in &self.seeds {
                    if self.db.seed(m).await? {
                        tracing::info!(model = %m.id, "imported from the models folder");
                    }
                }
                self.resync(&st.models).await
            }
            .await;
            match out {
                Ok(()) => return,
                Err(e) => {
                    self.set_fault(Some(e.to_string()));
                    tokio::time::sleep(TICK).await;
                }
            }
        }
    }

    /// Brings `models` to the database's latest versions: on a notification, on the
    /// tick (the health check too), before a job, after a commit conflict. Only models
    /// whose commit sequence number changed are read.
    pub async fn resync(&self, models: &Models) -> Result<(), StoreError> {
        let mut seen = self.seen.lock().await;
        let heads: HashMap<String, Head> = self.db.heads().await?.into_iter().collect();
        self.set_fault(None);
        for id in models.ids() {
            if !heads.contains_key(&id) {
                models.remove(&id);
                seen.remove(&id);
            }
        }
        let mut skipped = self.skipped.write().expect("lock").clone();
        skipped.retain(|s| heads.contains_key(&s.file));
        for (id, head) in heads {
            if seen.get(&id) == Some(&head.seq) {
                continue;
            }
            match self.db.fetch(&id, Some(head.version)).await {
                Ok(Some((m, h))) => {
                    models.put(m);
                    seen.insert(id.clone(), h.seq);
                    skipped.retain(|s| s.file != id);
                }
                Ok(None) => {
                    models.remove(&id);
                    seen.remove(&id);
                }
                Err(e @ StoreError::Unavailable(_)) => return Err(e),
                // A damaged row is this model's problem, not the replica's: it is
                // listed by readiness and not read again until a new version lands.
                Err(e) => {
                    tracing::warn!(model = %id, error = %e, "model skipped");
                    seen.insert(id.clone(), head.seq);
                    skipped.retain(|s| s.file != id);
                    skipped.push(Skipped {
                        file: id,
                        reason: e.to_string(),
                    });
                }
            }
        }
        *self.skipped.write().expect("lock") = skipped;
        Ok(())
    }

    /// Models whose latest version could not be read, with the reasons.
    pub fn skipped(&self) -> Vec<Skipped> {
        self.skipped.read().expect("lock").clone()
    }

    /// Starts the replica's background work: the listener, the tick (re-sync, health,
    /// reaper), the job runner and the heartbeat. `app` runs the jobs' requests.
    pub fn start(self: &Arc<Self>, st: Arc<AppState>, app: Router) {
        tokio::spawn(listen::listen(self.clone(), st.clone()));
        tokio::spawn(queue::run_jobs(self.clone(), st.clone(), app));
        tokio::spawn(queue::heartbeat(self.clone()));
        let shared = self.clone();
        tokio::spawn(async move {
            loop {
                tokio::time::sleep(TICK).await;
                if let Err(e) = shared.resync(&st.models).await {
                    shared.set_fault(Some(e.to_string()));
                    continue;
                }
                shared.reap().await;
            }
        });
    }

    /// What a notification on `channel` means here.
    async fn notified(&self, st: &AppState, channel: &str, payload: &str) {
        match channel {
            MODELS_CHANNEL => {
                if let Err(e) = self.resync(&st.models).await {
                    tracing::warn!(model = payload, error = %e, "re-sync failed; the tick retries");
                }
            }
            crate::store::pg::jobs::QUEUED_CHANNEL => self.wake.notify_one(),
            crate::store::pg::jobs::CANCEL_CHANNEL => self.cancel_here(payload),
            _ => {}
        }
    }
}
