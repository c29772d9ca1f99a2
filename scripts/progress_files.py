"""Reading a sweep's per-run progress files, shared by scripts/robot_reach.py and
scripts/calibration_boxes.py: a finished run's progress.csv, or the .progress.csv.partial
a running (or stopped) run is still writing, whose last line may be half written."""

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
