"""The Python client and its plots against a running shuttled (ctest label
`python`). Standard library only, besides the client's own dependencies.

    SHUTTLE_TARGET=127.0.0.1:50051 python3 tests/client/python/test_client.py

Environment:
    SHUTTLE_TARGET     the server (default 127.0.0.1:50051)
    SHUTTLE_TOKEN      a bearer token, when the server has auth configured
    SHUTTLE_PY_STUBS   the generated stubs (default: the repository's build/proto/python)
    SHUTTLE_CLIENT_PY  the directory holding shuttle_client (default: client/python)
"""

import os
import pathlib
import subprocess
import sys
import tempfile
import unittest

_REPO = pathlib.Path(__file__).resolve().parents[3]
CLIENT_PY = pathlib.Path(os.environ.get("SHUTTLE_CLIENT_PY", _REPO / "client" / "python"))
sys.path.insert(0, str(CLIENT_PY))

import grpc  # noqa: E402

from shuttle_client import ShuttleClient, ShuttleError  # noqa: E402

TARGET = os.environ.get("SHUTTLE_TARGET", "127.0.0.1:50051")
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
LB = 0.45359237  # [kg]


def setUpModule():
    global CLIENT
    CLIENT = ShuttleClient(TARGET, timeout=120.0, token=os.environ.get("SHUTTLE_TOKEN"))
    try:
        CLIENT.wait_ready(timeout=15.0)
    except ShuttleError as error:
        raise RuntimeError(
            f"no shuttled at {TARGET} (set SHUTTLE_TARGET): {error}") from None


def tearDownModule():
    CLIENT.close()


class PlanTest(unittest.TestCase):
    def test_max_rate_for_4cm(self):
        plan = CLIENT.plan_max_rate(0.04)
        self.assertEqual(plan.branch, "max_trajectory")
        self.assertAlmostEqual(plan.stroke_m, 0.04, places=12)
        self.assertGreater(plan.cycle_hz, 0.0)
        self.assertGreater(plan.predicted_cycle_hz, 0.0)
        self.assertGreater(plan.vendor_settings.distance_counts, 0)
        self.assertGreater(plan.vendor_settings.vel_limit_rpm, 0.0)
        self.assertGreater(plan.vendor_settings.acc_limit_rpm_s, 0.0)

    def test_sweep_point_agrees_with_plan_within_2_percent(self):
        plan = CLIENT.plan_max_rate(0.04, omit_trajectory=True)
        points = CLIENT.sweep([0.04])
        self.assertEqual(len(points), 1)
        self.assertEqual(points[0].error, "")
        self.assertLess(abs(points[0].cycle_hz - plan.cycle_hz), 0.02 * plan.cycle_hz)

    def test_fixed_rate_has_result_and_desired_trajectories(self):
        plan = CLIENT.plan_fixed_rate(0.04, 2.0, profile="trapezoidal", mode="paper")
        self.assertIn(plan.branch, ("real_torque", "max_to_real"))
        self.assertAlmostEqual(plan.cycle_hz, 2.0, places=9)
        self.assertGreater(plan.stroke_m, 0.0)  # achieved; real_torque may overshoot a little
        self.assertGreater(len(plan.trajectory.time_s), 8)
        self.assertEqual(len(plan.desired.time_s), len(plan.trajectory.time_s))

    def test_invalid_stroke_names_the_field(self):
        with self.assertRaises(ShuttleError) as caught:
            CLIENT.plan_max_rate(-0.04)
        self.assertEqual(caught.exception.code, grpc.StatusCode.INVALID_ARGUMENT)
        self.assertTrue(any("stroke_m" in v.field for v in caught.exception.violations),
                        caught.exception.violations)


class SweepTest(unittest.TestCase):
    def test_small_grid_in_order(self):
        progress = []
        points = CLIENT.sweep([0.02, 0.04], loads_kg=[0.0, 40 * LB],
                              on_progress=lambda done, total: progress.append((done, total)))
        self.assertEqual([p.index for p in points], [0, 1, 2, 3])
        self.assertEqual(progress[-1], (4, 4))
        for point in points:
            self.assertEqual(point.error, "", point)
            self.assertGreater(point.cycle_hz, 0.0)
        by_key = {(round(p.load_kg, 6), round(p.stroke_m, 6)): p.cycle_hz for p in points}
        for load in (0.0, round(40 * LB, 6)):
            self.assertGreater(by_key[(load, 0.02)], by_key[(load, 0.04)])  # shorter is faster
        for stroke in (0.02, 0.04):
            self.assertGreaterEqual(by_key[(0.0, stroke)] * (1 + 1e-9),
                                    by_key[(round(40 * LB, 6), stroke)])  # heavier: not faster

    def test_stroke_range_includes_the_stop(self):
        points = CLIENT.sweep(stroke_range=(0.015, 0.03, 0.005))
        self.assertEqual(len(points), 4)
        self.assertAlmostEqual(points[-1].stroke_m, 0.03, places=9)


class DescribeTest(unittest.TestCase):
    def test_describe_stage(self):
        description = CLIENT.describe()
        self.assertNotEqual(description.axis, "")
        self.assertIn(description.axis, list(description.axes))
        self.assertIn(description.backend, ("virtual", "clearpath"))
        self.assertIn(description.axis_state,
                      ("disabled", "ready", "moving", "faulted", "e-stopped"))
        self.assertGreaterEqual(len(description.stage.motor.peak), 2)
        self.assertGreater(description.effective_inertia_kg_m2, 0.0)


class PlotTest(unittest.TestCase):
    def setUp(self):
        self.directory = tempfile.TemporaryDirectory(prefix="shuttle_plots_")
        self.addCleanup(self.directory.cleanup)

    def plot(self, name, *args):
        out = pathlib.Path(self.directory.name) / name
        env = dict(os.environ)
        env["PYTHONPATH"] = os.pathsep.join(
            [str(CLIENT_PY)] + ([env["PYTHONPATH"]] if env.get("PYTHONPATH") else []))
        env["MPLBACKEND"] = "Agg"
        env.setdefault("MPLCONFIGDIR", self.directory.name)
        completed = subprocess.run(
            [sys.executable, "-m", "shuttle_client", "plot", *args, "--target", TARGET,
             "--out", str(out)],
            env=env, capture_output=True, text=True, timeout=600)
        self.assertEqual(completed.returncode, 0, completed.stderr)
        self.assertTrue(out.is_file(), completed.stderr)
        data = out.read_bytes()
        self.assertTrue(data.startswith(PNG_SIGNATURE), name)
        self.assertGreater(len(data), 10_000, name)
        return out

    def test_rate_vs_stroke(self):
        self.plot("rate.png", "rate-vs-stroke", "--strokes", "1.5cm:10cm:0.5cm", "--loads",
                  "0,40lb,80lb")

    def test_envelope(self):
        self.plot("env.png", "envelope", "--stroke", "4cm", "--rate", "2hz")

    def test_trajectory(self):
        self.plot("traj.png", "trajectory", "--stroke", "4cm", "--rate", "2hz")


if __name__ == "__main__":
    unittest.main()
