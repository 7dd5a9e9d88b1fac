# CPU is the plans' cost: utilization of the requested cores is 0.885 x the workers' load rho
# (85 ms of CPU per 96 ms plan). Scale at 55 %, rho = 0.62: with 2 workers and a queue of 4 per
# pod, Poisson arrivals then find the pod full about 0.6 % of the time (RESOURCE_EXHAUSTED) and
# p99 is 2.5 x p50; at rho = 0.7, 1.6 % (measured: 12 of 757) and 3.2 x. docs/benchmarks.md,
# "Load and scale-out", has the queueing model; pods with more workers pool better.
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
        target: {type: Utilization, averageUtilization: 55}
  behavior:
    scaleDown:
      stabilizationWindowSeconds: 300
