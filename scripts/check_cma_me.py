"""gaitmap's CMA-ME against pyribs' own on the linear-projection sphere (see
examples/cma_me_sphere.rs for the problem): the same budget, archive, emitters, λ, σ0 and
rules, over the same seeds; prints both QD scores and coverages per seed, their medians
and ratios, and fails when gaitmap's median QD score is outside [0.8, 1.25] × pyribs'.

    python3 scripts/check_cma_me.py GAITMAP_CSV [--evaluations N] [--emitters E] [--dim D]

GAITMAP_CSV is the example's output; pyribs runs here (import ribs).
"""
import argparse
import csv
import statistics
import sys

import numpy as np
from ribs.archives import GridArchive
from ribs.emitters import EvolutionStrategyEmitter
from ribs.schedulers import Scheduler

SHIFT = 5.12 * 0.4
FOLD = 5.12


def evaluate(x):
    n = x.shape[1]
    worst = (-FOLD - SHIFT) ** 2 * n
    raw = np.sum(np.square(x - SHIFT), axis=1)
    objective = (raw - worst) / (0.0 - worst) * 100.0
    folded = x.copy()
    out = np.abs(folded) > FOLD
    folded[out] = FOLD / folded[out]
    measures = np.stack(
        [folded[:, : n // 2].sum(axis=1), folded[:, n // 2 :].sum(axis=1)], axis=1
    )
    return objective, measures


def pyribs_run(seed, evaluations, emitters, dim):
    bound = FOLD * dim / 2
    archive = GridArchive(
        solution_dim=dim, dims=[100, 100], ranges=[(-bound, bound)] * 2, seed=seed
    )
    x0 = np.zeros(dim)
    obj, meas = evaluate(x0[None])
    archive.add(x0[None], obj, meas)
    ems = [
        EvolutionStrategyEmitter(
            archive,
            x0=x0,
            sigma0=0.5,
            ranker="2imp",
            selection_rule="filter",
            restart_rule="no_improvement",
            seed=seed * 1000 + i,
        )
        for i in range(emitters)
    ]
    scheduler = Scheduler(archive, ems)
    done = 1
    while done < evaluations:
        x = scheduler.ask()
        obj, meas = evaluate(x)
        scheduler.tell(obj, meas)
        done += len(x)
    objectives = archive.data("objective")
    return float(np.sum(objectives)), len(archive) / archive.cells, done


def main():
    p = argparse.ArgumentParser()
    p.add_argument("gaitmap_csv")
    p.add_argument("--evaluations", type=int, default=50_000)
    p.add_argument("--emitters", type=int, default=5)
    p.add_argument("--dim", type=int, default=20)
    a = p.parse_args()
    with open(a.gaitmap_csv) as f:
        ours = list(csv.DictReader(f))
    print(
        f"linear-projection sphere, {a.dim}-D, 100 × 100 grid, {a.emitters} CMA-ME emitters "
        f"(2imp, filter, no_improvement, default λ, σ0 0.5), {a.evaluations} evaluations"
    )
    print("| seed | gaitmap QD score | pyribs QD score | gaitmap coverage | pyribs coverage |")
    print("|---|---|---|---|---|")
    rows = []
    for r in ours:
        seed = int(r["seed"])
        qd, cov, _ = pyribs_run(seed, a.evaluations, a.emitters, a.dim)
        rows.append((float(r["qd_score"]), qd, float(r["coverage"]), cov))
        print(f"| {seed} | {rows[-1][0]:.0f} | {qd:.0f} | {rows[-1][2]:.4f} | {cov:.4f} |")
    med = [statistics.median(c) for c in zip(*rows)]
    print(f"| median | {med[0]:.0f} | {med[1]:.0f} | {med[2]:.4f} | {med[3]:.4f} |")
    qd_ratio, cov_ratio = med[0] / med[1], med[2] / med[3]
    print(f"ratios gaitmap / pyribs: QD score {qd_ratio:.3f}, coverage {cov_ratio:.3f}")
    if not 0.8 <= qd_ratio <= 1.25:
        print("check-cma-me: FAIL: the median QD score ratio is outside [0.8, 1.25]")
        sys.exit(1)
    print("check-cma-me: OK")


if __name__ == "__main__":
    main()
