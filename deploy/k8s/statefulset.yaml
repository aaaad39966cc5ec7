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
            # Plaintext gRPC inside the cluster, limited by networkpolicy.yaml;
            # set "0" and add tls to the config to require TLS.
            - name: SHUTTLE_ALLOW_INSECURE_REMOTE
              value: "1"
          ports:
            - name: grpc
              containerPort: 50051
              protocol: TCP
          # Native gRPC probes (grpc.health.v1.Health/Check, service "").
          startupProbe:
            grpc:
              port: 50051
            periodSeconds: 2
            failureThreshold: 30
          readinessProbe:
            grpc:
              port: 50051
            periodSeconds: 5
            timeoutSeconds: 2
            failureThreshold: 2
          livenessProbe:
            grpc:
              port: 50051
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
            - name: runs
              mountPath: /var/lib/shuttle
            - name: tmp                # SQLite's temporary files; the root is read-only
              mountPath: /tmp
      volumes:
        - name: config
          configMap:
            name: shuttle-stage-config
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
