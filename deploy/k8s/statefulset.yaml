# One pod per virtual stage, with stable names shuttle-stage-0..N-1 (scale
# with `kubectl scale statefulset shuttle-stage --replicas=N`), each with its
# own run-record volume that survives restarts and rescheduling.
apiVersion: apps/v1
kind: StatefulSet
metadata:
  name: shuttle-stage
  labels:
    app.kubernetes.io/name: shuttle-stage
    app.kubernetes.io/part-of: shuttle
spec:
  serviceName: shuttle-stage
  replicas: 3
  # Stages are independent: start and stop them all at once.
  podManagementPolicy: Parallel
  selector:
    matchLabels:
      app.kubernetes.io/name: shuttle-stage
  template:
    metadata:
      labels:
        app.kubernetes.io/name: shuttle-stage
        app.kubernetes.io/part-of: shuttle
      # Prometheus's Kubernetes pod discovery (the common relabelling of
      # these annotations) scrapes each stage's metrics port.
      annotations:
        prometheus.io/scrape: "true"
        prometheus.io/port: "9464"
        prometheus.io/path: /metrics
    spec:
      # SIGTERM: shuttled ramps the axis to a stop (<= 10 s), then shuts down (<= 5 s).
      terminationGracePeriodSeconds: 30
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        fsGroup: 10001             # the run-record volume is writable by shuttle
        seccompProfile:
          type: RuntimeDefault
      containers:
        - name: shuttled
          # Built from deploy/container/Containerfile; push it to the cluster's
          # registry and set the name here (or with kustomize `images:`).
          image: localhost/shuttle:0.1.0
          imagePullPolicy: IfNotPresent
          env:
            - name: SHUTTLE_LISTEN
              value: "0.0.0.0:50051"
            - name: SHUTTLE_CONFIG
              value: /etc/shuttle/shuttled.yaml
            - name: SHUTTLE_RUN_DB
              value: /var/lib/shuttle/runs.db
            # TLS and per-role tokens from the Secrets that
            # deploy/k8s/make-secrets.sh makes; no plaintext on the pod IP.
            - name: SHUTTLE_TLS_DIR
              value: /etc/shuttle-tls
            - name: SHUTTLE_TOKENS_DIR
              value: /etc/shuttle-tokens
            - name: SHUTTLE_ALLOW_INSECURE_REMOTE
              value: "0"
            # Prometheus metrics (plaintext, no secrets in them), on their own
            # port; the NetworkPolicy lets only Prometheus pods reach it.
            - name: SHUTTLE_METRICS_LISTEN
              value: "0.0.0.0:9464"
          ports:
            - name: grpc
              containerPort: 50051
              protocol: TCP
            - name: metrics
              containerPort: 9464
              protocol: TCP
          # grpc.health.v1.Health/Check over TLS from inside the pod (native
          # grpc probes speak plaintext only): shuttle-health dials
          # 127.0.0.1 and checks the certificate against SHUTTLE_TLS_DIR/ca.crt.
          startupProbe:
            exec:
              command: ["/usr/local/bin/shuttle-health"]
            periodSeconds: 2
            timeoutSeconds: 3
            failureThreshold: 30
          readinessProbe:
            exec:
              command: ["/usr/local/bin/shuttle-health"]
            periodSeconds: 5
            timeoutSeconds: 3
            failureThreshold: 2
          livenessProbe:
            exec:
              command: ["/usr/local/bin/shuttle-health"]
            periodSeconds: 10
            timeoutSeconds: 3
            failureThreshold: 3
          resources:
            requests:
              cpu: 250m
              memory: 128Mi
            limits:
              cpu: "1"
              memory: 512Mi
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities:
              drop: ["ALL"]
          volumeMounts:
            - name: config
              mountPath: /etc/shuttle
              readOnly: true
            - name: tls
              mountPath: /etc/shuttle-tls
              readOnly: true
            - name: tokens
              mountPath: /etc/shuttle-tokens
              readOnly: true
            - name: runs
              mountPath: /var/lib/shuttle
            - name: tmp                # SQLite's temporary files; the root is read-only
              mountPath: /tmp
      volumes:
        - name: config
          configMap:
            name: shuttle-stage-config
        - name: tls
          secret:
            secretName: shuttle-stage-tls
            defaultMode: 0440       # group shuttle (fsGroup) reads the key
        - name: tokens
          secret:
            secretName: shuttle-stage-tokens
            defaultMode: 0440
        - name: tmp
          emptyDir:
            sizeLimit: 64Mi
  volumeClaimTemplates:
    - metadata:
        name: runs
        labels:
          app.kubernetes.io/name: shuttle-stage
      spec:
        accessModes: ["ReadWriteOnce"]
        resources:
          requests:
            storage: 1Gi
