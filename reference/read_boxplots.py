"""Reads the paper's robot3 box plots (Fig. "Box plots of the three objectives for robot3
grouped by parameter", \\label{fig:boxes}) off the TikZ in its LaTeX source and prints
them as the [[robot3_axis]] and [[robot3_boxplot]] entries of reference/paper.toml.

    python3 reference/read_boxplots.py [PAPER]            # print the TOML entries
    python3 reference/read_boxplots.py --check [PAPER]    # compare with reference/paper.toml

`--check` also reads Table III's cells from the LaTeX and compares them with the
hand-written [[table3]] entries, so a transcription slip cannot go unnoticed.

PAPER defaults to ../shared/paper/000_a8e70e9250d14d70.txt next to the repository. The
figure is tikzDevice output of R/ggplot2, so every element has a recognisable shape:

- a box is a filled closed path (x0,q3) -- (x0,q1) -- (x1,q1) -- (x1,q3) -- cycle;
- its median is the 1.1pt segment across the box;
- its whiskers are the two 0.6pt vertical segments at the box centre, one from q3 up and
  one from q1 down;
- the y axis ticks are 2.25pt horizontal segments ending at the panel's left edge, labelled
  by the `anchor=base east` nodes; the x ticks hang below the panel at the box centres,
  labelled by the rotated nodes; the parameter groups are separated by the 50 % opaque
  vertical lines and named by the "Magnitude", "Resolution", "Type" nodes.

Values come from the linear map value = a + b·y fitted by least squares to the y ticks.
Coordinates are printed to 0.01pt, so each is within ±0.005pt of what was drawn; the
reading precision propagates that rounding through the datum and through the fit (see
`bound`), plus half a unit of the last decimal written.

Standard library only, so anyone can re-derive the numbers.
"""

import math
import os
import re
import sys

PAPER_NAME = "000_a8e70e9250d14d70.txt"
COORD_ROUNDING_PT = 0.005
HEADERS = {"Magnitude": "sigma", "Resolution": "resolution", "Type": "selection"}
POINT = re.compile(r"\(\s*(-?[\d.]+)\s*,\s*(-?[\d.]+)\s*\)")
NODE = re.compile(r"\\node\[(?P<opts>[^\]]*)\] at \((?P<x>[^,]+),(?P<y>[^)]+)\) \{(?P<text>[^}]*)\}")


def statements(lines, first, last):
    """TikZ statements of lines[first..=last] (0-based) as (first line, last line, text),
    line numbers 1-based as an editor shows them; a statement ends with ';'."""
    out, start, buf = [], None, []
    for i in range(first, last + 1):
        s = lines[i].strip()
        if not s:
            continue
        if start is None:
            start = i + 1
        buf.append(s)
        if s.endswith(";") or s.startswith("\\begin") or s.startswith("\\end") or s.startswith("\\definecolor"):
            out.append((start, i + 1, " ".join(buf)))
            start, buf = None, []
    return out


def points(text):
    return [(float(x), float(y)) for x, y in POINT.findall(text)]


def lines_label(a, b):
    return f"l. {a}" if a == b else f"ll. {a}–{b}"


def fit(ticks):
    """Least-squares value = a + b·y over (y_pt, value) ticks, with the largest residual in pt."""
    n = len(ticks)
    ym = sum(y for y, _ in ticks) / n
    vm = sum(v for _, v in ticks) / n
    syy = sum((y - ym) ** 2 for y, _ in ticks)
    b = sum((y - ym) * (v - vm) for y, v in ticks) / syy
    a = vm - b * ym
    residual_pt = max(abs((a + b * y - v) / b) for y, v in ticks)
    return a, b, residual_pt


def bound(ticks, b, y):
    """Worst-case error of the value read at y, from ±COORD_ROUNDING_PT on y and on every
    tick. Seen from the ticks' side, the fit is y = α + β·value with the tick values exact;
    the fitted y at value v moves by Σ w_i(v)·e_i with w_i(v) = 1/n + (v − v̄)(v_i − v̄)/S_vv,
    so the total error in pt is at most ε(1 + Σ|w_i|), and in value units that over |β|."""
    n = len(ticks)
    vs = [v for _, v in ticks]
    vm = sum(vs) / n
    svv = sum((v - vm) ** 2 for v in vs)
    ym = sum(y for y, _ in ticks) / n
    v = vm + (y - ym) * b  # the value at y, near enough for the weights
    weights = sum(abs(1 / n + (v - vm) * (vi - vm) / svv) for vi in vs)
    return COORD_ROUNDING_PT * (1 + weights) * abs(b)


