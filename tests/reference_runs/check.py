#!/usr/bin/env python3
"""The reference runs: every method on the actuator and the oscillator, both jack
models, compressible oil and every scenario, run through the program and compared
with their stored outcomes (expected.json beside this file) at round-off.

A change that is meant to leave every trajectory as it is must pass this
unchanged. A change that is meant to move numbers refreshes the file and says
in its commit why they moved:

    tests/reference_runs/check.py BUILD/frictionlab            # compare
    tests/reference_runs/check.py BUILD/frictionlab --refresh  # rewrite expected.json

What is compared, per run: the event sequence (from, to, cause) exactly and its
times to 1e-9 s; the position every 10 ms and the final state to 1e-11 m (and
1e-11 of each state's size for the final state); the final mode exactly; the
step count exactly for the fixed-step methods (an adaptive method's may move by
one under a round-off change).
"""
import csv
import json
import math
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
EXPECTED = os.path.join(HERE, "expected.json")

FIXED = {"borello-fixed": "1e-6", "karnopp-fixed": "1e-6", "kikuuwe-fixed": "1e-5"}
ADAPTIVE = ["event-cvode", "event-ida", "event-arkode", "switch-cvode", "regularized-cvode", "lugre-cvode"]


def runs():
    """name -> the simulate arguments."""
    out = {}
    for method in list(FIXED) + ADAPTIVE:
        knob = ["--step-s", FIXED[method]] if method in FIXED else ["--rtol", "1e-9"]
        base = ["--method", method] + knob
        out[f"{method}/figure3-step"] = base
        out[f"{method}/figure3-step/0.1kg-1e9Pa"] = base + ["--set", "jack_mass_kg=0.1", "--set", "bulk_modulus_Pa=1e9"]
        out[f"{method}/oscillator"] = base + ["--system", "oscillator"]
        if method not in ("karnopp-fixed",):  # needs the speed as a state
            out[f"{method}/first-order"] = base + ["--model", "first-order"]
    for scenario in ["sine-tracking", "low-speed-ramp", "hold-under-load", "chirp"]:
        for method in ["borello-fixed", "event-cvode", "event-ida", "kikuuwe-fixed"]:
            knob = ["--step-s", FIXED[method]] if method in FIXED else ["--rtol", "1e-9"]
            out[f"{method}/{scenario}"] = ["--method", method, "--scenario", scenario] + knob
    return out


def outcome(cli, args, work):
    csv_path, json_path = os.path.join(work, "run.csv"), os.path.join(work, "run.json")
    done = subprocess.run([cli, "simulate", *args, "--dt-out", "1e-2", "--out", csv_path, "--stats", json_path],
                          capture_output=True, text=True)
    if done.returncode != 0:
        return {"exit": done.returncode, "stderr": done.stderr.strip()}
    with open(json_path) as f:
        stats = json.load(f)
    with open(csv_path) as f:
        rows = list(csv.DictReader(f))
    final = rows[-1]
    return {
        "exit": 0,
        "events": [[e["from"], e["to"], e["cause"], e["t_s"]] for e in stats["events"]],
        "x_m": [float(r["x_m"]) for r in rows],
        "final_state": [float(final[k]) for k in final if k not in ("t_s", "mode")],
        "final_mode": stats["final_mode"],
        "steps": stats["steps"],
    }


def differences(name, want, got, fixed_step):
    problems = []
    if want["exit"] != got["exit"]:
        return [f"exit {got['exit']} (expected {want['exit']}): {got.get('stderr', '')}"]
    if want["exit"] != 0:
        return []
    if [e[:3] for e in want["events"]] != [e[:3] for e in got["events"]]:
        problems.append(f"events {len(got['events'])} (expected {len(want['events'])}), "
                        f"first differing: {next((g for w, g in zip(want['events'], got['events']) if w[:3] != g[:3]), None)}")
    else:
        worst = max([abs(w[3] - g[3]) for w, g in zip(want["events"], got["events"])], default=0.0)
        if worst > 1e-9:
            problems.append(f"an event time moved by {worst:.3g} s")
    if len(want["x_m"]) != len(got["x_m"]):
        problems.append("another number of output rows")
    else:
        worst = max(abs(w - g) for w, g in zip(want["x_m"], got["x_m"]))
        if worst > 1e-11:
            problems.append(f"the position moved by {worst:.3g} m")
    for i, (w, g) in enumerate(zip(want["final_state"], got["final_state"])):
        if not (abs(w - g) <= 1e-11 * max(1.0, abs(w)) or (math.isnan(w) and math.isnan(g))):
            problems.append(f"final state column {i} {g!r} (expected {w!r})")
            break
    if want["final_mode"] != got["final_mode"]:
        problems.append(f"final mode {got['final_mode']} (expected {want['final_mode']})")
    if fixed_step and want["steps"] != got["steps"]:
        problems.append(f"steps {got['steps']} (expected {want['steps']})")
    return problems


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    cli, refresh = sys.argv[1], "--refresh" in sys.argv[2:]
    expected = {}
    if not refresh:
        with open(EXPECTED) as f:
            expected = json.load(f)
    got, failures = {}, 0
    with tempfile.TemporaryDirectory() as work:
        for name, args in runs().items():
            got[name] = outcome(cli, args, work)
            if refresh:
                continue
            if name not in expected:
                print(f"{name}: not in expected.json (run with --refresh if the run is new)")
                failures += 1
                continue
            problems = differences(name, expected[name], got[name], name.split("/")[0] in FIXED)
            for p in problems:
                print(f"{name}: {p}")
            failures += 1 if problems else 0
    if refresh:
        with open(EXPECTED, "w") as f:
            json.dump(got, f, indent=0, sort_keys=True)
            f.write("\n")
        print(f"reference runs: wrote {len(got)} outcomes to {EXPECTED}")
        return
    missing = sorted(set(expected) - set(got))
    for name in missing:
        print(f"{name}: in expected.json but no longer run")
    failures += len(missing)
    print(f"reference runs: {len(got) - failures} passed, {failures} failed")
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
