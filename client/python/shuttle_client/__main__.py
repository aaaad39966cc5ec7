"""python3 -m shuttle_client {plot {rate-vs-stroke,envelope,trajectory},sweep,identify} ...

    plot rate-vs-stroke --strokes 1.5cm:10cm:0.5cm --loads 0,40lb,80lb --out rate.png [--kind K]
    plot envelope --stroke 4cm --rate 2hz [--allow-shorter-stroke] --out env.png
    plot trajectory --stroke 4cm [--rate 2hz] [--allow-shorter-stroke] --out traj.png
    plot trajectory --stroke 4cm [--duty continuous|2h] [--tracking-limit 3200] --out traj.png
    sweep --strokes 1cm:10cm:0.01cm [--loads 0,40lb] [--paper-columns-only] > rate.csv
    identify RUN_ID [--half-window 10] [--min-speed-fraction 0.05] [--min-speed 5rad/s]

--target defaults to $SHUTTLE_TARGET, then 127.0.0.1:50051. Units as in
shuttlectl, except that a quantity needs its unit: a bare number other than 0
is refused with a hint. A plot writes its PNG (its path on stderr); with
nothing to draw it writes none. The envelope and trajectory plots print the
plan's recommendation (what to program) on stdout; with --rate max, --duty
(continuous, or a run's length from cold, e.g. 2h) makes it the highest rate
the motor holds that long (kind duty). Exit codes as
shuttlectl's (EXIT_CODES); a fixed rate the motor cannot reach exits 31
(OUT_OF_RANGE) naming the max rate at the stroke and the max stroke at the
rate.
"""

import argparse
import csv
import math
import os
import sys

from . import units
from ._stubs import plan_pb2
from .client import DEFAULT_TARGET, ShuttleClient, ShuttleError
from .labels import label

EXIT_USAGE = 2
EXIT_POINTS_FAILED = 5
EXIT_GRPC_BASE = 20

UNITS_HELP = ("Strokes, loads, rates, speeds and durations need a unit, any case: m cm mm um "
              "in; kg g lb; hz khz cpm; rpm rps rad/s; s ms min h. A bare number other than 0 "
              "is refused (0.04 could be meant as 4 cm); --deadline is a plain number of "
              "seconds (and a plot's --tracking-limit of counts).")
EXIT_CODES = ("Exit codes: 0 ok; 2 usage (bad options or units; nothing sent); 5 points "
              "failed (sweep: some, see the error column; plot: nothing to draw, no file "
              "written); 20 + the gRPC code of a failed call (e.g. 23 INVALID_ARGUMENT, 31 "
              "OUT_OF_RANGE, 34 UNAVAILABLE).")
# plots.RATE_KINDS as --kind takes them (a space as "-"); here so that the
# parser needs no matplotlib.
RATE_KIND_OPTIONS = ("paper-compatible", "symmetric", "time-optimal", "feasible-settings",
                     "predicted", "measured")
_BEYOND_PAPER_KINDS = ("symmetric", "time-optimal", "feasible-settings")
_LISTED_ERRORS = 10  # failed points named on stderr, at most


def _add_connection(parser):
    parser.add_argument("--target", default=os.environ.get("SHUTTLE_TARGET", DEFAULT_TARGET),
                        help="server host:port (default: $SHUTTLE_TARGET or %(default)s)")
    parser.add_argument("--deadline", type=float, default=120.0,
                        help="per call, in seconds (a plain number)")
    parser.add_argument("--token", default=os.environ.get("SHUTTLE_TOKEN"),
                        help="bearer token (default: $SHUTTLE_TOKEN)")
    parser.add_argument("--tls-ca", help="TLS: PEM file of the CA that signed the server")
    parser.add_argument("--tls-server-name", help="TLS: the name in the server's certificate")


