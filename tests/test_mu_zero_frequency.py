"""Real μ at zero frequency: a real closed-loop pole crossing through s = 0."""

from __future__ import annotations

import control
import numpy as np
import pytest

from ifl_nb.mu import robust_stability


def test_divergence_boundary_closed_form():
    # x' = (A0 + diag(δ1, δ2)) x, A0 = [[-1, 2], [-1, -3]] (stable).  As the loop
    # z = x, w = Δ z around T11 = (sI - A0)⁻¹ (det(I - T11 Δ) convention):
    # det(A0 + diag(δ1, δ2)) = 5 - 3δ1 - δ2 + δ1δ2 is multilinear, so on the box |δ| ≤ t it
    # first vanishes at a vertex: (t, -t) gives 5 - 2t - t² = 0, t = √6 - 1 (the other
    # vertices need larger t or have no real root).  A Hopf crossing needs trace 0,
    # δ1 + δ2 = 4, i.e. |δ| ≥ 2 > √6 - 1: the real μ peak is 1/(√6 - 1) at ω = 0.
    a0 = np.array([[-1.0, 2.0], [-1.0, -3.0]])
    sys = control.ss(a0, np.eye(2), np.eye(2), np.zeros((2, 2)))
    t_star = np.sqrt(6.0) - 1.0
    # the claim is about ω = 0 (solved apart from the grid): a short grid suffices
    res = robust_stability(sys, [[-1, 0], [-1, 0]], omega=np.logspace(-2, 2, 10))
    assert res.mu_lower == pytest.approx(1.0 / t_star, rel=1e-9)
    assert res.mu_upper >= res.mu_lower
    assert res.critical_frequency == 0.0
    d1, d2 = res.delta_blocks
    assert d1 == pytest.approx(t_star, rel=1e-9) and d2 == pytest.approx(-t_star, rel=1e-9)
    # closing the loop with Δ puts a real pole at s = 0 (independent check)
    poles = np.linalg.eigvals(a0 + np.diag([d1, d2]))
    assert np.min(np.abs(poles)) < 1e-9
    assert abs(res.closed_loop_pole) < 1e-9


def test_repeated_block_zero_frequency():
    # one repeated real δ on both states: det(A0 + δ I) = (δ - 1)(δ - 3) + 2 = δ² - 4δ + 5
    # has no real root, and with δ I the eigenvalues are those of A0 shifted by δ: the real
    # parts -2 + δ cross 0 at δ = 2 with ω = 1 (complex pair), not at ω = 0.  So the
    # zero-frequency check must not report anything above 1/2.
    a0 = np.array([[-1.0, 2.0], [-1.0, -3.0]])
    sys = control.ss(a0, np.eye(2), np.eye(2), np.zeros((2, 2)))
    # ω = 0 is solved apart from the grid: a short grid (ω = 1 not on it) and one refined
    # peak suffice (μ is 0 on the grid, its "peaks" are flat; the crossing search still runs).
    # With the same grid, two independent δ (previous test) report 0.69 > 1/2.
    res = robust_stability(sys, [[-2, 0]], omega=np.logspace(-2, 2, 10), npeaks=1)
    assert res.mu_lower <= 0.5 * (1 + 1e-6)
    assert res.mu_upper >= res.mu_lower


def test_real_matrix_lower_bound_vertices():
    # For a REAL M and real scalar blocks, det(I - M Δ) is real and multilinear: real μ is
    # the largest real positive eigenvalue of M Q over the 2^n sign vertices Q (brute force).
    import itertools

    from ifl_nb.mu import mussv

    rng = np.random.default_rng(0)
    for _ in range(3):
        m = rng.standard_normal((8, 8))
        truth = 0.0
        for s in itertools.product([-1.0, 1.0], repeat=8):
            ev = np.linalg.eigvals(m * np.array(s)[None, :])
            ok = (np.abs(ev.imag) < 1e-10 * np.abs(ev)) & (ev.real > 0)
            if ok.any():
                truth = max(truth, ev.real[ok].max())
        bnd, info = mussv(m, [[-1, 0]] * 8)
        assert bnd[1] <= truth * (1 + 1e-9)
        assert bnd[1] >= 0.95 * truth
        assert bnd[0] >= truth * (1 - 1e-9)
        assert info.det_residual[0] <= info.det_tol
