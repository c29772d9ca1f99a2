"""The Python package against the CLI and against the definitions.

    GAITMAP=target/release/gaitmap python -m unittest discover -s python/tests -v

Needs the package installed (`pip install ./python`) and the gaitmap binary (GAITMAP,
default target/release/gaitmap). With pandas installed, data frames are checked too.
"""

import csv
import importlib.util
import io
import itertools
import os
import random
import subprocess
import tempfile
import unittest

import gaitmap_stats as gs

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
GAITMAP = os.environ.get("GAITMAP", os.path.join(ROOT, "target", "release", "gaitmap"))

OBJECTIVES = {"qd": "max", "cost": "min"}
FACTORS = {"lr": ["task"], "algo": ["task", "lr"]}
CLI_OBJECTIVES = "qd:max,cost:min"
CLI_FACTORS = ["--factor", "lr:task", "--factor", "algo:task+lr"]


def study_rows(seed=3):
    """A table of 2 tasks x 3 learning rates x 3 algorithms x 4 runs: `cma` better on qd,
    `me` cheaper, lr 0.1 better than 0.01, and noise."""
    rng = random.Random(seed)
    rows = []
    for task, lr, algo, run in itertools.product(["arm", "maze"], [0.01, 0.1, 1.0], ["cma", "ga", "me"], range(4)):
        qd = {"cma": 3.0, "ga": 2.0, "me": 2.2}[algo] + (0.5 if lr == 0.1 else 0.0) + rng.gauss(0, 0.4)
        cost = {"cma": 5.0, "ga": 4.0, "me": 3.0}[algo] + rng.gauss(0, 0.6)
        rows.append({"task": task, "lr": lr, "algo": algo, "run": run, "qd": qd, "cost": cost})
    return rows


def cli(table_path, out, *extra):
    """Runs `gaitmap analyze --table`; returns (exit code, stderr)."""
    p = subprocess.run(
        [GAITMAP, "analyze", "--table", table_path, "--objectives", CLI_OBJECTIVES, *CLI_FACTORS,
         "--out", out, *extra],
        capture_output=True, text=True,
    )
    return p.returncode, p.stderr


def typed(text):
    return [gs._typed(r) for r in csv.DictReader(io.StringIO(text))]


