"""robot3's box medians of a sweep folder after N evaluations, against the paper's boxes
(reference/paper.toml): the same count as `gaitmap compare DIR` ("k/30 robot3 boxes"),
but read off every run's progress file, so it works on a calibration loop that is still
running (unfinished runs count once they have reached N) and at any budget.

    python3 scripts/calibration_boxes.py DIR [DIR ...] [--at N] [--robot NAME] [--resample B] [--by-operator]
                                         [--reevaluate] [--floor-shift DH] [--eval-robot R] [--gaitmap BIN]

Several folders (two master seeds of one plan, say) are pooled: their runs count as one
sweep's. After the boxes, the calibration's four targets are checked (docs/decisions/0007-readings-as-settings.md: at least
25/30 boxes; the `all` and `some` boxes inside in coverage and precision; coverage rising
with σ at every step; precision at σ 0.2 no more than 0.5 below σ 0.05's).

Without --at, N is the largest evaluation count every run has reached. With --resample,
also how far k would move by chance: B times, the runs that share σ, resolution and
selection (all/some; their hard and soft runs, and repeated runs) are drawn again with
replacement, and the 5–95 % range of the B counts is printed. A change of the robots that
moves k by less than that range has not been shown to help. Strata holding one run only
(the all-hard loop of configs/calibrate.toml with 1 run each) cannot vary, so the range
is then too narrow; it is a lower bound on the noise of k. With --by-operator, also the
median coverage / precision of each σ × operator (the operator tables of docs/readings.md), which the
boxes mix: a σ box holds all four operators' runs.

With --reevaluate (finished runs only), every elite of every final archive is evaluated
once more (`gaitmap eval`, from standing; robot --eval-robot, default --robot), and the
stored precision minus the precision of those new evaluations is printed by σ: how much
of a map's precision is luck, since a cell keeps its best evaluation of noisy tries.
With --floor-shift DH (implies --reevaluate), an estimate of the same sweep with the
reference point DH metres lower: the height penalty 10^(−h̄/0.05) is a floor under every
gait's penalty, so lowering the point raises the floor and compresses precision. Each
elite's penalty 10^(−f/5) gets the floor's change at its re-evaluated mean height h̄, and
the runs' precision and reliability are recomputed, then counted in the boxes; coverage
and the elites are kept (the floor changes by about the same for every gait, so a
cell's best gait stays its best).
The runs and their identities come from `gaitmap inspect DIR --json` (the binary:
--gaitmap, else $GAITMAP, else target/release/gaitmap). Python standard library only
(tomllib: Python >= 3.11); otherwise an independent reading of the files, not gaitmap's.
"""

import argparse
import csv
import json
import math
import os
import random
import statistics
import subprocess
import sys
import tempfile
import tomllib

from progress_files import gaitmap_binary, progress_file, runs as sweep_runs, whole_rows

parser = argparse.ArgumentParser()
parser.add_argument("out", nargs="+")
parser.add_argument("--at", type=int)
parser.add_argument("--robot", default="robot3")
parser.add_argument("--resample", type=int, default=0, metavar="B")
parser.add_argument("--by-operator", action="store_true")
parser.add_argument("--floor-shift", type=float, metavar="DH")
parser.add_argument("--reevaluate", action="store_true")
parser.add_argument("--eval-robot", metavar="R")
parser.add_argument("--gaitmap", default=None, metavar="BIN")
args = parser.parse_args()
here = os.path.dirname(os.path.abspath(__file__))
paper = tomllib.load(open(os.path.join(here, "..", "reference", "paper.toml"), "rb"))


runs = []
planned = [run for out in args.out for run in sweep_runs(out, args.robot, args.gaitmap)]
for run in planned:
    path = progress_file(run["path"])
    if path is None:
        continue
    rows = whole_rows(path)
    if not rows:
        continue
    # As text, as the paper's boxes (reference/paper.toml) name the values.
    runs.append(
        {
            "resolution": str(run["resolution"]),
            "selection": run["selection"],
            "operator": run["mutation"],
            "sigma": str(run["sigma"]),
            "rows": rows,
            "folder": run["path"],
        }
    )
if not runs:
    sys.exit(f"{', '.join(args.out)}: no {args.robot} runs")
at = args.at or min(int(r["rows"][-1]["evaluation"]) for r in runs)
for r in runs:
    row = next((x for x in r["rows"] if int(x["evaluation"]) == at), None)
    if row is None:
        r["measures"] = None
        continue
    r["measures"] = {m: float(row[m]) for m in ("coverage", "reliability", "precision")}
