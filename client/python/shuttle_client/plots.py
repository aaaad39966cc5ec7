"""Plots of shuttle results with matplotlib (Agg backend, PNG files):
rate against stroke per load (from a sweep: paper-compatible, symmetric,
time-optimal, feasible-settings, predicted and measured rates, one panel per
kind, one line per load), the torque-speed envelope with a plan's path over
it (from DescribeStage and Plan), and a plan's trajectory over one cycle,
desired against result. A plot with nothing to draw raises NothingToPlot and
writes no file."""

import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402

from ._stubs import plan_pb2  # noqa: E402
from .labels import label as enum_label  # noqa: E402  ("label" is a plot's word here)

_RPM_TO_RAD_S = 2.0 * math.pi / 60.0
_DPI = 120


def _save(figure, out):
    figure.tight_layout()
    figure.savefig(out, dpi=_DPI, format="png")
    plt.close(figure)
    return out


# The rate-against-stroke curves, in drawing order: (name, SweepPoint column,
# line style, line width). The paper-compatible curve falls back to cycle_hz
# (the planned rate: paper-compatible in paper mode, the default) where
# paper_method_cycle_hz is absent, so sweeps without the beyond-the-paper
# columns (older servers, paper_columns_only) still plot.
RATE_CURVES = (
    ("paper-compatible", "paper_method_cycle_hz", "-", 1.8),
    ("symmetric", "symmetric_cycle_hz", "-.", 1.2),
    ("time-optimal", "time_optimal_cycle_hz", ":", 2.2),
    ("feasible settings", "feasible_cycle_hz", (0, (6, 2, 1, 2, 1, 2)), 1.2),
    ("predicted", "predicted_cycle_hz", "--", 1.2),
)


# The kinds of rate rate_vs_stroke draws, one panel each: RATE_CURVES' names
# and "measured" (executed points), with the SweepPoint column of each, as
# the plotted table names it.
RATE_KINDS = tuple(name for name, _, _, _ in RATE_CURVES) + ("measured",)
KIND_COLUMNS = {**{name: column for name, column, _, _ in RATE_CURVES},
                "measured": "measured_cycle_hz"}


class NothingToPlot(ValueError):
    """A plot with no data to draw (every point failed, or none has the rate
    asked for); nothing is drawn and no file is written."""


def _load_label(load_kg):
    return f"load {load_kg:.3g} kg ({load_kg / 0.45359237:.0f} lb)"


def _series_labels(keys):
    """Labels of (motor, profile, load_kg) series: the load always, the motor
    and the profile only when they differ between series."""
    motors = {k[0] for k in keys}
    profiles = {k[1] for k in keys}
    labels = {}
    for motor, profile, load in keys:
        parts = [motor] if len(motors) > 1 else []
        parts += [profile] if len(profiles) > 1 else []
        labels[(motor, profile, load)] = ", ".join(parts + [_load_label(load)])
    return labels


def _by_series(points):
    """The successful points grouped by (motor, profile, load_kg), the groups
    in key order and each by stroke: [(key, [SweepPoint])]."""
    by_series = {}
    for point in points:
        if point.error:
            continue
        key = (point.motor, point.profile, round(point.load_kg, 9))
        by_series.setdefault(key, []).append(point)
    return [(key, sorted(group, key=lambda p: p.stroke_m))
            for key, group in sorted(by_series.items())]


def _point_rates(point):
    """{kind: rate [Hz]} of a SweepPoint, NaN where it has none (a zero
    column): paper-compatible falls back to cycle_hz where
    paper_method_cycle_hz is absent, measured is of executed points only."""
    rates = {name: getattr(point, column) for name, column, _, _ in RATE_CURVES}
    if not rates["paper-compatible"] > 0:
        rates["paper-compatible"] = point.cycle_hz
    rates["measured"] = point.measured_cycle_hz if point.executed else 0.0
    return {kind: rate if rate > 0 else math.nan for kind, rate in rates.items()}


