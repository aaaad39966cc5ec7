# shuttled's config for every stage pod, mounted at /etc/shuttle.
# One virtual axis on the reference stage, real time (accelerated: false):
# an Execute takes as long as it would on the bench. The listen address and
# the run DB come from the pod's environment (SHUTTLE_LISTEN, SHUTTLE_RUN_DB).
apiVersion: v1
kind: ConfigMap
metadata:
  name: shuttle-stage-config
  labels:
    app.kubernetes.io/name: shuttle-stage
    app.kubernetes.io/part-of: shuttle
data:
  shuttled.yaml: |
    axes:
      - name: axis0
        backend: virtual
        stage: reference
        virtual:
          clock: realtime            # accelerated: false
          servo_rate_hz: 10000
          telemetry_rate_hz: 1000
