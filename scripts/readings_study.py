"""The two readings' study (configs/readings-study.toml): the k of `some` and the phase
unit, robot3 at 5 x 5, read off the sweep's summary.csv (while it runs: its finished runs, from
`gaitmap inspect DIR --json`).

    python3 scripts/readings_study.py DIR [--gaitmap BIN] [--resamples B] [--svg FILE]

Prints, per phase unit, k and sigma, the median coverage and precision of the runs (with
their q1-q3), beside the paper's robot3 sigma boxes (reference/paper.toml); then the
Pareto deltas (precision, coverage) that answer the study's two questions, each computed
by `gaitmap analyze --table` on a slice of the same table (99 % bootstrap intervals):

- `some` at k against `all` (k = 1, which mutates every gene with all's draws), inside
  one phase unit and sigma: where does `some` become indistinguishable from `all`?
- sigma 0.2 against 0.05 and 0.8 against 0.2, inside one phase unit and k: which
  reading gives the paper's rise of coverage with sigma (its Table III: 0.2 vs 0.05
  +0.393, 0.8 vs 0.2 about +0.3)?

With --svg, also a figure: every setting's median (coverage, precision), one panel per
phase unit, the paper's sigma boxes drawn as q1-q3 rectangles. Python standard library
only.
"""

import argparse
import csv
import os
import statistics
import subprocess
import sys
import tempfile
import tomllib

from progress_files import gaitmap_binary, runs as sweep_runs

K = "map_elites.some_k"
UNIT = "controller.phase_unit"

parser = argparse.ArgumentParser()
parser.add_argument("out")
parser.add_argument("--gaitmap", default=None, metavar="BIN")
parser.add_argument("--resamples", type=int, default=9999)
parser.add_argument("--svg", metavar="FILE")
args = parser.parse_args()
here = os.path.dirname(os.path.abspath(__file__))
gaitmap = gaitmap_binary(args.gaitmap)
paper = tomllib.load(open(os.path.join(here, "..", "reference", "paper.toml"), "rb"))

def finished_runs(out):
    """The finished runs' rows (`gaitmap inspect`, measures from their done.json), for a
    sweep still running."""
    import json

    rows = []
    for run in sweep_runs(out, gaitmap=gaitmap):
        if run["state"] != "finished":
            continue
        done = json.load(open(os.path.join(run["path"], "done.json")))
        row = {"sigma": str(run["sigma"]), "precision": done["precision"],
               "coverage": done["coverage"]}
        row.update(run["factors"])
        rows.append(row)
    return rows


summary = os.path.join(args.out, "summary.csv")
if os.path.exists(summary):
    with open(summary, newline="") as f:
        rows = list(csv.DictReader(f))
else:
    rows = finished_runs(args.out)
    print(f"(no summary.csv yet: the {len(rows)} finished runs' done.json)")
if not rows or K not in rows[0] or UNIT not in rows[0]:
    sys.exit(f"readings_study: {args.out}/summary.csv has no {K} and {UNIT} columns")
for r in rows:
    r["precision"] = float(r["precision"])
    r["coverage"] = float(r["coverage"])


def k_order(k):
    return (1, 0) if k == "genes" else (0, int(k))


units = sorted({r[UNIT] for r in rows})
ks = sorted({r[K] for r in rows}, key=k_order)
sigmas = sorted({r["sigma"] for r in rows}, key=float)


def quartiles(xs):
    xs = sorted(xs)
    if len(xs) < 2:
        return xs[0], xs[0], xs[0]
    q = statistics.quantiles(xs, n=4, method="inclusive")
    return q[0], statistics.median(xs), q[2]


def box(measure, sigma):
    for b in paper["robot3_boxplot"]:
        if b["measure"] == measure and b["parameter"] == "sigma" and b["value"] == sigma:
            return b
    return None


cells = {}
for r in rows:
    cells.setdefault((r[UNIT], r[K], r["sigma"]), []).append(r)

print("Median coverage / precision [q1-q3] per phase unit, k and sigma")
print(f"({len(rows)} runs; k = 1 is `all`; the paper's robot3 sigma boxes below)\n")
print("| phase unit | k | " + " | ".join(f"σ {s}" for s in sigmas) + " |")
print("|---|---|" + "---|" * len(sigmas))
for unit in units:
    for k in ks:
        line = []
        for s in sigmas:
            rs = cells.get((unit, k, s), [])
            if not rs:
                line.append("–")
                continue
            c = quartiles([r["coverage"] for r in rs])
            p = quartiles([r["precision"] for r in rs])
            line.append(f"{c[1]:.3f} / {p[1]:.2f} (n {len(rs)})")
        print(f"| {unit} | {k if k != '1' else '1 (all)'} | " + " | ".join(line) + " |")
