# Alert rules for a fleet of shuttled servers (README "Metrics").
# Checked in the test command: `promtool check rules` and `promtool test
# rules shuttle-alerts.test.yml` (deploy/prometheus/check.sh).
groups:
  - name: shuttle
    rules:
      - alert: ShuttleServerDown
        expr: up{job="shuttle"} == 0
        for: 1m
        labels:
          severity: page
        annotations:
          summary: "shuttled at {{ $labels.instance }} does not answer scrapes"
          description: >-
            Prometheus has not scraped {{ $labels.instance }} for a minute: the
            server, its host or its network is down. Runs it owned are marked
            interrupted at its next start (`shuttlectl runs list --state interrupted`).

      - alert: ShuttleAxisFaulted
        expr: shuttle_axis_state{state=~"faulted|estopped"} == 1
        for: 15s
        labels:
          severity: page
        annotations:
          summary: "axis {{ $labels.axis }} on {{ $labels.instance }} is {{ $labels.state }}"
          # The rig's gRPC address: the target's host and the port its
          # shuttle_server_info names (the target is the metrics port).
          description: >-
            {{ $port := "50051" }}{{ with query (printf `shuttle_server_info{instance="%s"}`
            $labels.instance) }}{{ $port = (index . 0).Labels.grpc_port }}{{ end }}{{ $rig :=
            printf "%s:%s" (reReplaceAll ":[0-9]+$" "" $labels.instance) $port }}The axis
            refuses motion until cleared. `shuttlectl --target {{ $rig }} describe --axis
            {{ $labels.axis }}` says why; `shuttlectl --target {{ $rig }} stop --clear --axis
            {{ $labels.axis }}` clears it once the cause is fixed.

      - alert: ShuttleRunStoppedByLimit
        expr: increase(shuttle_runs_finished_total{reason="limit"}[10m]) > 0
        labels:
          severity: ticket
        annotations:
          summary: "a run on axis {{ $labels.axis }} ({{ $labels.instance }}) was stopped by a limit"
          description: >-
            {{ $port := "50051" }}{{ with query (printf `shuttle_server_info{instance="%s"}`
            $labels.instance) }}{{ $port = (index . 0).Labels.grpc_port }}{{ end }}A stop
            condition (rate drift, following error, torque, RMS over rated, duration) ended a
            run. `shuttlectl --target {{ reReplaceAll ":[0-9]+$" "" $labels.instance }}:{{ $port
            }} runs list --state limit` names it; its summary says which limit and at which
            cycle.

      - alert: ShuttleRateDrifting
        # The ratio first: its value is the alert's $value.
        expr: |
          abs(shuttle_axis_measured_cycle_hz - shuttle_axis_predicted_cycle_hz)
            / shuttle_axis_predicted_cycle_hz > 0.05
          and shuttle_axis_predicted_cycle_hz > 0
          and shuttle_axis_measured_cycle_hz > 0
        for: 10m
        labels:
          severity: ticket
        annotations:
          summary: >-
            axis {{ $labels.axis }} on {{ $labels.instance }} runs {{ $value | humanizePercentage }}
            off its predicted rate
          description: >-
            For 10 minutes the measured rate (mean of the last 10 cycles) has
            been more than 5 % from the prediction: wear, a changed load or
            friction. A run's own stop_if.rate_drift_fraction stops it; this
            only warns.

      - alert: ShuttleDiskUnderADay
        expr: min by (instance, axis) (shuttle_record_free_recording_seconds) < 86400
        for: 5m
        labels:
          severity: ticket
        annotations:
          summary: >-
            {{ $labels.instance }} has room for {{ $value | humanizeDuration }} of recording
            on axis {{ $labels.axis }}
          description: >-
            Under a day of recording (default policy, 2 Hz) is left on the run
            database's disk. A run that would not fit is refused at its start;
            free space or move run_db.
