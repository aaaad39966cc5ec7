#!/usr/bin/env python3
"""shuttled's metrics scraped by a real Prometheus (Debian's), as a lab runs it.

Starts a shuttled (accelerated virtual axis) with --metrics-listen, then
Debian's prometheus on loopback with a scrape config for it, and drives the
server through shuttlectl, the user's entry point:
  - an Execute of N cycles: Prometheus's HTTP API shows
    shuttle_axis_cycles_total risen by exactly N, the run counted under its
    stop reason, and the RPC histogram holding the Plan and Execute calls made;
  - a detached run: /metrics during it carries the per-axis series with the
    run's live values, and `promtool check metrics` passes on it;
  - bad input: a taken or malformed metrics address fails start-up with a
    message naming it; a scraper that holds its connection without sending is
    dropped after metrics.timeout_ms while another scrape is served.

Usage: prometheus_test.py SHUTTLED SHUTTLECTL
"""
import json
import os
import socket
import subprocess
import sys
import tempfile
import time
import unittest
import urllib.parse
import urllib.request

SHUTTLED = SHUTTLECTL = None
CYCLES = 60          # the Execute's cycles
PLANS = 3            # Plan calls made through shuttlectl
SCRAPE_INTERVAL = "250ms"


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def http_get(url, timeout=5.0):
    with urllib.request.urlopen(url, timeout=timeout) as response:
        return response.read().decode()


def wait_for(what, predicate, timeout_s=30.0, period_s=0.1):
    """Polls `predicate` until it returns a truthy value; fails naming `what`."""
    deadline = time.monotonic() + timeout_s
    last = None
    while time.monotonic() < deadline:
        try:
            last = predicate()
        except (OSError, ValueError) as e:  # not up yet
            last = e
        if last and not isinstance(last, Exception):
            return last
        time.sleep(period_s)
    raise AssertionError(f"timed out after {timeout_s} s waiting for {what} (last: {last!r})")


def terminate(proc):
    """SIGTERM, then SIGKILL if it has not exited within 20 s."""
    proc.terminate()
    try:
        proc.wait(timeout=20)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.wait()


class Shuttled:
    """A shuttled process; its gRPC target and metrics port from its first lines."""

    def __init__(self, workdir, *extra):
        self.log_path = os.path.join(workdir, "shuttled.log")
        self.log = open(self.log_path, "w")  # its log: never a pipe nobody reads
        self.proc = subprocess.Popen(
            [SHUTTLED, "--listen", "127.0.0.1:0", "--clock", "accelerated",
             "--run-db", os.path.join(workdir, "runs.db"), *extra],
            stdout=subprocess.PIPE, stderr=self.log, text=True)
        first = self.proc.stdout.readline()
        if "listening on" not in first:
            self.proc.kill()
            self.proc.wait()
            with open(self.log_path) as log:
                raise AssertionError(f"shuttled did not start: {first!r} {log.read()}")
        self.target = first.split()[-1]
        second = self.proc.stdout.readline()
        assert "metrics on http://" in second, second
        self.metrics_url = second.split()[-1]
        self.metrics_port = int(urllib.parse.urlparse(self.metrics_url).port)

    def stop(self):
        terminate(self.proc)
        self.proc.stdout.close()
        self.log.close()


def shuttlectl(target, *args, check=True):
    done = subprocess.run([SHUTTLECTL, "--target", target, *args], capture_output=True,
                          text=True, timeout=120)
    if check and done.returncode != 0:
        raise AssertionError(f"shuttlectl {' '.join(args)} exited {done.returncode}: "
                             f"{done.stdout}{done.stderr}")
    return done


class Prometheus:
    """Debian's prometheus on loopback, scraping one target every 250 ms."""

    def __init__(self, workdir, target):
        self.port = free_port()
        config = os.path.join(workdir, "prometheus.yml")
        with open(config, "w") as f:
            f.write(f"""global:
  scrape_interval: {SCRAPE_INTERVAL}
  scrape_timeout: 200ms
scrape_configs:
  - job_name: shuttle
    static_configs:
      - targets: ["{target}"]
""")
        self.log = open(os.path.join(workdir, "prometheus.log"), "w")
        self.proc = subprocess.Popen(
            ["prometheus", f"--config.file={config}",
             f"--storage.tsdb.path={os.path.join(workdir, 'tsdb')}",
             f"--web.listen-address=127.0.0.1:{self.port}", "--log.level=warn"],
            stdout=self.log, stderr=subprocess.STDOUT)
        wait_for("prometheus ready",
                 lambda: "Ready" in http_get(f"http://127.0.0.1:{self.port}/-/ready"))

    def query(self, expr):
        """The instant vector of `expr` now, as {labels-tuple: value}."""
        url = (f"http://127.0.0.1:{self.port}/api/v1/query?"
               + urllib.parse.urlencode({"query": expr}))
        answer = json.loads(http_get(url))
        if answer["status"] != "success":
            raise ValueError(answer)
        return {tuple(sorted(r["metric"].items())): float(r["value"][1])
                for r in answer["data"]["result"]}

    def value(self, expr):
        """The single value of `expr`, or None while it has none."""
        result = self.query(expr)
        if len(result) > 1:
            raise AssertionError(f"{expr} has {len(result)} series: {result}")
        return next(iter(result.values())) if result else None

    def stop(self):
        terminate(self.proc)
        self.log.close()


