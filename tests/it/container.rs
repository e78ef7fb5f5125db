//! The container image's run stage, checked statically (no container engine runs on the
//! development machines): it runs as a non-root numeric user, serves the bundled models
//! from a volume and has a health check that works without curl.

const DOCKERFILE: &str = include_str!("../../Dockerfile");

/// The instructions of the last stage, as (keyword, arguments).
fn run_stage() -> Vec<(String, String)> {
    let lines: Vec<&str> = DOCKERFILE
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty() && !l.starts_with('#'))
        .collect();
    let last_from = lines
        .iter()
        .rposition(|l| l.to_ascii_uppercase().starts_with("FROM "))
        .expect("a FROM line");
    lines[last_from..]
        .iter()
        .map(|l| {
            let (k, a) = l.split_once(' ').unwrap_or((l, ""));
            (k.to_ascii_uppercase(), a.trim().to_string())
        })
        .collect()
}

#[test]
fn the_server_runs_as_a_non_root_user() {
    let stage = run_stage();
    let users: Vec<&str> = stage
        .iter()
        .filter(|(k, _)| k == "USER")
        .map(|(_, a)| a.as_str())
        .collect();
    let user = users.last().expect("the run stage sets USER");
    let uid = user.split(':').next().unwrap();
    assert!(
        uid.parse::<u32>().is_ok_and(|u| u >= 1000),
        "USER {user}: a numeric uid >= 1000 (Kubernetes' runAsNonRoot needs a number)"
    );
    let entry = stage.iter().position(|(k, _)| k == "ENTRYPOINT").unwrap();
    let last_user = stage.iter().rposition(|(k, _)| k == "USER").unwrap();
    assert!(last_user < entry, "USER must come before ENTRYPOINT");
}

#[test]
fn models_are_a_volume_owned_by_that_user_with_a_health_check() {
    let stage = run_stage();
    let has = |k: &str, needle: &str| stage.iter().any(|(a, b)| a == k && b.contains(needle));
    assert!(has("COPY", "--chown=10001:10001 models /app/models"));
    assert!(has("VOLUME", "/app/models"));
    assert!(has("ENV", "AEROELM_MODELS=/app/models"));
    assert!(has("HEALTHCHECK", "\"aeroelm\", \"healthcheck\""));
    assert!(has("EXPOSE", "8080"));
}
