"""Summarises a robot-reach sweep (scripts/robot-reach): per robot and sigma the median
final coverage, the runs that ended by the tilt rule and the median precision (from
summary.csv); per robot the envelope of the union of its runs' elites (from every
runs/*/archive.csv) and of every candidate evaluated (progress.csv, neither tilted nor
unstable). Prints a table and whether each target holds; exits 1 when one does not.

Targets: at sigma 0.4 median coverage >= 0.35 and median precision >= 3; no run ended by
the tilt rule at sigma 0.4 or 0.8; the elites reach forward speed >= +0.45 and <= -0.30
m/s and turn rates beyond +-1.8 rad/s.
"""

import csv
import glob
import os
import statistics
import sys

out = sys.argv[1] if len(sys.argv) > 1 else "results/robot-reach"
rows = list(csv.DictReader(open(os.path.join(out, "summary.csv"))))
if not rows:
    sys.exit(f"{out}/summary.csv has no runs")

failures = []
print(f"{'robot':<8} {'sigma':>5} {'runs':>4} {'coverage':>9} {'tilted':>6} {'precision':>9} {'evaluations':>11}")
by = {}
for r in rows:
    by.setdefault((r["robot"], float(r["sigma"])), []).append(r)
for (robot, sigma), rs in sorted(by.items()):
    cov = statistics.median(float(r["coverage"]) for r in rs)
    prec = statistics.median(float(r["precision"]) for r in rs)
    tilted = sum(r["stop_reason"] == "tilted" for r in rs)
    evals = statistics.median(int(r["evaluations"]) for r in rs)
    print(f"{robot:<8} {sigma:>5} {len(rs):>4} {cov:>9.3f} {tilted:>6} {prec:>9.2f} {evals:>11.0f}")
    if tilted:
        failures.append(f"{robot} sigma {sigma}: {tilted} runs ended by the tilt rule")
    if sigma == 0.4 and cov < 0.35:
        failures.append(f"{robot} sigma 0.4: median coverage {cov:.3f} < 0.35")
    if sigma == 0.4 and prec < 3:
        failures.append(f"{robot} sigma 0.4: median precision {prec:.2f} < 3")

print()
print(f"{'robot':<8} {'elites: turn rate (rad/s)':>26} {'forward speed (m/s)':>22}   {'candidates: turn rate':>22} {'forward speed':>16}")
for robot in sorted({r["robot"] for r in rows}):
    el_t, el_f, ca_t, ca_f = [], [], [], []
    for run in glob.glob(os.path.join(out, "runs", f"{robot}-*")):
        for e in csv.DictReader(open(os.path.join(run, "archive.csv"))):
            el_t.append(float(e["turn_rate"]))
            el_f.append(float(e["forward_speed"]))
        for p in csv.DictReader(open(os.path.join(run, "progress.csv"))):
            if p["tilted"] in ("true", "1") or p["unstable"] in ("true", "1"):
                continue
            ca_t.append(float(p["turn_rate"]))
            ca_f.append(float(p["forward_speed"]))
    print(f"{robot:<8} {min(el_t):>+12.2f} … {max(el_t):>+5.2f}   {min(el_f):>+10.3f} … {max(el_f):>+6.3f}   "
          f"{min(ca_t):>+12.2f} … {max(ca_t):>+5.2f}   {min(ca_f):>+7.3f} … {max(ca_f):>+6.3f}")
    if max(el_f) < 0.45 or min(el_f) > -0.30:
        failures.append(f"{robot}: elites' forward speed {min(el_f):+.3f} … {max(el_f):+.3f} does not reach +0.45 and -0.30")
    if max(el_t) <= 1.8 or min(el_t) >= -1.8:
        failures.append(f"{robot}: elites' turn rate {min(el_t):+.2f} … {max(el_t):+.2f} does not go beyond +-1.8")

print()
if failures:
    print("targets not met:")
    for f in failures:
        print("  " + f)
    sys.exit(1)
print("all targets met")
