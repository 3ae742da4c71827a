"""The Janssen models of Tools/janssen_fit.py: hand-computed values, the algebra of Eqs. 16 -> 17,
the relations between the two readings of Eq. 17, the self-consistent fixed point, and the fit's
recovery of a known kappa with a sensible coverage of its reported uncertainty."""
import math

import numpy as np
import pytest

import janssen_fit as jf
import reference_models as ref

# The paper's geometry: W0 = D0 = 0.025 m, H0 = 0.75 m, mu_w = 0.5, kappa = 0.225; M_p g = 5 N.
D0, W0, H0, WEIGHT, MU_W, KAPPA = 0.025, 0.025, 0.75, 5.0, 0.5, 0.225
BED = jf.Bed(depth=D0, width0=W0, height0=H0, weight=WEIGHT, wall_friction=MU_W, density=2500.0)


def test_classical_model_matches_values_computed_by_hand():
    # W = W0 = 0.025: lambda = 0.025*0.025 / (2*0.05*0.225*0.5) = 0.000625/0.01125 = 0.0555556 m (the
    # paper's "lambda = 0.06 m"), H = 0.75 m, H/lambda = 13.5, and rho eta g = 5/(0.025*0.025*0.75)
    # = 10666.67 N/m^3, so F = 0.025*0.025*10666.67*0.0555556*(1 - e^-13.5) = 0.3703699 N.
    lam = 0.025 * 0.025 / (2 * 0.05 * 0.225 * 0.5)
    assert lam == pytest.approx(0.0555556, rel=1e-6)
    expected = 0.025 * 0.025 * (5 / (0.025 * 0.025 * 0.75)) * lam * (1 - math.exp(-0.75 / lam))
    assert expected == pytest.approx(0.3703699, rel=1e-6)
    assert float(jf.base_force("classical", W0, BED, KAPPA)) == pytest.approx(expected, rel=1e-12)
    assert float(jf.decay_length(W0, D0, KAPPA, MU_W)) == pytest.approx(lam, rel=1e-12)
    # W = 0.1: lambda = 0.1*0.025/(2*0.125*0.1125) = 0.0888889 m, H = 0.1875 m, H/lambda = 2.109375,
    # e^-2.109375 = e^-2 e^-0.109375 = 0.1353353 * 0.8963970 = 0.1213138, so
    # F = 5 * (lambda/H) * (1 - e^-2.109375) = 5 * 0.4740741 * 0.8786862 = 2.082812 N.
    lam = 0.1 * 0.025 / (2 * 0.125 * 0.225 * 0.5)
    expected = 0.025 * 0.1 * (5 / (0.025 * 0.025 * 0.75)) * lam * (1 - math.exp(-0.1875 / lam))
    assert expected == pytest.approx(2.082812, rel=1e-6)
    assert float(jf.base_force("classical", 0.1, BED, KAPPA)) == pytest.approx(expected, rel=1e-12)


def test_dynamic_models_match_values_computed_by_hand():
    # W = 0.1 m: W D0 / (2 (W + D0)) = 0.0025/0.25 = 0.01 m; static lambda = 0.0888889 m,
    # 1 - e^(-0.1875/lambda) = 0.8786862; kappa~ = 0.01 * (1/(0.0888889*0.8786862) - 0.1/(0.025*0.75))
    # = 0.01 * (12.803205 - 5.333333) = 0.0746987.
    g, lam = 0.01, 0.1 * 0.025 / (2 * 0.125 * 0.225 * 0.5)
    kt = g * (1 / (lam * (1 - math.exp(-0.1875 / lam))) - 0.1 / (0.025 * 0.75))
    assert kt == pytest.approx(0.0746987, rel=1e-5)
    assert float(jf.dynamic_kappa(0.1, BED, lam)) == pytest.approx(kt, rel=1e-12)
    # literal: lambda~ = 0.01 / (kappa~ * 0.5) = 0.267742 m, H/lambda~ = 0.700300, e^-0.7003 = 0.496437,
    # F = 5 * 1.427957 * 0.503563 = 3.59533 N; consistent: lambda~ = 0.01 / kappa~ = 0.133871 m,
    # H/lambda~ = 1.400600, e^-1.4006 = 0.246450, F = 5 * 0.713979 * 0.753550 = 2.69010 N.
    for model, decay, force in (("dynamic-literal", 0.267742, 3.59533), ("dynamic-consistent", 0.133871, 2.69010)):
        assert g / (kt * (MU_W if model == "dynamic-literal" else 1.0)) == pytest.approx(decay, rel=1e-5)
        by_hand = 5 * (decay / 0.1875) * (1 - math.exp(-0.1875 / decay))
        assert by_hand == pytest.approx(force, rel=1e-5)
        assert float(jf.model_decay_length(model, 0.1, BED, KAPPA)) == pytest.approx(decay, rel=1e-5)
        assert float(jf.base_force(model, 0.1, BED, KAPPA)) == pytest.approx(force, rel=1e-5)


