"""Evaluators by name and the design layer's optimisation with Python objectives."""
import math
import unittest

import design
from support import study

RIG = study("drivelines", "rig_conventional.toml")
RHO, D0, L = 8000.0, 9.525e-3, 0.816


def mass(d1):
    # Shaft 1 at outer diameter d1 keeps the baseline's wall (D0 / 2: the solid shaft's radius),
    # so it becomes a tube of bore d1 - D0; shaft 2 stays solid.
    return RHO * math.pi / 4 * (d1**2 - (d1 - D0) ** 2 + D0**2) * L


class DesignTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.rig = design.Driveline.from_toml(RIG)

    def test_evaluators_by_name(self):
        names = [n for n, _, _ in design.evaluator_names()]
        self.assertIn("shaft_mass_kg", names)
        v = self.rig.evaluate(["shaft_mass_kg", "first_bending_frequency_Hz"])
        self.assertTrue(v["shaft_mass_kg"]["ok"])
        self.assertAlmostEqual(v["shaft_mass_kg"]["value"] / mass(D0), 1.0, delta=1e-14)
        self.assertEqual(v["shaft_mass_kg"]["unit"], "kg")
        self.assertGreater(v["first_bending_frequency_Hz"]["value"], 1.0)
        with self.assertRaisesRegex(design.InputError, "shaft_mass_kg"):
            self.rig.evaluate(["shaft_mas_kg"])  # the message lists the known names
        with self.assertRaisesRegex(design.InputError, "settings.speed_rpm: unknown key"):
            self.rig.evaluate(["shaft_mass_kg"], {"speed_rpm": 1.0})

    def test_python_objective_with_named_constraint(self):
        # Maximise -(d1 - 12 mm)^2 with the shafts' mass at most that of d1 = 11 mm: the mass
        # constraint is active and the optimum is d1 = 11 mm (closed form).
        seen = []

        def objective(p):
            seen.append(p.values[0])
            return -(p.values[0] - 0.012) ** 2

        r = design.optimize_design(
            self.rig,
            variables=[{"name": "d1", "kind": "outer_diameter", "target": "shaft 1",
                        "lower": D0, "upper": 0.014}],
            objective=objective, sense="maximize",
            constraints=[{"evaluator": "shaft_mass_kg", "max": mass(0.011), "scale": 0.1}],
            starts=2, max_evaluations=300)
        self.assertTrue(r["feasible"], r["report"])
        self.assertAlmostEqual(r["best"]["d1"], 0.011, delta=1e-6)
        self.assertAlmostEqual(r["at_best"]["shaft_mass_kg"], mass(r["best"]["d1"]), delta=1e-12)
        self.assertGreater(len(seen), 5)
        # A design point kept after the optimisation still evaluates.
        kept = []
        design.optimize_design(
            self.rig,
            variables=[{"name": "d1", "kind": "outer_diameter", "target": "shaft 1",
                        "lower": D0, "upper": 0.014}],
            objective=lambda p: kept.append(p) or p.values[0], max_evaluations=5, starts=1)
        self.assertAlmostEqual(kept[-1].evaluate("shaft_mass_kg"), mass(kept[-1].values[0]),
                               delta=1e-12)

    def test_python_constraint_and_design_point_evaluate(self):
        # Minimise mass with a Python constraint on a built-in evaluator of the design point.
        r = design.optimize_design(
            self.rig,
            variables=[{"name": "d1", "kind": "outer_diameter", "target": "shaft 1",
                        "lower": D0, "upper": 0.014}],
            objective="shaft_mass_kg",
            constraints=[{"evaluator": lambda p: p.evaluate("shaft_mass_kg") - mass(0.010),
                          "min": 0.0, "scale": 0.1}],
            starts=1, max_evaluations=300, threads=2)
        self.assertAlmostEqual(r["best"]["d1"], 0.010, delta=1e-6)

    def test_python_exception_propagates(self):
        def broken(p):
            raise RuntimeError("objective failed on purpose")

        with self.assertRaisesRegex(RuntimeError, "on purpose"):
            design.optimize_design(
                self.rig,
                variables=[{"name": "d1", "kind": "outer_diameter", "target": "shaft 1",
                            "lower": D0, "upper": 0.014}],
                objective=broken)
        with self.assertRaises(RuntimeError):  # pybind11's cast error: not a number
            design.optimize_design(
                self.rig,
                variables=[{"name": "d1", "kind": "outer_diameter", "target": "shaft 1",
                            "lower": D0, "upper": 0.014}],
                objective=lambda p: "heavy")
        with self.assertRaisesRegex(design.InputError, "kind"):
            design.optimize_design(self.rig, variables=[{"name": "x", "kind": "diameter"}],
                                   objective="shaft_mass_kg")


if __name__ == "__main__":
    unittest.main()
