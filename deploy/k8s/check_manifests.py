#!/usr/bin/python3
"""Structural check of deploy/k8s: the fields that make the fleet work.

    /usr/bin/python3 deploy/k8s/check_manifests.py [DIR]   (default: this file's folder)

Loads every manifest that kustomization.yaml lists (python3-yaml) and checks:
kinds and names; the StatefulSet's selector matches its pod labels and the
Service's selector; serviceName is a headless Service (clusterIP: None) with
the gRPC port; readiness and liveness (and startup) probes run shuttle-health
(gRPC health over TLS); the server gets TLS and tokens from the Secrets
make-secrets.sh makes, and no plaintext remote bind; resources have requests and limits; the
ConfigMap is mounted at /etc/shuttle, referenced by name, holds the file the
container is told to read, and that file is a virtual axis with accelerated
off; a volumeClaimTemplate is mounted at the run-record directory; the pod
runs as non-root; the NetworkPolicy (if any) selects the stage pods and opens
the gRPC port; the metrics: SHUTTLE_METRICS_LISTEN on a wildcard address
at the container's metrics port, the pod's prometheus.io annotations naming
it, the Service and the NetworkPolicy opening it. Prints one line per failed
check and exits 1, else "ok".
"""

import pathlib
import sys

import yaml

GRPC_PORT = 50051
METRICS_PORT = 9464
CONFIG_DIR = "/etc/shuttle"
RUNS_DIR = "/var/lib/shuttle"
HEALTH_PROBE = "/usr/local/bin/shuttle-health"
SECRETS = {"SHUTTLE_TLS_DIR": ("shuttle-stage-tls", {"tls.crt", "tls.key", "ca.crt"}),
           "SHUTTLE_TOKENS_DIR": ("shuttle-stage-tokens", {"observe", "operate"})}

failures = []


def check(condition, what):
    if not condition:
        failures.append(what)
    return bool(condition)


def matches(selector, labels):
    return bool(selector) and all(labels.get(k) == v for k, v in selector.items())


def env_of(container):
    return {e["name"]: e.get("value") for e in container.get("env", [])}


def load(directory):
    kustomization = yaml.safe_load((directory / "kustomization.yaml").read_text())
    docs = []
    for name in kustomization.get("resources", []):
        path = directory / name
        if not check(path.is_file(), f"kustomization: {name} does not exist"):
            continue
        for doc in yaml.safe_load_all(path.read_text()):
            if doc:
                doc["__file__"] = name
                docs.append(doc)
    listed = set(kustomization.get("resources", []))
    for path in sorted(directory.glob("*.yaml")):
        if path.name not in listed | {"kustomization.yaml", "yamllint.yaml"}:
            check(False, f"{path.name}: a manifest not listed in kustomization.yaml")
    return docs


def check_probe(container, kind, ports):
    probe = container.get(kind)
    if not check(probe is not None, f"container {container['name']}: no {kind}"):
        return
    # Native grpc probes speak plaintext only: the TLS server is checked by
    # the image's shuttle-health, which dials the listen port on 127.0.0.1.
    check(set(probe) & {"grpc", "httpGet", "tcpSocket", "exec"} == {"exec"},
          f"{kind}: must be an exec probe of shuttle-health only (got {sorted(probe)})")
    command = (probe.get("exec") or {}).get("command", [])
    check(command[:1] == [HEALTH_PROBE], f"{kind}: command must be {HEALTH_PROBE} (got {command})")
    check(probe.get("timeoutSeconds", 1) >= 2, f"{kind}: timeoutSeconds >= 2 (a Python probe starts)")


