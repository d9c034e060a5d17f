"""The Floquet evaluators of a file-read driveline from Python: Configuration I read from
studies/design/config1_floquet_pid.toml ([driveline] files and the [ncv] U-joint chain) against
the built-in Configuration I (defined in C++) evaluated by robust_stability over the same box --
a driveline written in TOML against the one written in code -- the box settings' errors, and
Ctrl-C between evaluators."""
import math
import os
import signal
import threading
import time
import unittest

import design
from support import study

FILE = study("design", "config1_floquet_pid.toml")
RPM = math.pi / 30


class FloquetEvaluatorsTest(unittest.TestCase):
    def test_file_read_chain_equals_the_built_in_configuration_one(self):
        box = {"speeds_rad_s": [2500 * RPM, 4815 * RPM], "torques_N_m": [0.0, 2500.0],
               "misalignments_rad": [0.0, math.radians(4.0)]}
        d = design.Driveline.from_toml(FILE, strict=False)
        v = d.evaluate(["worst_floquet_exponent_per_s", "robust_stability_index"],
                       settings=dict(box, refine_speeds=False, multiplier_tolerance=1e-6))
        self.assertTrue(v["worst_floquet_exponent_per_s"]["ok"], v)
        ref = design.NcvAmbDriveline.configuration_one(num_modes=20).robust_stability(
            box=box, refine_speeds=False, multiplier_tolerance=1e-6, threads=2)
        worst = v["worst_floquet_exponent_per_s"]["value"]
        self.assertAlmostEqual(worst, ref["worst_exponent_per_s"],
                               delta=1e-6 * abs(ref["worst_exponent_per_s"]))
        self.assertEqual(v["robust_stability_index"]["value"], ref["index"])
        print(f"[ achieved ] file {worst!r} 1/s vs built-in {ref['worst_exponent_per_s']!r} 1/s")

    def test_without_the_chain_or_the_box_the_evaluator_says_why(self):
        d = design.Driveline.from_toml(study("drivelines", "ah64_config1.toml"))
        v = d.evaluate(["worst_floquet_exponent_per_s"], settings={"speeds_rad_s": [100.0]})
        self.assertFalse(v["worst_floquet_exponent_per_s"]["ok"])
        self.assertIn("U-joint", v["worst_floquet_exponent_per_s"]["message"])
        with self.assertRaisesRegex(design.InputError, "speeds_rad_s"):
            d.evaluate(["shaft_mass_kg"], settings={"speed_rpm": [100.0]})

    def test_ctrl_c_stops_after_the_evaluator_under_way(self):
        d = design.Driveline.from_toml(FILE, strict=False)
        box = {"speeds_rad_s": [4815 * RPM], "refine_speeds": False}
        one = time.monotonic()
        d.evaluate(["worst_floquet_exponent_per_s"], settings=box)
        one = time.monotonic() - one
        timer = threading.Timer(0.5, os.kill, (os.getpid(), signal.SIGINT))
        start = time.monotonic()
        timer.start()
        with self.assertRaises(KeyboardInterrupt):
            d.evaluate(["worst_floquet_exponent_per_s"] * 200, settings=box)
        timer.join()
        self.assertLess(time.monotonic() - start, 0.5 + 3 * one + 2.0)


if __name__ == "__main__":
    unittest.main()