@pytest.mark.parametrize("model", jf.MODELS)
def test_vectorised_models_agree_with_the_scalar_reference(model):
    widths = np.array([0.025, 0.04, 0.07, 0.13, 0.25])
    for mu_w, kappa, height0 in ((0.5, 0.225, 0.75), (0.25, 0.4, 0.6), (1.0, 0.1, 0.3)):
        bed = jf.Bed(depth=0.05, width0=0.025, height0=height0, weight=7.0, wall_friction=mu_w)
        expected = [ref.force(model, w, 0.05, 0.025, height0, 7.0, mu_w, kappa) for w in widths]
        np.testing.assert_allclose(jf.base_force(model, widths, bed, kappa), expected, rtol=1e-12)


def test_eq_17_follows_from_eq_16():
    """Eq. 16 evaluated term by term (Eqs. 8, 11, 15, 1) equals Eq. 17: the mu of Eq. 8 cancels the
    1/mu of Eq. 15, and 2 W0 H0 (1 + D0/W) = 2 W0 H0 (W + D0) / W gives the prefactor of Eq. 17."""
    rho_eta_g = WEIGHT / (W0 * D0 * H0)
    for w in (0.025, 0.05, 0.1, 0.2):
        h = H0 * W0 / w
        lam = w * D0 / (2 * (w + D0) * KAPPA * MU_W)
        sigma_base = rho_eta_g * lam * (1 - math.exp(-h / lam))                                    # Eq. 1
        f_wall = rho_eta_g * D0 / MU_W * (W0 * H0 - w * lam * (1 - math.exp(-h / lam)))            # Eq. 15
        a_wall = 2 * W0 * H0 * (1 + D0 / w)                                                        # Eq. 11
        eq16 = MU_W * f_wall / (a_wall * sigma_base)                                               # Eq. 16
        assert ref.kappa_tilde(w, D0, W0, H0, lam) == pytest.approx(eq16, rel=1e-12)             # Eq. 17
        assert float(jf.dynamic_kappa(w, BED, lam)) == pytest.approx(eq16, rel=1e-12)
        # and Eq. 10 (A_wall = 2 (W0 H0 + D0 H)) is Eq. 11
        assert 2 * (W0 * H0 + D0 * h) == pytest.approx(a_wall, rel=1e-12)


def test_the_two_readings_and_their_bounds():
    """lambda < lambda~_consistent < 2 lambda at every W, lambda~_literal = lambda~_consistent / mu_w,
    so that for the same kappa both dynamic models carry more weight on the base than the classical
    one; for mu_w = 1 the readings coincide."""
    widths = np.geomspace(0.01, 1.0, 50)
    for mu_w in (0.25, 0.5, 1.0):
        bed = jf.Bed(depth=D0, width0=W0, height0=H0, weight=WEIGHT, wall_friction=mu_w)
        static = jf.decay_length(widths, D0, KAPPA, mu_w)
        consistent = jf.model_decay_length("dynamic-consistent", widths, bed, KAPPA)
        literal = jf.model_decay_length("dynamic-literal", widths, bed, KAPPA)
        assert np.all(static < consistent) and np.all(consistent < 2 * static)
        np.testing.assert_allclose(literal, consistent / mu_w, rtol=1e-12)
        classical = jf.base_force("classical", widths, bed, KAPPA)
        assert np.all(jf.base_force("dynamic-consistent", widths, bed, KAPPA) > classical)
        assert np.all(jf.base_force("dynamic-literal", widths, bed, KAPPA) >= jf.base_force(
            "dynamic-consistent", widths, bed, KAPPA) * (1 - 1e-12))
        assert np.all(jf.dynamic_kappa(widths, bed, static) > 0)


