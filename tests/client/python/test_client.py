"""The Python client and its plots against a running shuttled (ctest label
`python`). Standard library only, besides the client's own dependencies.

    SHUTTLE_TARGET=127.0.0.1:50051 python3 tests/client/python/test_client.py

Environment:
    SHUTTLE_TARGET     the server (default 127.0.0.1:50051)
    SHUTTLE_TOKEN      a bearer token, when the server has auth configured
    SHUTTLE_PY_STUBS   the generated stubs (default: the repository's build/proto/python)
    SHUTTLE_CLIENT_PY  the directory holding shuttle_client (default: client/python)
"""

import math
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
EXIT_NOT_FOUND = 20 + grpc.StatusCode.NOT_FOUND.value[0]
# The rate-vs-stroke curves: paper-compatible and predicted always, the
# others from the beyond-the-paper columns.
PAPER_CURVES = {"paper-compatible", "predicted"}
BEYOND_PAPER_CURVES = {"symmetric", "time-optimal", "feasible settings"}


def run_cli(*args, directory):
    """Runs `python3 -m shuttle_client ARGS --target TARGET`; returns the CompletedProcess."""
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join(
        [str(CLIENT_PY)] + ([env["PYTHONPATH"]] if env.get("PYTHONPATH") else []))
    env["MPLBACKEND"] = "Agg"
    env["PYTHONIOENCODING"] = "utf-8"  # "±" and "R²" whatever the locale
    env.setdefault("MPLCONFIGDIR", directory)
    return subprocess.run([sys.executable, "-m", "shuttle_client", *args, "--target", TARGET],
                          env=env, capture_output=True, encoding="utf-8", timeout=600)


def curve_names(axes):
    """{curve name: how many lines} of draw_rate_vs_stroke's "<load>, <curve>" labels."""
    names = {}
    for line in axes.get_lines():
        name = line.get_label().rsplit(", ", 1)[-1]
        names[name] = names.get(name, 0) + 1
    return names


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

    def test_max_rate_reports_beyond_the_paper(self):
        plan = CLIENT.plan_max_rate(0.04, omit_trajectory=True)
        optimal, feasible = plan.time_optimal, plan.feasible_settings
        self.assertGreater(optimal.symmetric_cycle_hz, 0.0)
        self.assertGreater(optimal.paper_cycle_hz, 0.0)
        self.assertGreaterEqual(optimal.cycle_hz, optimal.symmetric_cycle_hz * (1 - 1e-9))
        self.assertGreater(feasible.cycle_hz, 0.0)
        self.assertLessEqual(feasible.cycle_hz, optimal.cycle_hz * (1 + 1e-9))
        self.assertGreater(feasible.vendor_settings.distance_counts, 0)
        self.assertGreater(plan.thermal.rms_torque_n_m, 0.0)
        self.assertGreater(plan.energy.electrical_input_j, 0.0)

    def test_report_options_and_measured_stage_values(self):
        plan = CLIENT.plan_max_rate(0.04, omit_trajectory=True, thermal_time_constant_s=120.0,
                                    motor_constant_n_m_per_sqrt_w=0.3, regen_efficiency=0.5,
                                    effective_inertia_kg_m2=3e-5, coulomb_torque_n_m=0.05)
        self.assertAlmostEqual(plan.thermal.time_constant_s, 120.0, places=9)
        self.assertAlmostEqual(plan.effective_inertia_kg_m2 / 3e-5, 1.0, places=9)
        self.assertGreater(plan.cycle_hz, 0.0)

    def test_invalid_regen_efficiency_names_the_field(self):
        with self.assertRaises(ShuttleError) as caught:
            CLIENT.plan_max_rate(0.04, omit_trajectory=True, regen_efficiency=1.5)
        self.assertEqual(caught.exception.code, grpc.StatusCode.INVALID_ARGUMENT)
        self.assertTrue(any("regen_efficiency" in v.field for v in caught.exception.violations),
                        caught.exception.violations)

    def test_invalid_stroke_names_the_field(self):
        with self.assertRaises(ShuttleError) as caught:
            CLIENT.plan_max_rate(-0.04)
        self.assertEqual(caught.exception.code, grpc.StatusCode.INVALID_ARGUMENT)
        self.assertTrue(any("stroke_m" in v.field for v in caught.exception.violations),
                        caught.exception.violations)


@unittest.skipIf(os.environ.get("SHUTTLE_FAKE_SERVER"),
                 "the real server's drive-timing model (client_python_real_server_test)")