paper_line = []
for s in sigmas:
    c, p = box("coverage", s), box("precision", s)
    paper_line.append(
        f"{c['median']:.3f} [{c['q1']:.3f}–{c['q3']:.3f}] / {p['median']:.2f} [{p['q1']:.2f}–{p['q3']:.2f}]"
        if c and p
        else "–"
    )
print("| paper | all operators | " + " | ".join(paper_line) + " |")


def analyze(subset, factor, label):
    """Pareto deltas of `factor` on the rows `subset` (every other column pooled)."""
    if len({r[factor] for r in subset}) < 2:
        return []
    with tempfile.TemporaryDirectory() as tmp:
        table = os.path.join(tmp, "runs.csv")
        with open(table, "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["run", "factor", "precision", "coverage"])
            for i, r in enumerate(subset):
                w.writerow([i, r[factor], r["precision"], r["coverage"]])
        out = os.path.join(tmp, "effects")
        done = subprocess.run(
            [gaitmap, "analyze", "--table", table, "--objectives",
             "precision:max,coverage:max", "--factor", "factor", "--out", out,
             "--resamples", str(args.resamples)],
            capture_output=True, text=True,
        )
        if done.returncode != 0:
            sys.exit(f"readings_study: analyze failed on {label}: {done.stderr.strip()}")
        with open(os.path.join(out, "effects.csv"), newline="") as f:
            return list(csv.DictReader(f))


def delta_text(effects, a, b, measure="pareto"):
    for e in effects:
        if e["measure"] != measure:
            continue
        sign = 1
        if (e["a"], e["b"]) == (b, a):
            sign = -1
        elif (e["a"], e["b"]) != (a, b):
            continue
        d, lo, hi = (sign * float(e[x]) for x in ("delta", "ci_low", "ci_high"))
        lo, hi = min(lo, hi), max(lo, hi)
        mark = "*" if e["significant"] == "true" else ""
        if e["insufficient_data"]:
            mark = "†"
        return f"{d:+.2f} [{lo:+.2f}, {hi:+.2f}]{mark}"
    return "–"


print("\nPareto delta (precision, coverage) of `some` at k against `all` (k = 1),")
print("inside one phase unit and sigma; 99 % interval, * significant\n")
others = [k for k in ks if k != "1"]
measures = {}
print("| phase unit | σ | " + " | ".join(f"k {k}" for k in others) + " |")
print("|---|---|" + "---|" * len(others))
for unit in units:
    for s in sigmas:
        subset = [r for r in rows if r[UNIT] == unit and r["sigma"] == s]
        effects = analyze(subset, K, f"{unit} σ {s}")
        print(f"| {unit} | {s} | " + " | ".join(delta_text(effects, k, "1") for k in others) + " |")
        for measure in ("coverage", "precision"):
            measures[(unit, s, measure)] = [delta_text(effects, k, "1", measure) for k in others]

print("\nCliff's delta of `some` at k against `all`, per measure (the Pareto delta counts a")
print("trade-off, more coverage for less precision, as no difference)\n")
print("| phase unit | σ | measure | " + " | ".join(f"k {k}" for k in others) + " |")
print("|---|---|---|" + "---|" * len(others))
for (unit, s, measure), texts in measures.items():
    print(f"| {unit} | {s} | {measure} | " + " | ".join(texts) + " |")

pairs = [(b, a) for a, b in zip(sigmas, sigmas[1:])]
if "0.05" in sigmas and "0.8" in sigmas:
    pairs.append(("0.8", "0.05"))
print("\nPareto delta (precision, coverage) between sigmas, inside one phase unit and k")
print("(the paper's Table III, robot3 pooled with the other robots: 0.2 vs 0.05 +0.393)\n")
print("| phase unit | k | " + " | ".join(f"σ {a} vs {b}" for a, b in pairs) + " |")
print("|---|---|" + "---|" * len(pairs))
for unit in units:
    for k in ks:
        subset = [r for r in rows if r[UNIT] == unit and r[K] == k]
        effects = analyze(subset, "sigma", f"{unit} k {k}")
        print(f"| {unit} | {k if k != '1' else '1 (all)'} | "
              + " | ".join(delta_text(effects, a, b) for a, b in pairs) + " |")


def svg_figure(path):
    """Median (coverage, precision) of every setting, a panel per phase unit."""
    w, h, pad = 360, 300, 48
    cmax, pmin, pmax = 0.7, 2.5, 8.0
    colours = ["#1b9e77", "#d95f02", "#7570b3", "#e7298a", "#66a61e", "#e6ab02"]
    shapes = {s: i for i, s in enumerate(sigmas)}

    def x(c, panel):
        return panel * (w + 20) + pad + c / cmax * (w - pad - 10)

    def y(p):
        return h - pad - (p - pmin) / (pmax - pmin) * (h - pad - 20)

    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{2 * (w + 20)}" height="{h + 40}" '
           'font-family="sans-serif" font-size="11">', '<rect width="100%" height="100%" fill="white"/>']
    for panel, unit in enumerate(units):
        x0 = panel * (w + 20)
        out.append(f'<text x="{x0 + w / 2}" y="14" text-anchor="middle" font-size="13">phase unit: {unit}</text>')
        out.append(f'<line x1="{x(0, panel)}" y1="{y(pmin)}" x2="{x(cmax, panel)}" y2="{y(pmin)}" stroke="black"/>')
        out.append(f'<line x1="{x(0, panel)}" y1="{y(pmin)}" x2="{x(0, panel)}" y2="{y(pmax)}" stroke="black"/>')
        for c in (0.1, 0.2, 0.3, 0.4, 0.5, 0.6):
            out.append(f'<text x="{x(c, panel)}" y="{y(pmin) + 14}" text-anchor="middle">{c:.1f}</text>')
        for p in (3, 4, 5, 6, 7, 8):
            out.append(f'<text x="{x(0, panel) - 6}" y="{y(p) + 4}" text-anchor="end">{p}</text>')
        out.append(f'<text x="{x(cmax / 2, panel)}" y="{h - 12}" text-anchor="middle">median coverage</text>')
        out.append(f'<text x="{x0 + 12}" y="{y((pmin + pmax) / 2)}" transform="rotate(-90 {x0 + 12} '
                   f'{y((pmin + pmax) / 2)})" text-anchor="middle">median precision</text>')
        for s in sigmas:
            c, p = box("coverage", s), box("precision", s)
            if c and p:
                out.append(f'<rect x="{x(c["q1"], panel)}" y="{y(p["q3"])}" width="{x(c["q3"], panel) - x(c["q1"], panel)}" '
                           f'height="{y(p["q1"]) - y(p["q3"])}" fill="none" stroke="#999" stroke-dasharray="3,2"/>')
                out.append(f'<text x="{x(c["q3"], panel) + 2}" y="{y(p["q3"]) + 9}" fill="#777">paper σ {s}</text>')
        for ki, k in enumerate(ks):
            pts = []
            for s in sigmas:
                rs = cells.get((unit, k, s), [])
                if rs:
                    pts.append((s, statistics.median(r["coverage"] for r in rs),
                                statistics.median(r["precision"] for r in rs)))
            colour = colours[ki % len(colours)]
            out.append('<polyline fill="none" stroke="{}" points="{}"/>'.format(
                colour, " ".join(f"{x(c, panel):.1f},{y(p):.1f}" for _, c, p in pts)))
            for s, c, p in pts:
                r = 2.5 + 1.5 * shapes[s]
                out.append(f'<circle cx="{x(c, panel):.1f}" cy="{y(p):.1f}" r="{r}" fill="{colour}"/>')
        if panel == 0:
            for ki, k in enumerate(ks):
                yy = 30 + 14 * ki
                label = "k 1 (all)" if k == "1" else f"k {k}"
                out.append(f'<rect x="{x(0.5, 0)}" y="{yy - 8}" width="10" height="8" fill="{colours[ki % len(colours)]}"/>')
                out.append(f'<text x="{x(0.5, 0) + 14}" y="{yy}">{label}</text>')
            out.append(f'<text x="{x(0.5, 0)}" y="{30 + 14 * len(ks)}">dot size: σ {", ".join(sigmas)}</text>')
    out.append("</svg>")
    with open(path, "w") as f:
        f.write("\n".join(out) + "\n")


if args.svg:
    svg_figure(args.svg)
    print(f"\nwrote {args.svg}")
