"""gaitmap's CMA-ES against an independent one, CyberAgent's `cmaes` package (`cmaes.CMA`,
Hansen's tutorial with its default active update): evaluations to reach f < target on the
problems that `examples/cma_es_bench.rs` ran, with the same dimension, x0, sigma0, lambda,
budget and seeds (read from its CSV), counted the same way (whole generations up to the
first with a candidate under the target).

cmaes uses the tutorial's negative weights for the worse half (active CMA); gaitmap's uses
positive weights only (w_i = 0 for i > mu, what pyribs' CMA-ME uses too). So it is also
run a second time with its negative weights set to zero, the same algorithm as ours: that
ratio is printed beside the first, for information (it pokes cmaes' private `_weights`).

    python3 scripts/check_cma_es.py OURS.csv [--low 0.67] [--high 1.5] [--out BOTH.csv]

Prints, per problem, the median and quartiles of each and the ratio of the medians
ours/reference; a run that misses the target within the budget counts as infinitely many
evaluations (so it moves the median up, never down). Exits 1 when a ratio of medians is
outside [low, high].
"""

import argparse
import csv
import math
import sys

import numpy as np
from cmaes import CMA


def sphere(x):
    return float(np.dot(x, x))


def rosenbrock(x):
    return float(np.sum(100.0 * (x[1:] - x[:-1] ** 2) ** 2 + (1.0 - x[:-1]) ** 2))


FUNCTIONS = {"sphere": sphere, "rosenbrock": rosenbrock}


def reference_evaluations(f, dimension, x0, sigma0, lam, target, budget, seed, active=True):
    es = CMA(mean=np.full(dimension, x0), sigma=sigma0, population_size=lam, seed=seed)
    if not active:
        es._weights = np.maximum(es._weights, 0.0)
    evaluations = 0
    while evaluations < budget:
        told = []
        for _ in range(es.population_size):
            x = es.ask()
            told.append((x, f(x)))
        evaluations += len(told)
        if min(v for _, v in told) < target:
            return evaluations
        es.tell(told)
    return math.inf


def quantile(values, q):
    """Linear interpolation between order statistics (numpy's default), inf-aware."""
    s = sorted(values)
    pos = q * (len(s) - 1)
    lo, hi = math.floor(pos), math.ceil(pos)
    if math.isinf(s[hi]):
        return math.inf
    return s[lo] + (s[hi] - s[lo]) * (pos - lo)


def spell(x):
    return "inf" if math.isinf(x) else f"{x:.0f}"


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("ours")
    parser.add_argument("--low", type=float, default=0.67)
    parser.add_argument("--high", type=float, default=1.5)
    parser.add_argument("--out")
    args = parser.parse_args()
    with open(args.ours, newline="") as fh:
        rows = list(csv.DictReader(fh))
    both = []
    for row in rows:
        ours = int(row["evaluations"]) if row["evaluations"] else math.inf
        problem = (
            FUNCTIONS[row["function"]], int(row["dimension"]), float(row["x0"]),
            float(row["sigma0"]), int(row["lambda"]), float(row["target"]),
            int(row["budget"]), int(row["seed"]))
        ref = reference_evaluations(*problem)
        positive = reference_evaluations(*problem, active=False)
        both.append({**row, "ours": ours, "reference": ref, "reference_positive": positive})
    if args.out:
        with open(args.out, "w", newline="") as fh:
            w = csv.DictWriter(fh, fieldnames=list(both[0].keys()))
            w.writeheader()
            w.writerows(both)

    failed = False
    print(f"{'function':<11} {'n':>3} {'lambda':>6} {'seeds':>5}  {'ours q1/median/q3':>20}"
          f"  {'cmaes q1/median/q3':>20}  {'ratio':>5}"
          f"  {'cmaes w>=0 q1/med/q3':>20}  {'ratio':>5}  missed (ours/cmaes/w>=0)")
    for name in dict.fromkeys(r["function"] for r in both):
        runs = [r for r in both if r["function"] == name]
        cols = {}
        for who in ("ours", "reference", "reference_positive"):
            v = [r[who] for r in runs]
            cols[who] = [quantile(v, q) for q in (0.25, 0.5, 0.75)]
        ratio = cols["ours"][1] / cols["reference"][1]
        ratio_positive = cols["ours"][1] / cols["reference_positive"][1]
        ok = args.low <= ratio <= args.high
        failed |= not ok
        missed = [sum(math.isinf(r[who]) for r in runs) for who in cols]
        print(f"{name:<11} {runs[0]['dimension']:>3} {runs[0]['lambda']:>6} {len(runs):>5}"
              f"  {'/'.join(map(spell, cols['ours'])):>20}"
              f"  {'/'.join(map(spell, cols['reference'])):>20}"
              f"  {ratio:5.2f}  {'/'.join(map(spell, cols['reference_positive'])):>20}"
              f"  {ratio_positive:5.2f}  {'/'.join(map(str, missed))}{'' if ok else '  OUTSIDE'}")
    print(f"check-cma-es: {'FAIL' if failed else 'ok'}: ratio of medians ours/cmaes (as it is) "
          f"{'outside' if failed else 'within'} [{args.low}, {args.high}]")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
