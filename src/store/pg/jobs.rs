//! The shared job table: submitted by any replica, taken by whichever has a free worker
//! (`FOR UPDATE SKIP LOCKED`), kept alive by its owner's heartbeat.
//!
//! Invariants: a job is owned by the replica that took it and only its owner moves it
//! out of `running`, except the reaper, which fails a job whose owner has not
//! heartbeated within the timeout (the owner is presumed dead; a late finish by it then
//! changes nothing). A finished job never changes again; it is removed after the
//! retention time.

use super::{OP_TIMEOUT, PgStore, bounded};
use crate::store::StoreError;
use serde_json::Value;
use std::time::Duration;
use tokio_postgres::Row;

/// Channel notified when a job is queued (payload: its id): free workers wake up.
pub const QUEUED_CHANNEL: &str = "aeroelm_jobs";
/// Channel notified with a job id when its cancellation is requested.
pub const CANCEL_CHANNEL: &str = "aeroelm_job_cancel";

/// A job as stored.
#[derive(Debug, Clone)]
pub struct JobRow {
    /// Id.
    pub id: String,
    /// What it does (the API's kind name).
    pub kind: String,
    /// queued | running | succeeded | failed | cancelled.
    pub status: String,
    /// In [0, 1].
    pub progress: f64,
    /// RFC 3339 (UTC).
    pub created_at: String,
    /// The answer of a succeeded job.
    pub result: Option<Value>,
    /// The problem of a failed job.
    pub problem: Option<Value>,
    /// The replica that took it.
    pub owner: Option<String>,
}

/// A request to run as a job, as it arrived.
#[derive(Debug, Clone)]
pub struct Submitted {
    /// What it does.
    pub kind: String,
    /// HTTP method.
    pub method: String,
    /// Path and query.
    pub target: String,
    /// Its `Content-Type`.
    pub content_type: Option<String>,
    /// Its body.
    pub body: Vec<u8>,
}

/// A job taken by this replica: its id, creation time and request.
#[derive(Debug, Clone)]
pub struct Claimed {
    /// Id.
    pub id: String,
    /// RFC 3339 creation time.
    pub created_at: String,
    /// The request.
    pub request: Submitted,
}

const COLUMNS: &str = "id, kind, status, progress, \
    to_char(created_at AT TIME ZONE 'UTC', 'YYYY-MM-DD\"T\"HH24:MI:SS\"Z\"'), result, problem, owner";

fn job_row(r: &Row) -> JobRow {
    JobRow {
        id: r.get(0),
        kind: r.get(1),
        status: r.get(2),
        progress: r.get(3),
        created_at: r.get(4),
        result: r.get(5),
        problem: r.get(6),
        owner: r.get(7),
    }
}

impl PgStore {
    /// Queues `job` unless `max_queued` jobs already wait (then None), and wakes the
    /// replicas' free workers.
    pub async fn submit_job(
        &self,
        job: &Submitted,
        max_queued: i64,
    ) -> Result<Option<JobRow>, StoreError> {
        bounded(OP_TIMEOUT, async {
            let c = self.client().await?;
            let sql = format!(
                "WITH q AS (SELECT count(*) AS n FROM jobs WHERE status = 'queued') \
                 INSERT INTO jobs (id, kind, status, method, target, content_type, body) \
                 SELECT 'job-' || substr(replace(gen_random_uuid()::text, '-', ''), 1, 20), \
                 $1, 'queued', $2, $3, $4, $5 FROM q WHERE q.n < $6 RETURNING {COLUMNS}"
            );
            let row = c
                .query_opt(
                    &sql,
                    &[
                        &job.kind,
                        &job.method,
                        &job.target,
                        &job.content_type,
                        &job.body,
                        &max_queued,
                    ],
                )
                .await?;
            if let Some(r) = &row {
                let id: String = r.get(0);
                c.execute("SELECT pg_notify($1, $2)", &[&QUEUED_CHANNEL, &id])
                    .await?;
            }
            Ok(row.as_ref().map(job_row))
        })
        .await
    }

    /// One job.
    pub async fn job(&self, id: &str) -> Result<Option<JobRow>, StoreError> {
        bounded(OP_TIMEOUT, async {
            let sql = format!("SELECT {COLUMNS} FROM jobs WHERE id = $1");
            let row = self.client().await?.query_opt(&sql, &[&id]).await?;
            Ok(row.as_ref().map(job_row))
        })
        .await
    }

    /// The newest `limit` jobs, newest first.
    pub async fn jobs(&self, limit: i64) -> Result<Vec<JobRow>, StoreError> {
        bounded(OP_TIMEOUT, async {
            let sql = format!("SELECT {COLUMNS} FROM jobs ORDER BY seq DESC LIMIT $1");
            let rows = self.client().await?.query(&sql, &[&limit]).await?;
            Ok(rows.iter().map(job_row).collect())
        })
        .await
    }

    /// Jobs queued and running, over every replica.
    pub async fn job_counts(&self) -> Result<(i64, i64), StoreError> {
        bounded(OP_TIMEOUT, async {
            let r = self
                .client()
                .await?
                .query_one(
                    "SELECT count(*) FILTER (WHERE status = 'queued'), \
                     count(*) FILTER (WHERE status = 'running') FROM jobs \
                     WHERE status IN ('queued', 'running')",
                    &[],
                )
                .await?;
            Ok((r.get(0), r.get(1)))
        })
        .await
    }