def settled(prom, expr, want, timeout_s=30.0):
    """Waits until Prometheus's latest sample of `expr` is `want`."""
    return wait_for(f"{expr} == {want}", lambda: prom.value(expr) == want, timeout_s)


class RealPrometheusTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.server = Shuttled(self.tmp.name, "--metrics-listen", "127.0.0.1:0")
        self.prom = Prometheus(self.tmp.name, f"127.0.0.1:{self.server.metrics_port}")

    def tearDown(self):
        self.prom.stop()
        self.server.stop()
        self.tmp.cleanup()

    def test_an_execute_of_n_cycles_counts_exactly_n_in_prometheus(self):
        started = time.monotonic()
        prom = self.prom
        cycles = 'shuttle_axis_cycles_total{job="shuttle",axis="axis0"}'
        before = wait_for("the first scrape", lambda: prom.value(cycles) is not None)
        before = prom.value(cycles)
        self.assertEqual(prom.value('up{job="shuttle"}'), 1.0)
        # Every stop reason's series is there from the start, at 0, so the
        # first run that ends with one is an increase (the limit alert).
        self.assertEqual(
            prom.value('shuttle_runs_finished_total{axis="axis0",reason="limit"}'), 0.0)
        # The gRPC port the alerts' descriptions name, beside the metrics port.
        grpc_port = self.server.target.rsplit(":", 1)[1]
        self.assertEqual(prom.value(f'shuttle_server_info{{grpc_port="{grpc_port}"}}'), 1.0)
        for _ in range(PLANS):
            shuttlectl(self.server.target, "plan", "--stroke", "4cm")
        done = shuttlectl(self.server.target, "execute", "--stroke", "4cm",
                          "--cycles", str(CYCLES))
        self.assertIn("completed", done.stdout)
        settled(prom, cycles, before + CYCLES)
        # A few scrapes later it has not moved past N.
        time.sleep(1.0)
        self.assertEqual(prom.value(cycles), before + CYCLES)
        self.assertEqual(
            prom.value('shuttle_runs_finished_total{axis="axis0",reason="completed"}'), 1.0)
        self.assertEqual(prom.value('shuttle_runs_started_total{axis="axis0"}'), 1.0)
        self.assertEqual(prom.value('shuttle_runs_running{axis="axis0"}'), 0.0)
        plan = '/shuttle.v1.Motion/Plan'
        execute = '/shuttle.v1.Motion/Execute'
        self.assertEqual(
            prom.value(f'shuttle_rpc_handling_seconds_count{{method="{plan}"}}'), PLANS)
        self.assertEqual(
            prom.value(f'shuttle_rpc_handling_seconds_count{{method="{execute}"}}'), 1.0)
        self.assertEqual(
            prom.value(f'shuttle_rpc_handled_total{{method="{execute}",code="OK"}}'), 1.0)
        # Every Plan answered within the histogram's 1 s bucket.
        self.assertEqual(
            prom.value(f'shuttle_rpc_handling_seconds_bucket{{method="{plan}",le="1"}}'), PLANS)
        self.assertEqual(prom.value('shuttle_axis_state{axis="axis0",state="ready"}'), 1.0)
        print(f"real-Prometheus test: {time.monotonic() - started:.1f} s from Prometheus "
              f"ready to the last query", file=sys.stderr)

    def test_metrics_during_a_run_carry_its_live_values(self):
        shuttlectl(self.server.target, "execute", "--stroke", "4cm", "--cycles", "1000000",
                   "--detach")
        text = wait_for("a run's cycles in /metrics", lambda: (
            lambda t: t if 'shuttle_axis_state{axis="axis0",state="moving"} 1' in t
            and float(series(t, 'shuttle_run_cycles_done{axis="axis0"}')) > 20 else None)(
                http_get(self.server.metrics_url)))
        self.assertEqual(series(text, 'shuttle_run_cycles_requested{axis="axis0"}'), "1000000")
        measured = float(series(text, 'shuttle_axis_measured_cycle_hz{axis="axis0"}'))
        predicted = float(series(text, 'shuttle_axis_predicted_cycle_hz{axis="axis0"}'))
        self.assertAlmostEqual(measured / predicted, 1.0, delta=0.03)
        self.assertGreater(float(series(text, 'shuttle_axis_peak_torque_newton_meters{axis="axis0"}')), 0)
        self.assertGreater(
            float(series(text, 'shuttle_axis_following_error_max_meters{axis="axis0"}')), 0)
        self.assertEqual(series(text, 'shuttle_runs_running{axis="axis0"}'), "1")
        self.assertEqual(series(text, 'shuttle_axis_busy{axis="axis0"}'), "1")
        self.assertGreater(float(series(text, 'shuttle_axis_cycles_total{axis="axis0"}')), 20)
        for name in ("shuttle_axis_faults_total", "shuttle_axis_estops_total",
                     "shuttle_axis_host_watchdog_trips_total", "shuttle_streams_in_use",
                     "shuttle_request_queue_depth", "shuttle_record_queue_batches",
                     "shuttle_record_written_bytes_total", "shuttle_record_write_errors_total",
                     "shuttle_record_database_bytes", "shuttle_record_free_bytes",
                     "shuttle_record_free_recording_seconds", "shuttle_axis_alerts_total"):
            self.assertIn(f"\n{name}", text, name)
        lint = subprocess.run(["promtool", "check", "metrics"], input=text, capture_output=True,
                              text=True)
        self.assertEqual(lint.returncode, 0, lint.stdout + lint.stderr)
        # An operator's Stop is counted under its reason, and Prometheus sees it.
        shuttlectl(self.server.target, "stop")
        settled(self.prom, 'shuttle_runs_finished_total{axis="axis0",reason="stopped"}', 1.0)
        settled(self.prom, 'shuttle_axis_predicted_cycle_hz{axis="axis0"}', 0.0)


