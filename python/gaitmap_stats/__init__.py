"""The statistics of "Multi-objective Analysis of MAP-Elites Performance" for any table of
quality-diversity runs, from gaitmap's Rust crate `gaitmap-stats`, in-process.

    import gaitmap_stats as gs
    effects = gs.analyze(runs, objectives={"qd": "max", "cost": "min"},
                         factors={"lr": ["task"], "algo": ["task", "lr"]}, seed=1)
    gs.partial_order(effects, "algo")          # e.g. 'cma ≻ {ga, me}'

`runs` is a pandas DataFrame or an iterable of dicts (one per run). The result has the
rows and columns of gaitmap's `effects.csv`: a pandas DataFrame when pandas is installed,
else a list of dicts. The numbers are those `gaitmap analyze --table` gives on the same
table and seed, and a bad table raises ValueError with the CLI's one-line message.
"""

import csv
import io
import math

from . import _native

__all__ = [
    "analyze",
    "effects_csv",
    "cliff_delta",
    "pareto_delta",
    "partial_order",
    "EFFECT_COLUMNS",
]

#: The columns of `effects.csv`, in order, with the Python type of their values.
EFFECT_COLUMNS = {
    "parameter": str,
    "a": str,
    "b": str,
    "measure": str,
    "delta": float,
    "ci_low": float,
    "ci_high": float,
    "q25": float,
    "q75": float,
    "significant": bool,
    "groups": int,
    "n_a": int,
    "n_b": int,
    "grouped_by": str,
    "confidence": float,
    "resamples": int,
    "fewest_runs_per_arm": int,
    "min_runs_per_arm": int,
    "insufficient_data": str,
}


def _objectives(objectives):
    """`{"qd": "max"}`, `["qd:max"]` or `"qd:max,cost:min"` as the CLI's `name:dir` list."""
    if isinstance(objectives, str):
        return [objectives]
    if isinstance(objectives, dict):
        return [f"{name}:{direction}" for name, direction in objectives.items()]
    if isinstance(objectives, (list, tuple)):
        return [str(o) for o in objectives]
    raise TypeError(f"objectives must be a dict, a list or a string, not {type(objectives).__name__}")


def _factors(factors):
    """`{"lr": ["task"]}`, `["lr:task"]` or `"lr"` as the CLI's `name[:g1+g2]` list."""
    if isinstance(factors, str):
        return [factors]
    if isinstance(factors, dict):
        out = []
        for name, groups in factors.items():
            if isinstance(groups, str):
                groups = [groups]
            groups = list(groups or [])
            out.append(name + (":" + "+".join(groups) if groups else ""))
        return out
    if isinstance(factors, (list, tuple)):
        return [str(f) for f in factors]
    raise TypeError(f"factors must be a dict, a list or a string, not {type(factors).__name__}")


def _cell(value):
    """A value as the CSV cell a table written by Python's csv module would hold."""
    if value is None:
        return ""
    if isinstance(value, bool):
        return str(value)
    if isinstance(value, float):
        # A DataFrame's missing value is NaN; pandas writes it as an empty cell.
        if math.isnan(value):
            return ""
        return repr(value)
    # numpy scalars and other numbers: their Python value
    item = getattr(value, "item", None)
    if callable(item) and not isinstance(value, (str, bytes)):
        try:
            return _cell(item())
        except (TypeError, ValueError):
            pass
    return str(value)


def _rows(runs):
    """(header, rows of cells) of a DataFrame or an iterable of dicts."""
    to_dict = getattr(runs, "to_dict", None)
    if callable(to_dict) and hasattr(runs, "columns"):
        header = [str(c) for c in runs.columns]
        records = to_dict("records")
    else:
        if isinstance(runs, (str, bytes)) or not hasattr(runs, "__iter__"):
            raise TypeError(f"runs must be a DataFrame or an iterable of dicts, not {type(runs).__name__}")
        records = list(runs)
        header = []
        for i, r in enumerate(records):
            if not isinstance(r, dict):
                raise TypeError(f"runs[{i}] is a {type(r).__name__}, not a dict (one per run)")
            for k in r:
                if str(k) not in header:
                    header.append(str(k))
    rows = []
    for record in records:
        record = {str(k): v for k, v in record.items()}
        rows.append([_cell(record[c]) if c in record else "" for c in header])
    return header, rows


