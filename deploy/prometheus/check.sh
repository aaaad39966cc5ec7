#!/bin/bash
# The Prometheus files in the test command: the fleet config and the alert
# rules parse (promtool check config / check rules), every alert fires on
# the series written for it and stays silent on the others (promtool test
# rules), and a rule broken on purpose fails that test (so it can disagree).
# Usage: check.sh
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
command -v promtool > /dev/null || { echo "check: no promtool: run deploy/install-deps.sh" >&2; exit 1; }
cd "$here"
promtool check config prometheus.yml
promtool check rules shuttle-alerts.yml
promtool test rules shuttle-alerts.test.yml

work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
# A drift threshold of 10 % would miss the 5.3 % drift the tests write.
sed 's|/ shuttle_axis_predicted_cycle_hz > 0.05|/ shuttle_axis_predicted_cycle_hz > 0.10|' \
  shuttle-alerts.yml > "$work/shuttle-alerts.yml"
cmp -s shuttle-alerts.yml "$work/shuttle-alerts.yml" && { echo "check: the mutation did not apply" >&2; exit 1; }
cp shuttle-alerts.test.yml "$work/"
if (cd "$work" && promtool test rules shuttle-alerts.test.yml > /dev/null 2>&1); then
  echo "check: the rule tests pass with a broken drift rule: they cannot disagree" >&2
  exit 1
fi
echo "check: prometheus config and alert rules OK (a broken rule is caught)"
