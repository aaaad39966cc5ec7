"""Plots of shuttle results with matplotlib (Agg backend, PNG files):
rate against stroke per load (from a sweep: paper-compatible, symmetric,
time-optimal, feasible-settings, predicted and measured rates), the
torque-speed envelope with a plan's path over it (from DescribeStage and
Plan), and a plan's trajectory over one cycle, desired against result."""

import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402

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
# paper_cycle_hz is absent, so sweeps without the beyond-the-paper columns
# (older servers, paper_columns_only) still plot.
RATE_CURVES = (
    ("paper-compatible", "paper_cycle_hz", "-", 1.8),
    ("symmetric", "symmetric_cycle_hz", "-.", 1.2),
    ("time-optimal", "time_optimal_cycle_hz", ":", 2.2),
    ("feasible settings", "feasible_cycle_hz", (0, (6, 2, 1, 2, 1, 2)), 1.2),
    ("predicted", "predicted_cycle_hz", "--", 1.2),
)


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


def rate_curves(points):
    """The curves of rate_vs_stroke as data: {series label: {name:
    (strokes_m, rates_hz)}}, one series per motor, profile and load (the
    label names the load, and the motor and profile when a sweep varies
    them), names in RATE_CURVES order plus "measured" (executed points). A
    curve is there only when its column is non-zero at some point; points
    where it is zero hold NaN (a gap in the line). Failed points are left
    out."""
    by_series = {}
    for point in points:
        if point.error:
            continue
        key = (point.motor, point.profile, round(point.load_kg, 9))
        by_series.setdefault(key, []).append(point)
    labels = _series_labels(by_series.keys())
    curves = {}
    for key, group in sorted(by_series.items()):
        series = labels[key]
        group.sort(key=lambda p: p.stroke_m)
        strokes_m = np.array([p.stroke_m for p in group], dtype=float)
        curves[series] = {}
        for name, column, _, _ in RATE_CURVES:
            rates = np.array([getattr(p, column) for p in group], dtype=float)
            if column == "paper_cycle_hz":
                rates = np.where(rates > 0, rates, [p.cycle_hz for p in group])
            if not np.any(rates > 0):
                continue
            curves[series][name] = (strokes_m, np.where(rates > 0, rates, np.nan))
        executed = [p for p in group if p.executed]
        if executed:
            curves[series]["measured"] = (np.array([p.stroke_m for p in executed], dtype=float),
                                        np.array([p.measured_cycle_hz for p in executed],
                                                 dtype=float))
    return curves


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


def rate_vs_stroke(points, out, title="Max cycle rate against stroke"):
    """One colour per load: the paper-compatible cycle rate (solid), and
    where the sweep has them the symmetric exact max trajectory (dash-dot),
    the time-optimal stroke (dotted, the stroke's true max rate), the fastest
    followable vendor settings (dash-dot-dot), the rate predicted for the
    paper's vendor settings (dashed) and the measured rate (markers,
    executed points), against stroke. The beyond-the-paper rates include the
    per-move dwell. `points`: SweepPoints; failed points are left out.
    Returns `out`."""
    figure, axes = plt.subplots(figsize=(9, 6))
    draw_rate_vs_stroke(axes, points, title)
    return _save(figure, out)


def envelope_curves(description, torque_level="peak", friction=True, samples=400):
    """Returns (rpm, motor_torque, envelope, floor, speed_cap) of a
    StageDescription: the motor curve on [0, speed cap] (zero past its last
    point) and the envelope max(T_m - tau_c - b w, floor) [N m]."""
    stage = description.stage
    curve = stage.motor.rated if torque_level == "rated" else stage.motor.peak
    speeds = np.array([p.speed_rpm for p in curve], dtype=float)
    torques = np.array([p.torque_n_m for p in curve], dtype=float)
    if speeds.size == 0:
        raise ValueError(f"the stage's motor has no {torque_level} curve")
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
                            f"{plan.branch}, {plan.stroke_m * 100:.3g} cm at {plan.cycle_hz:.3g} Hz")
    axes.grid(True, alpha=0.3)
    axes.legend(fontsize="small")
    return _save(figure, out)


def trajectory(plan, out, title=None):
    """Position, velocity, acceleration and torque over one cycle: the plan's
    result (solid) and the desired profile (dashed, fixed-rate plans).
    Returns `out`."""
    result, desired = plan.trajectory, plan.desired
    if len(result.time_s) == 0:
        raise ValueError("the plan has no sampled trajectory (omit_trajectory?)")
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
    axes[0].set_title(title or f"One cycle: {plan.branch}, {plan.stroke_m * 100:.3g} cm at "
                               f"{plan.cycle_hz:.3g} Hz ({plan.mode})")
    return _save(figure, out)
