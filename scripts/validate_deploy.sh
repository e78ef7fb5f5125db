#!/usr/bin/env bash
# Validates the deployment files offline: the Kubernetes manifests against the
# Kubernetes API schemas (kubernetes-validate, strict: unknown fields fail), the compose
# file against the Compose specification (check-jsonschema's vendored schema).
# Needs both on PATH (`.ci/run` installs the pinned versions into its venv).
set -euo pipefail
cd "$(dirname "$0")/.."
kubernetes-validate --strict --kubernetes-version "${KUBERNETES_VERSION:-1.30.0}" deploy/kubernetes/*.yaml
check-jsonschema --builtin-schema vendor.compose-spec deploy/compose/compose.yaml
