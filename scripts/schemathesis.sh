#!/usr/bin/env bash
# Schema conformance: runs schemathesis (PyPI) against openapi.yaml and a server started
# here on a scratch copy of the bundled model. Needs `pip install schemathesis`.
# Usage: scripts/schemathesis.sh [max-examples per operation, default 30]
set -euo pipefail
cd "$(dirname "$0")/.."
examples=${1:-30}
port=18765
models=$(mktemp -d)
cp models/flat-plate.aeroelm "$models/"
cargo build --release --quiet
./target/release/aeroelm serve --addr 127.0.0.1:$port --models "$models" > "$models/server.log" 2>&1 &
pid=$!
trap 'kill $pid 2>/dev/null; rm -rf "$models"' EXIT
for _ in $(seq 50); do curl -sf "http://127.0.0.1:$port/health/ready" > /dev/null && break; sleep 0.1; done
# The coverage phase is skipped: with Python 3.11 it trips an internal Hypothesis error
# ("AST constructor recursion depth mismatch") unrelated to the API.
schemathesis run openapi.yaml --url "http://127.0.0.1:$port" --max-examples "$examples" \
  --phases examples,fuzzing,stateful --workers 2 \
  --checks not_a_server_error,response_schema_conformance,status_code_conformance,content_type_conformance