def main(directory):
    docs = load(directory)
    by_kind = {}
    for doc in docs:
        check(doc.get("apiVersion") and doc.get("kind") and doc.get("metadata", {}).get("name"),
              f"{doc['__file__']}: apiVersion, kind and metadata.name are required")
        by_kind.setdefault(doc.get("kind"), []).append(doc)
    for kind in ("StatefulSet", "Service", "ConfigMap"):
        check(len(by_kind.get(kind, [])) == 1, f"exactly one {kind} (got {len(by_kind.get(kind, []))})")
    if failures:
        return

    sts = by_kind["StatefulSet"][0]
    svc = by_kind["Service"][0]
    cm = by_kind["ConfigMap"][0]
    check(sts["apiVersion"] == "apps/v1", "StatefulSet: apiVersion apps/v1")
    check(sts["metadata"]["name"] == "shuttle-stage", "StatefulSet: named shuttle-stage")
    spec = sts["spec"]
    template = spec["template"]
    pod_labels = template["metadata"].get("labels", {})
    selector = spec.get("selector", {}).get("matchLabels", {})
    check(set(spec.get("selector", {})) == {"matchLabels"}, "StatefulSet: selector uses matchLabels only")
    check(matches(selector, pod_labels), f"StatefulSet: selector {selector} does not match the pod labels {pod_labels}")
    check(isinstance(spec.get("replicas"), int) and spec["replicas"] >= 1, "StatefulSet: replicas >= 1")

    # The headless Service that gives each pod its DNS name.
    check(spec.get("serviceName") == svc["metadata"]["name"],
          f"StatefulSet: serviceName {spec.get('serviceName')!r} is not the Service {svc['metadata']['name']!r}")
    check(svc["spec"].get("clusterIP") == "None", "Service: headless (clusterIP: None)")
    check(matches(svc["spec"].get("selector"), pod_labels),
          f"Service: selector {svc['spec'].get('selector')} does not match the pod labels")

    containers = template["spec"]["containers"]
    check(len(containers) == 1, "StatefulSet: one container")
    c = containers[0]
    ports = {p["containerPort"]: p for p in c.get("ports", [])}
    named = {p.get("name"): p["containerPort"] for p in c.get("ports", [])}
    check(GRPC_PORT in ports, f"container: containerPort {GRPC_PORT}")
    check(ports.get(GRPC_PORT, {}).get("protocol", "TCP") == "TCP", "container: grpc port is TCP")
    svc_ports = svc["spec"].get("ports", [])
    check(any(p.get("port") == GRPC_PORT and
              (p.get("targetPort", p.get("port")) == GRPC_PORT or named.get(p.get("targetPort")) == GRPC_PORT)
              for p in svc_ports), f"Service: port {GRPC_PORT} targets the container's grpc port")
    for kind in ("readinessProbe", "livenessProbe"):
        check_probe(c, kind, set(ports))
    if "startupProbe" in c:
        check_probe(c, "startupProbe", set(ports))

    env = env_of(c)
    listen = env.get("SHUTTLE_LISTEN", "")
    check(listen.rsplit(":", 1)[-1] == str(GRPC_PORT) and listen.rsplit(":", 1)[0] in ("0.0.0.0", "[::]"),
          f"container: SHUTTLE_LISTEN {listen!r} must be a wildcard address on {GRPC_PORT} (probes and peers use the pod IP)")

    # Prometheus scrapes the metrics port the server listens on.
    metrics_listen = env.get("SHUTTLE_METRICS_LISTEN", "")
    check(metrics_listen.rsplit(":", 1)[-1] == str(METRICS_PORT)
          and metrics_listen.rsplit(":", 1)[0] in ("0.0.0.0", "[::]"),
          f"container: SHUTTLE_METRICS_LISTEN {metrics_listen!r} must be a wildcard address on "
          f"{METRICS_PORT}")
    check(named.get("metrics") == METRICS_PORT, f"container: a port named metrics, {METRICS_PORT}")
    annotations = template["metadata"].get("annotations", {})
    check(annotations.get("prometheus.io/scrape") == "true"
          and annotations.get("prometheus.io/port") == str(METRICS_PORT)
          and annotations.get("prometheus.io/path", "/metrics") == "/metrics",
          f"pod: prometheus.io annotations scrape port {METRICS_PORT} at /metrics")
    check(any(p.get("port") == METRICS_PORT and p.get("targetPort") in ("metrics", METRICS_PORT)
              for p in svc_ports), f"Service: port {METRICS_PORT} targets the metrics port")

    # Secure by default: TLS and tokens from Secrets, never plaintext on the pod IP.
    check(env.get("SHUTTLE_ALLOW_INSECURE_REMOTE", "0") == "0",
          "container: SHUTTLE_ALLOW_INSECURE_REMOTE must be 0 (TLS from the Secrets instead)")
    volumes_by_name = {v["name"]: v for v in template["spec"].get("volumes", [])}
    mounts_by_path = {m["mountPath"]: m for m in c.get("volumeMounts", [])}
    for variable, (secret_name, keys) in SECRETS.items():
        directory = env.get(variable, "")
        mount = mounts_by_path.get(directory)
        if check(mount is not None, f"container: {variable} {directory!r} is a mounted volume"):
            secret = volumes_by_name.get(mount["name"], {}).get("secret", {})
            check(secret.get("secretName") == secret_name,
                  f"volume {mount['name']}: secret.secretName must be {secret_name!r} (make-secrets.sh)")
            check(mount.get("readOnly") is True, f"{directory}: mounted read-only")
            items = {i.get("key") for i in secret.get("items", [])}
            check(not items or keys <= items, f"volume {mount['name']}: items must include {sorted(keys)}")

    resources = c.get("resources", {})
    for part in ("requests", "limits"):
        for res in ("cpu", "memory"):
            check(res in resources.get(part, {}), f"container: resources.{part}.{res} is set")

    # The ConfigMap: mounted at /etc/shuttle, referenced by name, with the file.
    volumes = {v["name"]: v for v in template["spec"].get("volumes", [])}
    mounts = {m["mountPath"]: m for m in c.get("volumeMounts", [])}
    cm_name = cm["metadata"]["name"]
    config_mount = mounts.get(CONFIG_DIR)
    if check(config_mount is not None, f"container: a volume mounted at {CONFIG_DIR}"):
        volume = volumes.get(config_mount["name"], {})
        check(volume.get("configMap", {}).get("name") == cm_name,
              f"volume {config_mount['name']}: configMap.name must be {cm_name!r}")
        check(config_mount.get("readOnly") is True, f"{CONFIG_DIR}: mounted read-only")
    config_file = env.get("SHUTTLE_CONFIG", f"{CONFIG_DIR}/shuttled.yaml")
    check(config_file.startswith(CONFIG_DIR + "/"), f"SHUTTLE_CONFIG {config_file!r} is under {CONFIG_DIR}")
    key = config_file.rsplit("/", 1)[-1]
    text = cm.get("data", {}).get(key)
    if check(text is not None, f"ConfigMap {cm_name}: no key {key!r} (the file SHUTTLE_CONFIG names)"):
        config = yaml.safe_load(text) or {}
        axes = config.get("axes", [])
        check(len(axes) >= 1, "config: at least one axis")
        for axis in axes:
            check(axis.get("backend") == "virtual", f"config: axis {axis.get('name')}: backend virtual")
            clock = (axis.get("virtual") or {}).get("clock", "realtime")
            check(clock == "realtime", f"config: axis {axis.get('name')}: clock realtime (accelerated false)")
        check("listen" not in config or config["listen"] == listen,
              "config: listen, if set, agrees with SHUTTLE_LISTEN")

    # Run records on a per-pod claim.
    claims = {t["metadata"]["name"]: t for t in spec.get("volumeClaimTemplates", [])}
    runs_mount = mounts.get(RUNS_DIR)
    if check(runs_mount is not None, f"container: a volume mounted at {RUNS_DIR}"):
        claim = claims.get(runs_mount["name"])
        if check(claim is not None, f"{RUNS_DIR}: mounted from a volumeClaimTemplate"):
            check("storage" in claim["spec"].get("resources", {}).get("requests", {}),
                  "volumeClaimTemplate: requests storage")
            check("ReadWriteOnce" in claim["spec"].get("accessModes", []),
                  "volumeClaimTemplate: ReadWriteOnce")
    run_db = env.get("SHUTTLE_RUN_DB", "")
    check(run_db.startswith(RUNS_DIR + "/"), f"SHUTTLE_RUN_DB {run_db!r} is in {RUNS_DIR}")
    for mount in c.get("volumeMounts", []):
        check(mount["name"] in volumes or mount["name"] in claims,
              f"volumeMount {mount['name']}: no such volume or claim")

    pod_security = template["spec"].get("securityContext", {})
    check(pod_security.get("runAsNonRoot") is True, "pod: runAsNonRoot")
    check(isinstance(pod_security.get("runAsUser"), int) and pod_security["runAsUser"] != 0,
          "pod: runAsUser non-zero")
    check("fsGroup" in pod_security, "pod: fsGroup (the run volume must be writable)")

    for policy in by_kind.get("NetworkPolicy", []):
        name = policy["metadata"]["name"]
        check(matches(policy["spec"].get("podSelector", {}).get("matchLabels"), pod_labels),
              f"NetworkPolicy {name}: podSelector selects the stage pods")
        opened = [p.get("port") for rule in policy["spec"].get("ingress", []) for p in rule.get("ports", [])]
        check(GRPC_PORT in opened or "grpc" in opened, f"NetworkPolicy {name}: opens {GRPC_PORT}")
        check(METRICS_PORT in opened or "metrics" in opened,
              f"NetworkPolicy {name}: opens the metrics port {METRICS_PORT} (to Prometheus)")


if __name__ == "__main__":
    folder = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else pathlib.Path(__file__).parent)
    main(folder)
    for failure in failures:
        print(f"k8s-check: {failure}")
    if failures:
        sys.exit(1)
    print("k8s-check: structure ok")