class DriveTimingTest(unittest.TestCase):
    """The drive's per-move timing (issue 11): band, overrides, calibration."""

    def test_predict_has_the_band_and_the_overhead(self):
        plan = CLIENT.predict(51200, 3000, 299880, dwell_ms=1.0)
        self.assertLess(plan.predicted_cycle_hz_low, plan.predicted_cycle_hz)
        self.assertGreater(plan.predicted_cycle_hz_high, plan.predicted_cycle_hz)
        self.assertGreater(plan.per_move_overhead_ms, 0.0)
        given = CLIENT.predict(51200, 3000, 299880, dwell_ms=1.0, ras_delay_ms=0.0,
                               move_done_verify_ms=0.0)
        self.assertAlmostEqual(given.predicted_cycle_hz, plan.predicted_cycle_hz_high, places=9)
        overridden = CLIENT.predict(51200, 3000, 299880, per_move_overhead_ms=5.0)
        self.assertAlmostEqual(overridden.per_move_overhead_ms, 5.0, places=12)
        self.assertTrue(overridden.drive_overhead.overhead_given)

    def test_calibrate_refits_and_refuses_the_impossible(self):
        fit = CLIENT.calibrate(51200, 3000, 299880, measured_cycle_hz=2.5, strokes_m=[0.02, 0.05])
        self.assertGreater(fit.per_move_overhead_ms, fit.modelled_overhead_ms)
        self.assertEqual([p.stroke_m for p in fit.predictions], [0.02, 0.05])
        with self.assertRaises(ShuttleError) as caught:
            CLIENT.calibrate(51200, 3000, 299880, measured_cycle_hz=5.0)
        self.assertEqual(caught.exception.code, grpc.StatusCode.OUT_OF_RANGE)
        self.assertTrue(any(v.field == "measured_cycle_hz" for v in caught.exception.violations),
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

    def test_batches_and_per_point_events_give_the_same_points(self):
        batched = list(CLIENT.sweep_points([0.02, 0.03, 0.04, 0.05], paper_columns_only=True))
        events = list(CLIENT.sweep_events([0.02, 0.03, 0.04, 0.05], paper_columns_only=True))
        self.assertTrue(all(not e.HasField("point") for e in events))
        self.assertEqual(sum(len(e.points) for e in events), 4)
        per_point = list(CLIENT.sweep_points([0.02, 0.03, 0.04, 0.05], paper_columns_only=True,
                                             per_point_events=True))
        self.assertEqual([p.index for p in batched], [0, 1, 2, 3])
        self.assertEqual(batched, per_point)

    def test_sweep_command_writes_csv(self):
        with tempfile.TemporaryDirectory() as directory:
            done = run_cli("sweep", "--strokes", "2cm,4cm", "--paper-columns-only",
                           directory=directory)
        self.assertEqual(done.returncode, 0, done.stderr)
        lines = done.stdout.splitlines()
        self.assertEqual(len(lines), 3, done.stdout)
        self.assertTrue(lines[0].startswith("index,motor,profile,stroke_m,load_kg,cycle_hz"))
        self.assertTrue(lines[2].startswith("1,"), lines[2])

    def test_stroke_range_includes_the_stop(self):
        points = CLIENT.sweep(stroke_range=(0.015, 0.03, 0.005))
        self.assertEqual(len(points), 4)
        self.assertAlmostEqual(points[-1].stroke_m, 0.03, places=9)

    def test_beyond_the_paper_columns(self):
        for point in CLIENT.sweep([0.02, 0.04], loads_kg=[0.0, 40 * LB]):
            self.assertEqual(point.error, "", point)
            self.assertGreater(point.symmetric_cycle_hz, 0.0, point)
            self.assertGreaterEqual(point.time_optimal_cycle_hz,
                                    point.symmetric_cycle_hz * (1 - 1e-9), point)
            self.assertGreater(point.feasible_cycle_hz, 0.0, point)
            self.assertLessEqual(point.feasible_cycle_hz,
                                 point.time_optimal_cycle_hz * (1 + 1e-9), point)
            # Paper-compatible: the symmetric rate, paper-stepped (a few percent off).
            self.assertLess(abs(point.paper_cycle_hz / point.symmetric_cycle_hz - 1.0), 0.15,
                            point)
            self.assertGreater(point.feasible_settings.distance_counts, 0, point)
            self.assertGreater(point.rms_torque_n_m, 0.0, point)
            self.assertGreater(point.rated_torque_n_m, 0.0, point)

    def test_paper_columns_only_leaves_them_out(self):
        (point,) = CLIENT.sweep([0.04], paper_columns_only=True)
        self.assertEqual(point.error, "", point)
        self.assertGreater(point.cycle_hz, 0.0)
        self.assertGreater(point.predicted_cycle_hz, 0.0)
        self.assertEqual(point.time_optimal_cycle_hz, 0.0)
        self.assertEqual(point.symmetric_cycle_hz, 0.0)
        self.assertEqual(point.feasible_cycle_hz, 0.0)


class IdentifyTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        summaries = [e.summary for e in CLIENT.execute(3, stroke_m=0.04, telemetry_hz=0.0)
                     if e.HasField("summary")]
        assert len(summaries) == 1, summaries
        cls.run_id = summaries[0].run_id
        cls.directory = tempfile.TemporaryDirectory(prefix="shuttle_identify_")

    @classmethod
    def tearDownClass(cls):
        cls.directory.cleanup()

    def test_identify_round_trip(self):
        response = CLIENT.identify(self.run_id)
        self.assertEqual(response.run_id, self.run_id)
        self.assertNotEqual(response.axis, "")
        for estimate in (response.effective_inertia_kg_m2,
                         response.viscous_damping_n_m_s_per_rad, response.coulomb_torque_n_m):
            self.assertLessEqual(estimate.ci95_low, estimate.value)
            self.assertLessEqual(estimate.value, estimate.ci95_high)
            self.assertGreaterEqual(estimate.std_error, 0.0)
        self.assertGreater(response.effective_inertia_kg_m2.value, 0.0)
        self.assertGreater(response.samples_used, 0)
        self.assertGreater(response.r_squared, 0.0)
        self.assertLessEqual(response.r_squared, 1.0)
        self.assertGreater(response.model_effective_inertia_kg_m2, 0.0)
        self.assertTrue(response.identified_stage.HasField("effective_inertia_kg_m2"))
        self.assertEqual(response.identified_stage.effective_inertia_kg_m2,
                         response.effective_inertia_kg_m2.value)
        self.assertGreater(response.measured_cycle_hz, 0.0)
        for predicted, error in ((response.model_predicted_cycle_hz, response.model_rate_error),
                                 (response.identified_predicted_cycle_hz,
                                  response.identified_rate_error)):
            self.assertGreater(predicted, 0.0)
            self.assertAlmostEqual(error, response.measured_cycle_hz / predicted - 1.0, places=9)

    def test_replan_with_the_identified_stage(self):
        response = CLIENT.identify(self.run_id)
        plan = CLIENT.plan_max_rate(0.04, stage=response.identified_stage, omit_trajectory=True)
        self.assertAlmostEqual(plan.effective_inertia_kg_m2 /
                               response.effective_inertia_kg_m2.value, 1.0, places=9)
        self.assertGreater(plan.cycle_hz, 0.0)

    def test_identify_options(self):
        response = CLIENT.identify(self.run_id, half_window=5, min_speed_fraction=0.1,
                                   min_speed_rad_s=1.0)
        self.assertGreater(response.samples_used, 0)
        self.assertGreaterEqual(response.speed_threshold_rad_s, 1.0)

    def test_unknown_run_is_not_found(self):
        with self.assertRaises(ShuttleError) as caught:
            CLIENT.identify("no-such-run")
        self.assertEqual(caught.exception.code, grpc.StatusCode.NOT_FOUND)
        self.assertIn("no-such-run", caught.exception.message)

    def test_empty_run_id_names_the_field(self):
        with self.assertRaises(ShuttleError) as caught:
            CLIENT.identify("")
        self.assertEqual(caught.exception.code, grpc.StatusCode.INVALID_ARGUMENT)
        self.assertIn("run_id", [v.field for v in caught.exception.violations])

    def test_identify_command_prints_the_fit(self):
        completed = run_cli("identify", self.run_id, directory=self.directory.name)
        self.assertEqual(completed.returncode, 0, completed.stderr)
        for text in ("effective inertia", "viscous damping", "Coulomb torque", "±", "95 % CI",
                     "R²", "measured rate"):
            self.assertIn(text, completed.stdout)
        for name in ("model predicts", "fit predicts"):
            self.assertRegex(completed.stdout, name + r" +\S+ Hz, error [+-]\d+\.\d\d %")

    def test_identify_command_of_an_unknown_run(self):
        completed = run_cli("identify", "no-such-run", directory=self.directory.name)
        self.assertEqual(completed.returncode, EXIT_NOT_FOUND, completed.stderr)
        self.assertIn("NOT_FOUND", completed.stderr)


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
        completed = run_cli("plot", *args, "--out", str(out), directory=self.directory.name)
        self.assertEqual(completed.returncode, 0, completed.stderr)
        self.assertTrue(out.is_file(), completed.stderr)
        data = out.read_bytes()
        self.assertTrue(data.startswith(PNG_SIGNATURE), name)
        self.assertGreater(len(data), 10_000, name)
        return out

    def test_rate_vs_stroke(self):
        self.plot("rate.png", "rate-vs-stroke", "--strokes", "1.5cm:10cm:0.5cm", "--loads",
                  "0,40lb,80lb")

    def test_rate_vs_stroke_paper_columns_only(self):
        self.plot("rate_paper.png", "rate-vs-stroke", "--strokes", "2cm:6cm:1cm",
                  "--paper-columns-only")

    def draw(self, points):
        """draw_rate_vs_stroke's curve names (with their line counts) of `points`."""
        from shuttle_client import plots
        figure, axes = plots.plt.subplots()
        self.addCleanup(plots.plt.close, figure)
        self.assertIs(plots.draw_rate_vs_stroke(axes, points), axes)
        self.assertEqual(axes.get_xlabel(), "stroke (one way) [cm]")
        self.assertEqual(axes.get_ylabel(), "cycle rate [Hz]")
        return curve_names(axes)

    def test_rate_vs_stroke_draws_the_beyond_paper_curves(self):
        from shuttle_client import plots
        points = CLIENT.sweep([0.02, 0.04, 0.06], loads_kg=[0.0, 40 * LB])
        names = self.draw(points)
        self.assertEqual(set(names), PAPER_CURVES | BEYOND_PAPER_CURVES)
        self.assertTrue(all(count == 2 for count in names.values()), names)  # one per load
        out = pathlib.Path(self.directory.name) / "rate_in_process.png"
        self.assertEqual(plots.rate_vs_stroke(points, out), out)
        self.assertTrue(out.read_bytes().startswith(PNG_SIGNATURE))

    def test_rate_vs_stroke_without_the_beyond_paper_columns(self):
        names = self.draw(CLIENT.sweep([0.02, 0.04], paper_columns_only=True))
        self.assertEqual(set(names), PAPER_CURVES)

    def test_rate_curves_of_old_data_and_gaps(self):
        from shuttle_client import plots
        from shuttle.v1 import sweep_pb2
        old = [sweep_pb2.SweepPoint(index=i, stroke_m=s, cycle_hz=1.0 / s)
               for i, s in enumerate((0.02, 0.04))]
        self.assertEqual(set(self.draw(old)), {"paper-compatible"})
        curves = plots.rate_curves(old)
        self.assertEqual(list(curves), ["load 0 kg (0 lb)"])
        strokes_m, rates_hz = curves["load 0 kg (0 lb)"]["paper-compatible"]
        self.assertEqual(list(strokes_m), [0.02, 0.04])
        self.assertEqual(list(rates_hz), [50.0, 25.0])  # cycle_hz without paper_cycle_hz
        # A point without the time-optimal column leaves a gap, not a zero.
        mixed = [sweep_pb2.SweepPoint(stroke_m=0.02, cycle_hz=5.0, paper_cycle_hz=4.9,
                                      time_optimal_cycle_hz=5.5),
                 sweep_pb2.SweepPoint(stroke_m=0.04, cycle_hz=2.5),
                 sweep_pb2.SweepPoint(stroke_m=0.03, error="failed")]
        curves = plots.rate_curves(mixed)["load 0 kg (0 lb)"]
        self.assertEqual(set(curves), {"paper-compatible", "time-optimal"})
        self.assertEqual(list(curves["paper-compatible"][1]), [4.9, 2.5])
        optimal = curves["time-optimal"][1]
        self.assertEqual(optimal[0], 5.5)
        self.assertTrue(math.isnan(optimal[1]))

    def test_rate_curves_keep_motors_and_profiles_apart(self):
        from shuttle_client import plots
        from shuttle.v1 import sweep_pb2
        points = [sweep_pb2.SweepPoint(motor=m, profile="vendor_trapezoid", load_kg=0.0,
                                       stroke_m=s, cycle_hz=r / s)
                  for m, r in (("motor-a", 0.1), ("motor-b", 0.2)) for s in (0.02, 0.04)]
        curves = plots.rate_curves(points)
        self.assertEqual(sorted(curves), ["motor-a, load 0 kg (0 lb)",
                                          "motor-b, load 0 kg (0 lb)"])
        self.assertEqual(list(curves["motor-b, load 0 kg (0 lb)"]["paper-compatible"][1]),
                         [10.0, 5.0])

    def test_envelope(self):
        self.plot("env.png", "envelope", "--stroke", "4cm", "--rate", "2hz")

    def test_trajectory(self):
        self.plot("traj.png", "trajectory", "--stroke", "4cm", "--rate", "2hz")


if __name__ == "__main__":
    unittest.main()
