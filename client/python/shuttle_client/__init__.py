"""shuttle_client: a Python client of the shuttle motion service (shuttle.v1.Motion).

    from shuttle_client import ShuttleClient, label
    from shuttle.v1 import plan_pb2  # importable once shuttle_client is
    with ShuttleClient("127.0.0.1:50051") as client:
        plan = client.plan_max_rate(0.04)
        print(plan.cycle_hz, plan.vendor_settings.distance_counts)
        print(label(plan_pb2.RecommendationKind, plan.recommendation.kind),
              plan.recommendation.vendor_settings)

The generated stubs come from SHUTTLE_PY_STUBS or the repository's
build/proto/python (see _stubs.py). The responses' enums (stop_reason,
axis_state, state, limit, branch, mode, kind) read as labels with
label(enum_type, value) ("completed", "torque_envelope"; shuttle_client.labels),
and from them with labels.value_of. Plots: shuttle_client.plots, or
`python3 -m shuttle_client plot --help`.
"""

from .client import (  # noqa: F401
    DEFAULT_TARGET,
    FieldViolation,
    ShuttleClient,
    ShuttleError,
    format_out_of_reach,
    make_duty,
    plan_request,
    run_state,
    vendor_settings,
)
from .labels import label, value_of  # noqa: F401

__all__ = ["DEFAULT_TARGET", "FieldViolation", "ShuttleClient", "ShuttleError",
           "format_out_of_reach", "label", "make_duty", "plan_request", "run_state",
           "value_of", "vendor_settings"]
