"""Clients agree (issue 25, item 6): the CLI, the Python client and the Node
client run one shared table of Plan cases (tests/cases/plan_cases.json),
each in its own form, against one shuttled ($SHUTTLE_TARGET, started by
with_server.sh). Every case must give each client the table's rate (or
its refusal code), and the three clients the same recommended settings.

  with_server.sh SHUTTLED --clock accelerated -- python3 clients_agree.py \\
      --cli SHUTTLECTL --node NODE TABLE

--node '' leaves the Node client out (where no host node runs it)."""
import argparse
import json
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "client", "python"))
from shuttle_client import ShuttleClient, ShuttleError  # noqa: E402


def cli_result(cli, target, case):
    run = subprocess.run([cli, "--target", target, *case["cli"].split(), "--json",
                          "--omit-trajectory"], capture_output=True, text=True, timeout=120)
    if run.returncode != 0:
        # The CLI names the status code first: "target: CODE: message".
        for code in ("OUT_OF_RANGE", "INVALID_ARGUMENT", "FAILED_PRECONDITION", "NOT_FOUND"):
            if f": {code}:" in run.stderr:
                return {"code": code}
        return {"code": f"exit {run.returncode}: {run.stderr.strip()}"}
    r = json.loads(run.stdout)["recommendation"]
    s = r["vendor_settings"]
    return {"rate_hz": r["predicted_cycle_hz"],
            "settings": [int(s["distance_counts"]), s["vel_limit_rpm"], s["acc_limit_rpm_s"],
                         s.get("dwell_ms", 0)]}


def python_result(client, case):
    call = case["python"]
    kwargs = dict(call["kwargs"])
    if call["call"] != "predict":
        kwargs["omit_trajectory"] = True
    try:
        plan = getattr(client, call["call"])(**kwargs)
    except ShuttleError as error:
        return {"code": error.code_name}
    r = plan.recommendation
    s = r.vendor_settings
    return {"rate_hz": r.predicted_cycle_hz,
            "settings": [s.distance_counts, s.vel_limit_rpm, s.acc_limit_rpm_s, s.dwell_ms]}


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--cli", required=True)
    parser.add_argument("--node", default="")
    parser.add_argument("table")
    args = parser.parse_args()
    target = os.environ["SHUTTLE_TARGET"]
    with open(args.table, encoding="utf-8") as f:
        cases = json.load(f)["cases"]
    node = {}
    if args.node:
        out = subprocess.run([args.node, os.path.join(HERE, "clients_agree_node.js"), args.table],
                             capture_output=True, text=True, timeout=300,
                             env={**os.environ, "SHUTTLE_TARGET": target})
        if out.returncode != 0:
            print(out.stderr, file=sys.stderr)
            return 1
        node = {r["name"]: r for r in json.loads(out.stdout)}
    failures = 0
    with ShuttleClient(target) as client:
        for case in cases:
            results = {"cli": cli_result(args.cli, target, case),
                       "python": python_result(client, case)}
            if args.node:
                results["node"] = {k: v for k, v in node[case["name"]].items() if k != "name"}
            problems = []
            for who, got in results.items():
                if "code" in case:
                    if got.get("code") != case["code"]:
                        problems.append(f"{who}: expected {case['code']}, got {got}")
                elif "rate_hz" not in got:
                    problems.append(f"{who}: refused: {got}")
                elif abs(got["rate_hz"] / case["rate_hz"] - 1.0) > case["rel_tol"]:
                    problems.append(f"{who}: {got['rate_hz']:.6g} Hz, expected {case['rate_hz']} "
                                    f"within {case['rel_tol']}")
            settings = {who: [float(v) for v in got["settings"]] if "settings" in got else None
                        for who, got in results.items()}
            if len({json.dumps(s) for s in settings.values()}) != 1:
                problems.append(f"the clients' settings differ: {settings}")
            shown = ", ".join(f"{who} {got.get('rate_hz', got.get('code'))}"
                              for who, got in results.items())
            print(f"{'FAIL' if problems else 'ok  '} {case['name']}: {shown}")
            for p in problems:
                print(f"     {p}")
            failures += bool(problems)
    print(f"{len(cases) - failures} of {len(cases)} cases agree across "
          f"{'the CLI, Python and Node' if args.node else 'the CLI and Python'}")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