def test_the_self_consistent_fixed_point_has_no_free_parameter():
    for c in (0.25, 0.5, 1.0, 2.0, 3.0):
        assert jf.fixed_point_height_ratio(c) is None
    # phi(x) = x / (1 - e^-x) - 1 stays below x / c for c <= 1 (so no root) ...
    x = np.geomspace(1e-6, 60, 2000)
    phi = x / -np.expm1(-x) - 1
    assert np.all(phi < x)
    # ... and for 1 < c < 2 the root depends on c alone.
    for c in (1.2, 1.5, 1.9):
        root = jf.fixed_point_height_ratio(c)
        assert root / (1 - math.exp(-root)) - 1 == pytest.approx(root / c, rel=1e-9)


def test_small_height_over_decay_is_computed_without_cancellation():
    # x / (1 - e^-x) - 1 = x/2 + x^2/12 - ... ; at x = 1e-9 the naive form loses every digit.
    assert float(jf._excess(1e-9)) == pytest.approx(5e-10, rel=1e-6)
    assert float(jf._excess(2.0)) == pytest.approx(2 / (1 - math.exp(-2)) - 1, rel=1e-14)


def _synthetic_points(model, kappa, noise, seed, bed=BED, n=30):
    rng = np.random.default_rng(seed)
    widths = np.linspace(0.025, 0.25, n)
    exact = np.array([ref.force(model, w, bed.depth, bed.width0, bed.height0, bed.weight, bed.wall_friction, kappa)
                      for w in widths])
    return widths, exact * (1 + noise * rng.standard_normal(n))


@pytest.mark.parametrize("model", jf.MODELS)
def test_fit_recovers_kappa_from_noise_free_data(model):
    widths, forces = _synthetic_points(model, 0.31, 0.0, 0)
    fit = jf.fit_kappa(model, [(BED, widths, forces)])
    assert fit.kappa == pytest.approx(0.31, rel=1e-8)
    assert fit.rms_rel < 1e-9 and not fit.at_bound


@pytest.mark.parametrize("model", jf.MODELS)
def test_fit_uncertainty_has_sensible_coverage(model):
    """Over many noise seeds, |kappa_fit - kappa_true| <= sigma in about 68 % of the fits, and
    <= 2 sigma in about 95 % (binomial scatter for 120 seeds is +-4 %)."""
    seeds = range(120)
    within1 = within2 = 0
    for seed in seeds:
        widths, forces = _synthetic_points(model, KAPPA, 0.03, seed)
        fit = jf.fit_kappa(model, [(BED, widths, forces)])
        assert np.isfinite(fit.kappa_err) and fit.kappa_err > 0
        within1 += abs(fit.kappa - KAPPA) <= fit.kappa_err
        within2 += abs(fit.kappa - KAPPA) <= 2 * fit.kappa_err
    assert 0.56 <= within1 / len(seeds) <= 0.80
    assert within2 / len(seeds) >= 0.88


def test_joint_fit_of_beds_with_different_depths_recovers_one_kappa():
    beds = [jf.Bed(depth=d, width0=0.025, height0=0.7, weight=5.0 * d / 0.025, wall_friction=0.5)
            for d in (0.025, 0.05, 0.1)]
    points = []
    for k, bed in enumerate(beds):
        widths, forces = _synthetic_points("dynamic-consistent", 0.27, 0.02, 100 + k, bed)
        points.append((bed, widths, forces))
    fit = jf.fit_kappa("dynamic-consistent", points, names=("a", "b", "c"))
    assert fit.n_points == 90 and fit.label == "joint (3 sets)"
    assert abs(fit.kappa - 0.27) < 4 * fit.kappa_err
    assert fit.kappa_err < 0.01


def test_a_single_point_has_no_uncertainty_and_data_above_the_weight_hit_the_bound():
    one = jf.fit_kappa("classical", [(BED, np.array([0.1]), np.array([2.0]))])
    assert math.isnan(one.kappa_err) and one.rms_rel < 1e-9
    above = jf.fit_kappa("classical", [(BED, np.array([0.1, 0.2]), np.array([5.5, 5.6]))])
    assert above.at_bound and math.isnan(above.kappa_err)
