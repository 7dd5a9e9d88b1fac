# For the Prometheus operator: scrape every pod's /metrics through the ClusterIP Service.
apiVersion: monitoring.coreos.com/v1
kind: ServiceMonitor
metadata:
  name: aquavis-server
spec:
  selector:
    matchLabels: {app.kubernetes.io/name: aquavis-server}
  endpoints:
    - {port: metrics, path: /metrics, interval: 15s}
