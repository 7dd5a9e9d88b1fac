# CPU is the plans' cost (each worker keeps one core busy while it plans): scale at 70 % of the
# requested cores, so that a replica's queue seldom fills (docs/benchmarks.md has the model).
apiVersion: autoscaling/v2
kind: HorizontalPodAutoscaler
metadata:
  name: aquavis-server
spec:
  scaleTargetRef: {apiVersion: apps/v1, kind: Deployment, name: aquavis-server}
  minReplicas: 2
  maxReplicas: 16
  metrics:
    - type: Resource
      resource:
        name: cpu
        target: {type: Utilization, averageUtilization: 70}
  behavior:
    scaleDown:
      stabilizationWindowSeconds: 300
