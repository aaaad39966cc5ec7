# Headless Service: no virtual IP, one DNS record per ready pod,
# shuttle-stage-<i>.shuttle-stage.<namespace>.svc:50051. It is the
# StatefulSet's serviceName.
apiVersion: v1
kind: Service
metadata:
  name: shuttle-stage
  labels:
    app.kubernetes.io/name: shuttle-stage
    app.kubernetes.io/part-of: shuttle
spec:
  clusterIP: None
  selector:
    app.kubernetes.io/name: shuttle-stage
  ports:
    - name: grpc
      port: 50051
      targetPort: grpc
      protocol: TCP
      appProtocol: grpc
    - name: metrics
      port: 9464
      targetPort: metrics
      protocol: TCP
