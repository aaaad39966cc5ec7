#!/usr/bin/python3
"""Smoke test of a running shuttled: one Plan, one short Execute, its replay
by idempotency key, GetRun and ListRuns.

    SHUTTLE_PY_STUBS=<dir with shuttle/v1/*_pb2.py> /usr/bin/python3 smoke.py HOST:PORT

Over TLS with a token: SHUTTLE_SMOKE_CA=ca.crt SHUTTLE_SMOKE_TOKEN_FILE=operate.

Uses the generated stubs only (not client/python), so it depends on nothing
but the .proto files. Prints one line per step; exits non-zero on the first
check that fails.
"""

import os
import sys
import time
import uuid

sys.path.insert(0, os.environ.get("SHUTTLE_PY_STUBS", "build/proto/python"))

import grpc  # noqa: E402
from shuttle.v1 import execute_pb2, motion_pb2_grpc, plan_pb2, runs_pb2  # noqa: E402
from shuttle.v1 import motion_pb2  # noqa: E402

STROKE_M = 0.02
CYCLES = 2


def check(condition, what):
    if not condition:
        print(f"smoke: FAILED: {what}", file=sys.stderr)
        sys.exit(1)


def execute(stub, request):
    events = list(stub.Execute(request, timeout=60))
    accepted = [e.accepted for e in events if e.WhichOneof("event") == "accepted"]
    summaries = [e.summary for e in events if e.WhichOneof("event") == "summary"]
    check(len(accepted) == 1 and len(summaries) == 1,
          f"Execute: one accepted and one summary event (got {len(events)} events)")
    return accepted[0], summaries[0], events


def channel_for(target):
    """Plaintext, or TLS with $SHUTTLE_SMOKE_CA and the bearer token in the
    file $SHUTTLE_SMOKE_TOKEN_FILE on every call."""
    ca_file = os.environ.get("SHUTTLE_SMOKE_CA")
    if not ca_file:
        return grpc.insecure_channel(target)
    with open(ca_file, "rb") as f:
        credentials = grpc.ssl_channel_credentials(root_certificates=f.read())
    token_file = os.environ.get("SHUTTLE_SMOKE_TOKEN_FILE")
    if token_file:
        with open(token_file) as f:
            token = f.readline().strip()
        credentials = grpc.composite_channel_credentials(
            credentials, grpc.access_token_call_credentials(token))
    return grpc.secure_channel(target, credentials)


def main(target):
    channel = channel_for(target)
    grpc.channel_ready_future(channel).result(timeout=10)
    stub = motion_pb2_grpc.MotionStub(channel)

    description = stub.DescribeStage(motion_pb2.DescribeStageRequest(), timeout=10)
    print(f"smoke: DescribeStage: axis {description.axis} ({description.backend}), "
          f"state {execute_pb2.AxisState.Name(description.axis_state)}, axes {list(description.axes)}")

    plan_request = plan_pb2.PlanRequest(max_rate=plan_pb2.MaxRateGoal(stroke_m=STROKE_M),
                                        omit_trajectory=True)
    t0 = time.monotonic()
    plan = stub.Plan(plan_request, timeout=30)
    check(plan.cycle_hz > 0 and plan.vendor_settings.distance_counts > 0,
          f"Plan: a positive rate and distance ({plan.cycle_hz} Hz)")
    print(f"smoke: Plan max rate at {STROKE_M * 100:g} cm: {plan.cycle_hz:.3f} Hz, "
          f"predicted {plan.predicted_cycle_hz:.3f} Hz, branch {plan_pb2.Branch.Name(plan.branch)} "
          f"({time.monotonic() - t0:.2f} s)")

    key = f"smoke-{uuid.uuid4()}"
    request = execute_pb2.ExecuteRequest(plan=plan_request, cycles=CYCLES, idempotency_key=key)
    t0 = time.monotonic()
    accepted, summary, events = execute(stub, request)
    cycles = sum(1 for e in events if e.WhichOneof("event") == "cycle")
    check(not accepted.replayed, "Execute: a new key is not a replay")
    check(summary.stop_reason == execute_pb2.STOP_REASON_COMPLETED and summary.completed_cycles == CYCLES,
          f"Execute: completed {CYCLES} cycles (got {execute_pb2.StopReason.Name(summary.stop_reason)}, "
          f"{summary.completed_cycles}: {summary.detail})")
    print(f"smoke: Execute {CYCLES} cycles: run {summary.run_id}, measured "
          f"{summary.measured_cycle_hz:.3f} Hz vs predicted {summary.predicted_cycle_hz:.3f} Hz, "
          f"{summary.telemetry_samples} samples, {cycles} cycle events "
          f"({time.monotonic() - t0:.2f} s)")

    again, replay_summary, _ = execute(stub, request)
    check(again.replayed and again.run_id == accepted.run_id,
          f"Execute again with the same idempotency_key replays run {accepted.run_id} "
          f"(got replayed={again.replayed}, run {again.run_id})")
    check(replay_summary.completed_cycles == CYCLES, "replayed summary: same cycles")
    print(f"smoke: Execute replay by idempotency_key: run {again.run_id}, replayed")

    run = stub.GetRun(runs_pb2.GetRunRequest(run_id=accepted.run_id), timeout=10)
    check(run.state == runs_pb2.RUN_STATE_COMPLETED,
          f"GetRun: state completed (got {runs_pb2.RunState.Name(run.state)})")
    runs = stub.ListRuns(runs_pb2.ListRunsRequest(limit=10), timeout=10)
    check(any(r.run_id == accepted.run_id for r in runs.runs), "ListRuns: lists the run")
    print(f"smoke: GetRun {run.run_id}: {runs_pb2.RunState.Name(run.state)}, created {run.created_at}; "
          f"ListRuns: {len(runs.runs)} run(s)")
    channel.close()
    print("smoke: OK")
    return 0


if __name__ == "__main__":
    if len(sys.argv) != 2:
        print(__doc__, file=sys.stderr)
        sys.exit(2)
    sys.exit(main(sys.argv[1]))
