"""python3 -m shuttle_client {plot {rate-vs-stroke,envelope,trajectory},sweep,identify} ...

    plot rate-vs-stroke --strokes 1.5cm:10cm:0.5cm --loads 0,40lb,80lb --out rate.png
    plot envelope --stroke 4cm --rate 2hz --out env.png
    plot trajectory --stroke 4cm --rate 2hz --out traj.png
    sweep --strokes 1cm:10cm:0.01cm [--loads 0,40lb] [--paper-columns-only] > rate.csv
    identify RUN_ID [--half-window 10] [--min-speed-fraction 0.05] [--min-speed 5rad/s]

--target defaults to $SHUTTLE_TARGET, then 127.0.0.1:50051. Units as in
shuttlectl. Exit codes as shuttlectl's: 0 ok, 2 usage, 20 + the gRPC code of
a failed call (e.g. 23 INVALID_ARGUMENT, 34 UNAVAILABLE).
"""

import argparse
import os
import sys

from . import units
from .client import DEFAULT_TARGET, ShuttleClient, ShuttleError

EXIT_USAGE = 2
EXIT_GRPC_BASE = 20


def _add_connection(parser):
    parser.add_argument("--target", default=os.environ.get("SHUTTLE_TARGET", DEFAULT_TARGET),
                        help="server host:port (default: $SHUTTLE_TARGET or %(default)s)")
    parser.add_argument("--deadline", type=float, default=120.0, help="per call [s]")
    parser.add_argument("--token", default=os.environ.get("SHUTTLE_TOKEN"),
                        help="bearer token (default: $SHUTTLE_TOKEN)")
    parser.add_argument("--tls-ca", help="TLS: PEM file of the CA that signed the server")
    parser.add_argument("--tls-server-name", help="TLS: the name in the server's certificate")


def _add_common(parser):
    _add_connection(parser)
    parser.add_argument("--out", required=True, help="PNG file to write")
    parser.add_argument("--mode", choices=("paper", "physical"))
    parser.add_argument("--torque-level", choices=("peak", "rated"))
    parser.add_argument("--no-friction", action="store_true")
    parser.add_argument("--load", help="load on the platform, e.g. 40lb [kg]")
    parser.add_argument("--stage", help="a stage configured on the server")
    parser.add_argument("--motor", help="a catalogue motor")


def _parser():
    parser = argparse.ArgumentParser(prog="python3 -m shuttle_client",
                                     description="Plots and drive identification from a "
                                                 "shuttle server.")
    commands = parser.add_subparsers(dest="command", required=True)
    plot = commands.add_parser("plot", help="write a PNG plot")
    kinds = plot.add_subparsers(dest="kind", required=True)

    rate = kinds.add_parser("rate-vs-stroke",
                            help="max cycle rate against stroke, per load: paper-compatible, "
                                 "time-optimal and feasible-settings curves")
    _add_common(rate)
    rate.add_argument("--strokes", required=True, help="start:stop:step or a,b,c [m]")
    rate.add_argument("--loads", help="a,b,c or start:stop:step [kg]")
    rate.add_argument("--execute", action="store_true", help="also run each point on the axis")
    rate.add_argument("--cycles", type=int, default=0, help="per executed point")
    rate.add_argument("--axis", default="")
    rate.add_argument("--paper-columns-only", action="store_true",
                      help="only the paper-compatible and predicted curves (faster sweeps)")

    for name, text in (("envelope", "torque-speed envelope with the plan's path"),
                       ("trajectory", "x, v, a and torque over one cycle")):
        kind = kinds.add_parser(name, help=text)
        _add_common(kind)
        kind.add_argument("--stroke", required=True, help="one-way stroke, e.g. 4cm [m]")
        kind.add_argument("--rate", default="max", help="cycle rate, e.g. 2hz, or max [Hz]")
        kind.add_argument("--profile", default="trapezoidal", help="fixed-rate profile")
        kind.add_argument("--axis", default="", help="envelope: the axis to describe")

    sweep = commands.add_parser("sweep", help="a plan-only sweep as CSV on stdout, each row "
                                              "written as it arrives")
    _add_connection(sweep)
    sweep.add_argument("--strokes", required=True, help="start:stop:step or a,b,c [m]")
    sweep.add_argument("--loads", help="a,b,c or start:stop:step [kg]")
    sweep.add_argument("--mode", choices=("paper", "physical"))
    sweep.add_argument("--paper-columns-only", action="store_true",
                       help="leave out the beyond-the-paper columns (faster)")
    identify = commands.add_parser(
        "identify", help="fit inertia, viscous damping and Coulomb friction to a run")
    _add_connection(identify)
    identify.add_argument("run_id", metavar="RUN_ID", help="a run with recorded telemetry")
    identify.add_argument("--half-window", type=int, default=0,
                          help="smoothing half window [samples]; 0 = the server's (10)")
    identify.add_argument("--min-speed-fraction", type=float,
                          help="leave out samples slower than this share of the peak [-]")
    identify.add_argument("--min-speed",
                          help="... or slower than this, e.g. 5rad/s (a bare number: rpm)")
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
        return 1
    return 0


def _run(args):
    if args.command == "identify":
        return _identify(args)
    if args.command == "sweep":
        return _sweep(args)
    from . import plots  # matplotlib only when plotting

    client = _client(args)
    options = _plan_options(args)
    stage = _stage_options(args)
    if args.kind == "rate-vs-stroke":
        sweep = _sweep_request(args)
        if args.execute:
            sweep.update(execute=True, cycles=args.cycles, axis=args.axis)
        points = client.sweep(timeout=args.deadline, **sweep, **stage, **options)
        plots.rate_vs_stroke(points, args.out)
        return 0
    stroke_m = units.parse_quantity(args.stroke, units.LENGTH)
    cycle_hz = units.parse_rate(args.rate)
    if cycle_hz is None:
        plan = client.plan_max_rate(stroke_m, **stage, **options)
    else:
        plan = client.plan_fixed_rate(stroke_m, cycle_hz, profile=args.profile, **stage,
                                      **options)
    if args.kind == "envelope":
        description = client.describe(args.axis)
        plots.envelope(description, plan, args.out, torque_level=args.torque_level or "peak",
                       friction=not args.no_friction)
    else:
        plots.trajectory(plan, args.out)
    return 0


def main(argv=None):
    args = _parser().parse_args(argv)
    try:
        code = _run(args)
    except (ValueError, OSError) as error:
        print(f"shuttle_client: {error}", file=sys.stderr)
        return EXIT_USAGE
    except ShuttleError as error:
        print(f"shuttle_client: {error}", file=sys.stderr)
        return EXIT_GRPC_BASE + (error.code.value[0] if error.code is not None else 2)
    if args.command == "plot":
        print(args.out)
    return code


if __name__ == "__main__":
    sys.exit(main())
