# promtool test rules shuttle-alerts.test.yml: each alert on written series,
# firing when it should and silent when it should not.
rule_files:
  - shuttle-alerts.yml
evaluation_interval: 15s
tests:
  - interval: 15s
    input_series:
      - series: 'up{job="shuttle", instance="rig1:9464"}'
        values: '1 1 0 0 0 0 0 0'
      - series: 'up{job="shuttle", instance="rig2:9464"}'
        values: '1 1 1 1 1 1 1 1'
    alert_rule_test:
      - eval_time: 30s
        alertname: ShuttleServerDown
        exp_alerts: []
      - eval_time: 105s
        alertname: ShuttleServerDown
        exp_alerts:
          - exp_labels: {severity: page, job: shuttle, instance: "rig1:9464"}
            exp_annotations:
              summary: "shuttled at rig1:9464 does not answer scrapes"
              description: >-
                Prometheus has not scraped rig1:9464 for a minute: the server, its host or
                its network is down. Runs it owned are marked interrupted at its next start
                (`shuttlectl runs list --state interrupted`).

  - interval: 15s
    input_series:
      # rig1 serves gRPC on 50052 (its shuttle_server_info says so): the
      # descriptions give the address shuttlectl needs, not the metrics port.
      - series: 'shuttle_server_info{instance="rig1:9464", job="shuttle", grpc_port="50052", version="0.1.0"}'
        values: '1+0x10'
      - series: 'shuttle_axis_state{instance="rig1:9464", job="shuttle", axis="axis0", state="faulted"}'
        values: '0 0 1 1 1 0'
      - series: 'shuttle_axis_state{instance="rig1:9464", job="shuttle", axis="axis1", state="faulted"}'
        values: '0 0 0 0 0 0'
      - series: 'shuttle_axis_state{instance="rig1:9464", job="shuttle", axis="axis1", state="estopped"}'
        values: '0 0 0 1 1 1'
    alert_rule_test:
      - eval_time: 15s
        alertname: ShuttleAxisFaulted
        exp_alerts: []
      - eval_time: 45s
        alertname: ShuttleAxisFaulted
        exp_alerts:
          - exp_labels: {severity: page, instance: "rig1:9464", job: shuttle, axis: axis0, state: faulted}
            exp_annotations:
              summary: "axis axis0 on rig1:9464 is faulted"
              description: >-
                The axis refuses motion until cleared. `shuttlectl --target rig1:50052 describe
                --axis axis0` says why; `shuttlectl --target rig1:50052 stop --clear --axis
                axis0` clears it once the cause is fixed.
      - eval_time: 75s
        alertname: ShuttleAxisFaulted
        exp_alerts:
          - exp_labels: {severity: page, instance: "rig1:9464", job: shuttle, axis: axis1, state: estopped}
            exp_annotations:
              summary: "axis axis1 on rig1:9464 is estopped"
              description: >-
                The axis refuses motion until cleared. `shuttlectl --target rig1:50052 describe
                --axis axis1` says why; `shuttlectl --target rig1:50052 stop --clear --axis
                axis1` clears it once the cause is fixed.

  - interval: 1m
    input_series:
      # The server starts every reason's series at 0, so the first limit
      # stop after a start is an increase.
      - series: 'shuttle_runs_finished_total{instance="rig1:9464", axis="axis0", reason="limit"}'
        values: '0 0 0 1 1 1 1 1 1 1 1 1 1 1 1 1 1 1'
      - series: 'shuttle_runs_finished_total{instance="rig1:9464", axis="axis0", reason="completed"}'
        values: '0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17'
    alert_rule_test:
      - eval_time: 2m
        alertname: ShuttleRunStoppedByLimit
        exp_alerts: []
      - eval_time: 4m
        alertname: ShuttleRunStoppedByLimit
        exp_alerts:
          - exp_labels: {severity: ticket, instance: "rig1:9464", axis: axis0, reason: limit}
            exp_annotations:
              summary: "a run on axis axis0 (rig1:9464) was stopped by a limit"
              description: >-
                A stop condition (rate drift, following error, torque, RMS over rated,
                duration) ended a run. `shuttlectl --target rig1:50051 runs list --state
                limit` names it; its summary says which limit and at which cycle.
      - eval_time: 16m
        alertname: ShuttleRunStoppedByLimit
        exp_alerts: []

  - interval: 1m
    input_series:
      # axis0 drifts to 2.5 Hz of 2.641 predicted (5.3 % slow) from minute 2.
      - series: 'shuttle_axis_predicted_cycle_hz{instance="rig1:9464", axis="axis0"}'
        values: '2.641+0x20'
      - series: 'shuttle_axis_measured_cycle_hz{instance="rig1:9464", axis="axis0"}'
        values: '2.638 2.638 2.5+0x18'
      # axis1 runs 2 % slow: inside the band. axis2 has no run: both gauges 0.
      - series: 'shuttle_axis_predicted_cycle_hz{instance="rig1:9464", axis="axis1"}'
        values: '2.0+0x20'
      - series: 'shuttle_axis_measured_cycle_hz{instance="rig1:9464", axis="axis1"}'
        values: '1.96+0x20'
      - series: 'shuttle_axis_predicted_cycle_hz{instance="rig1:9464", axis="axis2"}'
        values: '0+0x20'
      - series: 'shuttle_axis_measured_cycle_hz{instance="rig1:9464", axis="axis2"}'
        values: '0+0x20'
    alert_rule_test:
      - eval_time: 8m
        alertname: ShuttleRateDrifting
        exp_alerts: []
      - eval_time: 13m
        alertname: ShuttleRateDrifting
        exp_alerts:
          - exp_labels: {severity: ticket, instance: "rig1:9464", axis: axis0}
            exp_annotations:
              summary: "axis axis0 on rig1:9464 runs 5.339% off its predicted rate"
              description: >-
                For 10 minutes the measured rate (mean of the last 10 cycles) has been more
                than 5 % from the prediction: wear, a changed load or friction. A run's own
                stop_if.rate_drift_fraction stops it; this only warns.

  - interval: 1m
    input_series:
      # 30 h of recording left, falling an hour a minute (under a day from
      # minute 7); rig2 has years.
      - series: 'shuttle_record_free_recording_seconds{instance="rig1:9464", axis="axis0"}'
        values: '108000-3600x20'
      - series: 'shuttle_record_free_recording_seconds{instance="rig2:9464", axis="axis0"}'
        values: '1e9+0x20'
    alert_rule_test:
      - eval_time: 10m
        alertname: ShuttleDiskUnderADay
        exp_alerts: []
      - eval_time: 12m
        alertname: ShuttleDiskUnderADay
        exp_alerts:
          - exp_labels: {severity: ticket, instance: "rig1:9464", axis: axis0}
            exp_annotations:
              summary: "rig1:9464 has room for 18h 0m 0s of recording on axis axis0"
              description: >-
                Under a day of recording (default policy, 2 Hz) is left on the run database's
                disk. A run that would not fit is refused at its start; free space or move
                run_db.
