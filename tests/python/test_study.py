"""Study files from Python: validate, run, typed results, the same numbers as the C++ program,
and bad input as design.InputError with file:line:column."""
import os
import re
import signal
import threading
import time
import unittest

import numpy as np

import design
from support import run_cli, study, temp_dir

# What differs between two runs of one study: when and how long, and nothing else.
RUN_DEPENDENT = ("run",)


class StudyTest(unittest.TestCase):
    def test_validate_names_kind(self):
        v = design.validate_study(study("laminate", "fmc_table_5_1.toml"))
        self.assertEqual(v["kind"], "laminate")
        self.assertEqual(len(v["hash"]), 16)
        self.assertIn("laminate", design.study_kinds())

    def assert_same_as_cli(self, path):
        tmp = temp_dir(self)
        cli = run_cli(path, os.path.join(tmp, "cli"))
        py = design.run_study(path, os.path.join(tmp, "py"))
        self.assertTrue(py.complete, py.message)
        # The build's git revision may differ between the two binaries (a tree modified
        # between builds); the instruction set, which changes the last bits, must not.
        for d in (cli, py.results):
            d["program"].pop("git_revision")
        for key in cli:
            if key not in RUN_DEPENDENT:
                # Exact: every number of results.json, bit for bit (JSON round-trips doubles).
                self.assertEqual(py.results[key], cli[key], key)
        self.assertEqual(sorted(py.results), sorted(cli))
        for name, table in py.tables.items():
            other = design.Table(os.path.join(tmp, "cli", name + ".csv"))
            self.assertEqual(table.columns, other.columns)
            np.testing.assert_array_equal(table.data, other.data)
        return py

    def test_laminate_study_same_numbers_as_cli(self):
        py = self.assert_same_as_cli(study("laminate", "fmc_table_5_1.toml"))
        self.assertGreater(len(py.tables), 0)

    def test_floquet_study_same_numbers_as_cli(self):
        self.assert_same_as_cli(study("floquet", "damped_mathieu.toml"))

    def test_robust_smoke_study_same_numbers_as_cli(self):
        py = self.assert_same_as_cli(study("robust", "smoke.toml"))
        t = py.tables["design_point"]
        self.assertEqual(t.data.shape[0], 24)
        # A column is a view into the table's array, not a copy.
        self.assertTrue(np.shares_memory(t["max_real_exponent_per_s"], t.data))

    def test_bad_value_raises_input_error_with_location(self):
        tmp = temp_dir(self)
        path = os.path.join(tmp, "bad.toml")
        with open(os.path.join(study("floquet", "damped_mathieu.toml")), encoding="utf-8") as f:
            text = f.read()
        with open(path, "w", encoding="utf-8") as f:
            f.write(text.replace("period_s = 3.141592653589793", "period_s = -1"))
        line = 1 + text[:text.index("period_s =")].count("\n")
        with self.assertRaises(design.InputError) as ctx:
            design.validate_study(path)
        self.assertRegex(str(ctx.exception), re.escape(path) + f":{line}:\\d+: error: system.period_s")
        self.assertIsInstance(ctx.exception, ValueError)
        with self.assertRaises(design.InputError):
            design.run_study(path, os.path.join(tmp, "out"))

    def test_unknown_key_suggests(self):
        tmp = temp_dir(self)
        path = os.path.join(tmp, "typo.toml")
        with open(path, "w", encoding="utf-8") as f:
            f.write('kind = "floquet"\n[system]\nperiod_s = 1.0\nA_mean = [[-1.0]]\nA_meen = 2\n')
        with self.assertRaisesRegex(design.InputError, r"typo\.toml:5:\d+: .*did you mean"):
            design.validate_study(path)

    def test_ctrl_c_stops_a_run_and_keeps_the_journals(self):
        # As SIGINT stops `design run`: the sweep stops at its next point, the journal is kept
        # (finish with resume=True), and Python sees KeyboardInterrupt.
        # The signal is sent once the first sweep has journalled a point (not after a fixed
        # delay, which an idle machine used to beat: the study finished first and the late
        # signal hit the next test).
        out = os.path.join(temp_dir(self), "out")
        stop = threading.Event()

        def interrupt_once_journalled():
            while not stop.is_set():
                try:
                    names = [n for n in os.listdir(out) if n.startswith("journal-")]
                    if any(os.path.getsize(os.path.join(out, n)) > 0 for n in names):
                        os.kill(os.getpid(), signal.SIGINT)
                        return
                except OSError:
                    pass
                time.sleep(0.005)

        watcher = threading.Thread(target=interrupt_once_journalled)
        start = time.monotonic()
        watcher.start()
        try:
            with self.assertRaises(KeyboardInterrupt):
                design.run_study(study("robust", "smoke.toml"), out)
        finally:
            stop.set()
            watcher.join()
        self.assertLess(time.monotonic() - start, 6.0)
        self.assertFalse(os.path.exists(os.path.join(out, "results.json")))
        self.assertTrue(any(n.startswith("journal-") for n in os.listdir(out)))


if __name__ == "__main__":
    unittest.main()
