#!/usr/bin/env python3
"""The emitters' study (docs/emitters.md) from its sweeps: configs/emitters-study.toml
(the paper's all-hard at σ 0.4, CMA-ME, the σ bandit and self-adaptive σ),
configs/emitters-study-s0.05.toml (all-hard at σ 0.05) and, if given,
configs/emitters-study-mixture.toml (the σ bandit's control, the σ mixture). Writes
OUT/runs.csv (one row per run: robot, resolution, operator and the final coverage,
precision and QD score) and
OUT/traces.csv (every run's map after every 250 evaluations), runs the paper's analysis on
them with `gaitmap analyze --table` (operator compared within robot × resolution, Pareto
delta over coverage and precision, 99 % bootstrap intervals; the report draws the traces),
and prints the medians and every delta against σ 0.4 as Markdown.

    python3 scripts/emitters_study.py results/emitters results/emitters-s0.05
        [results/emitters-mixture] [--out DIR] [--gaitmap target/release/gaitmap]

DIR defaults to results/emitters-study.
"""
import argparse
import csv
import json
import os
import statistics
import subprocess
import sys

EVERY = 250
ORDER = ["σ 0.4", "σ 0.05", "cma-me", "sigma-bandit", "self-adaptive", "sigma-mixture"]


def runs_of(sweep, gaitmap):
    """(row, run folder) for every finished run of a sweep: its robot, resolution, σ and
    sweep factors as `gaitmap inspect --json` gives them, and its final measures from its
    done.json."""
    out = subprocess.run([gaitmap, "inspect", sweep, "--json"], check=True,
                         capture_output=True, text=True).stdout
    for run in json.loads(out)["runs"]:
        if run["state"] != "finished":
            sys.exit(f"emitters_study: {run['name']} in {sweep} is {run['state']}, not finished")
        folder = os.path.join(sweep, run["folder"])
        with open(os.path.join(folder, "done.json")) as f:
            done = json.load(f)
        row = {"robot": run["robot"], "resolution": run["resolution"], "sigma": run["sigma"],
               "factors": run["factors"]}
        row.update({k: done[k] for k in ["coverage", "precision", "qd_score"]})
        yield row, folder


def operator(row):
    """The paper's emitter by its σ, another by its name and any other factor it was run
    with (`cma-me cma_restart=basic emitters=5`)."""
    factors = dict(row["factors"])
    emitter = factors.pop("map_elites.emitter", "paper")
    if emitter == "paper":
        return f"σ {row['sigma']}"
    return " ".join([emitter] + [f"{k.split('.')[-1]}={v}" for k, v in sorted(factors.items())])


def write(folder, name, rows):
    with open(os.path.join(folder, name), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]), lineterminator="\n")
        w.writeheader()
        w.writerows(rows)


def analyze(gaitmap, folder, factor):
    """`gaitmap analyze --table` of folder's runs.csv and traces.csv, into folder."""
    command = [gaitmap, "analyze", "--table", os.path.join(folder, "runs.csv"),
               "--objectives", "coverage:max,precision:max", "--factor", factor,
               "--traces", os.path.join(folder, "traces.csv"), "--out", folder]
    print("$ " + " ".join(command))
    subprocess.run(command, check=True, stdout=subprocess.DEVNULL)


def against(effects, op, measure, base="σ 0.4"):
    """`op` against `base` on `measure` (sign turned so that > 0 means op is better)."""
    e = next((e for e in effects if e["measure"] == measure and
              {e["a"], e["b"]} == {op, base}), None)
    if e is None:
        return ""
    sign = 1 if e["a"] == op else -1
    d, lo, hi = (sign * float(e[k]) + 0.0 for k in ["delta", "ci_low", "ci_high"])
    lo, hi = min(lo, hi), max(lo, hi)
    star = "*" if e["significant"] == "true" else ""
    return f"{d:+.3f} [{lo:+.3f}, {hi:+.3f}]{star}"


def read_effects(folder):
    with open(os.path.join(folder, "effects.csv"), newline="") as f:
        return [e for e in csv.DictReader(f) if e["parameter"] == "operator"]


