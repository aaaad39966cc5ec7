"""A tiny fake shuttled for checking the Python client without the real one:
plausible numbers (no physics), trapezoidal trajectories (max-rate and
stroke-for-rate plans carry theirs too, as shuttled's do), BadRequest errors
(a stroke outside [1e-6, 100] m or past the 0.3 m travel fails as in
shuttled: the Plan call, or the sweep point with its error string), a
recommendation on every plan, the OUT_OF_RANGE refusal of a fixed rate the
motor cannot reach (above REACH_SHARE of the fake's max rate: about 2.8 Hz
at 4 cm) with a shuttle.v1.RateOutOfReach detail beside the BadRequest, and
that rate kept on a shorter stroke with allow_shorter_stroke (the shortfall
in stroke_shortfall_m), made-up beyond-the-paper reports (time-optimal >=
symmetric >= feasible settings, paper-compatible near symmetric), a
made-up Identify fit, the outputs' enums as shuttled sets them (branch,
mode, kind, limit, stop reason, axis and run states) and ListRuns' state
filter.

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
from shuttle.v1 import execute_pb2, identify_pb2, motion_pb2, motion_pb2_grpc  # noqa: E402
from shuttle.v1 import plan_pb2, runs_pb2, stage_pb2, sweep_pb2  # noqa: E402

LEAD_M = 0.01           # [m/rev]
COUNTS_PER_REV = 6400
INERTIA = 2e-5          # [kg m^2]
COULOMB = 0.04          # [N m]
VISCOUS = 1e-5          # [N m s/rad]
FLOOR = 0.1             # [N m]
TRAVEL_M = 0.3          # [m] the stage travel; longer strokes fail
PEAK = ((0.0, 0.95), (1000.0, 0.9), (2000.0, 0.8), (3000.0, 0.6), (4000.0, 0.35))
RATED = 0.5             # [N m] the rated curve, flat
DWELL_S = 1e-3          # [s] the default dwell after each move
# The beyond-the-paper rates as shares of the symmetric one (with dwell):
TIME_OPTIMAL_GAIN = 1.12
PAPER_SHARE = 0.985
FEASIBLE_SHARE = 0.9
# A fixed rate is reachable up to this share of _rate (the max-rate plan's):
# 2.798 Hz at 4 cm and no load; faster ones are refused (RateOutOfReach).
REACH_SHARE = 1.04


def _abort(context, code, message, details):
    """Aborts with a google.rpc.Status of `details` (messages) in the trailers."""
    status = error_details_pb2.Status(code=code.value[0], message=message)
    for detail in details:
        status.details.add().Pack(detail)
    context.set_trailing_metadata((("grpc-status-details-bin", status.SerializeToString()),))
    context.abort(code, message)


def _violation(field, description):
    return error_details_pb2.BadRequest(field_violations=[
        error_details_pb2.BadRequest.FieldViolation(field=field, description=description)])


def _bad_request(context, code, message, field, description):
    _abort(context, code, message, [_violation(field, description)])


def _stroke_error(stroke_m, field):
    """shuttled's refusal of a one-way stroke [m], as (gRPC code, message), or
    None: outside [1e-6, 100] m (INVALID_ARGUMENT), past the travel
    (OUT_OF_RANGE)."""
    if not 1e-6 <= stroke_m <= 100.0:
        return grpc.StatusCode.INVALID_ARGUMENT, (f"{field} = {stroke_m:g}: must be in "
                                                  "[1e-06, 100] m")
    if stroke_m > TRAVEL_M:
        return grpc.StatusCode.OUT_OF_RANGE, (f"{field} = {stroke_m:g}: past the stage travel "
                                              f"of {TRAVEL_M:g} m")
    return None


def _check_stroke(context, stroke_m, field):
    """Aborts the call as shuttled does for a stroke _stroke_error refuses."""
    refused = _stroke_error(stroke_m, field)
    if refused:
        _bad_request(context, refused[0], refused[1], field, refused[1])


def _rate(stroke_m, load_kg):
    return 0.1076 / stroke_m / (1.0 + load_kg / 100.0)


def _max_reach_hz(stroke_m, load_kg):
    """[Hz] The fastest fixed rate the fake keeps at a stroke."""
    return REACH_SHARE * _rate(stroke_m, load_kg)


def _max_reach_stroke_m(cycle_hz, load_kg):
    """[m] The longest stroke the fake keeps at a fixed rate (at most the travel)."""
    return min(TRAVEL_M, REACH_SHARE * _rate(1.0, load_kg) / cycle_hz)


def _refuse_rate(context, goal, load_kg):
    """Aborts as shuttled refuses a fixed rate the motor cannot reach:
    OUT_OF_RANGE, a BadRequest naming fixed_rate.cycle_hz and a
    RateOutOfReach with the limits."""
    reach = plan_pb2.RateOutOfReach(
        field="fixed_rate.cycle_hz", requested_cycle_hz=goal.cycle_hz, stroke_m=goal.stroke_m,
        max_cycle_hz_at_stroke=_max_reach_hz(goal.stroke_m, load_kg),
        max_stroke_m_at_rate=_max_reach_stroke_m(goal.cycle_hz, load_kg),
        reason="the fake's torque cannot keep the profile at that rate")
    message = (f"fixed_rate.cycle_hz = {goal.cycle_hz:g}: the motor cannot keep "
               f"{goal.cycle_hz:g} Hz at a stroke of {goal.stroke_m:g} m ({reach.reason}); at "
               f"most {reach.max_cycle_hz_at_stroke:.4g} Hz at that stroke, or at most "
               f"{reach.max_stroke_m_at_rate:.4g} m at that rate")
    _abort(context, grpc.StatusCode.OUT_OF_RANGE, message,
           [_violation("fixed_rate.cycle_hz", message), reach])


def _recommend(out, settings, predicted_hz, stroke_m, kind, why, thermal, shortfall_m=0.0,
               binding=plan_pb2.LIMIT_TORQUE_ENVELOPE):
    """Fills a Recommendation like shuttled's: the settings, their prediction
    with a +-2 % band, followable, the thermal check, the binding limit (a
    plan_pb2.Limit), the kind (a plan_pb2.RecommendationKind) and why."""
    out.vendor_settings.CopyFrom(settings)
    out.predicted_cycle_hz = predicted_hz
    out.predicted_cycle_hz_low = predicted_hz * 0.98
    out.predicted_cycle_hz_high = predicted_hz * 1.02
    out.stroke_m = stroke_m
    out.followable = True
    out.thermal_continuous = thermal.continuous
    out.thermal_time_allowed_s = thermal.time_allowed_s
    out.binding.limit = binding
    out.kind = kind
    out.why = why
    out.stroke_shortfall_m = shortfall_m


def _with_dwell(cycle_hz):
    return 1.0 / (1.0 / cycle_hz + 2.0 * DWELL_S)


def _rates(stroke_m, load_kg):
    """(time_optimal, symmetric, paper, feasible) [Hz] of a stroke, with dwell."""
    symmetric = _with_dwell(_rate(stroke_m, load_kg))
    return (symmetric * TIME_OPTIMAL_GAIN, symmetric, symmetric * PAPER_SHARE,
            symmetric * FEASIBLE_SHARE)


def _check_models(context, stage, options):
    """The validation of the real server's measured-value and report options."""
    checks = (
        (stage.HasField("effective_inertia_kg_m2"), "stage.effective_inertia_kg_m2",
         stage.effective_inertia_kg_m2, lambda v: v > 0, "must be > 0"),
        (stage.HasField("coulomb_torque_n_m"), "stage.coulomb_torque_n_m",
         stage.coulomb_torque_n_m, lambda v: v >= 0, "must be >= 0"),
        (options.HasField("thermal_time_constant_s"), "options.thermal_time_constant_s",
         options.thermal_time_constant_s, lambda v: 1e-3 <= v <= 1e7, "must be in [1e-3, 1e7]"),
        (options.HasField("motor_constant_n_m_per_sqrt_w"), "options.motor_constant_n_m_per_sqrt_w",
         options.motor_constant_n_m_per_sqrt_w, lambda v: 1e-6 <= v <= 1e6,
         "must be in [1e-6, 1e6]"),
        (options.HasField("regen_efficiency"), "options.regen_efficiency",
         options.regen_efficiency, lambda v: 0 <= v <= 1, "must be in [0, 1]"),
        (options.HasField("tracking_limit_counts"), "options.tracking_limit_counts",
         options.tracking_limit_counts, lambda v: 0 < v <= 1e9, "must be in (0, 1e9]"),
    )
    for given, field, value, ok, rule in checks:
        if given and not ok(value):
            _bad_request(context, grpc.StatusCode.INVALID_ARGUMENT, f"{field} = {value}: {rule}",
                         field, f"{field} = {value}: {rule}")


