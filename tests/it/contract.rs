//! The committed `openapi.yaml` is exactly what the code generates, and every route the
//! router answers is in it: the contract cannot drift from the implementation.

use crate::common::server::{config, scratch, start};

const COMMITTED: &str = include_str!("../../openapi.yaml");

#[test]
fn the_committed_contract_is_the_generated_one() {
    let generated = aeroelm::http::openapi::yaml();
    assert!(
        generated == COMMITTED,
        "openapi.yaml is stale: run `cargo run -- openapi > openapi.yaml` and commit it"
    );
}

#[test]
fn every_operation_is_named_and_served() {
    let doc = aeroelm::http::openapi::contract();
    let dir = scratch("contract");
    let s = start(&dir, config(None, 1 << 20));
    let mut seen = std::collections::BTreeSet::new();
    for (path, item) in &doc.paths.paths {
        let ops = [
            ("GET", &item.get),
            ("POST", &item.post),
            ("DELETE", &item.delete),
        ];
        for (method, op) in ops {
            let Some(op) = op else { continue };
            let id = op.operation_id.clone().expect("every operation has an id");
            assert!(seen.insert(id.clone()), "operation id {id} twice");
            // The documented route exists: anything but the router's 404 / 405 fallbacks.
            let url = path.replace("{id}", "flat-plate");
            let body = (method == "POST").then_some("{}");
            let (st, _, text) = s.call(method, &url, body, &[("content-type", "application/json")]);
            assert!(
                !text.contains("no such route") && st != 405,
                "{method} {path} is documented but not routed: {st} {text}"
            );
        }
    }
    assert!(seen.len() >= 18, "{} operations", seen.len());
    // The served contract is the generated one.
    let (st, ct, text) = s.call("GET", "/openapi.yaml", None, &[]);
    assert_eq!((st, ct.as_str()), (200, "application/yaml"));
    assert_eq!(text, COMMITTED);
    let _ = std::fs::remove_dir_all(&dir);
}