def _add_common(parser):
    _add_connection(parser)
    parser.add_argument("--out", required=True,
                        help="PNG file to write (not written when there is nothing to plot)")
    parser.add_argument("--mode", choices=("paper", "physical"))
    parser.add_argument("--torque-level", choices=("peak", "rated"))
    parser.add_argument("--no-friction", action="store_true")
    parser.add_argument("--load", help="load on the platform, e.g. 40lb or 18kg")
    parser.add_argument("--stage", help="a stage configured on the server")
    parser.add_argument("--motor", help="a catalogue motor")


def _subparser(commands, name, help_text, description=None):
    """A subcommand whose --help ends with the units rule and the exit codes."""
    return commands.add_parser(name, help=help_text, description=description or help_text,
                               epilog=f"{UNITS_HELP} {EXIT_CODES}")


def _parser():
    parser = argparse.ArgumentParser(prog="python3 -m shuttle_client",
                                     description="Plots and drive identification from a "
                                                 "shuttle server.",
                                     epilog=f"{UNITS_HELP} {EXIT_CODES}")
    commands = parser.add_subparsers(dest="command", required=True)
    plot = _subparser(commands, "plot", "write a PNG plot",
                      "Write a PNG plot. With nothing to draw (every point failed) a plot "
                      "writes no file, names the errors on stderr and exits 5; with some "
                      "points failed it plots the rest and warns on stderr. The PNG's path "
                      "goes to stderr.")
    kinds = plot.add_subparsers(dest="kind", required=True)

    rate = _subparser(kinds, "rate-vs-stroke",
                      "max cycle rate against stroke: one panel per kind of rate, one line "
                      "per load; the plotted table as CSV on stdout",
                      "Max cycle rate against stroke: one panel per kind of rate the sweep "
                      "has (paper-compatible, symmetric, time-optimal, feasible-settings, "
                      "predicted; measured with --execute), or only --kind's, with one line "
                      "per load. Prints the plotted table as CSV on stdout: stroke_m, "
                      "load_kg, then each plotted rate [Hz] (paper_method_cycle_hz, "
                      "symmetric_cycle_hz, time_optimal_cycle_hz, feasible_cycle_hz, "
                      "predicted_cycle_hz, measured_cycle_hz), one row per plotted point.")
    _add_common(rate)
    rate.add_argument("--strokes", required=True,
                      help="one-way strokes, start:stop:step or a,b,c, each with its unit: "
                           "1.5cm:10cm:0.5cm, 0.02m,0.04m")
    rate.add_argument("--loads", help="a,b,c or start:stop:step, e.g. 0,40lb,80lb or 0:20kg:5kg")
    rate.add_argument("--kind", dest="rate_kind", metavar="KIND", choices=RATE_KIND_OPTIONS,
                      help="plot only this kind of rate, in one panel: "
                           f"{', '.join(RATE_KIND_OPTIONS)} (default: one panel each)")
    rate.add_argument("--execute", action="store_true", help="also run each point on the axis")
    rate.add_argument("--cycles", type=int, default=0, help="per executed point")
    rate.add_argument("--axis", default="")
    rate.add_argument("--paper-columns-only", action="store_true",
                      help="only the paper-compatible and predicted curves (faster sweeps)")

    for name, text in (("envelope", "torque-speed envelope with the plan's path; the "
                                    "plan's recommendation on stdout"),
                       ("trajectory", "x, v, a and torque over one cycle of the plan (the "
                                      "max trajectory with --rate max, the default); the "
                                      "plan's recommendation on stdout")):
        kind = _subparser(kinds, name, text)
        _add_common(kind)
        kind.add_argument("--stroke", required=True, help="one-way stroke, e.g. 4cm or 0.04m")
        kind.add_argument("--rate", default="max", help="cycle rate, e.g. 2hz, or max")
        kind.add_argument("--profile", default=None,
                          help="fixed-rate profile the settings follow (default: the servo's own "
                               "move, with the trapezoidal profile drawn beside it)")
        kind.add_argument("--allow-shorter-stroke", action="store_true",
                          help="a fixed --rate the motor cannot reach at --stroke: keep the "
                               "rate on a shorter stroke (the shortfall is printed) instead "
                               "of the OUT_OF_RANGE refusal")
        kind.add_argument("--duty", metavar="DUTY",
                          help="--rate max only: 'continuous' (RMS torque within the rated "
                               "curve indefinitely) or a run's length from cold with its "
                               "unit, e.g. 2h or 600s: the recommendation printed is the "
                               "highest rate the motor holds that long (kind duty; the plot "
                               "still draws the max trajectory); refused with a fixed --rate")
        kind.add_argument("--tracking-limit", metavar="COUNTS",
                          help="the axis's following-error limit [counts, a plain number] "
                               "the recommendation keeps 80 %% clear of (server default "
                               "3200, the virtual stage's); a fixed rate that needs more lag "
                               "is refused")
        kind.add_argument("--axis", default="", help="envelope: the axis to describe")

    sweep = _subparser(commands, "sweep", "a plan-only sweep as CSV on stdout, each row "
                                          "written as it arrives")
    _add_connection(sweep)
    sweep.add_argument("--strokes", required=True,
                       help="start:stop:step or a,b,c, each with its unit: 1cm:10cm:0.01cm")
    sweep.add_argument("--loads", help="a,b,c or start:stop:step, e.g. 0,40lb")
    sweep.add_argument("--mode", choices=("paper", "physical"))
    sweep.add_argument("--paper-columns-only", action="store_true",
                       help="leave out the beyond-the-paper columns (faster)")
    identify = _subparser(commands, "identify",
                          "fit inertia, viscous damping and Coulomb friction to a run")
    _add_connection(identify)
    identify.add_argument("run_id", metavar="RUN_ID", help="a run with recorded telemetry")
    identify.add_argument("--half-window", type=int, default=0,
                          help="smoothing half window [samples]; 0 = the server's (10)")
    identify.add_argument("--min-speed-fraction", type=float,
                          help="leave out samples slower than this share of the peak [-]")
    identify.add_argument("--min-speed",
                          help="... or slower than this, e.g. 5rad/s or 50rpm")
    return parser