reached = [r for r in runs if r["measures"] is not None]
print(f"{len(reached)} of {len(runs)} {args.robot} runs at {at} evaluations")


def evaluate_once(gaitmap, robot, genome):
    """(fitness, h̄) of one evaluation of `genome` on `robot` from standing, by `gaitmap eval`."""
    with tempfile.NamedTemporaryFile("w", suffix=".json") as f:
        json.dump(genome, f)
        f.flush()
        out = subprocess.run([gaitmap, "eval", "--robot", robot, "--genome", f.name],
                             capture_output=True, text=True)
    if out.returncode != 0:
        sys.exit(f"gaitmap eval failed: {out.stderr.strip()}")
    e = json.loads(out.stdout.strip().splitlines()[-1])
    return e["fitness"], e["mean_height"]


def reevaluated(run, gaitmap, robot):
    """Every elite of `run`'s final archive: (stored fitness, fitness and h̄ evaluated again)."""
    if not os.path.exists(os.path.join(run["folder"], "done.json")):
        sys.exit(f"re-evaluation needs finished runs: {run['folder']} has no done.json")
    elites = []
    for row in csv.DictReader(open(os.path.join(run["folder"], "archive.csv"))):
        genome = [float(v) for k, v in row.items() if "." in k]
        elites.append((float(row["fitness"]), *evaluate_once(gaitmap, robot, genome)))
    return elites


def floor_shifted(run, dh):
    """Precision and reliability of `run`'s final archive with the reference point `dh` m lower."""
    behaviour = json.load(open(os.path.join(run["folder"], "done.json")))["settings"]["behaviour"]
    scale, hs = behaviour["fitness_scale"], behaviour["height_scale_m"]
    shifted = []
    for f, _, h in run["elites"]:
        if f <= 0:
            shifted.append(0.0)
            continue
        penalty = 10 ** (-f / scale) - 10 ** (-h / hs) + 10 ** (-(h - dh) / hs)
        shifted.append(max(0.0, -scale * math.log10(penalty)))
    cells = int(run["resolution"]) ** 2
    precision = statistics.mean(shifted) if shifted else 0.0
    return {"coverage": len(shifted) / cells, "precision": precision, "reliability": sum(shifted) / cells}


if args.floor_shift is not None or args.reevaluate:
    gaitmap = gaitmap_binary(args.gaitmap)
    if len(reached) < len(runs) or any(int(r["rows"][-1]["evaluation"]) != at for r in reached):
        sys.exit("re-evaluation reads the final archives: leave --at out and let every run finish")
    for r in reached:
        r["elites"] = reevaluated(r, gaitmap, args.eval_robot or args.robot)
    print("stored precision minus the precision of the same elites evaluated once more from standing"
          " (median over runs):")
    for sigma in sorted({float(r["sigma"]) for r in reached}):
        luck = [statistics.mean(f - g for f, g, _ in r["elites"]) for r in reached
                if float(r["sigma"]) == sigma and r["elites"]]
        print(f"  σ {sigma:g}: {statistics.median(luck):+.2f} ({len(luck)} runs)")
if args.floor_shift is not None:
    for r in reached:
        r["measures"] = floor_shifted(r, args.floor_shift)
    print(f"estimated with the reference point {args.floor_shift} m lower:")


def same_value(parameter, ours, papers):
    if parameter == "sigma":
        return float(ours) == float(papers)
    return ours == papers


def box_median(box, runs):
    """Our median of the box's measure over the `runs` of its parameter value, or None."""
    values = [
        r["measures"][box["measure"]]
        for r in runs
        if same_value(box["parameter"], r[box["parameter"]], box["value"])
    ]
    return (statistics.median(values), len(values)) if values else None


def holds(box, median):
    return box["q1"] <= median <= box["q3"]


def count_inside(runs):
    """How many of the paper's boxes hold the median of `runs`."""
    return sum(holds(box, m[0]) for box in paper["robot3_boxplot"] if (m := box_median(box, runs)))


inside = compared = 0
lines = []
for box in paper["robot3_boxplot"]:
    ours = box_median(box, reached)
    if ours is None:
        lines.append(f"{box['measure']:<11} {box['parameter']:<10} {box['value']:>5}  paper {box['median']:.3f} [{box['q1']:.3f}, {box['q3']:.3f}]  ours –")
        continue
    m, n = ours
    ok = holds(box, m)
    compared += 1
    inside += ok
    lines.append(
        f"{box['measure']:<11} {box['parameter']:<10} {box['value']:>5}  paper {box['median']:.3f} "
        f"[{box['q1']:.3f}, {box['q3']:.3f}]  ours {m:.3f} ({n}) {'inside' if ok else 'outside'}"
    )