def series(text, name_and_labels):
    """The value of one series in an exposition text."""
    for line in text.splitlines():
        if line.startswith(name_and_labels + " "):
            return line.split()[-1]
    raise ValueError(f"{name_and_labels} not in the exposition")


class BadMetricsInputTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()

    def tearDown(self):
        self.tmp.cleanup()

    def start_failing(self, *args):
        done = subprocess.run(
            [SHUTTLED, "--listen", "127.0.0.1:0", "--run-db",
             os.path.join(self.tmp.name, "runs.db"), *args],
            capture_output=True, text=True, timeout=30)
        self.assertNotEqual(done.returncode, 0)
        self.assertNotIn("listening on", done.stdout)  # never a server without its metrics
        return done.stderr

    def test_a_taken_port_fails_start_up_naming_it(self):
        with socket.socket() as taken:
            taken.bind(("127.0.0.1", 0))
            taken.listen()
            port = taken.getsockname()[1]
            err = self.start_failing("--metrics-listen", f"127.0.0.1:{port}")
        self.assertIn(f"metrics_listen = 127.0.0.1:{port}", err)
        self.assertIn("cannot serve metrics there", err)

    def test_a_malformed_address_is_refused_naming_the_flag(self):
        err = self.start_failing("--metrics-listen", "9464")
        self.assertIn("--metrics-listen = '9464'", err)
        err = self.start_failing("--metrics-listen", "127.0.0.1:99999")
        self.assertIn("port in [0, 65535]", err)

    def test_a_scraper_holding_its_connection_is_dropped_and_others_are_served(self):
        config = os.path.join(self.tmp.name, "shuttled.yaml")
        with open(config, "w") as f:
            f.write("metrics: {listen: '127.0.0.1:0', timeout_ms: 500}\n")
        server = Shuttled(self.tmp.name, "--config", config)
        try:
            hung = socket.create_connection(("127.0.0.1", server.metrics_port))
            hung.sendall(b"GET /metrics HTTP/1.1\r\n")  # and never the rest
            held_at = time.monotonic()
            # Meanwhile another scrape and a Plan are served.
            self.assertIn("shuttle_axis_state", http_get(server.metrics_url))
            shuttlectl(server.target, "plan", "--stroke", "4cm")
            hung.settimeout(10.0)
            answer = b""
            while chunk := hung.recv(4096):  # civetweb may answer 400 first; then it closes
                answer += chunk
            held_s = time.monotonic() - held_at
            self.assertTrue(answer == b"" or answer.startswith(b"HTTP/1.0 4"), answer)
            hung.close()
            self.assertLess(held_s, 5.0, "the hung scraper was not dropped near its timeout")
        finally:
            server.stop()


if __name__ == "__main__":
    SHUTTLED, SHUTTLECTL = sys.argv[1], sys.argv[2]
    del sys.argv[1:3]
    unittest.main()