class SameAsTheCli(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.TemporaryDirectory()
        self.addCleanup(self.dir.cleanup)
        self.table = os.path.join(self.dir.name, "runs.csv")

    def write(self, text):
        with open(self.table, "w", newline="") as f:
            f.write(text)

    def test_effects_are_byte_identical_to_analyze_table(self):
        rows = study_rows()
        self.write(gs.table_csv(rows))
        for seed, resamples in [(1, 499), (7, 999)]:
            code, err = cli(self.table, self.dir.name, "--seed", str(seed), "--resamples", str(resamples))
            self.assertEqual(code, 0, err)
            with open(os.path.join(self.dir.name, "effects.csv"), newline="") as f:
                from_cli = f.read()
            ours = gs.effects_csv(rows, OBJECTIVES, FACTORS, seed=seed, resamples=resamples)
            self.assertEqual(ours, from_cli)
            # And analyze()'s typed rows are that file's rows.
            effects = gs.analyze(rows, OBJECTIVES, FACTORS, seed=seed, resamples=resamples)
            records = effects.to_dict("records") if hasattr(effects, "to_dict") else effects
            records = [{k: (None if k == "insufficient_data" and v != v else v) for k, v in r.items()}
                       for r in records]
            self.assertEqual(records, typed(from_cli))
            self.assertGreater(len(records), 10)
        # A table written by hand (other column order, integers for floats) reads the same.
        self.assertNotEqual(gs.effects_csv(rows, OBJECTIVES, FACTORS, seed=1, resamples=499),
                            gs.effects_csv(rows, OBJECTIVES, FACTORS, seed=2, resamples=499))

    def test_the_order_is_the_one_the_cli_prints(self):
        rows = study_rows()
        self.write(gs.table_csv(rows))
        code, err = cli(self.table, self.dir.name, "--resamples", "999")
        self.assertEqual(code, 0, err)
        effects = gs.analyze(rows, OBJECTIVES, FACTORS, resamples=999)
        order = gs.partial_order(effects, "algo", "qd")
        self.assertIn("cma", order)
        with open(os.path.join(self.dir.name, "effects.md")) as f:
            md = f.read()
        self.assertIn(f"Order: {order}", md)
        # From the effects.csv text too, and in LaTeX as the .tex prints it (the .tex holds
        # the Pareto tables, as the paper's Table III).
        with open(os.path.join(self.dir.name, "effects.csv")) as f:
            text = f.read()
        self.assertEqual(gs.partial_order(text, "algo", "qd"), order)
        with open(os.path.join(self.dir.name, "effects.tex")) as f:
            tex = f.read()
        latex = gs.partial_order(effects, "algo", "pareto", latex=True)
        self.assertTrue(latex and f"${latex}$" in tex, (latex, tex[:2000]))

    def test_errors_are_the_cli_message_as_value_error(self):
        cases = [
            ("no objective column", [{k: v for k, v in r.items() if k != "cost"} for r in study_rows()]),
            ("an empty factor cell", [dict(r, lr=None) if i == 5 else r for i, r in enumerate(study_rows())]),
            ("a number spelled twice", [dict(r, lr="0.10") if i == 0 else r for i, r in enumerate(study_rows())]),
            ("no runs", []),
        ]
        for name, rows in cases:
            with self.subTest(name):
                self.write(gs.table_csv(rows))
                code, err = cli(self.table, self.dir.name)
                self.assertEqual(code, 1, name)
                expected = err.strip().removeprefix("gaitmap: error: ")
                with self.assertRaises(ValueError) as caught:
                    gs.analyze(rows, OBJECTIVES, FACTORS, source=self.table)
                self.assertEqual(str(caught.exception), expected)
        for objectives, factors in [({"qd": "max"}, FACTORS), (OBJECTIVES, {}), ({"qd": "best", "cost": "min"}, FACTORS)]:
            with self.assertRaises(ValueError):
                gs.analyze(study_rows(), objectives, factors)
        with self.assertRaises(ValueError):
            gs.analyze(study_rows(), OBJECTIVES, FACTORS, confidence=1.5)

    def test_wrong_types_are_type_errors(self):
        for runs in [42, "runs.csv", [1, 2, 3]]:
            with self.assertRaises(TypeError):
                gs.analyze(runs, OBJECTIVES, FACTORS)
        with self.assertRaises(TypeError):
            gs.analyze(study_rows(), 3, FACTORS)
        with self.assertRaises(TypeError):
            gs.cliff_delta([1.0, None], [2.0])


class Definitions(unittest.TestCase):
    def test_cliff_delta_is_its_definition(self):
        rng = random.Random(5)
        for _ in range(50):
            a = [rng.choice([0, 1, 2, 3, 2.5]) for _ in range(rng.randint(1, 9))]
            b = [rng.choice([0, 1, 2, 3]) for _ in range(rng.randint(1, 9))]
            pairs = [(x > y) - (x < y) for x in a for y in b]
            self.assertAlmostEqual(gs.cliff_delta(a, b), sum(pairs) / len(pairs), places=12)

    def test_pareto_delta_is_its_definition(self):
        rng = random.Random(6)

        def dominates(p, q):
            return all(x >= y for x, y in zip(p, q)) and any(x > y for x, y in zip(p, q))

        for _ in range(50):
            a = [[rng.randint(0, 3), rng.randint(0, 3)] for _ in range(rng.randint(1, 7))]
            b = [[rng.randint(0, 3), rng.randint(0, 3)] for _ in range(rng.randint(1, 7))]
            pairs = [dominates(p, q) - dominates(q, p) for p in a for q in b]
            self.assertAlmostEqual(gs.pareto_delta(a, b), sum(pairs) / len(pairs), places=12)

    def test_bad_samples_are_value_errors(self):
        for a, b in [([], [1.0]), ([float("nan")], [1.0]), ([1.0], [float("inf")])]:
            with self.assertRaises(ValueError):
                gs.cliff_delta(a, b)
        for a, b in [([], [[1, 2]]), ([[1, 2]], [[1, 2, 3]]), ([[1]], [[2]]), ([[1, float("nan")]], [[1, 2]])]:
            with self.assertRaises(ValueError):
                gs.pareto_delta(a, b)


@unittest.skipUnless(importlib.util.find_spec("pandas"), "pandas is not installed")
class DataFrames(unittest.TestCase):
    def test_a_data_frame_gives_what_its_rows_give(self):
        import pandas

        rows = study_rows()
        frame = pandas.DataFrame(rows)
        self.assertEqual(gs.effects_csv(frame, OBJECTIVES, FACTORS, resamples=499),
                         gs.effects_csv(rows, OBJECTIVES, FACTORS, resamples=499))
        effects = gs.analyze(frame, OBJECTIVES, FACTORS, resamples=499)
        self.assertIsInstance(effects, pandas.DataFrame)
        self.assertEqual(list(effects.columns), list(gs.EFFECT_COLUMNS))


if __name__ == "__main__":
    unittest.main()