def _thermal(options, load_kg, out):
    """Made-up RMS torque growing with the load against a flat rated curve."""
    tau = options.thermal_time_constant_s if options.HasField("thermal_time_constant_s") else 600.0
    out.rms_torque_n_m = 0.3 * (1.0 + load_kg / 40.0)
    out.peak_torque_n_m = 0.9
    out.rms_speed_rpm = 1500.0
    out.rated_torque_n_m = RATED
    out.thermal_load = (out.rms_torque_n_m / RATED) ** 2
    out.continuous = out.thermal_load <= 1.0
    out.time_allowed_s = 0.0 if out.continuous else tau * math.log(
        out.thermal_load / (out.thermal_load - 1.0))
    out.time_constant_s = tau
    if not out.continuous:
        out.binding.limit = plan_pb2.LIMIT_THERMAL


def _energy(options, out):
    """Made-up work per cycle; the regenerated share follows the efficiency."""
    efficiency = options.regen_efficiency if options.HasField("regen_efficiency") else 0.8
    out.motoring_work_j = 0.5
    out.regenerated_work_j = 0.3
    out.friction_work_j = 0.2
    out.copper_loss_j = 0.1
    out.electrical_input_j = out.motoring_work_j + out.copper_loss_j
    out.electrical_returned_j = efficiency * out.regenerated_work_j
    out.net_electrical_j = out.electrical_input_j - out.electrical_returned_j
    out.regenerated_share = out.electrical_returned_j / out.electrical_input_j
    out.mean_electrical_power_w = out.net_electrical_j * 2.6
    out.peak_mechanical_power_w = 40.0