def rate_curves(points):
    """The curves of rate_vs_stroke as data: {series label: {name:
    (strokes_m, rates_hz)}}, one series per motor, profile and load (the
    label names the load, and the motor and profile when a sweep varies
    them), names in RATE_CURVES order plus "measured" (executed points). A
    curve is there only when its column is non-zero at some point; points
    where it is zero hold NaN (a gap in the line). Failed points are left
    out."""
    groups = _by_series(points)
    labels = _series_labels([key for key, _ in groups])
    curves = {}
    for key, group in groups:
        series = labels[key]
        strokes_m = np.array([p.stroke_m for p in group], dtype=float)
        rates = [_point_rates(p) for p in group]
        curves[series] = {}
        for name, _, _, _ in RATE_CURVES:
            values = np.array([r[name] for r in rates], dtype=float)
            if not np.all(np.isnan(values)):
                curves[series][name] = (strokes_m, values)
        executed = [p for p in group if p.executed]
        if executed:
            curves[series]["measured"] = (np.array([p.stroke_m for p in executed], dtype=float),
                                        np.array([p.measured_cycle_hz for p in executed],
                                                 dtype=float))
    return curves


def plotted_kinds(points, kinds=None):
    """The kinds of rate rate_vs_stroke draws of `points`: those of `kinds`
    (names of RATE_KINDS; default all) that some successful point has, in
    RATE_KINDS order. Raises ValueError on an unknown name."""
    unknown = set(kinds or ()) - set(RATE_KINDS)
    if unknown:
        raise ValueError(f"unknown rate kind {sorted(unknown)}; expected one of {RATE_KINDS}")
    present = set()
    for _, group in _by_series(points):
        for point in group:
            present |= {k for k, rate in _point_rates(point).items() if not math.isnan(rate)}
    return [k for k in RATE_KINDS if k in present and (kinds is None or k in kinds)]


def rate_table(points, kinds=None):
    """The table rate_vs_stroke plots, as (header, rows): one row per
    successful point in plotting order (series, then stroke), with stroke_m
    [m], load_kg [kg], motor and profile when the sweep varies them, then the
    rate [Hz] of each plotted kind (plotted_kinds) in its KIND_COLUMNS column
    (paper_method_cycle_hz holds cycle_hz where a point lacks it), None where
    the point has none."""
    groups = _by_series(points)
    shown = plotted_kinds(points, kinds)
    varied = [(i, name) for i, name in ((0, "motor"), (1, "profile"))
              if len({key[i] for key, _ in groups}) > 1]  # key: (motor, profile, load)
    header = ["stroke_m", "load_kg"] + [name for _, name in varied] + [KIND_COLUMNS[k]
                                                                       for k in shown]
    rows = []
    for key, group in groups:
        for point in group:
            rates = _point_rates(point)
            rows.append([point.stroke_m, point.load_kg] + [key[i] for i, _ in varied]
                        + [None if math.isnan(rates[k]) else rates[k] for k in shown])
    return header, rows


def draw_rate_vs_stroke(axes, points, title="Max cycle rate against stroke"):
    """Draws rate_vs_stroke's curves on matplotlib `axes`, one colour per
    series (load; motor and profile when they vary) and one line style per
    curve, each line labelled "<series>, <curve>"; the legend keys the
    colours (series) and the styles (curves) apart.
    Returns `axes`."""
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    styles = {name: (style, width) for name, _, style, width in RATE_CURVES}
    styles["measured"] = ("none", 1.0)
    load_handles, drawn = [], set()
    for i, (series, curves) in enumerate(rate_curves(points).items()):
        colour = colours[i % len(colours)]
        load_handles.append(Line2D([], [], color=colour, lw=2.0, label=series))
        for name, (strokes_m, rates_hz) in curves.items():
            style, width = styles[name]
            axes.plot(strokes_m * 100.0, rates_hz, linestyle=style, lw=width, color=colour,
                      marker="o" if name == "measured" else None,
                      alpha=0.7 if name == "predicted" else 1.0,
                      label=f"{series}, {name}")
            drawn.add(name)
    axes.set_xlabel("stroke (one way) [cm]")
    axes.set_ylabel("cycle rate [Hz]")
    axes.set_title(title)
    axes.grid(True, alpha=0.3)
    curve_handles = [Line2D([], [], color="0.25", linestyle=styles[name][0], lw=styles[name][1],
                            marker="o" if name == "measured" else None, label=name)
                     for name in [c[0] for c in RATE_CURVES] + ["measured"] if name in drawn]
    if len(load_handles) > 1:
        axes.add_artist(axes.legend(handles=load_handles, fontsize="small", loc="upper right"))
        axes.legend(handles=curve_handles, fontsize="small", loc="center right")
    elif load_handles:
        axes.legend(handles=curve_handles, fontsize="small", loc="upper right",
                    title=load_handles[0].get_label(), title_fontsize="small")
    return axes


