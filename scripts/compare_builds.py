#!/usr/bin/python3
"""CPU time (user + system of the child) of two or more frictionlab builds on
the commands a user runs, interleaved at random so that the machine's drift
hits every build alike. What docs/performance.md's "what each speed-up buys"
table is measured with: build the code with and without a speed-up, then

    scripts/compare_builds.py with=build/frictionlab without=../other/build/frictionlab \\
        --reps 30 --commands figure3
    scripts/compare_builds.py with=... without=... --reps 5 --commands sweep-small

Prints, per command, each build's least and median CPU time and both against
the first build's. Outputs go to a temporary folder, removed at the end.
"""
import argparse
import os
import random
import resource
import statistics
import subprocess
import sys
import tempfile

COMMANDS = {
    # The main job's run without the picture: six curves and the paper's scheme overlaid.
    "figure3": lambda out: ["figure3", "--no-plot", "--overlay", "borello-fixed", "--step-s", "1e-5", "--out", out],
    # One simulate on the defaults (the paper's scheme, h = 1e-5 s) and one event-driven.
    "simulate": lambda out: ["simulate", "--out", out + ".csv", "--stats", out + ".json"],
    "simulate-cvode": lambda out: ["simulate", "--method", "event-cvode", "--rtol", "1e-10", "--out", out + ".csv",
                                   "--stats", out + ".json"],
    # 190 cases of the sweep on the Figure 3 step, one job, each run once (about 8 s).
    "sweep-small": lambda out: ["sweep", "--scenarios", "figure3-step", "--masses", "0.1,10,1000", "--bulk-moduli",
                                "1e9,inf", "--jobs", "1", "--repeats", "1", "--out", out + ".csv"],
}


def cpu_seconds(binary, arguments):
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    run = subprocess.run([binary] + arguments, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if run.returncode != 0:
        sys.exit(f"{binary} {' '.join(arguments)} failed: {run.stderr.decode(errors='replace')[:300]}")
    return (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("builds", nargs="+", help="NAME=PATH of a frictionlab binary; the first is the baseline")
    parser.add_argument("--reps", type=int, default=10)
    parser.add_argument("--commands", default="figure3", help="comma list of: " + ", ".join(COMMANDS))
    options = parser.parse_args()
    builds = [b.split("=", 1) for b in options.builds]
    if any(len(b) != 2 for b in builds):
        sys.exit("each build is NAME=PATH")
    commands = options.commands.split(",")
    for c in commands:
        if c not in COMMANDS:
            sys.exit(f"unknown command {c}; known: {', '.join(COMMANDS)}")
    times = {(name, c): [] for name, _ in builds for c in commands}
    with tempfile.TemporaryDirectory() as folder:
        for _ in range(options.reps):
            jobs = [(name, path, c) for name, path in builds for c in commands]
            random.shuffle(jobs)
            for name, path, c in jobs:
                times[(name, c)].append(cpu_seconds(path, COMMANDS[c](os.path.join(folder, f"{name}_{c}"))))
    first = builds[0][0]
    print("| command | " + " | ".join(f"{name}: least s (vs {first}), median" for name, _ in builds) + " |")
    print("|---" * (len(builds) + 1) + "|")
    for c in commands:
        least0, median0 = min(times[(first, c)]), statistics.median(times[(first, c)])
        cells = []
        for name, _ in builds:
            least, median = min(times[(name, c)]), statistics.median(times[(name, c)])
            cells.append(f"{least:.3f} ({100 * (least / least0 - 1):+.0f} %), {median:.3f} ({100 * (median / median0 - 1):+.0f} %)")
        print(f"| {c} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
