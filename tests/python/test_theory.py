"""The theory functions broadcast like numpy ufuncs, each element equal to
the scalar call, and satisfy the exact identities of the model."""
import math
import unittest

import numpy as np

import dsmc
from dsmc import theory


class Broadcasting(unittest.TestCase):
    def test_shapes_and_elementwise_equality(self):
        d = np.array([[1], [2], [3]])            # (3, 1)
        alpha = np.linspace(0.0, 1.0, 5)         # (5,)
        lam = theory.lambda_s(d, 1.0, alpha, 3.0)
        self.assertEqual(lam.shape, (3, 5))
        self.assertEqual(lam.dtype, np.float64)
        for i in range(3):
            for j in range(5):
                self.assertEqual(lam[i, j], theory.lambda_s(int(d[i, 0]), 1.0, alpha[j], 3.0))
        # d may be given as an integral float array
        np.testing.assert_array_equal(theory.lambda_s(d.astype(float), 1.0, alpha, 3.0), lam)

    def test_multi_output_and_struct_results(self):
        s = np.array([0.0, 1.0, 2.0, 7.0])
        val, method = theory.lambda_ex(3, 0.5, 0.7, s)
        self.assertEqual(val.shape, (4,))
        self.assertEqual(method.dtype, np.int64)
        self.assertEqual(method[0], theory.METHOD_ZERO)
        np.testing.assert_array_equal(val, theory.lambda_s(3, 0.5, 0.7, s))
        r = theory.root_wn([2, 3], 1.0, np.array([[0.2], [0.6]]))
        self.assertEqual(r.s.shape, (2, 2))
        self.assertEqual(r.why.shape, (2, 2))
        self.assertEqual(r.reason().shape, (2, 2))
        one = theory.root_wn(3, 1.0, 0.6)
        self.assertEqual(one.s, r.s[1, 1])
        self.assertIsInstance(one.s, float)
        self.assertIsInstance(one.reason(), str)
        m = theory.maxwell_moments(3, 0.0, [0.2, 0.5, 0.9])
        self.assertEqual(m.a2_wn.shape, (3,))
        empty = theory.lambda2(2, 1.0, np.array([]))
        self.assertEqual(empty.shape, (0,))

    def test_check_model(self):
        ok = theory.check_model([0, 1, 2], [0.0, -1.0, 1.0], 0.5)
        np.testing.assert_array_equal(ok, [False, False, True])
        self.assertIs(theory.check_model(2, 1.0, 0.5), True)


