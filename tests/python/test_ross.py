"""The reader of ROSS rotor files, on rotors written by hand in ROSS's save layout."""
import math
import os
import tempfile
import unittest
import warnings

import numpy as np

import design
from design import ross

DATA = os.path.join(os.path.dirname(__file__), "data")
UNIFORM = os.path.join(DATA, "ross_uniform_beam.toml")
TWO = os.path.join(DATA, "ross_two_materials.toml")


class RossTest(unittest.TestCase):
    def test_uniform_beam_first_frequency(self):
        # Closed form: a pinned-pinned uniform Euler-Bernoulli beam, w1 = (pi/L)^2 sqrt(EI/(rho A)).
        d = ross.load_ross(UNIFORM)
        self.assertEqual(ross.read_ross(UNIFORM)["driveline"]["element"], "euler_bernoulli")
        E, rho, D, L = 211e9, 7810.0, 0.05, 1.0
        A, I = math.pi * D**2 / 4, math.pi * D**4 / 64
        w1 = (math.pi / L) ** 2 * math.sqrt(E * I / (rho * A))
        freqs, _ = d.undamped_modes()
        lateral = freqs[freqs > 1.0]
        # The y and z bending modes: a pair at the same frequency.
        self.assertAlmostEqual(lateral[0] / w1, 1.0, delta=1e-5)
        self.assertAlmostEqual(lateral[1] / w1, 1.0, delta=1e-5)
        self.__class__.uniform_error = abs(lateral[0] / w1 - 1.0)
        # Mass: rho A L.
        self.assertAlmostEqual(d.translational_mass_kg("y") / (rho * A * L), 1.0, delta=1e-13)

    def test_two_materials_mass_and_bearings(self):
        doc = ross.read_ross(TWO, speed_rad_s=150.0)
        dl = doc["driveline"]
        self.assertEqual(dl["element"], "timoshenko")
        self.assertEqual(len(dl["segments"]), 6)
        self.assertEqual(len(dl["couplings"]), 5)
        self.assertEqual({m["name"] for m in dl["materials"]}, {"steel", "aluminium"})
        b0 = dl["bearings"][0]
        # ROSS's x, y lateral axes are y, z here; coefficients interpolated at 150 rad/s.
        self.assertAlmostEqual(b0["stiffness_yy_N_m"], 3e7)
        self.assertAlmostEqual(b0["stiffness_zz_N_m"], 4e7)
        self.assertAlmostEqual(b0["damping_yy_N_s_m"], 2.5e3)
        self.assertAlmostEqual(dl["disks"][0]["x_m"], 0.6)
        self.assertAlmostEqual(dl["disks"][1]["x_m"], 1.2)
        d = design.Driveline.from_dict(doc)
        # Mass: sum of rho A L of the elements plus the disk and the point mass.
        area = math.pi / 4 * (0.08**2 - 0.06**2)
        expected = (7810.0 * 3 + 2800.0 * 3) * area * 0.2 + 15.0 + 2.5
        self.assertAlmostEqual(d.translational_mass_kg("y") / expected, 1.0, delta=1e-13)
        self.assertAlmostEqual(d.translational_mass_kg("z") / expected, 1.0, delta=1e-13)
        # The anisotropic bearing splits the y and z modes of the rotor.
        modes = d.damped_modes(0.0, max_modes=4)
        self.assertEqual(len(modes), 4)

    def test_rotor_on_ambs_levitates(self):
        # A ROSS rotor brought onto AMBs: its two bearings replaced by Table 4.2 AMBs under the
        # Table 4.5 PID. Levitation margin k_i k_p / k_x = k_p h / i_bias (thesis Eq. 2.72 with
        # k_x = 4 G i^2 / h^3, k_i = 4 G i / h^2) = 15000 * 500e-6 / 2.5 = 3 (closed form).
        def on_ambs(xi):
            doc = ross.read_ross(UNIFORM, stiffness_damping_s=xi)
            dl = doc["driveline"]
            del dl["bearings"]
            amb = {"gap_um": 500, "bias_current_A": 2.5, "saturation_current_A": 5.3,
                   "force_constant_N_m2_A2": 9.1e-6, "peak_force_N": 445, "rms_force_N": 311,
                   "control_axis_angle_deg": 45, "sensor_offset_mm": 0.0,
                   "rotor_mass_kg": 0.645, "rotor_length_mm": 37.5, "backup_gap_um": 200}
            dl["ambs"] = [dict(amb, name="AMB1", segment="ShaftElement 2", x_m=0.1),
                          dict(amb, name="AMB2", segment="ShaftElement 17", x_m=0.9)]
            dl["controller"] = {"kp_A_m": 15000, "kd_A_s_m": 175, "ki_A_m_s": 1000}
            return design.Driveline.from_dict(doc)

        names = ["levitation_margin", "closed_loop_spectral_abscissa_per_s"]
        # Without material damping (ROSS has none) the loop's phase lag destabilises the
        # undamped element modes (observed near 57 kHz: spillover); xi = 1e-6 s removes it.
        undamped = on_ambs(0.0).evaluate(names)["closed_loop_spectral_abscissa_per_s"]
        self.assertGreater(undamped["value"], 0.0)
        d = on_ambs(1e-6)
        self.assertEqual(d.amb_names, ["AMB1", "AMB2"])
        v = d.evaluate(names)
        self.assertAlmostEqual(v["levitation_margin"]["value"], 3.0, delta=1e-12)
        self.assertTrue(v["closed_loop_spectral_abscissa_per_s"]["ok"],
                        v["closed_loop_spectral_abscissa_per_s"]["message"])
        self.assertLess(v["closed_loop_spectral_abscissa_per_s"]["value"], 0.0)

    def test_refuses_what_it_cannot_carry(self):
        with open(TWO, encoding="utf-8") as f:
            text = f.read()
        with tempfile.TemporaryDirectory() as tmp:
            path = os.path.join(tmp, "linked.toml")
            with open(path, "w", encoding="utf-8") as f:
                f.write(text.replace('n = 6\nscale_factor = 1\ntag = "Bearing 1"',
                                     'n = 6\nn_link = 7\nscale_factor = 1\ntag = "Bearing 1"'))
            with self.assertRaisesRegex(ValueError, "Bearing 1.n_link"):
                ross.read_ross(path)
            path = os.path.join(tmp, "ball.toml")
            with open(path, "w", encoding="utf-8") as f:
                f.write(text + '\n["BallBearingElement_B"]\nn = 2\nn_balls = 8\n')
            with self.assertRaisesRegex(ValueError, "BallBearingElement"):
                ross.read_ross(path)
            path = os.path.join(tmp, "taper.toml")
            with open(path, "w", encoding="utf-8") as f:
                f.write(text.replace("odr = 0.08\nn = 0", "odr = 0.09\nn = 0", 1))
            with warnings.catch_warnings(record=True) as w:
                warnings.simplefilter("always")
                ross.read_ross(path)
            self.assertTrue(any("tapered" in str(x.message) for x in w))


if __name__ == "__main__":
    unittest.main()