def _time_optimal(stroke_m, load_kg, out):
    time_optimal, symmetric, paper, _ = _rates(stroke_m, load_kg)
    out.cycle_hz = time_optimal
    out.symmetric_cycle_hz = symmetric
    out.paper_method_cycle_hz = paper
    out.gain_over_symmetric = time_optimal / symmetric - 1.0
    out.gain_over_paper = time_optimal / paper - 1.0
    out.stroke_m = stroke_m
    out.move_time_s = 1.0 / (2.0 * time_optimal) - DWELL_S
    out.accelerate_time_s = out.move_time_s * 0.55
    out.brake_time_s = out.move_time_s * 0.45
    out.peak_speed_rpm = 3000.0
    out.switch_position_m = stroke_m * 0.6
    out.binding.limit = plan_pb2.LIMIT_TORQUE_ENVELOPE


def _feasible(stroke_m, load_kg, out):
    time_optimal, _, _, feasible = _rates(stroke_m, load_kg)
    out.vendor_settings.CopyFrom(_vendor(stroke_m))
    out.vendor_settings.acc_limit_rpm_s *= 0.8
    out.cycle_hz = feasible
    out.predicted_cycle_hz = feasible * 0.99
    out.time_optimal_cycle_hz = time_optimal
    out.shortfall = 1.0 - feasible / time_optimal
    out.move_time_s = 1.0 / (2.0 * feasible) - DWELL_S
    out.peak_speed_rpm = 2800.0
    out.binding.limit = plan_pb2.LIMIT_TORQUE_ENVELOPE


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


