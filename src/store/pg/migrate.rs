//! Schema migrations: the files of `migrations/`, compiled in, applied in order at start.
//!
//! Safe when several replicas start at once: the whole run holds one transaction-scoped
//! advisory lock, taken before anything else, so the second replica waits, then finds
//! every migration applied. A migration and its bookkeeping row commit together.

use super::StoreError;

/// `(version, name, sql)`, in order. Never edit an applied migration: add one.
const MIGRATIONS: &[(i32, &str, &str)] = &[
    (
        1,
        "models",
        include_str!("../../../migrations/0001_models.sql"),
    ),
    (2, "jobs", include_str!("../../../migrations/0002_jobs.sql")),
    (
        3,
        "seeded",
        include_str!("../../../migrations/0003_seeded.sql"),
    ),
];

/// Advisory lock key of the migration run ("aeroelm" in ASCII, truncated).
const LOCK: i64 = 0x0061_6572_6f65_6c6d;

pub(super) async fn apply(c: &mut deadpool_postgres::Object) -> Result<(), StoreError> {
    let tx = c.transaction().await?;
    tx.execute("SELECT pg_advisory_xact_lock($1)", &[&LOCK])
        .await?;
    tx.batch_execute(
        "CREATE TABLE IF NOT EXISTS aeroelm_migrations (\
         version integer PRIMARY KEY, name text NOT NULL, \
         applied_at timestamptz NOT NULL DEFAULT now())",
    )
    .await?;
    let applied: Vec<i32> = tx
        .query("SELECT version FROM aeroelm_migrations", &[])
        .await?
        .iter()
        .map(|r| r.get(0))
        .collect();
    if let Some(newer) = applied.iter().find(|v| **v > MIGRATIONS.len() as i32) {
        return Err(StoreError::Io(format!(
            "the database has schema migration {newer}, newer than this build knows: \
             run a newer aeroelm"
        )));
    }
    for (version, name, sql) in MIGRATIONS {
        if applied.contains(version) {
            continue;
        }
        tx.batch_execute(sql).await?;
        tx.execute(
            "INSERT INTO aeroelm_migrations (version, name) VALUES ($1, $2)",
            &[version, name],
        )
        .await?;
        tracing::info!(version, name, "applied schema migration");
    }
    tx.commit().await?;
    Ok(())
}