def _plan_options(args):
    options = {}
    if args.mode:
        options["mode"] = args.mode
    if args.torque_level:
        options["torque_level"] = args.torque_level
    if args.no_friction:
        options["friction"] = False
    return options


def _tracking_limit(text):
    """--tracking-limit's counts: a plain number > 0 (ValueError: usage)."""
    try:
        counts = float(text)
    except ValueError:
        counts = math.nan
    if not (math.isfinite(counts) and counts > 0.0):
        raise ValueError(f"--tracking-limit '{text}': a plain number of counts > 0, e.g. 3200")
    return counts


def _goal_options(args, fixed_rate):
    """The plot's --duty and --tracking-limit as plan_request arguments
    (ValueError: usage, e.g. --duty with a fixed --rate)."""
    options = {}
    if args.tracking_limit is not None:
        options["tracking_limit_counts"] = _tracking_limit(args.tracking_limit)
    if args.duty is not None:
        if fixed_rate:
            raise ValueError("--duty is of --rate max (the default): a fixed --rate is the "
                             "rate itself (its thermal check is in the recommendation)")
        try:
            options["duty"] = units.parse_duty(args.duty)
        except ValueError as error:
            raise ValueError(f"--duty: {error}") from None
    return options


def _stage_options(args):
    stage = {"stage": args.stage, "motor": args.motor}
    if args.load:
        stage["load_kg"] = units.parse_quantity(args.load, units.MASS)
    return stage


def _client(args):
    root_certificates = None
    if args.tls_ca:
        with open(args.tls_ca, "rb") as ca:
            root_certificates = ca.read()
    return ShuttleClient(args.target, timeout=args.deadline, token=args.token,
                         root_certificates=root_certificates, server_name=args.tls_server_name)


