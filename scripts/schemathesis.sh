#!/usr/bin/env bash
# Schema conformance (issue 6): schemathesis (PyPI) against openapi.yaml and a server started
# here on a scratch copy of the bundled model; every phase, and the checks for server errors,
# response schemas, documented status codes and content types. Exits non-zero on a failure.
# Usage: scripts/schemathesis.sh [max-examples per operation, default 30]
# Environment: AEROELM_PROFILE=release|dev (default release; CI uses the dev build that
# `cargo test` just made), SCHEMATHESIS_SEED (default 1, for a reproducible run).
# Needs `schemathesis` on PATH (`.ci/run` installs the pinned version into a venv).
set -euo pipefail
cd "$(dirname "$0")/.."
examples=${1:-30}
case "${AEROELM_PROFILE:-release}" in
  release) cargo build --release --quiet; bin=target/release/aeroelm ;;
  dev) cargo build --quiet; bin=target/debug/aeroelm ;;
  *) echo "AEROELM_PROFILE must be release or dev" >&2; exit 2 ;;
esac
port=$(python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
models=$(mktemp -d)
cp models/flat-plate.aeroelm "$models/"
"$bin" serve --addr "127.0.0.1:$port" --models "$models" > "$models/server.log" 2>&1 &
pid=$!
trap 'kill $pid 2>/dev/null; wait $pid 2>/dev/null; rm -rf "$models"' EXIT
for _ in $(seq 100); do
  python3 -c "import urllib.request as u; u.urlopen('http://127.0.0.1:$port/health/ready', timeout=1)" \
    2> /dev/null && break
  sleep 0.1
done
checks=not_a_server_error,response_schema_conformance,status_code_conformance,content_type_conformance
run() {
  schemathesis run openapi.yaml --url "http://127.0.0.1:$port" --max-examples "$examples" \
    --seed "${SCHEMATHESIS_SEED:-1}" --checks "$checks" "$@"
}
# One worker: with two, Hypothesis's source cache raised an internal KeyError in the
# coverage phase (a tool fault, not an API one, but it fails the run).
run --phases coverage --workers 1
run --phases examples,fuzzing,stateful --workers 1