def _series_colours(count):
    """`count` distinct colours: the colour cycle's, or viridis past its length."""
    cycle = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    if count <= len(cycle):
        return cycle[:count]
    return [plt.cm.viridis(x) for x in np.linspace(0.0, 0.9, count)]


# One marker per series besides its colour, so that series lying on one
# another (loads that barely change the rate) stay apart.
_SERIES_MARKERS = ("o", "s", "^", "D", "v", "P", "X", "<", ">", "*")


def _panel_grid(count):
    """(rows, columns) of `count` panels: up to three in a row, four as 2 x 2."""
    columns = 2 if count == 4 else min(count, 3)
    return math.ceil(count / columns), columns


def draw_rate_panel(axes, points, kind, colours=None):
    """Draws one kind of rate (a name of RATE_KINDS) against stroke on
    matplotlib `axes`: one line per series (load; motor and profile when
    they vary), labelled with the series, coloured by `colours` (one per
    series of rate_curves; default distinct ones) and marked with its own
    marker (about 12 per line; measured rates: markers only). The axes'
    title is the kind. Returns `axes`."""
    curves = rate_curves(points)
    colours = colours or _series_colours(len(curves))
    measured = kind == "measured"
    for i, ((series, named), colour) in enumerate(zip(curves.items(), colours)):
        if kind in named:
            strokes_m, rates_hz = named[kind]
            axes.plot(strokes_m * 100.0, rates_hz, color=colour, lw=1.6,
                      linestyle="none" if measured else "-",
                      marker=_SERIES_MARKERS[i % len(_SERIES_MARKERS)], markersize=4,
                      markevery=1 if measured else max(1, len(strokes_m) // 12), label=series)
    axes.set_title(kind)
    axes.grid(True, alpha=0.3)
    axes.legend(fontsize="small", loc="upper right")
    return axes


def _why_no_rates(points, kinds):
    """Why plotted_kinds(points, kinds) is empty, in words."""
    failed = sum(bool(p.error) for p in points)
    if not points:
        return "the sweep has no points"
    if failed == len(points):
        return f"every point failed ({failed} of {len(points)})"
    return f"no point has a {' or '.join(kinds or RATE_KINDS)} rate"


def rate_vs_stroke_figure(points, kinds=None, title="Max cycle rate against stroke"):
    """A matplotlib figure of rate against stroke [cm]: one panel per kind of
    rate the sweep has (plotted_kinds: the paper-compatible rate, the
    symmetric exact max trajectory, the time-optimal stroke (the stroke's
    true max rate), the fastest followable vendor settings, the rate
    predicted for the paper's vendor settings, and the measured rate of
    executed points), or only `kinds`; in each, one line per load (motor and
    profile when they vary), the same colour in every panel. Panels share
    their axes. Raises NothingToPlot when no successful point has a rate of
    those kinds. Returns the figure (the caller closes it)."""
    shown = plotted_kinds(points, kinds)
    if not shown:
        raise NothingToPlot(f"nothing to plot: {_why_no_rates(points, kinds)}")
    rows, columns = _panel_grid(len(shown))
    size = (9, 6) if len(shown) == 1 else (5.2 * columns, 3.9 * rows + 0.4)
    figure, grid = plt.subplots(rows, columns, figsize=size, sharex=True, sharey=True,
                                squeeze=False)
    colours = _series_colours(len(rate_curves(points)))
    for i, axes in enumerate(grid.flat):
        if i >= len(shown):
            figure.delaxes(axes)
            continue
        draw_rate_panel(axes, points, shown[i], colours)
        if i + columns >= len(shown):  # no panel below: this one shows the stroke
            axes.tick_params(labelbottom=True)
            axes.set_xlabel("stroke (one way) [cm]")
        if i % columns == 0:
            axes.set_ylabel("cycle rate [Hz]")
    figure.suptitle(title)
    return figure


def rate_vs_stroke(points, out, title="Max cycle rate against stroke", kinds=None):
    """Writes rate_vs_stroke_figure(points, kinds, title) as a PNG: one
    panel per kind of rate (or only `kinds`), one line per load. The
    beyond-the-paper rates include the per-move dwell. `points`:
    SweepPoints; failed points are left out. Raises NothingToPlot, writing
    nothing, when no point has a rate to draw. Returns `out`."""
    return _save(rate_vs_stroke_figure(points, kinds, title), out)


def envelope_curves(description, torque_level="peak", friction=True, samples=400):
    """Returns (rpm, motor_torque, envelope, floor, speed_cap) of a
    StageDescription: the motor curve on [0, speed cap] (zero past its last
    point) and the envelope max(T_m - tau_c - b w, floor) [N m]."""
    stage = description.stage
    curve = stage.motor.rated if torque_level == "rated" else stage.motor.peak
    speeds = np.array([p.speed_rpm for p in curve], dtype=float)
    torques = np.array([p.torque_n_m for p in curve], dtype=float)
    if speeds.size == 0:
        raise NothingToPlot(f"nothing to plot: the stage's motor has no {torque_level} curve")
    if stage.motor.HasField("max_speed_rpm"):
        cap = stage.motor.max_speed_rpm
    else:
        cap = max(float(speeds[-1]), description.max_vel_limit_rpm)
    rpm = np.linspace(0.0, cap, samples)
    if speeds.size == 1:
        motor = np.where(rpm == 0.0, torques[0], 0.0)
    else:
        motor = np.interp(rpm, speeds, torques, right=0.0)
    coulomb = description.coulomb_torque_n_m if friction else 0.0
    viscous = stage.viscous_damping_n_m_s_per_rad if friction else 0.0
    floor = stage.torque_floor_n_m if stage.HasField("torque_floor_n_m") else 0.0
    envelope = np.maximum(motor - coulomb - viscous * rpm * _RPM_TO_RAD_S, floor)
    return rpm, motor, envelope, floor, cap


def envelope(description, plan, out, torque_level="peak", friction=True, title=None):
    """The torque-speed envelope of the stage (motor curve minus friction,
    with the floor) and the plan's |speed|-|net torque| path over it (the
    desired profile's too, for a fixed-rate plan). Returns `out`."""
    rpm, motor, drive, floor, cap = envelope_curves(description, torque_level, friction)
    figure, axes = plt.subplots(figsize=(8, 5))
    axes.plot(rpm, motor, color="0.6", lw=1.0, label=f"motor {torque_level} curve")
    axes.plot(rpm, drive, color="C0", lw=2.0, label="envelope: curve - friction, floored")
    if floor > 0:
        axes.axhline(floor, color="C0", ls=":", lw=1.0, label=f"torque floor {floor:g} N m")
    axes.axvline(cap, color="0.3", ls="--", lw=1.0, label=f"speed cap {cap:g} rpm")
    for trajectory, style, name in ((plan.desired, "--", "desired"),
                                    (plan.trajectory, "-", "plan")):
        n = min(len(trajectory.speed_rpm), len(trajectory.net_torque_n_m))
        if n == 0:
            continue
        speed = np.abs(np.array(trajectory.speed_rpm[:n]))
        net = np.abs(np.array(trajectory.net_torque_n_m[:n]))
        colour = "C3" if name == "plan" else "C2"
        axes.plot(speed, net, style, color=colour, lw=1.5, label=f"{name} path |net torque|")
        if len(trajectory.motor_torque_n_m) >= n and name == "plan":
            axes.plot(speed, np.abs(np.array(trajectory.motor_torque_n_m[:n])), ":",
                      color=colour, lw=1.0, label="plan path |motor torque|")
    axes.set_xlabel("motor speed [rpm]")
    axes.set_ylabel("torque [N m]")
    axes.set_xlim(0, cap * 1.05)
    axes.set_ylim(bottom=0)
    axes.set_title(title or f"Torque-speed envelope ({description.axis or 'stage'}): "
                            f"{enum_label(plan_pb2.Branch, plan.branch)}, "
                            f"{plan.stroke_m * 100:.3g} cm at {plan.cycle_hz:.3g} Hz")
    axes.grid(True, alpha=0.3)
    axes.legend(fontsize="small")
    return _save(figure, out)


def trajectory(plan, out, title=None):
    """Position, velocity, acceleration and torque over one cycle: the plan's
    result (solid: the max trajectory of a max-rate or stroke-for-rate
    plan, the fixed-rate result) and the desired profile (dashed, fixed-rate
    plans). Raises NothingToPlot, writing nothing, when the plan has no
    sampled trajectory (omit_trajectory, a predict plan, or a max-rate plan
    from a server older than the one that samples it). Returns `out`."""
    result, desired = plan.trajectory, plan.desired
    if len(result.time_s) == 0:
        raise NothingToPlot("nothing to plot, no file written: the plan carries no sampled "
                            "trajectory (omit_trajectory, a predict plan, or an older server "
                            "that samples none for a max-rate plan)")
    rows = (
        ("position [mm]", "position_m", 1e3),
        ("velocity [m/s]", "velocity_m_s", 1.0),
        ("acceleration [m/s²]", "acceleration_m_s2", 1.0),
        ("motor torque [N m]", "motor_torque_n_m", 1.0),
    )
    figure, axes = plt.subplots(len(rows), 1, figsize=(8, 9), sharex=True)
    for ax, (label, field, scale) in zip(axes, rows):
        for traj, style, name in ((desired, "--", "desired"), (result, "-", "result")):
            values = getattr(traj, field)
            n = min(len(traj.time_s), len(values))
            if n == 0:
                continue
            ax.plot(np.array(traj.time_s[:n]), np.array(values[:n]) * scale, style,
                    label=name, color="C1" if name == "desired" else "C0")
        if field == "motor_torque_n_m" and len(result.net_torque_n_m) > 0:
            n = min(len(result.time_s), len(result.net_torque_n_m))
            ax.plot(np.array(result.time_s[:n]), np.array(result.net_torque_n_m[:n]), ":",
                    color="C0", label="result, net")
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize="small", loc="upper right")
    axes[-1].set_xlabel("time [s]")
    axes[0].set_title(title or f"One cycle: {enum_label(plan_pb2.Branch, plan.branch)}, "
                               f"{plan.stroke_m * 100:.3g} cm at {plan.cycle_hz:.3g} Hz "
                               f"({enum_label(plan_pb2.PlannerMode, plan.mode)})")
    return _save(figure, out)


def cycles(frame, out, title=None):
    """A long run's rate [Hz] and max following error [mm] against cycle,
    from ShuttleClient.cycles_frame(): what a wear test watches drift."""
    if frame.empty:
        raise NothingToPlot("the run has no cycle rows")
    figure, (rate_axes, error_axes) = plt.subplots(2, 1, sharex=True, figsize=(8, 5.5))
    rate_axes.plot(frame.index, frame["rate_hz"], lw=0.8)
    rate_axes.set_ylabel("cycle rate [Hz]")
    rate_axes.ticklabel_format(axis="y", useOffset=False)  # Hz as they are, not 1e-5 + 1.999
    rate_axes.grid(True, alpha=0.3)
    error_axes.plot(frame.index, frame["max_following_error_m"] * 1e3, lw=1.0, color="tab:red")
    error_axes.set_ylabel("max following error [mm]")
    error_axes.set_xlabel("cycle")
    error_axes.grid(True, alpha=0.3)
    rate_axes.set_title(title or "Rate and following error against cycle")
    return _save(figure, out)
