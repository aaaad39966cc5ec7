#!/usr/bin/env bash
# Makes what a TLS fleet of virtual stages needs, with openssl, into OUT_DIR:
#   ca.crt ca.key          a private CA (keep ca.key offline; clients need ca.crt)
#   tls.crt tls.key        the stages' server certificate, for every name a
#                          client or probe dials: shuttle-stage-N.shuttle-stage
#                          [.NAMESPACE[.svc[.cluster.local]]], localhost, 127.0.0.1
#   observe operate        one bearer token per role (48 hex digits each)
#   secrets.yaml           the two Secrets the StatefulSet mounts:
#                          shuttle-stage-tls (tls.crt, tls.key, ca.crt) and
#                          shuttle-stage-tokens (observe, operate)
#
#   deploy/k8s/make-secrets.sh OUT_DIR [NAMESPACE]    (NAMESPACE default: default)
#   kubectl apply -n NAMESPACE -f OUT_DIR/secrets.yaml && kubectl apply -k deploy/k8s -n NAMESPACE
#
# secrets.yaml holds the private key and the tokens: never commit it.
set -euo pipefail
out=${1:?usage: $0 OUT_DIR [NAMESPACE]}
ns=${2:-default}
days=${SHUTTLE_CERT_DAYS:-825}
mkdir -p "$out"
cd "$out"
umask 077
openssl req -x509 -newkey rsa:3072 -nodes -keyout ca.key -out ca.crt -days "$days" \
  -subj "/CN=shuttle-stage CA" 2> /dev/null
san="DNS:shuttle-stage,DNS:*.shuttle-stage,DNS:*.shuttle-stage.$ns,DNS:*.shuttle-stage.$ns.svc"
san="$san,DNS:*.shuttle-stage.$ns.svc.cluster.local,DNS:localhost,IP:127.0.0.1"
openssl req -newkey rsa:3072 -nodes -keyout tls.key -out tls.csr -subj "/CN=shuttle-stage" 2> /dev/null
printf 'subjectAltName=%s\nextendedKeyUsage=serverAuth\n' "$san" > tls.ext
openssl x509 -req -in tls.csr -CA ca.crt -CAkey ca.key -CAcreateserial -out tls.crt \
  -days "$days" -extfile tls.ext 2> /dev/null
rm -f tls.csr tls.ext ca.srl
openssl rand -hex 24 > observe
openssl rand -hex 24 > operate
b64() { base64 -w0 < "$1"; }
cat > secrets.yaml <<YAML
# Made by deploy/k8s/make-secrets.sh for namespace $ns. Holds a private key
# and tokens: apply it, never commit it.
apiVersion: v1
kind: Secret
metadata:
  name: shuttle-stage-tls
  labels:
    app.kubernetes.io/part-of: shuttle
type: kubernetes.io/tls
data:
  tls.crt: $(b64 tls.crt)
  tls.key: $(b64 tls.key)
  ca.crt: $(b64 ca.crt)
---
apiVersion: v1
kind: Secret
metadata:
  name: shuttle-stage-tokens
  labels:
    app.kubernetes.io/part-of: shuttle
type: Opaque
data:
  observe: $(b64 observe)
  operate: $(b64 operate)
YAML
openssl verify -CAfile ca.crt tls.crt > /dev/null
echo "make-secrets: $out/secrets.yaml (CA $out/ca.crt, tokens $out/observe and $out/operate)"
