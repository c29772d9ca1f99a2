"""Summarises a sweep of the robots' regimes (scripts/robot-reach, configs/calibration-robots.toml):
per robot and sigma the median coverage and precision after AT evaluations (default: the
final ones, from summary.csv; with --at N, read off every run's progress file, so a short
or unfinished sweep can be looked at too), the runs that ended by the tilt rule, and per
robot the envelope of its elites. Prints a table and whether each target holds; exits 1
when one does not, 2 when some robot and sigma have no runs yet (their targets unchecked).

Targets (the issue "robots calibrated to the paper's robot3"): robot4 and robot5 with
median coverage <= 0.25 at sigma 0.05 and within [0.25, 0.50] at sigma 0.4, and median
precision >= 4.5 at sigma 0.05; robot2 with a lower median coverage and a higher median
precision than robot3 at every sigma; no run ended by the tilt rule at sigma 0.4 or 0.8.

    python3 scripts/robot_reach.py DIR [--at N]

The runs and their identities come from `gaitmap inspect DIR --json` (the binary: $GAITMAP,
else target/release/gaitmap).
"""

import argparse
import csv
import os
import statistics
import sys

from progress_files import progress_file, runs as sweep_runs, whole_rows

parser = argparse.ArgumentParser()
parser.add_argument("out", nargs="?", default="results/robot-reach")
parser.add_argument("--at", type=int, help="measures after this many evaluations")
args = parser.parse_args()
# Every run of the sweep's plan, with its identity and folder.
planned = sweep_runs(args.out)


def runs():
    """(robot, sigma, coverage, precision, stop_reason) of every run."""
    if args.at is None:
        path = os.path.join(args.out, "summary.csv")
        for r in csv.DictReader(open(path)):
            yield r["robot"], float(r["sigma"]), float(r["coverage"]), float(r["precision"]), r["stop_reason"]
        return
    for run in planned:
        path = progress_file(run["path"])
        if path is None:
            continue
        row = next((p for p in whole_rows(path) if int(p["evaluation"]) == args.at), None)
        if row is None:
            print(f"{run['name']}: not yet at {args.at} evaluations", file=sys.stderr)
            continue
        yield run["robot"], float(run["sigma"]), float(row["coverage"]), float(row["precision"]), "budget"


by = {}
for robot, sigma, cov, prec, stop in runs():
    by.setdefault((robot, sigma), []).append((cov, prec, stop))
if not by:
    sys.exit(f"{args.out}: no runs")

failures = []
medians = {}
budget = "final" if args.at is None else f"after {args.at}"
print(f"{'robot':<8} {'sigma':>5} {'runs':>4} {'coverage':>9} {'precision':>9} {'tilted':>6}   ({budget} evaluations)")
for (robot, sigma), rs in sorted(by.items()):
    cov = statistics.median(r[0] for r in rs)
    prec = statistics.median(r[1] for r in rs)
    tilted = sum(r[2] == "tilted" for r in rs)
    medians[(robot, sigma)] = (cov, prec)
    print(f"{robot:<8} {sigma:>5} {len(rs):>4} {cov:>9.3f} {prec:>9.2f} {tilted:>6}")
    if tilted and sigma >= 0.4:
        failures.append(f"{robot} sigma {sigma}: {tilted} runs ended by the tilt rule")
    if robot in ("robot4", "robot5"):
        if sigma == 0.05 and cov > 0.25:
            failures.append(f"{robot} sigma 0.05: median coverage {cov:.3f} > 0.25")
        if sigma == 0.05 and prec < 4.5:
            failures.append(f"{robot} sigma 0.05: median precision {prec:.2f} < 4.5")
        if sigma == 0.4 and not 0.25 <= cov <= 0.50:
            failures.append(f"{robot} sigma 0.4: median coverage {cov:.3f} outside [0.25, 0.50]")
for (robot, sigma), (cov, prec) in sorted(medians.items()):
    if robot != "robot2" or ("robot3", sigma) not in medians:
        continue
    cov3, prec3 = medians[("robot3", sigma)]
    if not cov < cov3:
        failures.append(f"robot2 sigma {sigma}: median coverage {cov:.3f} not below robot3's {cov3:.3f}")
    if not prec > prec3:
        failures.append(f"robot2 sigma {sigma}: median precision {prec:.2f} not above robot3's {prec3:.2f}")

print()
print(f"{'robot':<8} {'elites: turn rate (rad/s)':>26} {'forward speed (m/s)':>22}")
for robot in sorted({k[0] for k in by}):
    el_t, el_f = [], []
    for run in planned:
        path = os.path.join(run["path"], "archive.csv")
        if run["robot"] != robot or not os.path.exists(path):
            continue
        for e in csv.DictReader(open(path)):
            el_t.append(float(e["turn_rate"]))
            el_f.append(float(e["forward_speed"]))
    if el_t:
        print(f"{robot:<8} {min(el_t):>+12.2f} … {max(el_t):>+5.2f}   {min(el_f):>+10.3f} … {max(el_f):>+6.3f}")

# A robot and sigma without runs is neither met nor missed: name it as not checked.
unchecked = [
    f"{robot} sigma {sigma}"
    for robot in ("robot2", "robot3", "robot4", "robot5")
    for sigma in (0.05, 0.4, 0.8)
    if (robot, sigma) not in medians
]

print()
if unchecked:
    print("not checked, no runs (yet): " + ", ".join(unchecked))
if failures:
    print("targets not met:")
    for f in failures:
        print("  " + f)
    sys.exit(1)
if unchecked:
    print("the targets of the runs there are met; the others are not checked")
    sys.exit(2)
print("all targets met")