def _estimate(name, estimate, unit, model):
    half_width = (estimate.ci95_high - estimate.ci95_low) / 2.0
    return (f"{name:<17} {estimate.value:.4g} ± {half_width:.2g} {unit} (95 % CI "
            f"[{estimate.ci95_low:.4g}, {estimate.ci95_high:.4g}]; model {model:.4g})")


def _predicted(name, predicted_hz, error):
    if not predicted_hz > 0:
        return f"{name:<17} none"
    return f"{name:<17} {predicted_hz:.4g} Hz, error {error * 100.0:+.2f} %"


def format_identify(response):
    """The text `identify` prints for an IdentifyResponse: each parameter as
    value ± the half width of its 95 % interval, the fit's residual and R²,
    and the run's rate predicted with the model and with the fit against the
    measured one (errors: measured / predicted - 1)."""
    lines = [
        f"run {response.run_id} on {response.axis}: {response.samples_used} samples fitted "
        f"({response.samples_below_speed} below {response.speed_threshold_rad_s:.3g} rad/s "
        f"left out), condition number {response.condition_number:.3g}",
        _estimate("effective inertia", response.effective_inertia_kg_m2, "kg m^2",
                  response.model_effective_inertia_kg_m2),
        _estimate("viscous damping", response.viscous_damping_n_m_s_per_rad, "N m s/rad",
                  response.model_viscous_damping_n_m_s_per_rad),
        _estimate("Coulomb torque", response.coulomb_torque_n_m, "N m",
                  response.model_coulomb_torque_n_m),
        f"{'fit':<17} residual {response.residual_rms_n_m:.3g} N m rms, "
        f"R² {response.r_squared:.4f}",
    ]
    if response.measured_cycle_hz > 0:
        lines.append(f"{'measured rate':<17} {response.measured_cycle_hz:.4g} Hz "
                     "(errors: measured / predicted - 1)")
        lines.append(_predicted("model predicts", response.model_predicted_cycle_hz,
                                response.model_rate_error))
        lines.append(_predicted("fit predicts", response.identified_predicted_cycle_hz,
                                response.identified_rate_error))
    lines += [f"warning: {warning}" for warning in response.warnings]
    return "\n".join(lines)


def _identify(args):
    min_speed_rad_s = None
    if args.min_speed:
        min_speed_rad_s = units.parse_quantity(args.min_speed, units.SPEED) / units.SPEED["rad/s"]
    with _client(args) as client:
        response = client.identify(args.run_id, half_window=args.half_window,
                                   min_speed_fraction=args.min_speed_fraction,
                                   min_speed_rad_s=min_speed_rad_s)
    print(format_identify(response))
    return 0


def _yes_no(flag):
    return "yes" if flag else "no"


