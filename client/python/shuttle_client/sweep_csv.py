"""A sweep's points as CSV, written row by row as they arrive (nothing held).
The columns are fixed, whatever the sweep: the point, its rates (measured
only on executed sweeps), the vendor settings and binding (the limit's
label, e.g. torque_envelope), three of the beyond-the-paper rates (0 under
paper_columns_only), the error. shuttlectl's CSV chooses its columns by
request and carries more of them."""

import csv

from ._stubs import plan_pb2
from .labels import label

# (column, value of a SweepPoint)
COLUMNS = (
    ("index", lambda p: p.index),
    ("motor", lambda p: p.motor),
    ("profile", lambda p: p.profile),
    ("stroke_m", lambda p: p.stroke_m),
    ("load_kg", lambda p: p.load_kg),
    ("cycle_hz", lambda p: p.cycle_hz),
    ("predicted_cycle_hz", lambda p: p.predicted_cycle_hz),
    ("measured_cycle_hz", lambda p: p.measured_cycle_hz),
    ("predicted_cycle_hz_low", lambda p: p.predicted_cycle_hz_low),
    ("predicted_cycle_hz_high", lambda p: p.predicted_cycle_hz_high),
    ("per_move_overhead_ms", lambda p: p.per_move_overhead_ms),
    ("distance_counts", lambda p: p.vendor_settings.distance_counts),
    ("vel_limit_rpm", lambda p: p.vendor_settings.vel_limit_rpm),
    ("acc_limit_rpm_s", lambda p: p.vendor_settings.acc_limit_rpm_s),
    ("dwell_ms", lambda p: p.vendor_settings.dwell_ms),
    ("binding", lambda p: label(plan_pb2.Limit, p.binding.limit)),
    ("paper_method_cycle_hz", lambda p: p.paper_method_cycle_hz),
    ("time_optimal_cycle_hz", lambda p: p.time_optimal_cycle_hz),
    ("feasible_cycle_hz", lambda p: p.feasible_cycle_hz),
    ("error", lambda p: p.error),
)


def write_csv(points, out):
    """Writes the header, then one row per point of the iterable `points` as
    it yields them; returns (rows, failed rows)."""
    writer = csv.writer(out, lineterminator="\n")
    writer.writerow([name for name, _ in COLUMNS])
    rows = failed = 0
    for point in points:
        writer.writerow([value(point) for _, value in COLUMNS])
        rows += 1
        failed += bool(point.error)
    return rows, failed
