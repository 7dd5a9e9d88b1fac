apiVersion: policy/v1
kind: PodDisruptionBudget
metadata:
  name: aquavis-server
spec:
  maxUnavailable: 1