def format_recommendation(plan, requested_stroke_m=None):
    """The text the envelope and trajectory plots print for a PlanResponse's
    recommendation (empty when it has none, e.g. an older server): its kind
    and the vendor settings to program, the rate they achieve (with the band)
    at their stroke, the stroke shortfall (allow_shorter_stroke; in % of
    requested_stroke_m [m] when given), followability, the thermal check,
    the binding limit and why."""
    if not plan.HasField("recommendation"):
        return ""
    r = plan.recommendation
    s = r.vendor_settings
    settings = (f"{s.distance_counts} counts, {s.vel_limit_rpm:.6g} rpm, "
                f"{s.acc_limit_rpm_s:.6g} rpm/s, dwell {s.dwell_ms:g} ms")
    if s.move_done_delay_ms > 0:
        settings += f", move done delay {s.move_done_delay_ms:g} ms"
    band = ""
    if r.predicted_cycle_hz_low > 0 and r.predicted_cycle_hz_high > 0:
        band = f" (band {r.predicted_cycle_hz_low:.4g} to {r.predicted_cycle_hz_high:.4g} Hz)"
    lines = [f"recommendation ({label(plan_pb2.RecommendationKind, r.kind)}): {settings}",
             f"  predicted {r.predicted_cycle_hz:.4g} Hz{band} at a stroke of {r.stroke_m:.4g} m"]
    shortfall = r.stroke_shortfall_m or plan.stroke_shortfall_m
    if shortfall > 0:
        share = (f", {100.0 * shortfall / requested_stroke_m:.1f} % short of the "
                 f"{requested_stroke_m:.4g} m requested" if requested_stroke_m else "")
        lines.append(f"  stroke shortfall: {shortfall:.4g} m{share}")
    thermal = ("continuous" if r.thermal_continuous
               else f"{r.thermal_time_allowed_s:.4g} s from cold")
    lines.append(f"  followable: {_yes_no(r.followable)}; thermal: {thermal}; binding: "
                 f"{label(plan_pb2.Limit, r.binding.limit)}")
    if r.why:
        lines.append(f"  why: {r.why}")
    return "\n".join(lines)


def _sweep_request(args):
    """The sweep_points arguments of --strokes, --loads and --paper-columns-only."""
    strokes = units.parse_values(args.strokes, units.LENGTH)
    sweep = dict(stroke_range=strokes) if isinstance(strokes, tuple) else dict(strokes_m=strokes)
    if args.loads:
        sweep["loads_kg"] = units.expand(units.parse_values(args.loads, units.MASS))
    if args.paper_columns_only:
        sweep["paper_columns_only"] = True
    return sweep


def _sweep(args):
    from .sweep_csv import write_csv

    options = dict(mode=args.mode) if args.mode else {}
    with _client(args) as client:
        points = client.sweep_points(timeout=args.deadline, **_sweep_request(args), **options)
        rows, failed = write_csv(points, sys.stdout)
    if failed:
        print(f"shuttle_client: {failed} of {rows} points failed (see the error column)",
              file=sys.stderr)
        return EXIT_POINTS_FAILED
    return 0


def _point_errors(failed):
    """Lines naming failed SweepPoints (stroke [m], load [kg]) and their
    errors, at most _LISTED_ERRORS of them."""
    lines = [f"  {p.stroke_m:g} m, {p.load_kg:g} kg: {p.error}" for p in failed[:_LISTED_ERRORS]]
    if len(failed) > _LISTED_ERRORS:
        lines.append(f"  ... and {len(failed) - _LISTED_ERRORS} more (the sweep command lists "
                     "every point)")
    return lines


def _check_kind(args):
    """Refuses a --kind the sweep asked for cannot have (ValueError: usage)."""
    if args.rate_kind == "measured" and not args.execute:
        raise ValueError("--kind measured needs --execute (only executed points are measured)")
    if args.rate_kind in _BEYOND_PAPER_KINDS and args.paper_columns_only:
        raise ValueError(f"--kind {args.rate_kind} is left out by --paper-columns-only")


def _write_table(header, rows, out):
    """Writes plots.rate_table's table as CSV, 6 significant digits, an
    empty cell for a missing rate."""
    writer = csv.writer(out, lineterminator="\n")
    writer.writerow(header)
    for row in rows:
        writer.writerow(["" if v is None else f"{v:.6g}" if isinstance(v, float) else v
                         for v in row])


