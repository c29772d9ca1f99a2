"""A small study made with pyribs (the PyPI package `ribs`), written as a table of runs for
`gaitmap analyze --table`: MAP-Elites on pyribs' own sphere benchmark (its
examples/sphere.py: the shifted sphere in 10 dimensions, measures the clipped sums of the
two halves of the solution), with a GaussianEmitter. Two parameters, as the paper varies
its own: the emitter's mutation size `sigma` and the archive's `resolution` (cells per
measure), each run's final precision (mean objective of the elites, 0–100) and coverage,
and its trace every 10 iterations.

    python3 scripts/pyribs_study.py OUT_DIR [--seeds 5] [--iterations 300]

Writes OUT_DIR/runs.csv (run, seed, sigma, resolution, evaluations, precision, coverage,
qd_score) and OUT_DIR/traces.csv (run, evaluation, precision, coverage). With the Python
package gaitmap_stats installed (`pip install ./python`), the runs also go straight into
its `analyze`, in-process, and the effects are written as OUT_DIR/effects-inprocess.csv.
"""

import argparse
import csv
import os

import numpy as np
from ribs.archives import GridArchive
from ribs.emitters import GaussianEmitter
from ribs.schedulers import Scheduler

DIM = 10
SIGMAS = [0.05, 0.2, 0.8]
RESOLUTIONS = [10, 25]
BATCH = 36


def sphere(solutions):
    """pyribs' sphere benchmark: objectives normalised to [0, 100], 2 measures."""
    shift = 5.12 * 0.4
    worst = (-5.12 - shift) ** 2 * DIM
    raw = np.sum(np.square(solutions - shift), axis=1)
    objectives = (raw - worst) / (0.0 - worst) * 100
    clipped = solutions.copy()
    outside = (clipped < -5.12) | (clipped > 5.12)
    clipped[outside] = 5.12 / clipped[outside]
    half = DIM // 2
    measures = np.stack(
        [np.sum(clipped[:, :half], axis=1), np.sum(clipped[:, half:], axis=1)], axis=1
    )
    return objectives, measures


def one_run(sigma, resolution, seed, iterations, run, traces):
    bound = DIM / 2 * 5.12
    archive = GridArchive(
        solution_dim=DIM,
        dims=[resolution, resolution],
        ranges=[(-bound, bound), (-bound, bound)],
        seed=seed,
    )
    emitter = GaussianEmitter(archive, sigma=sigma, x0=np.zeros(DIM), batch_size=BATCH, seed=seed)
    scheduler = Scheduler(archive, [emitter])
    for i in range(1, iterations + 1):
        solutions = scheduler.ask()
        objectives, measures = sphere(solutions)
        scheduler.tell(objectives, measures)
        if i % 10 == 0 or i == iterations:
            s = archive.stats
            traces.writerow([run, i * BATCH, f"{float(s.obj_mean):.6f}", f"{float(s.coverage):.6f}"])
    s = archive.stats
    return iterations * BATCH, float(s.obj_mean), float(s.coverage), float(s.qd_score)


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("out")
    p.add_argument("--seeds", type=int, default=5)
    p.add_argument("--iterations", type=int, default=300)
    args = p.parse_args()
    os.makedirs(args.out, exist_ok=True)
    rows = []
    with open(os.path.join(args.out, "traces.csv"), "w", newline="") as t:
        traces = csv.writer(t)
        traces.writerow(["run", "evaluation", "precision", "coverage"])
        for sigma in SIGMAS:
            for resolution in RESOLUTIONS:
                for seed in range(args.seeds):
                    run = len(rows)
                    evaluations, precision, coverage, qd = one_run(
                        sigma, resolution, 1000 + seed, args.iterations, run, traces
                    )
                    rows.append({
                        "run": run, "seed": seed, "sigma": sigma, "resolution": resolution,
                        "evaluations": evaluations, "precision": precision, "coverage": coverage,
                        "qd_score": qd,
                    })
    # The table of runs for `gaitmap analyze --table`, every number in full (repr).
    with open(os.path.join(args.out, "runs.csv"), "w", newline="") as f:
        runs = csv.DictWriter(f, fieldnames=list(rows[0]))
        runs.writeheader()
        runs.writerows(rows)
    print(f"pyribs_study: {len(rows)} runs in {args.out}/runs.csv, traces in {args.out}/traces.csv")
    analyse_in_process(rows, args.out)


def analyse_in_process(rows, out):
    """The same runs straight into gaitmap_stats (no file, no binary): the effects as
    OUT/effects-inprocess.csv, which scripts/pyribs-study compares with the CLI's."""
    try:
        import gaitmap_stats as gs
    except ImportError:
        print("pyribs_study: gaitmap_stats is not installed (pip install ./python); no in-process analysis")
        return
    objectives = {"precision": "max", "coverage": "max"}
    factors = {"sigma": ["resolution"], "resolution": ["sigma"]}
    effects = gs.analyze(rows, objectives, factors)
    for factor in factors:
        print(f"pyribs_study: in-process order of {factor}: {gs.partial_order(effects, factor)}")
    with open(os.path.join(out, "effects-inprocess.csv"), "w", newline="") as f:
        f.write(gs.effects_csv(rows, objectives, factors))


if __name__ == "__main__":
    main()
