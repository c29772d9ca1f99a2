"""Reading a sweep's per-run folders, shared by scripts/robot_reach.py,
scripts/calibration_boxes.py, scripts/precision_parts.py and scripts/readings_study.py:
every run of the sweep with its identity, folder and state, from `gaitmap inspect DIR
--json` (docs/file-formats.md; a run folder's name is never split: a robot's name may
contain `-`), and a run's progress file (a finished run's progress.csv, or the
.progress.csv.partial a running (or stopped) run is still writing, whose last line may be
half written).

The binary is the GAITMAP environment variable's, else target/release/gaitmap of this
checkout (a script's --gaitmap flag, where it has one, comes first)."""

import csv
import json
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))


def gaitmap_binary(given=None):
    """The gaitmap binary: `given`, else $GAITMAP, else target/release/gaitmap."""
    return given or os.environ.get("GAITMAP") or os.path.join(HERE, "..", "target", "release", "gaitmap")


def inspect(out, gaitmap=None):
    """`gaitmap inspect OUT --json`, parsed; exits with its one-line error when it fails."""
    binary = gaitmap_binary(gaitmap)
    try:
        result = subprocess.run([binary, "inspect", out, "--json"], capture_output=True, text=True)
    except FileNotFoundError:
        sys.exit(f"{binary}: no such binary (cargo build --release, or set GAITMAP)")
    if result.returncode != 0:
        sys.exit(result.stderr.strip() or f"{binary} inspect {out} failed")
    return json.loads(result.stdout)


def runs(out, robot=None, gaitmap=None):
    """The runs of sweep folder `out` (of `robot` only, when given), in plan order: each
    `inspect --json` run with `path` (its folder), `selection` and `bounds` (the halves of
    its operator, `all`/`some` and `hard`/`soft`) added."""
    found = []
    for run in inspect(out, gaitmap)["runs"]:
        if robot is not None and run["robot"] != robot:
            continue
        run["path"] = os.path.join(out, run["folder"])
        run["selection"], run["bounds"] = run["mutation"].split("-")
        found.append(run)
    return found


def progress_file(run):
    """The progress file of run folder `run`, or None."""
    for name in ("progress.csv", ".progress.csv.partial"):
        path = os.path.join(run, name)
        if os.path.exists(path):
            return path
    return None


def whole_rows(path):
    """The rows of a progress file, by its header, without a half-written last line."""
    return [r for r in csv.DictReader(open(path)) if None not in r.values() and r.get("unstable")]
