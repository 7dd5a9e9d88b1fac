# aquavis-server with TLS: the certificate and key from the Secret aquavis-tls (type
# kubernetes.io/tls, plus ca.crt: e.g. from cert-manager), mounted read-only. The kubelet's gRPC
# probes do not speak TLS, so the probes become aquavis-probe over TLS.
#   kubectl create secret generic aquavis-tls --from-file=tls.crt --from-file=tls.key --from-file=ca.crt
#   kubectl apply -k deploy/k8s/overlays/tls
apiVersion: kustomize.config.k8s.io/v1beta1
kind: Kustomization
resources:
  - ../../base
patches:
  - path: tls.yaml
