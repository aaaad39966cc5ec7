#!/usr/bin/env bash
# Checks deploy/k8s without a cluster:
#   1. yamllint with deploy/k8s/yamllint.yaml;
#   2. the structural check (check_manifests.py, python3-yaml), and
#      `kubectl kustomize` when kubectl is installed (it needs no cluster);
#   3. that the structural check catches broken manifests (mutated copies);
#   4. make-secrets.sh makes a CA, the server certificate and the tokens, and
#      the Secrets it writes hold what the StatefulSet mounts;
#   5. when a shuttled is built (build/server/shuttled, or $1): it starts with
#      the ConfigMap's shuttled.yaml and the Secrets' certificate and tokens,
#      as the entrypoint gives them, and answers grpc.health.v1 over TLS as
#      the probes ask it (on 127.0.0.1 here, a free port); plaintext fails.
#
#   deploy/k8s/check.sh [SHUTTLED]
set -euo pipefail
cd "$(dirname "$0")/../.."
PY=/usr/bin/python3   # Debian's, with python3-yaml and python3-grpcio

missing=()
command -v yamllint > /dev/null || missing+=(yamllint)
"$PY" -c 'import yaml' 2> /dev/null || missing+=(python3-yaml)
if ((${#missing[@]})); then
  SUDO=""; [[ $(id -u) -ne 0 ]] && SUDO=sudo
  $SUDO apt-get update -qq && DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq "${missing[@]}" > /dev/null
fi

yamllint --strict -c deploy/k8s/yamllint.yaml deploy/k8s
echo "k8s-check: yamllint ok ($(yamllint --version))"
"$PY" deploy/k8s/check_manifests.py deploy/k8s
if command -v kubectl > /dev/null; then   # optional: kustomize renders offline
  kubectl kustomize deploy/k8s > /dev/null && echo "k8s-check: kubectl kustomize ok"
fi

# 3. Each mutation must make the structural check fail.
tmp=$(mktemp -d)
server_pid=""
cleanup() {
  [[ -n $server_pid ]] && kill "$server_pid" 2> /dev/null && wait "$server_pid" 2> /dev/null
  rm -rf "$tmp"
}
trap cleanup EXIT
mutations=(
  "service.yaml|clusterIP: None|clusterIP: 10.0.0.1"
  "statefulset.yaml|serviceName: shuttle-stage|serviceName: other"
  "statefulset.yaml|      app.kubernetes.io/name: shuttle-stage\n  template|      app.kubernetes.io/name: other\n  template"
  "statefulset.yaml|          readinessProbe:\n            exec:|          readinessProbe:\n            grpc:\n              port: 50051\n            exek:"
  "statefulset.yaml|          livenessProbe:\n            exec:\n              command: [\"/usr/local/bin/shuttle-health\"]|          livenessProbe:\n            exec:\n              command: [\"/bin/true\"]"
  "statefulset.yaml|            - name: SHUTTLE_ALLOW_INSECURE_REMOTE\n              value: \"0\"|            - name: SHUTTLE_ALLOW_INSECURE_REMOTE\n              value: \"1\""
  "statefulset.yaml|            secretName: shuttle-stage-tls|            secretName: other-tls"
  "statefulset.yaml|              mountPath: /etc/shuttle-tokens|              mountPath: /etc/other-tokens"
  "statefulset.yaml|            limits:|            limitz:"
  "statefulset.yaml|            name: shuttle-stage-config|            name: wrong-config"
  "statefulset.yaml|              mountPath: /etc/shuttle|              mountPath: /etc/other"
  "configmap.yaml|clock: realtime|clock: accelerated"
  "statefulset.yaml|              value: \"0.0.0.0:9464\"|              value: \"127.0.0.1:9464\""
  "statefulset.yaml|        prometheus.io/port: \"9464\"|        prometheus.io/port: \"9090\""
  "networkpolicy.yaml|        - port: 9464|        - port: 9090"
  "statefulset.yaml|  volumeClaimTemplates:\n    - metadata:\n        name: runs|  volumeClaimTemplates:\n    - metadata:\n        name: other"
)
caught=0
for m in "${mutations[@]}"; do
  IFS='|' read -r file from to <<< "$m"
  rm -rf "$tmp/k8s" && cp -r deploy/k8s "$tmp/k8s"
  "$PY" - "$tmp/k8s/$file" "$from" "$to" << 'EOF'
import sys
path, old, new = sys.argv[1], sys.argv[2].replace("\\n", "\n"), sys.argv[3].replace("\\n", "\n")
text = open(path).read()
assert old in text, f"mutation source not found in {path}: {old!r}"
open(path, "w").write(text.replace(old, new, 1))
EOF
  if "$PY" deploy/k8s/check_manifests.py "$tmp/k8s" > "$tmp/out" 2>&1; then
    echo "k8s-check: FAILED: the check missed a mutation of $file: $from -> $to" >&2
    exit 1
  fi
  caught=$((caught + 1))
done
echo "k8s-check: the structural check caught all $caught broken variants"

# 4. The Secrets, made as the README says.
deploy/k8s/make-secrets.sh "$tmp/secrets" shuttle > "$tmp/make-secrets.log"
"$PY" -c '
import sys, yaml
docs = {d["metadata"]["name"]: d for d in yaml.safe_load_all(open(sys.argv[1]))}
assert set(docs["shuttle-stage-tls"]["data"]) == {"tls.crt", "tls.key", "ca.crt"}, docs.keys()
assert docs["shuttle-stage-tls"]["type"] == "kubernetes.io/tls"
assert set(docs["shuttle-stage-tokens"]["data"]) == {"observe", "operate"}
' "$tmp/secrets/secrets.yaml"
openssl x509 -in "$tmp/secrets/tls.crt" -noout -ext subjectAltName | grep -q "shuttle-stage.shuttle.svc.cluster.local" ||
  { echo "k8s-check: FAILED: the certificate lacks the pods' DNS names" >&2; exit 1; }
echo "k8s-check: make-secrets.sh: CA, server certificate (verified) and tokens in two Secrets"

# 5. The ConfigMap's config with the Secrets' certificate and tokens, served for real.
shuttled=${1:-build/server/shuttled}
if [[ -x $shuttled ]]; then
  "$PY" -c 'import sys, yaml; d = yaml.safe_load(open(sys.argv[1])); open(sys.argv[2], "w").write(d["data"]["shuttled.yaml"])' \
    deploy/k8s/configmap.yaml "$tmp/shuttled.yaml"
  "$shuttled" --config "$tmp/shuttled.yaml" --listen 127.0.0.1:0 --run-db "$tmp/runs.db" \
    --tls-cert "$tmp/secrets/tls.crt" --tls-key "$tmp/secrets/tls.key" \
    --token-file "observe=$tmp/secrets/observe" --token-file "operate=$tmp/secrets/operate" > "$tmp/log" 2>&1 &
  server_pid=$!
  for _ in $(seq 50); do grep -q "listening on" "$tmp/log" && break; sleep 0.1; done
  port=$(sed -n 's/^shuttled listening on .*:\([0-9]*\)$/\1/p' "$tmp/log")
  [[ -n $port ]] || { cat "$tmp/log" >&2; echo "k8s-check: FAILED: shuttled with the ConfigMap config" >&2; exit 1; }
  SHUTTLE_TLS_DIR="$tmp/secrets" "$PY" deploy/container/health.py "127.0.0.1:$port" |
    sed 's/^/k8s-check: ConfigMap config over TLS: /'
  if SHUTTLE_TLS_DIR=/nonexistent "$PY" deploy/container/health.py "127.0.0.1:$port" > /dev/null 2>&1; then
    echo "k8s-check: FAILED: the TLS server answered plaintext" >&2; exit 1
  fi
else
  echo "k8s-check: (no $shuttled: skipped serving the ConfigMap config)"
fi
echo "k8s-check: PASS"
