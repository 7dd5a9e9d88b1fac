# gRPC from pods labelled aquavis-client=true in this namespace; /metrics from the monitoring
# namespace; nothing else comes in.
apiVersion: networking.k8s.io/v1
kind: NetworkPolicy
metadata:
  name: aquavis-server
spec:
  podSelector: {}
  policyTypes: [Ingress]
  ingress:
    - from:
        - podSelector:
            matchLabels: {aquavis-client: "true"}
      ports:
        - {port: 50051, protocol: TCP}
    - from:
        - namespaceSelector:
            matchLabels: {kubernetes.io/metadata.name: monitoring}
      ports:
        - {port: 9464, protocol: TCP}
