# kubectl apply -k deploy/k8s -n <namespace>
apiVersion: kustomize.config.k8s.io/v1beta1
kind: Kustomization
resources:
  - configmap.yaml
  - service.yaml
  - statefulset.yaml
  - networkpolicy.yaml
