# yamllint config for deploy/k8s (yamllint -c deploy/k8s/yamllint.yaml deploy/k8s).
extends: default
rules:
  line-length:
    max: 100
  # Kubernetes style: list items not indented under their key is also fine.
  indentation:
    spaces: 2
    indent-sequences: consistent
  # Manifests here are single documents without a leading ---.
  document-start: disable
  truthy:
    allowed-values: ["true", "false"]
    check-keys: false
  comments:
    min-spaces-from-content: 1