    /// Requests cancellation: a queued job is cancelled at once; a running one is flagged
    /// and its owner notified. None when there is no such job.
    pub async fn cancel_job(&self, id: &str) -> Result<Option<JobRow>, StoreError> {
        bounded(OP_TIMEOUT, async {
            let c = self.client().await?;
            let sql = format!(
                "UPDATE jobs SET cancel_requested = status IN ('queued', 'running'), \
                 status = CASE WHEN status = 'queued' THEN 'cancelled' ELSE status END, \
                 finished_at = CASE WHEN status = 'queued' THEN now() ELSE finished_at END \
                 WHERE id = $1 RETURNING {COLUMNS}"
            );
            let row = c.query_opt(&sql, &[&id]).await?;
            if row.is_some() {
                c.execute("SELECT pg_notify($1, $2)", &[&CANCEL_CHANNEL, &id])
                    .await?;
            }
            Ok(row.as_ref().map(job_row))
        })
        .await
    }

    /// Takes the oldest queued job for `owner`, or None. Concurrent claimers skip each
    /// other's locked rows, so every job is taken once.
    pub async fn claim_job(&self, owner: &str) -> Result<Option<Claimed>, StoreError> {
        bounded(OP_TIMEOUT, async {
            let row = self
                .client()
                .await?
                .query_opt(
                    "UPDATE jobs SET status = 'running', owner = $1, heartbeat_at = now() \
                     WHERE id = (SELECT id FROM jobs WHERE status = 'queued' ORDER BY seq \
                     FOR UPDATE SKIP LOCKED LIMIT 1) \
                     RETURNING id, to_char(created_at AT TIME ZONE 'UTC', \
                     'YYYY-MM-DD\"T\"HH24:MI:SS\"Z\"'), kind, method, target, content_type, body",
                    &[&owner],
                )
                .await?;
            Ok(row.map(|r| Claimed {
                id: r.get(0),
                created_at: r.get(1),
                request: Submitted {
                    kind: r.get(2),
                    method: r.get(3),
                    target: r.get(4),
                    content_type: r.get(5),
                    body: r.get(6),
                },
            }))
        })
        .await
    }

    /// Renews `owner`'s running jobs (with their progress); answers the ids among them
    /// whose cancellation was requested.
    pub async fn heartbeat(
        &self,
        owner: &str,
        running: &[(String, f64)],
    ) -> Result<Vec<String>, StoreError> {
        if running.is_empty() {
            return Ok(Vec::new());
        }
        let (ids, progress): (Vec<String>, Vec<f64>) = running.iter().cloned().unzip();
        bounded(OP_TIMEOUT, async {
            let rows = self
                .client()
                .await?
                .query(
                    "UPDATE jobs SET heartbeat_at = now(), progress = p.progress \
                     FROM unnest($2::text[], $3::float8[]) AS p(id, progress) \
                     WHERE jobs.id = p.id AND owner = $1 AND status = 'running' \
                     RETURNING jobs.id, cancel_requested",
                    &[&owner, &ids, &progress],
                )
                .await?;
            Ok(rows
                .iter()
                .filter(|r| r.get::<_, bool>(1))
                .map(|r| r.get(0))
                .collect())
        })
        .await
    }

    /// Records a job's outcome (`status` succeeded | failed | cancelled); false when the
    /// job is no longer this owner's to finish (the reaper failed it meanwhile).
    pub async fn finish_job(
        &self,
        id: &str,
        owner: &str,
        status: &str,
        result: Option<&Value>,
        problem: Option<&Value>,
    ) -> Result<bool, StoreError> {
        bounded(OP_TIMEOUT, async {
            let n = self
                .client()
                .await?
                .execute(
                    "UPDATE jobs SET status = $3, result = $4, problem = $5, finished_at = now(), \
                     progress = CASE WHEN $3 = 'succeeded' THEN 1 ELSE progress END \
                     WHERE id = $1 AND owner = $2 AND status = 'running'",
                    &[&id, &owner, &status, &result, &problem],
                )
                .await?;
            Ok(n == 1)
        })
        .await
    }

    /// Fails every running job whose owner has not heartbeated within `timeout`, with
    /// `problem` (its `detail` is replaced by one naming the owner), and removes jobs
    /// finished more than `retention` ago. Answers (failed, removed).
    pub async fn reap(
        &self,
        timeout: Duration,
        retention: Duration,
        problem: &Value,
    ) -> Result<(u64, u64), StoreError> {
        let (timeout_s, retention_s) = (timeout.as_secs_f64(), retention.as_secs_f64());
        bounded(OP_TIMEOUT, async {
            let c = self.client().await?;
            let failed = c
                .execute(
                    "UPDATE jobs SET status = 'failed', finished_at = now(), \
                     problem = jsonb_set($2::jsonb, '{detail}', to_jsonb(format( \
                     'replica %s, which was running this job, sent no heartbeat for %s s \
                     (it stopped or lost the database); the job did not finish: submit it again', \
                     owner, $1::float8))) \
                     WHERE status = 'running' AND heartbeat_at < now() - make_interval(secs => $1)",
                    &[&timeout_s, &problem],
                )
                .await?;
            let removed = c
                .execute(
                    "DELETE FROM jobs WHERE finished_at < now() - make_interval(secs => $1)",
                    &[&retention_s],
                )
                .await?;
            Ok((failed, removed))
        })
        .await
    }
}