print("\n".join(lines))
print(f"{inside}/{len(paper['robot3_boxplot'])} {args.robot} boxes: our median inside the paper's q1–q3"
      f" ({len(paper['robot3_boxplot']) - compared} without runs) after {at} evaluations")
by_sigma = {float(r["sigma"]): [] for r in reached}
for r in reached:
    by_sigma[float(r["sigma"])].append(r["measures"]["precision"])
if 0.05 in by_sigma and 0.2 in by_sigma:
    low, mid = statistics.median(by_sigma[0.05]), statistics.median(by_sigma[0.2])
    print(f"precision gap, median at σ 0.05 minus median at σ 0.2: {low - mid:.2f} ({low:.2f} − {mid:.2f})")


def target_lines(runs, inside):
    """The calibration's four targets, each met or missed, with its numbers."""
    def median_of(parameter, value, measure):
        m = box_median({"parameter": parameter, "value": value, "measure": measure}, runs)
        return m[0] if m else None

    boxes = {(b["parameter"], str(b["value"]), b["measure"]): b for b in paper["robot3_boxplot"]}
    lines = [f"{'met' if inside >= 25 else 'missed'}: {inside}/30 boxes (target ≥ 25)"]
    for selection in ("all", "some"):
        parts = []
        ok = True
        for measure in ("coverage", "precision"):
            m = median_of("selection", selection, measure)
            box = boxes[("selection", selection, measure)]
            ok = ok and m is not None and holds(box, m)
            parts.append(f"{measure} {m:.3f} in [{box['q1']:.3f}, {box['q3']:.3f}]" if m is not None else f"{measure} –")
        lines.append(f"{'met' if ok else 'missed'}: the {selection} box inside ({'; '.join(parts)})")
    sigmas = sorted({float(r["sigma"]) for r in runs})
    coverage = [median_of("sigma", s, "coverage") for s in sigmas]
    rising = all(a < b for a, b in zip(coverage, coverage[1:]))
    lines.append(f"{'met' if rising else 'missed'}: coverage rising with σ at every step ("
                 + " / ".join(f"{c:.3f}" for c in coverage) + ")")
    low, mid = median_of("sigma", 0.05, "precision"), median_of("sigma", 0.2, "precision")
    if low is not None and mid is not None:
        lines.append(f"{'met' if low - mid <= 0.5 else 'missed'}: precision gap σ 0.05 − σ 0.2 "
                     f"{low - mid:.2f} (target ≤ 0.5; the paper's 0.13)")
    return lines


print("\n".join(target_lines(reached, inside)))

if args.resample > 0:
    strata = {}
    for r in reached:
        strata.setdefault((float(r["sigma"]), r["resolution"], r["selection"]), []).append(r)
    rng = random.Random(1)
    counts = sorted(
        count_inside([rng.choice(s) for s in strata.values() for _ in s])
        for _ in range(args.resample)
    )
    low, high = counts[int(0.05 * len(counts))], counts[int(0.95 * len(counts)) - 1]
    singles = sum(len(s) == 1 for s in strata.values())
    print(f"resampled {args.resample} times within {len(strata)} strata of σ × resolution × selection"
          f" ({singles} of one run): k/{len(paper['robot3_boxplot'])} 5–95 % {low}–{high}, median {statistics.median(counts):g}")

if args.by_operator:
    operators = ["all-hard", "all-soft", "some-hard", "some-soft"]
    print(f"\nmedian coverage / precision (runs) by σ × operator after {at} evaluations")
    print("σ     " + "".join(f"{o:>20}" for o in operators))
    for sigma in sorted({float(r["sigma"]) for r in reached}):
        cells = []
        for operator in operators:
            group = [r["measures"] for r in reached if float(r["sigma"]) == sigma and r["operator"] == operator]
            if not group:
                cells.append(f"{'–':>20}")
                continue
            coverage = statistics.median(m["coverage"] for m in group)
            precision = statistics.median(m["precision"] for m in group)
            cells.append(f"{coverage:.2f} / {precision:.2f} ({len(group)})".rjust(20))
        print(f"{sigma:<6g}" + "".join(cells))
