"""The periodic closed loop at an operating point and robust stability over a grid, against the
amb_ncv_robust study's numbers and the Floquet analysis of the closed loop itself."""
import math
import os
import signal
import threading
import time
import unittest

import numpy as np

import design
from support import study, temp_dir

SMOKE = study("robust", "smoke.toml")


class RobustTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.driveline = design.NcvAmbDriveline.from_study(SMOKE)

    def test_reads_the_study(self):
        d = self.driveline
        self.assertEqual(d.num_modes, 9)
        self.assertEqual(d.controller, {"kp_A_m": 15000.0, "kd_A_s_m": 175.0, "ki_A_m_s": 1000.0})
        self.assertEqual(len(d.box["speeds_rad_s"]), 3)
        self.assertFalse(d.basis_frequencies_rad_s.flags.owndata)

    def test_grid_same_numbers_as_study(self):
        r = self.driveline.robust_stability(refine_speeds=False, multiplier_tolerance=1e-6)
        out = design.run_study(SMOKE, temp_dir(self))
        t = out.tables["design_point"]
        # Per point, in box order (speed fastest): bit-identical exponents.
        np.testing.assert_array_equal(r["exponents_per_s"].ravel(), t["max_real_exponent_per_s"])
        res = out.results["results"]["design_point"]
        self.assertEqual(r["index"], res["robust_stability_index_S"])
        self.assertEqual(r["worst_exponent_per_s"], res["worst_exponent_per_s"])
        self.assertEqual(r["exponents_per_s"].shape, (2, 2, 2, 3))

    def test_gain_map_same_numbers_as_study(self):
        # The study's verdict-only 3 x 3 map, every design tried first at the design point's
        # worst box point: S, margin, verdict and Floquet analyses spent, per design.
        d = self.driveline
        hint = d.robust_stability(refine_speeds=False)["worst_point_index"]
        kp, kd = [1000.0, 2500.0, 15000.0], [1.0, 10.0, 175.0]
        m = d.gain_map(kp, kd, verdict_only=True, refine_speeds=False, first_point_hint=hint)
        out = design.run_study(SMOKE, temp_dir(self))
        t = out.tables["gain_map"]
        np.testing.assert_array_equal(np.repeat(kp, 3), t["kp_A_m"])
        np.testing.assert_array_equal(np.tile(kd, 3), t["kd_A_s_m"])
        np.testing.assert_array_equal(m["index"].ravel(), t["robust_stability_index_S"])
        np.testing.assert_array_equal(m["worst_exponent_per_s"].ravel(), t["worst_exponent_per_s"])
        np.testing.assert_array_equal(m["robust"].ravel(), t["robust"])
        np.testing.assert_array_equal(m["points_evaluated"].ravel(), t["points_evaluated"])
        self.assertEqual(int(m["robust"].sum()), out.results["results"]["gain_map"]["robust_designs"])

    def test_point_is_the_floquet_analysis_of_the_closed_loop(self):
        point = {"speed_rad_s": 4815 * math.pi / 30, "load_torque_N_m": 2500.0,
                 "misalignment_v_rad": math.radians(4.0)}
        s = self.driveline.point_stability(point, multiplier_tolerance=1e-6)
        system = self.driveline.closed_loop(point)
        self.assertAlmostEqual(system.period_s, math.pi / point["speed_rad_s"], delta=1e-15)
        self.assertTrue(system.has_descriptor)
        f = design.floquet(system, multiplier_tolerance=1e-6)
        self.assertTrue(s["periodic"])
        self.assertEqual(s["max_real_exponent_per_s"], f.max_real_exponent_per_s)
        self.assertEqual(s["spectral_radius"], f.spectral_radius)
        # A destabilising gain: below the levitation limit (1843 A/m) the loop is unstable.
        low = self.driveline.point_stability(point, kp_A_m=1000.0)
        self.assertEqual(low["verdict"], "unstable")

    def test_bad_box_and_point(self):
        with self.assertRaisesRegex(design.InputError, "box"):
            self.driveline.robust_stability({"speeds_rad_s": [10.0, 5.0], "torques_N_m": [0.0],
                                             "misalignments_rad": [0.0]})
        with self.assertRaisesRegex(design.InputError, "point.speed_rpm: unknown key"):
            self.driveline.point_stability({"speed_rpm": 100})

    def test_ctrl_c_stops_a_grid(self):
        # A grid far longer than the delay (16 000 points; 800 took under 1 s on an idle
        # machine, so the signal used to arrive after the grid and stop the next test).
        box = {"speeds_rad_s": list(np.linspace(50, 500, 4000)), "torques_N_m": [0.0, 2500.0],
               "misalignments_rad": [0.0, 0.07]}
        timer = threading.Timer(0.5, os.kill, (os.getpid(), signal.SIGINT))
        start = time.monotonic()
        timer.start()
        with self.assertRaises(KeyboardInterrupt):
            self.driveline.robust_stability(box, refine_speeds=False)
        timer.join()
        self.assertLess(time.monotonic() - start, 10.0)


if __name__ == "__main__":
    unittest.main()