def _sweep_point(request, index, stroke_m, load_kg, field="strokes_m[0]"):
    """One SweepPoint of a max-rate sweep; a stroke shuttled refuses fails
    the point with its error string and status, naming the Sweep request's
    field (the sweep goes on)."""
    point = sweep_pb2.SweepPoint(index=index, load_kg=load_kg, stroke_m=stroke_m)
    refused = _stroke_error(stroke_m, field)
    if refused:
        point.error = refused[1]
        point.status.code = refused[0].value[0]
        point.status.message = refused[1]
        return point
    point.cycle_hz = _rate(stroke_m, load_kg)
    point.vendor_settings.CopyFrom(_vendor(stroke_m))
    point.predicted_cycle_hz = point.cycle_hz * 0.97
    point.binding.limit = plan_pb2.LIMIT_TORQUE_ENVELOPE
    if not request.paper_columns_only:
        (point.time_optimal_cycle_hz, point.symmetric_cycle_hz,
         point.paper_method_cycle_hz, point.feasible_cycle_hz) = _rates(stroke_m, load_kg)
        feasible = plan_pb2.FeasibleSettings()
        _feasible(stroke_m, load_kg, feasible)
        point.feasible_settings.CopyFrom(feasible.vendor_settings)
        thermal = plan_pb2.Thermal()
        _thermal(request.options, load_kg, thermal)
        point.rms_torque_n_m = thermal.rms_torque_n_m
        point.rated_torque_n_m = thermal.rated_torque_n_m
        point.thermal_continuous = thermal.continuous
        point.thermal_time_allowed_s = thermal.time_allowed_s
        energy = plan_pb2.Energy()
        _energy(request.options, energy)
        point.energy_per_cycle_j = energy.net_electrical_j
        point.regenerated_share = energy.regenerated_share
    if request.execute:
        point.executed = True
        point.measured_cycle_hz = point.cycle_hz * 0.95
    return point


def _answer_duty(context, request, response):
    """A max rate with a duty, as shuttled answers it: the highest rate the
    duty holds (made up: the RMS torque scales with the rate), branch
    BRANCH_DUTY, recommendation kind RECOMMENDATION_KIND_DUTY;
    INVALID_ARGUMENT for a duty that is neither continuous nor a duration
    > 0, or both."""
    duty = request.max_rate.duty
    if duty.continuous == (duty.duration_s != 0.0):
        message = (f"max_rate.duty.duration_s = {duty.duration_s:g}: give continuous or a "
                   "duration_s > 0, not both or neither")
        _bad_request(context, grpc.StatusCode.INVALID_ARGUMENT, message,
                     "max_rate.duty.duration_s", message)
    if not duty.continuous and not duty.duration_s > 0.0:
        message = f"max_rate.duty.duration_s = {duty.duration_s:g}: must be > 0 s"
        _bad_request(context, grpc.StatusCode.INVALID_ARGUMENT, message,
                     "max_rate.duty.duration_s", message)
    load = response.thermal.thermal_load
    tau = response.thermal.time_constant_s
    allowed = 1.0 if duty.continuous else 1.0 / -math.expm1(-duty.duration_s / tau)
    share = min(1.0, math.sqrt(allowed / load)) if load > 0 else 1.0
    held = plan_pb2.Thermal()
    held.CopyFrom(response.thermal)
    if share < 1.0:
        held.continuous = duty.continuous
        held.time_allowed_s = 0.0 if duty.continuous else duty.duration_s
    settings = plan_pb2.VendorSettings()
    settings.CopyFrom(response.vendor_settings)
    settings.vel_limit_rpm *= share
    settings.acc_limit_rpm_s *= share * share
    response.branch = plan_pb2.BRANCH_DUTY
    response.vendor_settings.CopyFrom(settings)
    response.predicted_cycle_hz *= share
    text = "continuously" if duty.continuous else f"for {duty.duration_s:g} s from cold"
    why = (f"the max rate holds {text}: heat does not bind" if share >= 1.0 else
           f"the highest rate the motor holds {text}, {100.0 * (1.0 - share):.1f}% below the "
           "max rate")
    response.branch_reason = why
    _recommend(response.recommendation, settings, response.predicted_cycle_hz,
               response.stroke_m, plan_pb2.RECOMMENDATION_KIND_DUTY, why, held,
               binding=plan_pb2.LIMIT_THERMAL if share < 1.0 else plan_pb2.LIMIT_TORQUE_ENVELOPE)


