# promtool test rules rules_test.yml: every alert of rules.yml firing and not firing.
rule_files:
  - rules.yml
evaluation_interval: 1m
tests:
  # Healthy: 10 calls/s, all OK, fast plans, no rejection, no restart: nothing fires.
  - interval: 1m
    input_series:
      - series: 'aquavis_requests_total{job="aquavis",instance="a",method="Plan",code="OK"}'
        values: '0+600x30'
      - series: 'aquavis_requests_total{job="aquavis",instance="a",method="Plan",code="INVALID_ARGUMENT"}'
        values: '0+60x30'
      - series: 'aquavis_request_duration_seconds_bucket{job="aquavis",instance="a",method="Plan",le="0.25"}'
        values: '0+600x30'
      - series: 'aquavis_request_duration_seconds_bucket{job="aquavis",instance="a",method="Plan",le="2.5"}'
        values: '0+660x30'
      - series: 'aquavis_request_duration_seconds_bucket{job="aquavis",instance="a",method="Plan",le="+Inf"}'
        values: '0+660x30'
      - series: 'aquavis_plan_outcomes_total{job="aquavis",instance="a",outcome="CONVERGED"}'
        values: '0+590x30'
      - series: 'aquavis_plan_outcomes_total{job="aquavis",instance="a",outcome="NO_SAFE_TRAJECTORY"}'
        values: '0+10x30'
      - series: 'aquavis_worker_restarts_total{job="aquavis",instance="a"}'
        values: '0x30'
      - series: 'aquavis_rejected_requests_total{job="aquavis",instance="a",reason="capacity"}'
        values: '0x30'
      - series: 'up{job="aquavis",instance="a"}'
        values: '1x30'
    promql_expr_test:
      - expr: aquavis:request_errors:ratio_rate5m
        eval_time: 20m
        exp_samples: [{labels: 'aquavis:request_errors:ratio_rate5m', value: 0}]
      - expr: aquavis:plan_no_safe_trajectory:ratio_rate15m
        eval_time: 20m
        exp_samples: [{labels: 'aquavis:plan_no_safe_trajectory:ratio_rate15m', value: 0.016666666666666666}]
    alert_rule_test:
      - {alertname: AquaVisErrorRatioHigh, eval_time: 30m}
      - {alertname: AquaVisPlansSlow, eval_time: 30m}
      - {alertname: AquaVisNoSafeTrajectoryRatioHigh, eval_time: 30m}
      - {alertname: AquaVisWorkerRestarts, eval_time: 30m}
      - {alertname: AquaVisRejectingForCapacity, eval_time: 30m}
      - {alertname: AquaVisReplicaDown, eval_time: 30m}

  # Failing: 10% INTERNAL, slow plans, 30% NO_SAFE_TRAJECTORY, a restart, capacity rejections, a
  # replica down: every alert fires once its `for` has passed, and not before.
  - interval: 1m
    input_series:
      - series: 'aquavis_requests_total{job="aquavis",instance="a",method="Plan",code="OK"}'
        values: '0+540x40'
      - series: 'aquavis_requests_total{job="aquavis",instance="a",method="Plan",code="INTERNAL"}'
        values: '0+60x40'
      - series: 'aquavis_request_duration_seconds_bucket{job="aquavis",instance="a",method="Plan",le="2.5"}'
        values: '0+300x40'
      - series: 'aquavis_request_duration_seconds_bucket{job="aquavis",instance="a",method="Plan",le="5"}'
        values: '0+600x40'
      - series: 'aquavis_request_duration_seconds_bucket{job="aquavis",instance="a",method="Plan",le="+Inf"}'
        values: '0+600x40'
      - series: 'aquavis_plan_outcomes_total{job="aquavis",instance="a",outcome="CONVERGED"}'
        values: '0+420x40'
      - series: 'aquavis_plan_outcomes_total{job="aquavis",instance="a",outcome="NO_SAFE_TRAJECTORY"}'
        values: '0+180x40'
      - series: 'aquavis_worker_restarts_total{job="aquavis",instance="a"}'
        values: '0x20 1x20'
      - series: 'aquavis_rejected_requests_total{job="aquavis",instance="a",reason="capacity"}'
        values: '0+30x40'
      - series: 'up{job="aquavis",instance="b"}'
        values: '1x20 0x20'
    promql_expr_test:
      - expr: aquavis:request_errors:ratio_rate5m
        eval_time: 30m
        exp_samples: [{labels: 'aquavis:request_errors:ratio_rate5m', value: 0.1}]
    alert_rule_test:
      - alertname: AquaVisErrorRatioHigh
        eval_time: 3m
      - alertname: AquaVisErrorRatioHigh
        eval_time: 30m
        exp_alerts:
          - exp_labels: {severity: page}
            exp_annotations: {summary: "More than 5% of calls fail on the server's side (10%)"}
      - alertname: AquaVisPlansSlow
        eval_time: 30m
        exp_alerts:
          - exp_labels: {severity: ticket}
            exp_annotations: {summary: "p99 plan time 4.95s: above the 2 s default budget plus margin"}
      - alertname: AquaVisNoSafeTrajectoryRatioHigh
        eval_time: 10m
      - alertname: AquaVisNoSafeTrajectoryRatioHigh
        eval_time: 35m
        exp_alerts:
          - exp_labels: {severity: ticket}
            exp_annotations: {summary: "30% of plans find no safe trajectory (maps, goals or clearance?)"}
      - alertname: AquaVisWorkerRestarts
        eval_time: 19m
      - alertname: AquaVisWorkerRestarts
        eval_time: 25m
        exp_alerts:
          - exp_labels: {severity: ticket, instance: a}
            exp_annotations: {summary: "a: 1 solver workers died and were replaced in 10 min"}
      - alertname: AquaVisRejectingForCapacity
        eval_time: 30m
        exp_alerts:
          - exp_labels: {severity: page, reason: capacity}
            exp_annotations: {summary: "Calls refused at capacity (0.5/s): add replicas or workers"}
      - alertname: AquaVisReplicaDown
        eval_time: 20m
      - alertname: AquaVisReplicaDown
        eval_time: 25m
        exp_alerts:
          - exp_labels: {severity: page, job: aquavis, instance: b}
            exp_annotations: {summary: "b is not answering its scrape"}