def round_up_1sig(x):
    e = math.floor(math.log10(x))
    m = math.ceil(x / 10**e - 1e-9)
    if m == 10:
        m, e = 1, e + 1
    return m * 10**e, max(0, -e)


def figure_range(lines):
    label = next(i for i, s in enumerate(lines) if "\\label{fig:boxes}" in s)
    begin = max(i for i in range(label) if "\\begin{figure*}" in lines[i])
    return begin, label


def measure_names(lines, begin, end):
    """The panels' subtitles, the row after the last picture: `Coverage & Reliability & Precision`."""
    last_pic = max(i for i in range(begin, end) if "\\end{tikzpicture}" in lines[i])
    row = []
    for i in range(last_pic + 1, end):
        s = lines[i].strip()
        if s.startswith("\\end{tabular}"):
            break
        if s and s not in ("\\\\", "&"):
            row.append((i + 1, s))
    return row


def read_panel(lines, first, last, measure, measure_line):
    st = statements(lines, first, last)
    clip = next(points(t) for _, _, t in st if t.startswith("\\path[clip]"))
    (px0, py0), (px1, py1) = clip
    segs, boxes, medians, seps, nodes = [], [], [], [], []
    for a, b, t in st:
        if t.startswith("\\node"):
            m = NODE.search(t)
            nodes.append((a, m["opts"], float(m["x"]), float(m["y"]), m["text"].strip()))
            continue
        if not t.startswith("\\path[draw"):
            continue
        p = points(t)
        if "cycle" in t and "fill=fillColor" in t:
            xs, ys = [x for x, _ in p], [y for _, y in p]
            boxes.append(dict(lines=(a, b), x0=min(xs), x1=max(xs), q1=min(ys), q3=max(ys)))
        elif "line width= 1.1pt" in t:
            medians.append((a, p))
        elif "draw opacity=0.50" in t:
            seps.append(p[0][0])
        elif len(p) == 2:
            segs.append((a, b, p))

    yticks = sorted(p[0][1] for _, _, p in segs if p[0][1] == p[1][1] and p[1][0] == px0)
    ytick_line = {p[0][1]: a for a, _, p in segs if p[0][1] == p[1][1] and p[1][0] == px0}
    ylabels = sorted((y, float(text), a) for a, o, _, y, text in nodes if "anchor=base east" in o)
    assert len(yticks) == len(ylabels) >= 2, (measure, yticks, ylabels)
    ticks = [(y, v) for y, (_, v, _) in zip(yticks, ylabels)]
    a, b, residual_pt = fit(ticks)
    tick_text = ", ".join(f"y={y:.2f} pt ↔ {v:g}" for y, v in ticks)
    tick_lines = sorted([ytick_line[y] for y in yticks] + [l for _, _, l in ylabels])
    axis = dict(
        measure=measure,
        ticks=ticks,
        intercept=a,
        slope=b,
        residual_pt=residual_pt,
        source=f"Fig. fig:boxes, {measure.capitalize()} panel (subtitle l. {measure_line}): y-axis tick marks "
        f"and labels {lines_label(tick_lines[0], tick_lines[-1])}: {tick_text}",
    )

    xticks = sorted(p[0][0] for _, _, p in segs if p[0][0] == p[1][0] and max(p[0][1], p[1][1]) <= py0)
    xlabels = sorted((x, text) for _, o, x, _, text in nodes if "rotate= 90.00" in o)
    assert len(xticks) == len(xlabels) == len(boxes), (measure, xticks, xlabels, len(boxes))
    headers = [(x, HEADERS[text]) for _, _, x, _, text in nodes if text in HEADERS]
    edges = [px0] + sorted(seps) + [px1]
    group_of = {}
    for lo, hi in zip(edges, edges[1:]):
        names = [p for x, p in headers if lo < x < hi]
        assert len(names) == 1, (measure, lo, hi, names)
        group_of[(lo, hi)] = names[0]

    entries = []
    for box, tick, (_, label) in zip(sorted(boxes, key=lambda b: b["x0"]), xticks, xlabels):
        centre = (box["x0"] + box["x1"]) / 2
        assert abs(centre - tick) <= 2 * COORD_ROUNDING_PT, (measure, centre, tick)
        (mline, mp), = [(l, p) for l, p in medians if p[0][0] == box["x0"] and p[1][0] == box["x1"]]
        assert mp[0][1] == mp[1][1]
        median_y = mp[0][1]
        up = [(l, p[1][1]) for l, _, p in segs if p[0][0] == p[1][0] == tick and p[0][1] == box["q3"] and p[1][1] >= box["q3"]]
        down = [(l, p[1][1]) for l, _, p in segs if p[0][0] == p[1][0] == tick and p[0][1] == box["q1"] and p[1][1] <= box["q1"]]
        assert len(up) == len(down) == 1, (measure, label, up, down)
        (uline, high_y), (dline, low_y) = up[0], down[0]
        assert low_y <= box["q1"] <= median_y <= box["q3"] <= high_y
        parameter = next(p for (lo, hi), p in group_of.items() if lo < tick < hi)
        value = label.replace("$\\times$", "x").split("x")[0]
        ys = dict(median=median_y, q1=box["q1"], q3=box["q3"], whisker_low=low_y, whisker_high=high_y)
        entries.append(
            dict(
                measure=measure,
                parameter=parameter,
                value=value,
                ys=ys,
                source=f"Fig. fig:boxes, {measure.capitalize()} panel, box over x tick {tick:.2f} pt labelled "
                f"`{label}`: median segment y = {median_y:.2f} pt (l. {mline}); box q1–q3 y = "
                f"{box['q1']:.2f}–{box['q3']:.2f} pt ({lines_label(*box['lines'])}); whiskers to "
                f"y = {low_y:.2f} pt (l. {dline}) and {high_y:.2f} pt (l. {uline}); "
                f"value = {a:.6f} + {b:.7f}·y from the axis ticks "
                f"({tick_text})",
            )
        )

    # ggplot pads the data range by 5 % on each side: the lowest and highest whisker must
    # sit 1/22 of the panel height inside it, or the whiskers are not the data's extremes.
    pad = (py1 - py0) / 22
    lowest = min(e["ys"]["whisker_low"] for e in entries)
    highest = max(e["ys"]["whisker_high"] for e in entries)
    assert abs(lowest - (py0 + pad)) <= 0.01 and abs(highest - (py1 - pad)) <= 0.01, (measure, lowest, highest)

    # One precision per panel, the worst over its readings, so a panel's numbers are
    # written alike.
    raw = max(bound(ticks, b, y) for e in entries for y in e["ys"].values())
    _, decimals = round_up_1sig(raw)
    decimals += 1  # one digit more than the precision, so writing it down costs little
    precision, digits = round_up_1sig(raw + 0.5 * 10**-decimals)
    for e in entries:
        ys = e.pop("ys")
        source = e.pop("source")
        e.update({k: round(a + b * y, decimals) for k, y in ys.items()})
        e["reading_precision"] = round(precision, digits)
        e["source"] = source
    axis["reading_precision"] = round(precision, digits)
    axis["decimals"] = decimals
    return axis, entries


