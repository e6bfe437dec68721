"""The μ engine on bad or extreme input (hardening issue, item 8): a scale near the
floating-point limits is rescaled (μ is homogeneous), sizes are checked before allocating,
argument errors are ValueErrors naming the argument, a pole on the grid is said plainly, and a
static gain or an empty grid is handled."""

from __future__ import annotations

import control as ct
import numpy as np
import pytest

from ifl_nb.mu import MussvOptions, mussv, robust_stability

M = np.array([[2.0, 2.0], [-1.0, -1.0]])  # rank one: mu = 3 exactly, real or complex
BLK = [[1, 0], [1, 0]]


@pytest.mark.parametrize("scale", [1e155, 1e200, 4e307, 1e-200, 1e-300])
def test_extreme_scales_are_rescaled_and_the_certificates_hold(scale):
    bnd, info = mussv(M * scale, BLK)
    np.testing.assert_allclose(bnd / scale, [3.0, 3.0], rtol=1e-6)
    # the destabilising delta is the one of M * scale: det(I - M Δ) = 0, |Δ| = 1 / lower
    d = info.delta[0]
    assert abs(np.linalg.det(np.eye(2) - (M * scale) @ d)) < 1e-9
    np.testing.assert_allclose(np.max(np.abs(np.diag(d))) * bnd[1], 1.0, rtol=1e-6)


def test_real_blocks_at_extreme_scale():
    rng = np.random.default_rng(8)
    m = rng.normal(size=(3, 3))
    blk = [[-1, 0]] * 3
    ref, _ = mussv(m, blk)
    big, info = mussv(m * 1e160, blk)
    np.testing.assert_allclose(big / 1e160, ref, rtol=1e-6)
    assert np.all(np.isfinite(info.g))


def test_huge_block_is_refused_before_allocating():
    with pytest.raises(ValueError, match="refusing before allocating"):
        mussv(M, [[10**9, 0]])


@pytest.mark.parametrize(
    "kw, word",
    [
        ({"accuracy": -1}, "accuracy"),
        ({"accuracy": float("nan")}, "accuracy"),
        ({"maxiter": 0}, "maxiter"),
        ({"restarts": -2}, "restarts"),
        ({"workers": 1.5}, "workers"),
        ({"polish": -1}, "polish"),
        ({"polish": True}, "polish"),
        ({"upper": False, "lower": False}, "nothing to compute"),
    ],
)
def test_bad_options_are_value_errors_naming_the_argument(kw, word):
    with pytest.raises(ValueError, match=word):
        MussvOptions(**kw)


def test_a_pole_on_an_evaluated_frequency_is_said_plainly():
    sys = ct.ss([[0.0, 1.0], [-1.0, 0.0]], [[0.0], [1.0]], [[1.0, 0.0]], [[0.0]])  # poles ±j
    with pytest.raises(ValueError, match="pole on one of the frequencies"):
        mussv(sys, [[-1, 0]], omega=[0.5, 1.0])


def test_static_gain_and_empty_grid_in_robust_stability():
    g = ct.ss([], [], [], [[0.5, 0.2], [0.1, 0.3]])
    r = robust_stability(g, [[-1, 0], [-1, 0]], [1.0, 2.0])
    exact = 0.5 * (0.8 + np.sqrt(0.04 + 0.08))  # spectral radius of the real 2x2 gain
    assert r.mu_lower == pytest.approx(exact, rel=1e-6)
    assert r.mu_upper == pytest.approx(exact, rel=1e-6)
    s = ct.ss([[-1.0]], [[1.0]], [[1.0]], [[0.0]])
    with pytest.raises(ValueError, match="empty grid"):
        robust_stability(s, [[-1, 0]], [])
    with pytest.raises(ValueError, match="finite"):
        robust_stability(s, [[-1, 0]], [1.0, np.inf])
