"""A tiny fake shuttled for checking the Python client without the real one:
plausible numbers (no physics), trapezoidal trajectories, BadRequest errors.

    python3 fake_server.py [--port 0]   # prints "127.0.0.1:<port>", serves until killed

or start(port=0) -> (server, target) from Python.
"""

import argparse
import math
import os
import pathlib
import sys
import time
from concurrent import futures

_CLIENT_PY = pathlib.Path(os.environ.get(
    "SHUTTLE_CLIENT_PY", pathlib.Path(__file__).resolve().parents[3] / "client" / "python"))
sys.path.insert(0, str(_CLIENT_PY))

import grpc  # noqa: E402

from shuttle_client import _stubs  # noqa: E402,F401  (stubs on sys.path)
from google.rpc import error_details_pb2  # noqa: E402
from shuttle.v1 import execute_pb2, motion_pb2, motion_pb2_grpc, plan_pb2, runs_pb2  # noqa: E402
from shuttle.v1 import stage_pb2, sweep_pb2  # noqa: E402

LEAD_M = 0.01           # [m/rev]
COUNTS_PER_REV = 6400
INERTIA = 2e-5          # [kg m^2]
COULOMB = 0.04          # [N m]
VISCOUS = 1e-5          # [N m s/rad]
FLOOR = 0.1             # [N m]
PEAK = ((0.0, 0.95), (1000.0, 0.9), (2000.0, 0.8), (3000.0, 0.6), (4000.0, 0.35))


def _bad_request(context, code, message, field, description):
    status = error_details_pb2.Status(code=code.value[0], message=message)
    status.details.add().Pack(error_details_pb2.BadRequest(field_violations=[
        error_details_pb2.BadRequest.FieldViolation(field=field, description=description)]))
    context.set_trailing_metadata((("grpc-status-details-bin", status.SerializeToString()),))
    context.abort(code, message)


def _rate(stroke_m, load_kg):
    return 0.1076 / stroke_m / (1.0 + load_kg / 100.0)


def _trapezoid(stroke_m, cycle_hz, nodes=200, ramp=0.125):
    """A trapezoidal out-and-back cycle sampled at nodes + 1 instants."""
    traj = plan_pb2.Trajectory()
    period = 1.0 / cycle_hz
    move = period / 2.0
    ta = ramp * 2.0 * move  # ramp time of one move
    vmax = stroke_m / (move - ta)
    acc = vmax / ta
    for i in range(nodes + 1):
        t = period * i / nodes
        tm = t % move if i < nodes else move
        sign = 1.0 if t < move else -1.0
        if tm < ta:
            x, v, a = 0.5 * acc * tm * tm, acc * tm, acc
        elif tm < move - ta:
            x, v, a = 0.5 * acc * ta * ta + vmax * (tm - ta), vmax, 0.0
        else:
            r = move - tm
            x, v, a = stroke_m - 0.5 * acc * r * r, acc * r, -acc
        position = x if sign > 0 else stroke_m - x
        omega = v / LEAD_M * 2.0 * math.pi
        net = INERTIA * a / LEAD_M * 2.0 * math.pi
        traj.time_s.append(t)
        traj.position_m.append(position)
        traj.velocity_m_s.append(sign * v)
        traj.acceleration_m_s2.append(sign * a)
        traj.net_torque_n_m.append(sign * net)
        traj.motor_torque_n_m.append(sign * (net + (COULOMB + VISCOUS * omega) * (v > 0)))
        traj.speed_rpm.append(sign * v / LEAD_M * 60.0)
    return traj


def _vendor(stroke_m):
    return plan_pb2.VendorSettings(distance_counts=round(stroke_m / LEAD_M * COUNTS_PER_REV),
                                   vel_limit_rpm=3000.0, acc_limit_rpm_s=299880.0, dwell_ms=1.0)