def read(lines):
    begin, end = figure_range(lines)
    names = measure_names(lines, begin, end)
    pics = []
    for i in range(begin, end):
        if "\\begin{tikzpicture}" in lines[i]:
            j = next(k for k in range(i, end) if "\\end{tikzpicture}" in lines[k])
            pics.append((i, j))
    assert len(pics) == len(names) == 3, (pics, names)
    axes, entries = [], []
    for (first, last), (line, name) in zip(pics, names):
        axis, es = read_panel(lines, first, last, name.lower(), line)
        axes.append(axis)
        entries += es
    return (begin + 1, end + 1), axes, entries


TABLE_TITLES = {"Map resolutions": "resolution", "Mutation types": "selection", "Mutation magnitudes": "sigma"}
FOOTNOTE = {"m": "sigma", "r": "resolution"}
CELL = re.compile(r"\\begin\{array\}\{c\}(?P<delta>[^\\]*?|\\mathbf\{[^}]*\}) \\\\ \\pm(?P<hw>[\d.]+)\\end\{array\}")


def table3(lines):
    """Table III's cells straight from the LaTeX, to check the hand transcription in
    paper.toml: (parameter, a, b, delta, half_width, bold, grouping, line)."""
    label = next(i for i, s in enumerate(lines) if "\\label{tbl:effectsizes}" in s)
    begin = max(i for i in range(label) if "\\begin{table}" in lines[i])
    cells, parameter, grouping, columns = [], None, None, None
    for i in range(begin, label):
        s = lines[i].strip()
        title = re.match(r"(?P<title>[A-Za-z ]+)\$\^\{?(?P<marks>[mr]+)\}?\$", s)
        if title and title["title"] in TABLE_TITLES:
            parameter = TABLE_TITLES[title["title"]]
            # The marks name σ and resolution; the robot is a group throughout (text, l. 656).
            grouping = ["robot"] + [FOOTNOTE[m] for m in title["marks"]]
        elif s.startswith("\\diagbox"):
            columns = [c.strip() for c in s.rstrip("\\ ").split("&")[1:]]
        elif "\\begin{array}" in s:
            row, *rest = [c.strip() for c in s.rstrip("\\ ").split("&")]
            for b, text in zip(columns, rest):
                m = CELL.search(text)
                if not m:
                    continue
                printed = m["delta"]
                bold = printed.startswith("\\mathbf")
                delta = float(printed.removeprefix("\\mathbf{").removesuffix("}"))
                cells.append((parameter, row, b, delta, float(m["hw"]), bold, grouping, i + 1))
    return cells