def _csv_text(header, rows):
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(header)
    writer.writerows(rows)
    return buffer.getvalue()


def table_csv(runs):
    """The CSV text of `runs` (a DataFrame or dicts), as `gaitmap analyze --table` reads it."""
    return _csv_text(*_rows(runs))


def effects_csv(runs, objectives, factors, *, resamples=_native.DEFAULT_RESAMPLES,
                confidence=_native.DEFAULT_CONFIDENCE, seed=_native.DEFAULT_SEED,
                min_runs=_native.DEFAULT_MIN_RUNS, source="table"):
    """The text of `effects.csv` for these runs: byte for byte what
    `gaitmap analyze --table` writes for the same table, objectives, factors and options.
    `source` names the table in error messages."""
    return _native.effects_csv(
        table_csv(runs), _objectives(objectives), _factors(factors),
        int(resamples), float(confidence), int(seed), int(min_runs), str(source),
    )


def _typed(row):
    out = {}
    for column, value in row.items():
        kind = EFFECT_COLUMNS.get(column, str)
        if value == "" and column == "insufficient_data":
            out[column] = None
        elif kind is bool:
            out[column] = value == "true"
        else:
            out[column] = kind(value)
    return out


def analyze(runs, objectives, factors, *, resamples=_native.DEFAULT_RESAMPLES,
            confidence=_native.DEFAULT_CONFIDENCE, seed=_native.DEFAULT_SEED,
            min_runs=_native.DEFAULT_MIN_RUNS, source="table"):
    """Every comparison of every factor's values: the Pareto delta over the objectives,
    then Cliff's delta on each, stratified by the factor's grouping columns, with
    percentile bootstrap intervals (`resamples`, `confidence`, `seed`); a comparison with
    fewer than `min_runs` runs of a value in a group is insufficient data.

    objectives: {"qd": "max", "cost": "min"} (or ["qd:max", "cost:min"]), at least two.
    factors: {"lr": ["task"], "algo": ["task", "lr"]}: each factor's values are compared
    inside groups of runs with equal grouping columns ([] pools every run).

    Returns the rows of `effects.csv` with typed values: a pandas DataFrame when pandas is
    installed, else a list of dicts."""
    text = effects_csv(runs, objectives, factors, resamples=resamples, confidence=confidence,
                       seed=seed, min_runs=min_runs, source=source)
    rows = [_typed(r) for r in csv.DictReader(io.StringIO(text))]
    try:
        import pandas
    except ImportError:
        return rows
    return pandas.DataFrame(rows, columns=list(EFFECT_COLUMNS))


def cliff_delta(a, b):
    """Cliff's delta of two samples: P(a > b) - P(a < b) over all pairs."""
    return _native.cliff_delta([float(x) for x in a], [float(x) for x in b])


def pareto_delta(a_points, b_points):
    """The Pareto delta of two samples of points (every objective maximised; negate one
    to minimise it): P(a dominates b) - P(b dominates a) over all pairs."""
    return _native.pareto_delta(
        [[float(x) for x in p] for p in a_points], [[float(x) for x in p] for p in b_points]
    )


def _effects_text(effects):
    if isinstance(effects, str):
        return effects
    if hasattr(effects, "to_dict") and hasattr(effects, "columns"):
        records = effects.to_dict("records")
    else:
        records = list(effects)
    rows = []
    for r in records:
        cells = []
        for column in EFFECT_COLUMNS:
            v = r.get(column)
            if isinstance(v, bool):
                cells.append("true" if v else "false")
            elif v is None:
                cells.append("")
            else:
                cells.append(_cell(v))
        rows.append(cells)
    return _csv_text(list(EFFECT_COLUMNS), rows)


def partial_order(effects, factor, measure="pareto", latex=False):
    """The partial order of `factor`'s values on `measure` ("pareto" or an objective) that
    the significant comparisons of `effects` (what `analyze` returned, or effects.csv
    text) imply, as gaitmap's tables print it beneath a table: e.g. '5 ≻ 7 ≻ 9', or a note
    such as 'none (no significant difference)'. With `latex`, the order alone in LaTeX."""
    text = _effects_text(effects)
    if latex:
        return _native.partial_order_latex(text, str(factor), str(measure))
    return _native.partial_order(text, str(factor), str(measure))