class Identities(unittest.TestCase):
    """Exact results the functions must reproduce (rounding-level tolerances)."""

    d = np.array([1, 2, 3])[:, None, None]
    sigma = np.array([0.0, 1.0, 2.0])[None, :, None]
    alpha = np.linspace(0.05, 1.0, 6)[None, None, :]

    def test_lambda_2_and_0(self):
        l2 = theory.lambda_s(self.d, self.sigma, self.alpha, 2.0)
        np.testing.assert_allclose(l2, theory.lambda2(self.d, self.sigma, self.alpha),
                                   rtol=1e-11, atol=1e-14)
        np.testing.assert_array_equal(theory.lambda_s(self.d, self.sigma, self.alpha, 0.0), 0.0)

    def test_lambda2_closed_form(self):
        # lambda_2 = 2 p q beta_(sigma+2), p = (1+alpha)/2, q = 1-p
        p = (1 + self.alpha) / 2
        expect = 2 * p * (1 - p) * theory.beta_s(self.d, self.sigma + 2)
        np.testing.assert_allclose(theory.lambda2(self.d, self.sigma, self.alpha), expect,
                                   rtol=1e-14, atol=1e-300)

    def test_beta_s_closed_form(self):
        # beta_s = Gamma(d/2) Gamma((s+1)/2) / (sqrt(pi) Gamma((s+d)/2)); beta_0 = 1
        for d in (2, 3, 5):
            for s in (0.0, 0.5, 2.0, 4.0):
                expect = (math.gamma(d / 2) * math.gamma((s + 1) / 2)
                          / (math.sqrt(math.pi) * math.gamma((s + d) / 2)))
                self.assertAlmostEqual(theory.beta_s(d, s), expect, delta=1e-14 * expect)
        np.testing.assert_array_equal(theory.beta_s(1, [0.5, 3.0]), 1.0)

    def test_one_dimensional_closed_form(self):
        # d = 1: lambda_s = 1 - p^s - q^s
        alpha = np.linspace(0, 1, 7)
        s = np.array([0.5, 1.0, 3.0, 10.0])[:, None]
        p = (1 + alpha) / 2
        np.testing.assert_allclose(theory.lambda_s(1, 0.0, alpha, s),
                                   1 - p ** s - (1 - p) ** s, rtol=1e-13, atol=1e-15)

    def test_quadrature_oracle_agrees(self):
        s = np.array([0.5, 3.0, 6.0])
        val, err = theory.lambda_quad(3, 1.0, 0.4, s)
        np.testing.assert_allclose(val, theory.lambda_s(3, 1.0, 0.4, s), rtol=1e-9)
        self.assertTrue((err >= 0).all())

    def test_stability_exponents(self):
        nu = np.array([-4.0, -2.0, 0.0, 1.0])
        np.testing.assert_array_equal(theory.b_wn(nu), 1 + nu / 2)
        np.testing.assert_array_equal(theory.b_nf(nu, 2.0), 1 + nu - 2.0)
        np.testing.assert_array_equal(theory.classify(theory.b_wn(nu)), [-1, 0, 1, 1])

    def test_tail_outcomes_are_results(self):
        t = theory.tail_wn(2, 1.0, 0.5, np.array([-4.0, -2.0, 1.0]), 2.0)
        np.testing.assert_array_equal(t.stability, [theory.UNSTABLE, theory.MARGINAL,
                                                    theory.STABLE])
        np.testing.assert_array_equal(t.status, [dsmc.EUNSTABLE, dsmc.ERANGE, 0])
        self.assertTrue(np.isnan(t.beta[:2]).all())
        self.assertAlmostEqual(t.b[2], 1.5)
        # beta b = sqrt(2 d beta_1 / (p q beta_3 <<g^(nu+2)>>)) at sigma = 1
        p = 0.75
        expect = math.sqrt(2 * 2 * theory.beta_s(2, 1.0)
                           / (p * (1 - p) * theory.beta_s(2, 3.0) * 2.0))
        self.assertAlmostEqual(t.beta_b[2], expect, delta=1e-12 * expect)

    def test_tail_terms_fig1_left(self):
        # d = 2, alpha = 1/2, sigma = nu = -1/2: three stretched terms and
        # chi = -3/8 + K^4 beta b / 8 (the resonance 2/(sigma+1) = 4)
        r = theory.tail_terms(2, -0.5, 0.5, -0.5, 1.5)
        np.testing.assert_allclose(r["b_j"], [9 / 16, 3 / 8, 3 / 16], rtol=1e-14)
        k1 = float(theory.k_sigma(2, -0.5, 0.5, 1.0))
        self.assertAlmostEqual(r["chi"], -3 / 8 + k1 ** 4 / 8, delta=1e-13)
        self.assertEqual(r["chi"], float(theory.tail_wn(2, -0.5, 0.5, -0.5, 1.5).chi))
        # negative friction, sigma = 1: no stretched term, the seed's chi_NF
        q = 0.25
        r = theory.tail_terms(3, 1.0, 0.5, 1.5, 2.0, theta=0.7, c_moment=1.0)
        self.assertEqual(r["b_j"], [])
        self.assertAlmostEqual(r["chi"], -0.7 + 2 * q * q / (1 - q * q), delta=1e-13)
        with self.assertRaises(dsmc.DsmcError):
            theory.tail_terms(2, 1.0, 0.5, -3.0, 2.0)   # b < 0: no stretched tail
        with self.assertRaises(TypeError):
            theory.tail_terms(2, 1.0, 0.5, 1.0, 2.0, theta=1.0)

    def test_roots_solve_their_equations(self):
        alpha = np.array([0.2, 0.5, 0.8])
        r = theory.root_wn(3, 1.0, alpha)
        np.testing.assert_array_equal(r.why, theory.ROOT_FOUND)
        g = theory.te_wn(3, 1.0, alpha, r.s)
        l2 = theory.lambda2(3, 1.0, alpha)
        self.assertTrue((np.abs(g) < 1e-9 * l2 * r.s ** 2).all())
        np.testing.assert_allclose(r.a, r.s + 3 - 2, rtol=1e-15)
        src = theory.root_source(2, 1.0, alpha, 0.5)
        self.assertTrue(((src.s > 0) & (src.s < 2)).all())
        np.testing.assert_allclose(theory.lambda_s(2, 1.0, alpha, src.s), 0, atol=1e-10)
        el = theory.root_wn(3, 1.0, 1.0)
        self.assertEqual(el.why, theory.ROOT_ELASTIC)
        self.assertTrue(math.isnan(el.s))
        self.assertEqual(el.status, dsmc.ENUMERIC)
        self.assertEqual(el.reason(), theory.root_reason(theory.ROOT_ELASTIC))
        self.assertIn("elastic", el.reason())

    def test_sonine_a2_closed_forms(self):
        # van Noije and Ernst's first Sonine approximation for hard spheres
        d = np.array([2, 3])[:, None]
        a = np.linspace(0.0, 0.95, 7)[None, :]
        num = 16 * (1 - a) * (1 - 2 * a ** 2)
        np.testing.assert_allclose(
            theory.sonine_a2_cooling(d, a),
            num / (9 + 24 * d - a * (41 - 8 * d) + 30 * (1 - a) * a ** 2), rtol=1e-13, atol=1e-16)
        np.testing.assert_allclose(
            theory.sonine_a2_wn(d, a),
            num / (73 + 56 * d - 3 * a * (35 + 8 * d) + 30 * (1 - a) * a ** 2), rtol=1e-13,
            atol=1e-16)
        self.assertAlmostEqual(theory.sonine_a2_cooling(3, 2 ** -0.5), 0.0, delta=1e-15)
        self.assertEqual(theory.sonine_a2_wn(3, 1.0), 0.0)

    def test_chi_wn_and_the_seed_differ_by_the_sign_of_the_q_term(self):
        a = np.array([0.2, 0.5, 0.8])
        q = (1 - a) / 2
        term = (3 - 1) * q ** 2 / (2 * (1 - q ** 2))
        np.testing.assert_allclose(theory.chi_wn(3, a, 1.0), -0.25 + term, rtol=1e-13)
        np.testing.assert_allclose(theory.chi_wn_seed(3, a, 1.0), -0.25 - term, rtol=1e-13)
        np.testing.assert_array_equal(theory.chi_wn_alt(3, a, 1.0), theory.chi_wn(3, a, 1.0))
        t = theory.tail_wn(3, 1.0, a, 1.0, 2.0)
        np.testing.assert_allclose(t.chi, theory.chi_wn(3, a, 1.0), rtol=1e-13)
        np.testing.assert_allclose(t.chi_seed, theory.chi_wn_seed(3, a, 1.0), rtol=1e-13)

    def test_k_sigma_at_sigma_1(self):
        # K_1 = (d-1) / ((1-q^2) beta b); K = 0 in d = 1
        a, bb = 0.6, 2.5
        q = (1 - a) / 2
        self.assertAlmostEqual(theory.k_sigma(3, 1.0, a, bb), 2 / ((1 - q ** 2) * bb),
                               delta=1e-12)
        self.assertEqual(theory.k_sigma(1, 1.0, a, bb), 0.0)

    def test_maxwell_moments_identities(self):
        alpha = np.linspace(0.1, 0.95, 5)
        m = theory.maxwell_moments(3, 0.0, alpha)
        np.testing.assert_allclose(m.A, theory.lambda_s(3, 0.0, alpha, 4.0), rtol=1e-12)
        np.testing.assert_allclose(m.lambda2, theory.lambda2(3, 0.0, alpha), rtol=1e-14)
        np.testing.assert_allclose(m.a2_wn, 3 * m.R_wn / 5 - 1, rtol=1e-12, atol=1e-15)
        np.testing.assert_allclose(m.R_wn, (m.B + 2 * 5 * m.lambda2 / 3) / m.A, rtol=1e-12)


if __name__ == "__main__":
    unittest.main()
