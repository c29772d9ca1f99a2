"""Where a sweep's precision comes from, read off its final archives (archive.csv):

    python3 scripts/precision_parts.py DIR [--robot NAME] [--sigma S]

1. At σ S (default 0.2), for each resolution and bounds: the cells the `all` run and the
   `some` run both fill, and the mean stored fitness of each run's elites there; then the
   mean fitness of the cells only the `all` run fills, and only the `some` run. When the
   shared cells hold equally fit elites, a precision gap between the operators comes
   from the cells one of them reaches and the other does not.
2. Over every run: the mean stored fitness of the elites by |b_F| (0.15 m/s bins, rows)
   and |b_T| (0.3 rad/s bins, columns), with the number of elites: how fitness falls as
   gaits get faster.

The finished runs and their identities come from `gaitmap inspect DIR --json` (the binary:
$GAITMAP, else target/release/gaitmap). Python standard library only; otherwise an
independent reading of the files, not gaitmap's.
"""

import argparse
import csv
import os
import statistics
import sys

from progress_files import runs

parser = argparse.ArgumentParser()
parser.add_argument("out")
parser.add_argument("--robot", default="robot3")
parser.add_argument("--sigma", type=float, default=0.2)
args = parser.parse_args()

archives = {}
for run in runs(args.out, args.robot):
    if run["state"] != "finished":
        continue
    key = (run["resolution"], run["selection"], run["bounds"], float(run["sigma"]))
    rows = list(csv.DictReader(open(os.path.join(run["path"], "archive.csv"))))
    archives.setdefault(key, []).append({int(r["cell"]): r for r in rows})
if not archives:
    sys.exit(f"{args.out}: no finished {args.robot} runs")


def mean_fitness(cells, which):
    values = [float(cells[c]["fitness"]) for c in which]
    return f"{statistics.mean(values):.2f}" if values else "–"


print(f"σ {args.sigma:g}: cells both operators fill, and cells one fills alone (mean stored fitness, cells)")
print(f"{'resolution':>10} {'bounds':>6} {'shared':>6} {'all there':>9} {'some there':>10} {'all alone':>12} {'some alone':>12}")
for res in sorted({k[0] for k in archives}):
    for bounds in ("hard", "soft"):
        pair = [archives.get((res, s, bounds, args.sigma)) for s in ("all", "some")]
        if not all(pair):
            continue
        # The first run of each: sweeps of one run per combination, as the calibration check.
        a, s = pair[0][0], pair[1][0]
        shared, a_only, s_only = set(a) & set(s), set(a) - set(s), set(s) - set(a)
        print(f"{res:>10} {bounds:>6} {len(shared):>6} {mean_fitness(a, shared):>9} {mean_fitness(s, shared):>10} "
              f"{mean_fitness(a, a_only) + f' ({len(a_only)})':>12} {mean_fitness(s, s_only) + f' ({len(s_only)})':>12}")

bins = {}
for runs in archives.values():
    for cells in runs:
        for r in cells.values():
            f = min(int(abs(float(r["forward_speed"])) / 0.15), 4)
            t = min(int(abs(float(r["turn_rate"])) / 0.3), 4)
            bins.setdefault((f, t), []).append(float(r["fitness"]))
print("\nevery run's elites: mean stored fitness (elites) by |b_F| (rows, m/s) and |b_T| (columns, rad/s)")
print(f"{'':>10}" + "".join(f"{f'{0.3 * t:.1f}–' + (f'{0.3 * (t + 1):.1f}' if t < 4 else ''):>13}" for t in range(5)))
for f in range(5):
    label = f"{0.15 * f:.2f}–" + (f"{0.15 * (f + 1):.2f}" if f < 4 else "")
    cells = [bins.get((f, t)) for t in range(5)]
    print(f"{label:>10}" + "".join(f"{f'{statistics.mean(c):.2f} ({len(c)})' if c else '–':>13}" for c in cells))
