# Only orchestrator pods (label shuttle.example/client: "true", in this
# namespace) reach the stages' gRPC port; only Prometheus pods (label
# app.kubernetes.io/name: prometheus, any namespace) reach the metrics
# port. Kubelet probes come from the node and are not subject to it on
# common CNIs.
apiVersion: networking.k8s.io/v1
kind: NetworkPolicy
metadata:
  name: shuttle-stage
  labels:
    app.kubernetes.io/name: shuttle-stage
    app.kubernetes.io/part-of: shuttle
spec:
  podSelector:
    matchLabels:
      app.kubernetes.io/name: shuttle-stage
  policyTypes: ["Ingress"]
  ingress:
    - from:
        - podSelector:
            matchLabels:
              shuttle.example/client: "true"
      ports:
        - port: 50051
          protocol: TCP
    - from:
        - namespaceSelector: {}
          podSelector:
            matchLabels:
              app.kubernetes.io/name: prometheus
      ports:
        - port: 9464
          protocol: TCP
