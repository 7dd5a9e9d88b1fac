apiVersion: apps/v1
kind: Deployment
metadata:
  name: aquavis-server
spec:
  replicas: 2
  revisionHistoryLimit: 3
  strategy:
    type: RollingUpdate
    rollingUpdate: {maxSurge: 1, maxUnavailable: 0}
  template:
    spec:
      # preStop (5 s, while the endpoints drop the pod) + AQUAVIS_GRACE (10 s of drain after
      # SIGTERM) + margin: the kubelet's SIGKILL comes only after in-flight plans finished.
      terminationGracePeriodSeconds: 20
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        seccompProfile: {type: RuntimeDefault}
      containers:
        - name: aquavis-server
          image: aquavis-server
          envFrom:
            - configMapRef: {name: aquavis-flags}
          env:
            - {name: AQUAVIS_LISTEN, value: "0.0.0.0:50051"}
            - {name: AQUAVIS_METRICS_ADDRESS, value: "0.0.0.0:9464"}
          ports:
            - {name: grpc, containerPort: 50051, protocol: TCP}
            - {name: metrics, containerPort: 9464, protocol: TCP}
          # Native gRPC probes (grpc.health.v1): NOT_SERVING until the workers are warm, and
          # from SIGTERM on, so the pod leaves the endpoints before it stops answering.
          startupProbe:
            grpc: {port: 50051}
            periodSeconds: 1
            failureThreshold: 60
          readinessProbe:
            grpc: {port: 50051, service: aquavis.v1.PlannerService}
            periodSeconds: 2
            failureThreshold: 1
          livenessProbe:
            grpc: {port: 50051}
            periodSeconds: 10
            timeoutSeconds: 3
            failureThreshold: 3
          lifecycle:
            preStop:
              exec: {command: ["/bin/sleep", "5"]}
          # Requests match AQUAVIS_WORKERS (2 solver processes, one core each); memory: about
          # 300 MB per worker on 1M-point clouds, plus the front end.
          resources:
            requests: {cpu: "2", memory: 1Gi}
            limits: {memory: 2Gi}
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities: {drop: [ALL]}
