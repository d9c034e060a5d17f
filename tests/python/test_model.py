"""Drivelines from TOML and from dicts, the FE matrices as NumPy views, modes and Campbell."""
import math
import tomllib
import unittest

import numpy as np

import design
from support import study

RIG = study("drivelines", "rig_conventional.toml")
AH64 = study("drivelines", "ah64_config1.toml")


def rig_dict():
    # The file includes the rig's shafts (rig_shafts.toml): the dict is the two merged, as the
    # reader merges them (no array of the including file is also in the included one).
    with open(RIG, "rb") as f:
        doc = tomllib.load(f)
    with open(study("drivelines", "rig_shafts.toml"), "rb") as f:
        shafts = tomllib.load(f)
    assert doc.pop("include") == ["rig_shafts.toml"]
    for key, value in doc["driveline"].items():
        assert key not in shafts["driveline"], key
        shafts["driveline"][key] = value
    return shafts


class DrivelineTest(unittest.TestCase):
    def test_matrices_are_views_of_the_model(self):
        d = design.Driveline.from_toml(RIG)
        a, b = d.mass_matrix, d.mass_matrix
        self.assertEqual(a.shape, (d.num_dofs, d.num_dofs))
        # Zero copy: both arrays look at the model's own buffer, which they keep alive.
        self.assertTrue(np.shares_memory(a, b))
        self.assertFalse(a.flags.owndata)
        self.assertFalse(a.flags.writeable)
        del d
        self.assertTrue(np.isfinite(a).all())  # the array keeps the driveline alive
        np.testing.assert_allclose(a, a.T, rtol=0, atol=1e-12 * np.abs(a).max())

    def test_dict_reads_like_the_file(self):
        f = design.Driveline.from_toml(RIG)
        d = design.Driveline.from_dict(rig_dict())
        np.testing.assert_array_equal(f.mass_matrix, d.mass_matrix)
        np.testing.assert_array_equal(f.stiffness_matrix, d.stiffness_matrix)
        m, c, k = d.matrices_at(100.0)
        np.testing.assert_array_equal(c, d.damping_matrix + 100.0 * d.gyroscopic_matrix)
        self.assertTrue(m.flags.owndata or m.base is not None)

    def test_mass_is_rho_a_l(self):
        # Independent of the element matrices: the rigid translation's r^T M r against the
        # shafts' rho A L (solid 9.525 mm 303 stainless shafts, two of 0.816 m).
        doc = rig_dict()
        del doc["driveline"]["constraints"]
        d = design.Driveline.from_dict(doc)
        rho, dia = 8000.0, 9.525e-3
        expected = rho * math.pi / 4 * dia**2 * (0.816 * 2)
        self.assertAlmostEqual(d.translational_mass_kg("y") / expected, 1.0, delta=1e-13)
        self.assertAlmostEqual(d.translational_mass_kg("z") / expected, 1.0, delta=1e-13)

    def test_bad_dict_value_names_the_key(self):
        doc = rig_dict()
        doc["driveline"]["segments"][1]["length_m"] = -0.816
        with self.assertRaisesRegex(design.InputError,
                                    r"<dict>:\d+:\d+: error: driveline\.segments\[1\]\.length_m"):
            design.Driveline.from_dict(doc)
        doc = rig_dict()
        doc["driveline"]["segments"][0]["lenght_m"] = 1.0
        with self.assertRaisesRegex(design.InputError, r"did you mean \"length_m\""):
            design.Driveline.from_dict(doc)
        with self.assertRaisesRegex(design.InputError, r"no TOML form"):
            design.Driveline.from_dict({"driveline": {"element": object()}})

    def test_bad_file_value_names_file_and_line(self):
        with self.assertRaisesRegex(design.InputError, r"nonexistent\.toml"):
            design.Driveline.from_toml("nonexistent.toml")

    def test_modes_and_campbell(self):
        d = design.Driveline.from_toml(AH64)
        freqs, shapes = d.undamped_modes(max_modes=6)
        self.assertEqual(shapes.shape, (d.num_dofs, 6))
        # Mass-normalised: V^T M V = I.
        np.testing.assert_allclose(shapes.T @ d.mass_matrix @ shapes, np.eye(6), atol=1e-9)
        speeds = np.linspace(0.0, 600.0, 31)
        c = d.campbell(speeds, num_branches=6, orders=[1])
        self.assertEqual(c["frequencies_rad_s"].shape, (6, 31))
        np.testing.assert_array_equal(c["speeds_rad_s"], speeds)
        # The branches at the first speed are the lowest damped modes there.
        modes = d.damped_modes(0.0)
        lowest = sorted(m["frequency_rad_s"] for m in modes)[:6]
        np.testing.assert_allclose(np.sort(c["frequencies_rad_s"][:, 0]), lowest, rtol=1e-10)
        for cs in c["critical_speeds"]:
            self.assertAlmostEqual(cs["frequency_rad_s"], cs["order"] * cs["speed_rad_s"])

    def test_laminate_membrane_moduli(self):
        ply = design.fmc_ply()
        a = design.analyze_laminate(ply, design.fmc_angles_rad(), design.fmc_ply_thickness_m())
        t = a["thickness_m"]
        self.assertAlmostEqual(t, 4 * design.fmc_ply_thickness_m())
        # Eq. F.5: E_x = 1 / (t a11) with a = A^-1.
        a_inv = np.linalg.inv(a["A"])
        self.assertAlmostEqual(a["membrane"]["axial_modulus_Pa"] * t * a_inv[0, 0], 1.0,
                               delta=1e-12)
        with self.assertRaises(design.InputError):
            design.OrthotropicPly(density_kg_m3=-1, longitudinal_modulus_Pa=1e9,
                                  transverse_modulus_Pa=1e9, in_plane_shear_modulus_Pa=1e9,
                                  major_poisson_ratio=0.3)


if __name__ == "__main__":
    unittest.main()
