#!/usr/bin/env bash
# The deployment files as a cluster would take them: deploy/k8s.yaml against the Kubernetes
# schemas (kubernetes-validate, strict: unknown fields refused) and the restricted Pod Security
# Standard with this project's own rules (scripts/deploy_check.py, which also shows each rule
# failing on a broken copy); deploy/compose.yaml's limits. Installs its tools into .tools/deploy.
set -euo pipefail
cd "$(dirname "$0")/.."
venv=.tools/deploy
if [ ! -x "$venv/bin/kubernetes-validate" ]; then
  python3 -m venv "$venv"
  "$venv/bin/pip" install -q 'kubernetes-validate==1.37.0' 'PyYAML>=6,<7'
fi
"$venv/bin/kubernetes-validate" --strict --quiet deploy/k8s.yaml
echo "deploy-check: deploy/k8s.yaml passes the Kubernetes 1.37 schemas (strict)"
"$venv/bin/python" scripts/deploy_check.py --self-test deploy/k8s.yaml deploy/compose.yaml
