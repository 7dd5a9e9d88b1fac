# Recording and alerting rules of aquavis-server (metrics: server/metrics.h). Checked by
# `promtool check rules` and unit-tested by `promtool test rules rules_test.yml` (ctest
# deploy.prometheus_rules). The dashboard (dashboard.json) plots these recorded series.
groups:
  - name: aquavis.recording
    rules:
      # Calls the server failed: its own faults, not the caller's (INVALID_ARGUMENT,
      # FAILED_PRECONDITION, CANCELLED are the caller's; RESOURCE_EXHAUSTED is a rejection).
      - record: aquavis:request_errors:ratio_rate5m
        expr: |
          (sum(rate(aquavis_requests_total{code=~"INTERNAL|UNKNOWN|UNAVAILABLE|DEADLINE_EXCEEDED|DATA_LOSS"}[5m])) or vector(0))
            / sum(rate(aquavis_requests_total[5m]))
      - record: aquavis:plan_duration_seconds:p99_5m
        expr: |
          histogram_quantile(0.99, sum by (le) (rate(aquavis_request_duration_seconds_bucket{method="Plan"}[5m])))
      - record: aquavis:plan_no_safe_trajectory:ratio_rate15m
        expr: |
          (sum(rate(aquavis_plan_outcomes_total{outcome="NO_SAFE_TRAJECTORY"}[15m])) or vector(0))
            / sum(rate(aquavis_plan_outcomes_total[15m]))
      - record: aquavis:worker_restarts:increase10m
        expr: sum by (instance) (increase(aquavis_worker_restarts_total[10m]))
      - record: aquavis:rejections:rate5m
        expr: sum by (reason) (rate(aquavis_rejected_requests_total[5m]))
  - name: aquavis.alerts
    rules:
      - alert: AquaVisErrorRatioHigh
        expr: aquavis:request_errors:ratio_rate5m > 0.05
        for: 5m
        labels: {severity: page}
        annotations:
          summary: "More than 5% of calls fail on the server's side ({{ $value | humanizePercentage }})"
      - alert: AquaVisPlansSlow
        expr: aquavis:plan_duration_seconds:p99_5m > 2.5
        for: 10m
        labels: {severity: ticket}
        annotations:
          summary: "p99 plan time {{ $value | humanizeDuration }}: above the 2 s default budget plus margin"
      - alert: AquaVisNoSafeTrajectoryRatioHigh
        expr: aquavis:plan_no_safe_trajectory:ratio_rate15m > 0.2
        for: 15m
        labels: {severity: ticket}
        annotations:
          summary: "{{ $value | humanizePercentage }} of plans find no safe trajectory (maps, goals or clearance?)"
      - alert: AquaVisWorkerRestarts
        expr: aquavis:worker_restarts:increase10m > 0
        labels: {severity: ticket}
        annotations:
          summary: "{{ $labels.instance }}: {{ $value }} solver workers died and were replaced in 10 min"
      - alert: AquaVisRejectingForCapacity
        expr: aquavis:rejections:rate5m{reason="capacity"} > 0.1
        for: 5m
        labels: {severity: page}
        annotations:
          summary: "Calls refused at capacity ({{ $value }}/s): add replicas or workers"
      - alert: AquaVisReplicaDown
        expr: up{job="aquavis"} == 0
        for: 1m
        labels: {severity: page}
        annotations:
          summary: "{{ $labels.instance }} is not answering its scrape"
