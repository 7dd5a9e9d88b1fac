#!/usr/bin/env bash
# Renders the Kubernetes manifests (kubectl kustomize: deploy/k8s/base and overlays/tls) and
# validates every object offline against the Kubernetes schema (validate.mjs: kubernetes-models'
# validators, and tsc for unknown fields, which `kubectl --local` would drop silently). Then two
# deliberately broken copies (an unknown field, a wrong type) must be refused, naming the object.
# Installs its npm packages (package-lock.json) into WORK_DIR. Prints "k8s: PASSED" at the end.
# Usage: deploy/k8s/validate/validate.sh [WORK_DIR]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
k8s=$(dirname "$here")
work=${1:-$(mktemp -d /tmp/aquavis-k8s.XXXXXX)}
mkdir -p "$work"
cp "$here/package.json" "$here/package-lock.json" "$here/validate.mjs" "$work/"
(cd "$work" && npm ci --no-audit --no-fund --loglevel=error >/dev/null)
for k in base overlays/tls; do
  kubectl kustomize "$k8s/$k" >"$work/rendered.yaml"
  if ! node "$work/validate.mjs" <"$work/rendered.yaml" >"$work/report.txt"; then
    cat "$work/report.txt"; echo "k8s: FAILED: $k"; exit 1
  fi
  echo "k8s: $k: $(tail -1 "$work/report.txt")"
done
# The validation can fail: a misspelt field and a wrong type, each in a copy.
for broken in 's/maxSurge: 1/maxSurges: 1/' 's/replicas: 2/replicas: "two"/'; do
  rm -rf "$work/broken" && cp -r "$k8s" "$work/broken"
  sed -i "$broken" "$work/broken/base/deployment.yaml"
  kubectl kustomize "$work/broken/overlays/tls" >"$work/rendered.yaml"
  if node "$work/validate.mjs" <"$work/rendered.yaml" >"$work/report.txt"; then
    echo "k8s: FAILED: a copy with '$broken' validated"; exit 1
  fi
  echo "k8s: refused ($broken): $(grep -m1 INVALID "$work/report.txt")"
done
echo "k8s: PASSED"
