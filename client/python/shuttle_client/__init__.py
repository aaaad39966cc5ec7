"""shuttle_client: a Python client of the shuttle motion service (shuttle.v1.Motion).

    from shuttle_client import ShuttleClient
    with ShuttleClient("127.0.0.1:50051") as client:
        plan = client.plan_max_rate(0.04)
        print(plan.cycle_hz, plan.vendor_settings.distance_counts)
        print(plan.recommendation.kind, plan.recommendation.vendor_settings)

The generated stubs come from SHUTTLE_PY_STUBS or the repository's
build/proto/python (see _stubs.py). Plots: shuttle_client.plots, or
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
    vendor_settings,
)

__all__ = ["DEFAULT_TARGET", "FieldViolation", "ShuttleClient", "ShuttleError",
           "format_out_of_reach", "make_duty", "plan_request", "vendor_settings"]
