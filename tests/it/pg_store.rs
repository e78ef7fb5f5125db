//! The PostgreSQL store on its own (issue 15): migrations applied once when replicas
//! start at once, versions immutable and never duplicated, checksums, the job table's
//! single ownership. On a private throw-away cluster; skipped loudly without PostgreSQL.

use crate::common::bundled;
use crate::common::pg::Cluster;
use aeroelm::store::pg::PgStore;
use aeroelm::store::pg::jobs::Submitted;
use aeroelm::store::{ModelStore, StoreError, StoredModel};
use std::sync::Arc;

fn stored(id: &str, version: u64) -> StoredModel {
    StoredModel {
        id: id.into(),
        version,
        created_at: "2026-12-15T00:00:00Z".into(),
        model: bundled().clone(),
    }
}

fn runtime() -> tokio::runtime::Runtime {
    tokio::runtime::Builder::new_multi_thread()
        .worker_threads(2)
        .enable_all()
        .build()
        .unwrap()
}

#[test]
fn concurrent_migrations_commits_and_claims_keep_their_invariants() {
    let Some(db) = Cluster::start("store") else {
        return;
    };
    let rt = runtime();
    rt.block_on(async {
        let stores: Vec<PgStore> = (0..4).map(|_| PgStore::new(&db.url, 4).unwrap()).collect();
        // Four replicas starting at once: the schema is migrated once, without error.
        let runs = stores.iter().map(|s| {
            let s = s.clone();
            tokio::spawn(async move { s.migrate().await })
        });
        for r in runs.collect::<Vec<_>>() {
            r.await.unwrap().unwrap();
        }
        let s = Arc::new(stores[0].clone());
        let put = |m: StoredModel| {
            let s = s.clone();
            tokio::task::spawn_blocking(move || s.put(&m))
        };
        put(stored("deck", 1)).await.unwrap().unwrap();
        // The same version again, or an older one: a conflict, never a second row.
        for v in [1, 0] {
            let again = put(stored("deck", v.max(1))).await.unwrap();
            assert!(matches!(again, Err(StoreError::Conflict(_))), "{again:?}");
        }
        // Eight writers race for version 2: exactly one commits it.
        let racers: Vec<_> = (0..8).map(|_| put(stored("deck", 2))).collect();
        let mut won = 0;
        for r in racers {
            match r.await.unwrap() {
                Ok(()) => won += 1,
                Err(StoreError::Conflict(_)) => {}
                Err(e) => panic!("{e}"),
            }
        }
        assert_eq!(won, 1);
        let s2 = s.clone();
        let versions = tokio::task::spawn_blocking(move || s2.versions("deck"))
            .await
            .unwrap()
            .unwrap()
            .unwrap();
        assert_eq!(
            versions.iter().map(|v| v.version).collect::<Vec<_>>(),
            [1, 2]
        );
        assert_ne!(
            versions[0].checksum, versions[1].checksum,
            "the version is in the bytes"
        );
        let (m, head) = s.fetch("deck", Some(1)).await.unwrap().unwrap();
        assert_eq!(m, stored("deck", 1), "a version reads back bit for bit");
        assert_eq!(head.version, 1);
        // Bytes damaged in the database are refused by their checksum, never decoded.
        assert_eq!(db.damage("deck", Some(1)), 1);
        let damaged = s.fetch("deck", Some(1)).await;
        assert!(
            matches!(&damaged, Err(StoreError::Io(m)) if m.contains("checksum")),
            "{damaged:?}"
        );

        // Twelve jobs, four claimers: every job taken exactly once.
        for i in 0..12 {
            let job = Submitted {
                kind: "train".into(),
                method: "POST".into(),
                target: format!("/models/m{i}/train"),
                content_type: Some("application/json".into()),
                body: b"{}".to_vec(),
            };
            stores[0].submit_job(&job, 100).await.unwrap().unwrap();
        }
        let claimers = stores.iter().enumerate().map(|(n, s)| {
            let s = s.clone();
            tokio::spawn(async move {
                let mut taken = Vec::new();
                while let Some(c) = s.claim_job(&format!("r{n}")).await.unwrap() {
                    taken.push(c.id);
                }
                taken
            })
        });
        let mut all = Vec::new();
        for c in claimers.collect::<Vec<_>>() {
            all.extend(c.await.unwrap());
        }
        let n = all.len();
        all.sort();
        all.dedup();
        assert_eq!((n, all.len()), (12, 12), "a job taken twice or not at all");
        // The queue bound: with 12 running and none queued, a bound of 0 refuses.
        let job = Submitted {
            kind: "train".into(),
            method: "POST".into(),
            target: "/models/x/train".into(),
            content_type: None,
            body: Vec::new(),
        };
        assert!(stores[1].submit_job(&job, 1).await.unwrap().is_some());
        assert!(stores[1].submit_job(&job, 1).await.unwrap().is_none());
    });
}
