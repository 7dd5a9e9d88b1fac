# aquavis-server on Kubernetes: kubectl apply -k deploy/k8s/base (plaintext) or
# deploy/k8s/overlays/tls (TLS from the Secret aquavis-tls). Rendered and schema-validated
# offline by deploy/k8s/validate/validate.sh (ctest deploy.k8s).
apiVersion: kustomize.config.k8s.io/v1beta1
kind: Kustomization
labels:
  - pairs:
      app.kubernetes.io/name: aquavis-server
      app.kubernetes.io/part-of: aquavis
    includeSelectors: true
resources:
  - deployment.yaml
  - services.yaml
  - hpa.yaml
  - pdb.yaml
  - networkpolicy.yaml
  - servicemonitor.yaml
# The server's flags, as its environment variables (aquavis-server --help lists every one).
# AQUAVIS_WORKERS must match the CPU request of deployment.yaml: one solver process per core.
configMapGenerator:
  - name: aquavis-flags
    literals:
      - AQUAVIS_WORKERS=2
      - AQUAVIS_QUEUE=4
      - AQUAVIS_GRACE=10
      - AQUAVIS_DEFAULT_BUDGET=2
      - AQUAVIS_MAX_BUDGET=30
      - AQUAVIS_LOG_LEVEL=info
images:
  - name: aquavis-server
    newName: localhost/aquavis-server
    newTag: latest