def toml_string(s):
    return '"' + s.replace("\\", "\\\\").replace('"', '\\"') + '"'


def toml_number(x):
    return repr(float(x)) if not float(x).is_integer() else f"{x:.1f}"


def emit(figure_lines, axes, entries):
    out = [
        f"# Generated by reference/read_boxplots.py from the paper, lines {figure_lines[0]}–{figure_lines[1]};",
        "# do not edit by hand: rerun the script and paste its output here.",
    ]
    for axis in axes:
        ticks = ", ".join(f"[{toml_number(y)}, {toml_number(v)}]" for y, v in axis["ticks"])
        out += [
            "",
            "[[robot3_axis]]",
            f"measure = {toml_string(axis['measure'])}",
            f"ticks = [{ticks}]  # [y_pt, value]",
            f"intercept = {axis['intercept']:.6f}",
            f"slope_per_pt = {axis['slope']:.7f}",
            f"residual_pt = {axis['residual_pt']:.4f}",
            f"reading_precision = {toml_number(axis['reading_precision'])}",
            f"source = {toml_string(axis['source'])}",
        ]
    for e in entries:
        out += ["", "[[robot3_boxplot]]"]
        for k, v in e.items():
            out.append(f"{k} = {toml_string(v) if isinstance(v, str) else toml_number(v)}")
    return "\n".join(out) + "\n"


def check(lines, axes, entries, toml_path):
    import tomllib

    with open(toml_path, "rb") as f:
        ref = tomllib.load(f)
    problems = []
    got = ref.get("robot3_boxplot", [])
    if len(got) != len(entries):
        problems.append(f"{len(got)} [[robot3_boxplot]] entries, the figure has {len(entries)}")
    for want, have in zip(entries, got):
        for k, v in want.items():
            if have.get(k) != v:
                problems.append(f"{want['measure']} {want['parameter']}={want['value']} {k}: file {have.get(k)!r}, figure {v!r}")
    cells = table3(lines)
    have_cells = ref.get("table3", [])
    if len(have_cells) != len(cells):
        problems.append(f"{len(have_cells)} [[table3]] cells, the LaTeX has {len(cells)}")
    for (parameter, a, b, delta, hw, bold, grouping, line), have in zip(cells, have_cells):
        want = dict(parameter=parameter, a=a, b=b, delta=delta, half_width=hw, bold=bold, grouping=grouping)
        for k, v in want.items():
            if have.get(k) != v:
                problems.append(f"table3 l. {line} {a} vs {b} {k}: file {have.get(k)!r}, LaTeX {v!r}")
        if f"l. {line}" not in have.get("source", ""):
            problems.append(f"table3 {a} vs {b}: source does not cite l. {line}")
    for want, have in zip(axes, ref.get("robot3_axis", [])):
        if have.get("ticks") != [list(t) for t in want["ticks"]]:
            problems.append(f"{want['measure']} axis ticks differ")
    return problems


def main(argv):
    do_check = "--check" in argv
    args = [a for a in argv if a != "--check"]
    repo = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    paper = args[0] if args else os.path.join(repo, "..", "shared", "paper", PAPER_NAME)
    with open(paper, encoding="utf-8") as f:
        lines = f.read().split("\n")
    figure_lines, axes, entries = read(lines)
    if not do_check:
        sys.stdout.write(emit(figure_lines, axes, entries))
        for axis in axes:
            print(f"# {axis['measure']}: slope {axis['slope']:.7f}/pt, largest tick residual {axis['residual_pt']:.4f} pt", file=sys.stderr)
        return 0
    problems = check(lines, axes, entries, os.path.join(repo, "reference", "paper.toml"))
    for p in problems:
        print(p, file=sys.stderr)
    print(f"{len(entries)} box-plot entries and {len(table3(lines))} Table III cells: "
          f"{'differ' if problems else 'match reference/paper.toml'}")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