class FakeMotion(motion_pb2_grpc.MotionServicer):
    def __init__(self):
        self.runs = {}

    def Plan(self, request, context):
        load = request.stage.load_kg if request.stage.HasField("load_kg") else 0.0
        goal = request.WhichOneof("goal")
        _check_models(context, request.stage, request.options)
        response = plan_pb2.PlanResponse(
            mode=plan_pb2.PLANNER_MODE_PHYSICAL
            if request.options.mode == plan_pb2.PLANNER_MODE_PHYSICAL
            else plan_pb2.PLANNER_MODE_PAPER)
        response.effective_inertia_kg_m2 = (request.stage.effective_inertia_kg_m2
                                            if request.stage.HasField("effective_inertia_kg_m2")
                                            else INERTIA)
        if goal == "max_rate":
            stroke = request.max_rate.stroke_m
            _check_stroke(context, stroke, "max_rate.stroke_m")
            response.branch = plan_pb2.BRANCH_MAX_TRAJECTORY
            response.cycle_hz = _rate(stroke, load)
        elif goal == "fixed_rate":
            fixed = request.fixed_rate
            _check_stroke(context, fixed.stroke_m, "fixed_rate.stroke_m")
            if not 0.0 < fixed.cycle_hz <= 1000.0:
                message = f"fixed_rate.cycle_hz = {fixed.cycle_hz:g}: must be in (0, 1000] Hz"
                _bad_request(context, grpc.StatusCode.INVALID_ARGUMENT, message,
                             "fixed_rate.cycle_hz", message)
            response.cycle_hz = fixed.cycle_hz
            if fixed.cycle_hz <= _max_reach_hz(fixed.stroke_m, load):
                stroke = fixed.stroke_m
                response.branch = plan_pb2.BRANCH_REAL_TORQUE
            elif fixed.allow_shorter_stroke:  # keep the time, give up stroke
                stroke = _max_reach_stroke_m(fixed.cycle_hz, load)
                response.branch = plan_pb2.BRANCH_MAX_TO_REAL
                response.stroke_shortfall_m = fixed.stroke_m - stroke
            else:
                _refuse_rate(context, fixed, load)
            if not request.omit_trajectory:
                response.desired.CopyFrom(_trapezoid(fixed.stroke_m, response.cycle_hz))
        elif goal == "stroke_for_rate":
            stroke = 0.1076 / request.stroke_for_rate.cycle_hz
            response.branch = plan_pb2.BRANCH_MAX_TRAJECTORY
            response.cycle_hz = request.stroke_for_rate.cycle_hz
        elif goal == "predict":
            response.branch = plan_pb2.BRANCH_VENDOR_PREDICTION
            response.vendor_settings.CopyFrom(request.predict.vendor_settings)
            response.predicted_cycle_hz = 2.6
            stroke = request.predict.vendor_settings.distance_counts / COUNTS_PER_REV * LEAD_M
            if stroke > 0:
                _time_optimal(stroke, load, response.time_optimal)
                _feasible(stroke, load, response.feasible_settings)
            response.followability.followable = True
            response.followability.acceleration_margin_rpm_s = 1000.0
            thermal = plan_pb2.Thermal()
            _thermal(request.options, load, thermal)
            _recommend(response.recommendation, response.vendor_settings,
                       response.predicted_cycle_hz, stroke,
                       plan_pb2.RECOMMENDATION_KIND_PREDICT,
                       "the settings given, as the motor runs them", thermal)
            return response
        else:
            _bad_request(context, grpc.StatusCode.INVALID_ARGUMENT, "no goal", "goal", "not set")
        response.stroke_m = stroke
        response.vendor_settings.CopyFrom(_vendor(stroke))
        response.predicted_cycle_hz = response.cycle_hz * 0.97
        if not request.omit_trajectory:
            response.trajectory.CopyFrom(_trapezoid(stroke, response.cycle_hz))
            response.peak_rpm = max(abs(s) for s in response.trajectory.speed_rpm)
        if goal == "fixed_rate":
            periodic = response.periodic
            periodic.stroke_m = request.fixed_rate.stroke_m * 0.9
            periodic.cycle_hz = response.cycle_hz
            periodic.speed_cap_stroke_m = request.fixed_rate.stroke_m * 1.2
            periodic.peak_rpm = 2900.0
            periodic.torque_utilisation = 1.0
            periodic.binding.limit = plan_pb2.LIMIT_TORQUE_ENVELOPE
        else:
            _time_optimal(stroke, load, response.time_optimal)
            _feasible(stroke, load, response.feasible_settings)
            response.followability.followable = True
            response.followability.acceleration_margin_rpm_s = 1000.0
        _thermal(request.options, load, response.thermal)
        _energy(request.options, response.energy)
        if goal == "fixed_rate":
            gentle = _vendor(stroke)
            gentle.acc_limit_rpm_s *= 0.6
            why = (f"the gentlest settings that keep {response.cycle_hz:g} Hz at {stroke:.4g} m: "
                   "the fake's made-up acceleration")
            if response.stroke_shortfall_m > 0:
                requested = request.fixed_rate.stroke_m
                why = (f"stroke shortfall: {response.stroke_shortfall_m:.4g} m, "
                       f"{100.0 * response.stroke_shortfall_m / requested:.1f}% short of the "
                       f"{requested:.4g} m requested (allow_shorter_stroke); " + why)
            _recommend(response.recommendation, gentle, response.cycle_hz, stroke,
                       plan_pb2.RECOMMENDATION_KIND_TARGET_RATE, why, response.thermal,
                       response.stroke_shortfall_m)
        elif goal == "max_rate" and request.max_rate.HasField("duty"):
            _answer_duty(context, request, response)
        elif goal == "stroke_for_rate":
            # As shuttled: the longest stroke whose settings keep the rate.
            _recommend(response.recommendation, response.vendor_settings,
                       response.cycle_hz, stroke, plan_pb2.RECOMMENDATION_KIND_TARGET_RATE,
                       "the longest stroke whose settings keep the rate", response.thermal)
        else:
            _recommend(response.recommendation, response.vendor_settings,
                       response.predicted_cycle_hz, stroke, plan_pb2.RECOMMENDATION_KIND_MAX_RATE,
                       "the max-rate plan's settings: the motor follows them", response.thermal)
        return response

    def Sweep(self, request, context):
        strokes = list(request.strokes_m)
        if request.HasField("stroke_range"):
            r = request.stroke_range
            n = math.floor((r.stop - r.start) / r.step + 1e-9) + 1
            strokes += [r.start + i * r.step for i in range(n)]
        loads = list(request.loads_kg) or [request.stage.load_kg]
        _check_models(context, request.stage, request.options)
        total = len(strokes) * len(loads)
        index = 0
        batch = []  # like shuttled: batches (here of up to 3 points) unless per_point_events
        for load in loads:
            for k, stroke in enumerate(strokes):
                field = "stroke_range" if not request.strokes_m else f"strokes_m[{k}]"
                point = _sweep_point(request, index, stroke, load, field)
                index += 1
                if request.per_point_events:
                    yield sweep_pb2.SweepEvent(point=point, done=index, total=total)
                    continue
                batch.append(point)
                if len(batch) == 3 or index == total:
                    yield sweep_pb2.SweepEvent(points=batch, done=index, total=total)
                    batch = []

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
            max_vel_limit_rpm=4000.0, max_acc_limit_rpm_s=500000.0,
            axis_state=execute_pb2.AXIS_STATE_READY,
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
            requested_cycles=request.cycles, stop_reason=execute_pb2.STOP_REASON_COMPLETED,
            axis_state=execute_pb2.AXIS_STATE_READY, alerts=0)
        self.runs[run_id] = runs_pb2.Run(run_id=run_id, axis=summary.axis,
                                         state=runs_pb2.RUN_STATE_COMPLETED, summary=summary)
        yield execute_pb2.ExecuteEvent(summary=summary)

    def Stop(self, request, context):
        return motion_pb2.StopResponse(axis_state=execute_pb2.AXIS_STATE_READY)

    def GetRun(self, request, context):
        if request.run_id not in self.runs:
            context.abort(grpc.StatusCode.NOT_FOUND, f"run {request.run_id}")
        return self.runs[request.run_id]

    def ListRuns(self, request, context):
        """As shuttled: newest first, at most `limit` (0: 50), of request.state
        only unless RUN_STATE_UNSPECIFIED."""
        runs = [run for run in reversed(self.runs.values())
                if request.state in (runs_pb2.RUN_STATE_UNSPECIFIED, run.state)
                and request.axis in ("", run.axis)]
        # Pages by position (the fake's runs do not change while listed).
        start = int(request.page_token or 0)
        size = request.page_size or request.limit or 50
        page = runs[start:start + size]
        more = start + size < len(runs)
        return runs_pb2.ListRunsResponse(runs=page,
                                         next_page_token=str(start + size) if more else "")

    def Identify(self, request, context):
        """A made-up fit near the fake's model, with the real server's errors:
        INVALID_ARGUMENT (BadRequest) for bad options, NOT_FOUND for an
        unknown run."""
        if not request.run_id:
            _bad_request(context, grpc.StatusCode.INVALID_ARGUMENT,
                         'run_id = "": give the id of a recorded run', "run_id",
                         'run_id = "": give the id of a recorded run')
        if request.half_window != 0 and not 2 <= request.half_window <= 1000:
            _bad_request(context, grpc.StatusCode.INVALID_ARGUMENT, "invalid identify request",
                         "half_window", f"half_window = {request.half_window}: must be in "
                         "[2, 1000]")
        fraction = request.min_speed_fraction if request.HasField("min_speed_fraction") else 0.05
        if not 0.0 <= fraction < 1.0:
            _bad_request(context, grpc.StatusCode.INVALID_ARGUMENT, "invalid identify request",
                         "min_speed_fraction", f"min_speed_fraction = {fraction}: must be in "
                         "[0, 1)")
        if request.run_id not in self.runs:
            context.abort(grpc.StatusCode.NOT_FOUND, f"run_id = '{request.run_id}': no such run")
        run = self.runs[request.run_id]
        half_window = request.half_window or 10
        peak_rad_s = 3000.0 * 2.0 * math.pi / 60.0
        threshold = max(fraction * peak_rad_s, request.min_speed_rad_s)
        below = round(400 * threshold / peak_rad_s)
        response = identify_pb2.IdentifyResponse(
            run_id=run.run_id, axis=run.axis, residual_rms_n_m=0.004, r_squared=0.995,
            samples_used=2000 - 2 * half_window - below, samples_below_speed=below,
            speed_threshold_rad_s=threshold, condition_number=12.0,
            model_effective_inertia_kg_m2=INERTIA, model_viscous_damping_n_m_s_per_rad=VISCOUS,
            model_coulomb_torque_n_m=COULOMB)
        for estimate, value in ((response.effective_inertia_kg_m2, INERTIA * 1.04),
                                (response.viscous_damping_n_m_s_per_rad, VISCOUS * 0.8),
                                (response.coulomb_torque_n_m, COULOMB * 1.1)):
            estimate.value = value
            estimate.std_error = 0.02 * value
            estimate.ci95_low = value - 1.96 * estimate.std_error
            estimate.ci95_high = value + 1.96 * estimate.std_error
        response.identified_stage.CopyFrom(stage_pb2.StageModel(
            stage_name="reference", load_kg=0.0,
            viscous_damping_n_m_s_per_rad=response.viscous_damping_n_m_s_per_rad.value,
            effective_inertia_kg_m2=response.effective_inertia_kg_m2.value,
            coulomb_torque_n_m=response.coulomb_torque_n_m.value))
        measured = run.summary.measured_cycle_hz
        response.measured_cycle_hz = measured
        response.model_predicted_cycle_hz = run.summary.predicted_cycle_hz
        response.identified_predicted_cycle_hz = measured * 1.004
        response.model_rate_error = measured / response.model_predicted_cycle_hz - 1.0
        response.identified_rate_error = measured / response.identified_predicted_cycle_hz - 1.0
        return response


def start(port=0):
    """Starts the fake on 127.0.0.1:port (0: a free one); returns (server, target)."""
    # No SO_REUSEPORT: otherwise port 0 may be given a port another server holds.
    server = grpc.server(futures.ThreadPoolExecutor(max_workers=8),
                         options=[("grpc.so_reuseport", 0)])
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