def _rate_vs_stroke(client, args, stage, options):
    """Sweeps, writes the panels' PNG and prints the plotted table (CSV on
    stdout). Raises NothingToPlot, naming the failed points' errors and
    writing nothing, when every point failed; warns on stderr with their
    count when some did."""
    from . import plots

    _check_kind(args)
    kinds = ([plots.RATE_KINDS[RATE_KIND_OPTIONS.index(args.rate_kind)]] if args.rate_kind
             else None)
    sweep = _sweep_request(args)
    if args.execute:
        sweep.update(execute=True, cycles=args.cycles, axis=args.axis)
    points = client.sweep(timeout=args.deadline, **sweep, **stage, **options)
    failed = [p for p in points if p.error]
    if points and len(failed) == len(points):
        raise plots.NothingToPlot("\n".join(
            [f"nothing to plot, no file written: every point failed ({len(failed)} of "
             f"{len(points)}):"] + _point_errors(failed)))
    if failed:
        print("\n".join([f"shuttle_client: warning: {len(failed)} of {len(points)} points "
                         "failed, left out of the plot:"] + _point_errors(failed)),
              file=sys.stderr)
    plots.rate_vs_stroke(points, args.out, kinds=kinds)
    _write_table(*plots.rate_table(points, kinds), sys.stdout)
    return 0


def _run(args):
    if args.command == "identify":
        return _identify(args)
    if args.command == "sweep":
        return _sweep(args)
    from . import plots  # matplotlib only when plotting

    options = _plan_options(args)
    stage = _stage_options(args)
    if args.kind == "rate-vs-stroke":
        with _client(args) as client:
            return _rate_vs_stroke(client, args, stage, options)
    stroke_m = units.parse_quantity(args.stroke, units.LENGTH)
    cycle_hz = units.parse_rate(args.rate)
    if cycle_hz is None and args.allow_shorter_stroke:
        raise ValueError("--allow-shorter-stroke is of a fixed --rate (the max rate keeps the "
                         "stroke)")
    options.update(_goal_options(args, fixed_rate=cycle_hz is not None))
    with _client(args) as client:
        if cycle_hz is None:
            plan = client.plan_max_rate(stroke_m, **stage, **options)
        else:
            plan = client.plan_fixed_rate(stroke_m, cycle_hz, profile=args.profile,
                                          allow_shorter_stroke=args.allow_shorter_stroke,
                                          **stage, **options)
        description = client.describe(args.axis) if args.kind == "envelope" else None
    if args.kind == "envelope":
        if len(plan.trajectory.time_s) == 0:
            print("shuttle_client: warning: the plan carries no sampled trajectory: the "
                  "envelope is drawn without its path", file=sys.stderr)
        plots.envelope(description, plan, args.out, torque_level=args.torque_level or "peak",
                       friction=not args.no_friction)
    else:
        plots.trajectory(plan, args.out)  # NothingToPlot when the plan has no trajectory
    text = format_recommendation(plan, requested_stroke_m=stroke_m)
    if text:
        print(text)
    return 0


def main(argv=None):
    args = _parser().parse_args(argv)
    try:
        code = _run(args)
    except ValueError as error:
        print(f"shuttle_client: {error}", file=sys.stderr)
        return EXIT_POINTS_FAILED if _nothing_to_plot(error) else EXIT_USAGE
    except OSError as error:
        print(f"shuttle_client: {error}", file=sys.stderr)
        return EXIT_USAGE
    except ShuttleError as error:
        print(f"shuttle_client: {error}", file=sys.stderr)
        reach = error.out_of_reach
        if reach is not None and getattr(args, "kind", None) in ("envelope", "trajectory"):
            print(f"  (or --allow-shorter-stroke to keep {reach.requested_cycle_hz:.4g} Hz on a "
                  "shorter stroke)", file=sys.stderr)
        return EXIT_GRPC_BASE + (error.code.value[0] if error.code is not None else 2)
    if args.command == "plot":
        print(f"shuttle_client: wrote {args.out}", file=sys.stderr)
    return code


def _nothing_to_plot(error):
    """Whether `error` is a plots.NothingToPlot (plots imported only if a plot ran)."""
    plots = sys.modules.get(f"{__package__ or 'shuttle_client'}.plots")
    return plots is not None and isinstance(error, plots.NothingToPlot)


if __name__ == "__main__":
    sys.exit(main())
