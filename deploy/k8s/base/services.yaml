# Headless: one DNS A record per ready pod, for the client library's round robin
# (ClientOptions.servers = {"aquavis-server-headless.NAMESPACE.svc:50051"}: gRPC's dns:///
# resolver balances every call over the pods).
apiVersion: v1
kind: Service
metadata:
  name: aquavis-server-headless
spec:
  clusterIP: None
  ports:
    - {name: grpc, port: 50051, targetPort: grpc, protocol: TCP}
---
# ClusterIP: for a gRPC-aware balancer or ingress in front (kube-proxy alone balances connections,
# not calls), and for the ServiceMonitor.
apiVersion: v1
kind: Service
metadata:
  name: aquavis-server
spec:
  type: ClusterIP
  ports:
    - {name: grpc, port: 50051, targetPort: grpc, protocol: TCP}
    - {name: metrics, port: 9464, targetPort: metrics, protocol: TCP}
