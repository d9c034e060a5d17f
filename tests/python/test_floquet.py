"""Floquet analysis of a user's periodic system: Fourier coefficients, samples, a callable;
closed forms, the study's numbers, zero copy, errors and Ctrl-C."""
import math
import os
import signal
import time
import unittest

import numpy as np

import design
from support import study, temp_dir

T = 2.0
W = 2 * math.pi / T
A1, A2 = -0.3, 0.1      # means of the diagonal
B1, B2, C2 = 2.0, 1.5, 0.7


def diagonal_a(t):
    return np.diag([A1 + B1 * math.cos(W * t), A2 + B2 * math.sin(2 * W * t) + C2 * math.cos(W * t)])


def diagonal_system():
    z = np.zeros((2, 2))
    return design.PeriodicSystem(T, np.diag([A1, A2]), [
        (1, z, np.diag([B1, C2])),
        (2, np.diag([0.0, B2]), z)])


class FloquetTest(unittest.TestCase):
    def check_diagonal(self, r):
        # x_i' = a_i(t) x_i: mu_i = exp(int_0^T a_i) = exp(mean_i T), so the exponents are the
        # means of the diagonal (closed form).
        self.assertEqual(r.verdict, "unstable")
        exps = np.sort(r.exponents_per_s.real)
        np.testing.assert_allclose(exps, [A1, A2], atol=1e-9)
        np.testing.assert_allclose(np.sort(np.abs(r.multipliers)),
                                   np.exp(np.array([A1, A2]) * T), rtol=1e-9)
        self.assertAlmostEqual(r.max_real_exponent_per_s, A2, delta=1e-9)
        return float(np.max(np.abs(exps - [A1, A2])))

    def test_diagonal_fourier(self):
        self.check_diagonal(design.floquet(diagonal_system(), multiplier_tolerance=1e-11))

    def test_diagonal_samples(self):
        n = 9  # > 2 x highest harmonic: trigonometric interpolation is exact
        samples = np.array([diagonal_a(k * T / n) for k in range(n)])
        s = design.PeriodicSystem.from_samples(T, samples)
        np.testing.assert_allclose(s.A(0.37), diagonal_a(0.37), atol=1e-13)
        self.check_diagonal(design.floquet(s, multiplier_tolerance=1e-11))

    def test_diagonal_callable(self):
        r = design.floquet_callable(diagonal_a, 2, T, multiplier_tolerance=1e-11)
        self.check_diagonal(r)

    def test_constant_system_is_exact(self):
        a = np.array([[0.0, 1.0], [-4.0, -0.4]])
        r = design.floquet(design.PeriodicSystem(1.0, a))
        ev = np.linalg.eigvals(a)
        np.testing.assert_allclose(sorted(r.exponents_per_s.real), sorted(ev.real), atol=1e-12)
        np.testing.assert_allclose(r.monodromy, _expm(a), atol=1e-12)

    def test_descriptor_scales_the_exponents(self):
        # E x' = A x with E = 2 I (+ a harmonic that keeps E invertible, acting on a zero state
        # block): x' = A/2 x, so the exponents halve.
        r1 = design.floquet(diagonal_system(), multiplier_tolerance=1e-11)
        s = diagonal_system()
        s2 = design.PeriodicSystem(T, s.mean, s.harmonics, E_mean=2 * np.eye(2))
        r2 = design.floquet(s2, multiplier_tolerance=1e-11)
        np.testing.assert_allclose(np.sort(r2.exponents_per_s.real),
                                   np.sort(r1.exponents_per_s.real) / 2, atol=1e-10)
        with self.assertRaisesRegex(design.InputError, "E_harmonics given without E_mean"):
            design.PeriodicSystem(T, s.mean, E_harmonics=[(1, np.eye(2), np.eye(2))])

    def test_mathieu_same_numbers_as_study_and_liouville(self):
        z = np.zeros((0, 0))
        s = design.PeriodicSystem(math.pi, np.array([[0.0, 1.0], [-1.0, -0.2]]),
                                  [(1, z, np.array([[0.0, 0.0], [1.0, 0.0]]))])
        r = design.floquet(s)
        out = design.run_study(study("floquet", "damped_mathieu.toml"), temp_dir(self))
        res = out.results["results"]
        self.assertEqual(r.max_real_exponent_per_s, res["max_real_exponent_per_s"])
        self.assertEqual(r.spectral_radius, res["spectral_radius"])
        self.assertEqual(r.steps, res["steps_per_base_period"])
        # Liouville: sum of the exponents = mean trace of A = -c = -0.2.
        self.assertAlmostEqual(float(np.sum(r.exponents_per_s.real)), -0.2, delta=1e-9)

    def test_monodromy_is_a_view(self):
        r = design.floquet(diagonal_system())
        a, b = r.monodromy, r.monodromy
        self.assertTrue(np.shares_memory(a, b))
        self.assertFalse(a.flags.owndata)
        del r
        self.assertTrue(np.isfinite(a).all())

    def test_errors(self):
        with self.assertRaisesRegex(design.InputError, "period"):
            design.floquet(design.PeriodicSystem(-1.0, np.eye(2)))
        with self.assertRaisesRegex(design.InputError, "3 x 3 matrix, expected 2 x 2"):
            design.floquet_callable(lambda t: np.eye(3), 2, 1.0)
        with self.assertRaises(ZeroDivisionError):
            design.floquet_callable(lambda t: np.eye(2) / 0 if t > 0.5 else 1 / 0, 2, 1.0)
        with self.assertRaisesRegex(design.InputError, "method"):
            design.floquet(diagonal_system(), method="euler")

    def test_ctrl_c_stops_a_callable_analysis(self):
        sent = []

        def slow(t):
            if not sent:
                sent.append(time.monotonic())
                os.kill(os.getpid(), signal.SIGINT)
            return diagonal_a(t)

        start = time.monotonic()
        with self.assertRaises(KeyboardInterrupt):
            # 2^16 steps per period with Python calls would take minutes.
            design.floquet_callable(slow, 2, T, fixed_steps=1 << 16, method="rk4")
        self.assertLess(time.monotonic() - start, 5.0)


def _expm(a):
    w, v = np.linalg.eig(a)
    return (v @ np.diag(np.exp(w)) @ np.linalg.inv(v)).real


if __name__ == "__main__":
    unittest.main()
