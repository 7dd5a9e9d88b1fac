apiVersion: apps/v1
kind: Deployment
metadata:
  name: aquavis-server
spec:
  template:
    spec:
      volumes:
        - name: tls
          secret: {secretName: aquavis-tls, defaultMode: 0440}
      containers:
        - name: aquavis-server
          env:
            - {name: AQUAVIS_TLS_CERT, value: /etc/aquavis/tls/tls.crt}
            - {name: AQUAVIS_TLS_KEY, value: /etc/aquavis/tls/tls.key}
          volumeMounts:
            - {name: tls, mountPath: /etc/aquavis/tls, readOnly: true}
          startupProbe:
            grpc: null
            exec: {command: [/opt/aquavis/bin/aquavis-probe, --quiet, --server, "127.0.0.1:50051", --tls-ca, /etc/aquavis/tls/ca.crt, --tls-server-name, aquavis-server]}
          readinessProbe:
            grpc: null
            exec: {command: [/opt/aquavis/bin/aquavis-probe, --quiet, --server, "127.0.0.1:50051", --service, aquavis.v1.PlannerService, --tls-ca, /etc/aquavis/tls/ca.crt, --tls-server-name, aquavis-server]}
          livenessProbe:
            grpc: null
            exec: {command: [/opt/aquavis/bin/aquavis-probe, --quiet, --server, "127.0.0.1:50051", --tls-ca, /etc/aquavis/tls/ca.crt, --tls-server-name, aquavis-server]}