def main():
    p = argparse.ArgumentParser()
    p.add_argument("sweeps", nargs="+")
    p.add_argument("--out", default="results/emitters-study")
    p.add_argument("--gaitmap", default="target/release/gaitmap")
    a = p.parse_args()
    os.makedirs(a.out, exist_ok=True)
    table, traces = [], []
    for sweep in a.sweeps:
        for row, folder in runs_of(sweep, a.gaitmap):
            run = os.path.basename(folder)
            table.append({
                "run": run,
                "robot": row["robot"],
                "resolution": row["resolution"],
                "operator": operator(row),
                "coverage": row["coverage"],
                "precision": row["precision"],
                "qd_score": row["qd_score"],
            })
            with open(os.path.join(folder, "progress.csv"), newline="") as f:
                rows = list(csv.DictReader(f))
            for k, r in enumerate(rows):
                if int(r["evaluation"]) % EVERY == 0 or k == len(rows) - 1:
                    traces.append({"run": run, "evaluation": r["evaluation"],
                                   "coverage": r["coverage"], "precision": r["precision"]})
    write(a.out, "runs.csv", table)
    write(a.out, "traces.csv", traces)
    analyze(a.gaitmap, a.out, "operator:robot+resolution")
    # Each robot × resolution alone too, for its own traces figure and deltas.
    groups = sorted({(r["robot"], int(r["resolution"])) for r in table})
    for robot, res in groups:
        sub = os.path.join(a.out, f"{robot}-r{res}")
        os.makedirs(sub, exist_ok=True)
        keep = {r["run"] for r in table if r["robot"] == robot and int(r["resolution"]) == res}
        write(sub, "runs.csv", [r for r in table if r["run"] in keep])
        write(sub, "traces.csv", [t for t in traces if t["run"] in keep])
        analyze(a.gaitmap, sub, "operator")

    order = [op for op in ORDER if any(r["operator"] == op for r in table)]
    order += sorted({r["operator"] for r in table} - set(order))
    print("\nMedian final coverage / precision / QD score (runs)\n")
    groups = sorted({(r["robot"], int(r["resolution"])) for r in table})
    print("| operator | " + " | ".join(f"{g[0]} {g[1]}×{g[1]}" for g in groups) + " |")
    print("|---|" + "---|" * len(groups))
    for op in order:
        cells = []
        for robot, res in groups:
            rs = [r for r in table if r["operator"] == op and r["robot"] == robot
                  and int(r["resolution"]) == res]
            if not rs:
                cells.append("")
                continue
            m = lambda k: statistics.median(float(r[k]) for r in rs)
            cells.append(f"{m('coverage'):.3f} / {m('precision'):.2f} / {m('qd_score'):.1f} ({len(rs)})")
        print(f"| {op} | " + " | ".join(cells) + " |")

    effects = read_effects(a.out)
    print("\nDeltas against σ 0.4 (a vs σ 0.4; > 0: a better), within robot × resolution, "
          "99 % intervals; * significant\n")
    print("| a | Pareto | Cliff coverage | Cliff precision |")
    print("|---|---|---|---|")
    for op in order[1:]:
        cells = [against(effects, op, m) for m in ["pareto", "coverage", "precision"]]
        print(f"| {op} | " + " | ".join(cells) + " |")
    print("\nPareto delta against σ 0.4 in each robot × resolution alone (6 against 6 runs)\n")
    print("| a | " + " | ".join(f"{g[0]} {g[1]}×{g[1]}" for g in groups) + " |")
    print("|---|" + "---|" * len(groups))
    per = {g: read_effects(os.path.join(a.out, f"{g[0]}-r{g[1]}")) for g in groups}
    for op in order[1:]:
        print(f"| {op} | " + " | ".join(against(per[g], op, "pareto") for g in groups) + " |")
    if {"sigma-bandit", "sigma-mixture"} <= {r["operator"] for r in table}:
        print("\nThe σ bandit against its control, the σ mixture (> 0: the bandit better)\n")
        print("| | Pareto | Cliff coverage | Cliff precision |")
        print("|---|---|---|---|")
        cells = [against(effects, "sigma-bandit", m, "sigma-mixture")
                 for m in ["pareto", "coverage", "precision"]]
        print("| within robot × resolution | " + " | ".join(cells) + " |")
        for g in groups:
            cells = [against(per[g], "sigma-bandit", m, "sigma-mixture")
                     for m in ["pareto", "coverage", "precision"]]
            print(f"| {g[0]} {g[1]}×{g[1]} | " + " | ".join(cells) + " |")
    with open(os.path.join(a.out, "effects.md")) as f:
        text = f.read()
    print("\nOrders (effects.md):")
    for line in text.splitlines():
        if line.startswith("## ") or line.startswith("Order:"):
            print("  " + line)


if __name__ == "__main__":
    main()
