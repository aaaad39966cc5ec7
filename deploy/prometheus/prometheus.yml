# A Prometheus config for a fleet of three shuttled rigs (README "Metrics").
# Each rig's shuttled serves /metrics with `--metrics-listen 0.0.0.0:9464`
# (or `metrics: {listen: ...}` in its config); list the rigs below, or put
# them in a file_sd file. Checked by `promtool check config` in the test
# command (deploy/prometheus/check.sh).
global:
  scrape_interval: 15s
  evaluation_interval: 15s

rule_files:
  - shuttle-alerts.yml

scrape_configs:
  - job_name: shuttle
    scrape_interval: 5s
    scrape_timeout: 4s
    static_configs:
      - targets: ["rig1.lab:9464", "rig2.lab:9464", "rig3.lab:9464"]
        labels:
          lab: wear
