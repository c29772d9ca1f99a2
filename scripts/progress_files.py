"""Reading a sweep's per-run folders, shared by scripts/robot_reach.py,
scripts/calibration_boxes.py and scripts/precision_parts.py: a run's identity from its
folder name, and its progress file (a finished run's progress.csv, or the
.progress.csv.partial a running (or stopped) run is still writing, whose last line may be
half written)."""

import csv
import os


def progress_file(run):
    """The progress file of run folder `run`, or None."""
    for name in ("progress.csv", ".progress.csv.partial"):
        path = os.path.join(run, name)
        if os.path.exists(path):
            return path
    return None


def whole_rows(path):
    """The rows of a progress file, without a half-written last line."""
    return [r for r in csv.DictReader(open(path)) if None not in r.values() and r.get("unstable")]


def run_identity(run):
    """Robot, resolution, selection (all/some), bounds (hard/soft) and σ of run folder
    `run`, as strings, from its name ROBOT-rRES-SELECTION-BOUNDS-sSIGMA-[FACTORS-]RUN
    (`RunSpec::name` in identity.rs)."""
    parts = os.path.basename(run).split("-")
    return {
        "robot": parts[0],
        "resolution": parts[1][1:],
        "selection": parts[2],
        "bounds": parts[3],
        "sigma": parts[4][1:],
    }