class FakeMotion(motion_pb2_grpc.MotionServicer):
    def __init__(self):
        self.runs = {}

    def Plan(self, request, context):
        load = request.stage.load_kg if request.stage.HasField("load_kg") else 0.0
        goal = request.WhichOneof("goal")
        response = plan_pb2.PlanResponse(mode="physical" if request.options.mode == 2 else "paper")
        if goal == "max_rate":
            stroke = request.max_rate.stroke_m
            if not stroke > 0:
                _bad_request(context, grpc.StatusCode.INVALID_ARGUMENT, "invalid plan request",
                             "max_rate.stroke_m", f"must be > 0, got {stroke}")
            response.branch = "max_trajectory"
            response.cycle_hz = _rate(stroke, load)
        elif goal == "fixed_rate":
            stroke = request.fixed_rate.stroke_m * 0.93
            response.branch = "max_to_real"
            response.cycle_hz = request.fixed_rate.cycle_hz
            response.desired.CopyFrom(_trapezoid(request.fixed_rate.stroke_m, response.cycle_hz))
        elif goal == "stroke_for_rate":
            stroke = 0.1076 / request.stroke_for_rate.cycle_hz
            response.branch = "max_trajectory"
            response.cycle_hz = request.stroke_for_rate.cycle_hz
        elif goal == "predict":
            response.branch = "vendor_prediction"
            response.vendor_settings.CopyFrom(request.predict.vendor_settings)
            response.predicted_cycle_hz = 2.6
            return response
        else:
            _bad_request(context, grpc.StatusCode.INVALID_ARGUMENT, "no goal", "goal", "not set")
        response.stroke_m = stroke
        response.vendor_settings.CopyFrom(_vendor(stroke))
        response.predicted_cycle_hz = response.cycle_hz * 0.97
        if not request.omit_trajectory:
            response.trajectory.CopyFrom(_trapezoid(stroke, response.cycle_hz))
            response.peak_rpm = max(abs(s) for s in response.trajectory.speed_rpm)
        return response

    def Sweep(self, request, context):
        strokes = list(request.strokes_m)
        if request.HasField("stroke_range"):
            r = request.stroke_range
            n = math.floor((r.stop - r.start) / r.step + 1e-9) + 1
            strokes += [r.start + i * r.step for i in range(n)]
        loads = list(request.loads_kg) or [request.stage.load_kg]
        total = len(strokes) * len(loads)
        index = 0
        for load in loads:
            for stroke in strokes:
                point = sweep_pb2.SweepPoint(index=index, load_kg=load, stroke_m=stroke,
                                             cycle_hz=_rate(stroke, load),
                                             vendor_settings=_vendor(stroke))
                point.predicted_cycle_hz = point.cycle_hz * 0.97
                if request.execute:
                    point.executed = True
                    point.measured_cycle_hz = point.cycle_hz * 0.95
                index += 1
                yield sweep_pb2.SweepEvent(point=point, done=index, total=total)

    def DescribeStage(self, request, context):
        motor = stage_pb2.Motor(catalog_name="fake-motor", max_speed_rpm=4000.0,
                                peak=[stage_pb2.CurvePoint(speed_rpm=s, torque_n_m=t)
                                      for s, t in PEAK])
        stage = stage_pb2.StageModel(stage_name="reference", motor=motor, load_kg=0.0,
                                     viscous_damping_n_m_s_per_rad=VISCOUS,
                                     torque_floor_n_m=FLOOR, travel_m=0.3)
        return motion_pb2.StageDescription(
            axis=request.axis or "axis0", backend="virtual", stage=stage,
            effective_inertia_kg_m2=INERTIA, coulomb_torque_n_m=COULOMB, travel_m=0.3,
            max_vel_limit_rpm=4000.0, max_acc_limit_rpm_s=500000.0, axis_state="ready",
            axes=["axis0"], motors=["fake-motor"], stages=["reference"])

    def Execute(self, request, context):
        run_id = f"run-{len(self.runs) + 1}"
        yield execute_pb2.ExecuteEvent(accepted=execute_pb2.Accepted(
            run_id=run_id, axis=request.axis or "axis0", predicted_cycle_hz=2.6))
        for cycle in range(1, request.cycles + 1):
            yield execute_pb2.ExecuteEvent(cycle=execute_pb2.CycleCompleted(cycle=cycle,
                                                                             period_s=0.39))
        summary = execute_pb2.ExecuteSummary(
            run_id=run_id, axis=request.axis or "axis0", measured_cycle_hz=2.56,
            predicted_cycle_hz=2.6, completed_cycles=request.cycles,
            requested_cycles=request.cycles, stop_reason="completed", axis_state="ready")
        self.runs[run_id] = runs_pb2.Run(run_id=run_id, axis=summary.axis, state="completed",
                                         summary=summary)
        yield execute_pb2.ExecuteEvent(summary=summary)

    def Stop(self, request, context):
        return motion_pb2.StopResponse(axis_state="ready")

    def GetRun(self, request, context):
        if request.run_id not in self.runs:
            context.abort(grpc.StatusCode.NOT_FOUND, f"run {request.run_id}")
        return self.runs[request.run_id]

    def ListRuns(self, request, context):
        return runs_pb2.ListRunsResponse(runs=list(self.runs.values()))


def start(port=0):
    """Starts the fake on 127.0.0.1:port (0: a free one); returns (server, target)."""
    # No SO_REUSEPORT: otherwise port 0 may be given a port another server holds.
    server = grpc.server(futures.ThreadPoolExecutor(max_workers=8), options=[("grpc.so_reuseport", 0)])
    motion_pb2_grpc.add_MotionServicer_to_server(FakeMotion(), server)
    bound = server.add_insecure_port(f"127.0.0.1:{port}")
    server.start()
    return server, f"127.0.0.1:{bound}"


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--port", type=int, default=0)
    args = parser.parse_args()
    server, target = start(args.port)
    print(target, flush=True)
    try:
        while True:
            time.sleep(3600)
    except KeyboardInterrupt:
        server.stop(0)


if __name__ == "__main__":
    main()
