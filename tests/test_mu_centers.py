"""The method of centers for full D/G blocks (ifl_nb.mu.centers)."""

from __future__ import annotations

import numpy as np
import pytest

from ifl_nb.mu import mussv
from ifl_nb.mu.centers import _amat, _Barrier, _Layout, _pencil_max, centers_dg
from ifl_nb.mu.structure import parse_blk
from ifl_nb.mu.upper import Scalings, check_lmi, upper_bound


def test_barrier_derivatives_match_finite_differences():
    rng = np.random.default_rng(0)
    st = parse_blk([[-2, 0], [-1, 0], [2, 0], [1, 1], [-3, 0]])
    n = st.n
    m = (rng.standard_normal((n, n)) + 1j * rng.standard_normal((n, n))) / np.sqrt(n)
    lay = _Layout(st)
    bar = _Barrier(lay, m, 10.0, 1.7)
    x = lay.coords(np.eye(n, dtype=complex), np.zeros((n, n)))
    x[lay.nd :] = 0.05 * rng.standard_normal(lay.ng)
    x[: lay.nd] += 0.05 * rng.standard_normal(lay.nd)
    d, g = lay.dg(x)
    lam = 1.5 * _pencil_max(_amat(m, d, g), d)
    grad, hess = bar.derivatives(x, lam)
    h = 1e-6
    eye = np.eye(lay.nx)
    gfd = np.array([(bar.value(x + h * e, lam) - bar.value(x - h * e, lam)) / (2 * h) for e in eye])
    hfd = np.array(
        [
            (bar.derivatives(x + h * e, lam)[0] - bar.derivatives(x - h * e, lam)[0]) / (2 * h)
            for e in eye
        ]
    )
    assert np.abs(grad - gfd).max() <= 1e-6 * np.abs(gfd).max()
    assert np.abs(hess - hfd).max() <= 1e-6 * np.abs(hfd).max()


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_centers_agree_with_the_scalar_optimiser(seed):
    # scalar blocks only: the (log t, ĝ) optimiser of upper.py (written separately) and the
    # method of centers minimise the same generalised eigenvalue
    rng = np.random.default_rng(seed)
    blk = [[-1, 0]] * 4 + [[1, 0]] * 2 + [[2, 2]]
    st = parse_blk(blk)
    n = st.n
    m = rng.standard_normal((n, n)) + 1j * rng.standard_normal((n, n))
    sc = Scalings(st)
    ref = upper_bound(sc, st.pad(m)).bound
    r = centers_dg(st, st.pad(m), np.eye(n))
    beta = np.sqrt(r.value)
    assert check_lmi(st.pad(m), r.d, r.g, r.value * (1 + 1e-9))[1]
    np.testing.assert_allclose(beta, ref, rtol=1e-5)


def test_repeated_complex_block_gives_the_spectral_radius():
    # δ I (complex, repeated): μ = ρ(M), reached by D scaling with a full D block
    rng = np.random.default_rng(4)
    m = rng.standard_normal((5, 5)) + 1j * rng.standard_normal((5, 5))
    bnd, info = mussv(m, [[5, 0]])
    rho = np.abs(np.linalg.eigvals(m)).max()
    np.testing.assert_allclose(bnd[0], rho, rtol=1e-5)
    assert bnd[0] >= bnd[1]


@pytest.mark.slow
def test_satellite_zero_frequency_bounds_meet():
    # the satellite's T11(0), one real δ per parameter (23 blocks, 15 of them repeated, 45
    # channels): σ̄(T11(0)) ≈ 2100 against μ ≈ 0.25.  L-BFGS-B on (log T, Ĝ) stopped at
    # 1.864 from the Perron start; the method of centers must close the gap to the
    # certified lower bound (measured: 0.2546 against 0.2523)
    from ifl_nb.examples import satellite_rw as sr

    # the exact rotor model at full rank, one parameter per spin-axis component: the
    # ill-conditioned problem these numbers were measured on (not the example's default)
    t11, blk = sr.mu_problem(wheel_model="coupled", vectors="components", rtol=1e-9)
    a, b, c, d = (np.asarray(x, float) for x in (t11.A, t11.B, t11.C, t11.D))
    m0 = d - c @ np.linalg.solve(a, b)
    assert np.linalg.norm(m0, 2) > 1e3
    bnd, info = mussv(m0, blk)
    assert not info.fallback[0]
    assert bnd[1] > 0
    assert bnd[1] <= bnd[0] <= 1.02 * bnd[1]


def test_the_centre_scaling_certifies_the_level_and_holds_on_a_wider_interval():
    """The analytic centre of the scalings certifying β (``centre_scaling``) certifies β
    (LMI checked directly) and stays valid over a wider frequency interval than the D,G
    optimum: checked by evaluating both LMIs on a fine frequency grid around ω0 (not with
    the covering's Hamiltonian test), on a 2-parameter modal problem whose μ is within 1 %
    of the level over a wide band (the covering crept there, 0.2 % of ω per frequency)."""
    from ifl_nb.frequency import freqresp
    from ifl_nb.mu.centers import centre_scaling
    from ifl_nb.mu.problems import random_modal_lft

    sys = random_modal_lft(2, 3, seed=2)
    abcd = tuple(np.asarray(x, float) for x in (sys.A, sys.B, sys.C, sys.D))
    st = parse_blk([[-1, 0]] * 2)
    level = 0.11749  # the covering's target there
    w0 = 0.04
    m0 = freqresp(abcd, [w0], method="direct")[0]
    bnd, info = mussv(m0, [[-1, 0]] * 2)
    assert bnd[0] < level
    d, g = info.dl[0], info.g[0]
    dc, gc = centre_scaling(st, m0, d, g, level)
    assert check_lmi(m0, dc, gc, level**2)[1]
    assert np.allclose(dc, np.diag(np.diag(dc))) and np.allclose(gc, gc.conj().T)

    def reach(dd, gg):
        """Relative half-width of the frequency band around w0 where (dd, gg) certifies."""
        out = []
        for sgn in (1.0, -1.0):
            ws = w0 * (1.0 + sgn * np.geomspace(1e-5, 0.2, 400))
            ok = [check_lmi(mk, dd, gg, level**2)[1] for mk in freqresp(abcd, ws, method="direct")]
            first_bad = ok.index(False) if False in ok else len(ok)
            out.append(abs(ws[max(first_bad - 1, 0)] / w0 - 1.0))
        return min(out)

    assert reach(dc, gc) > 4.0 * reach(d, g)  # measured 8.7x by the Hamiltonian test
    # a scaling that does not certify the level gets no centre
    assert centre_scaling(st, m0, d, g, 0.9 * bnd[0]) is None


def test_a_centre_is_found_from_an_optimum_with_a_huge_g():
    """Where real μ is 0 (the same problem at 0.43 rad/s) the D,G optimum has |G| ~ 1e5,
    outside the default G ball: the centre is still sought from it (the ball is widened to
    hold the start) and certifies the level; its interval is as wide as the start's
    there (measured 7.0e-4 of ω both: the limit is real μ's jump from 0.084 at 0.42 rad/s
    to 0, not the size of G)."""
    from ifl_nb.frequency import freqresp
    from ifl_nb.mu.centers import centre_scaling
    from ifl_nb.mu.problems import random_modal_lft

    sys = random_modal_lft(2, 3, seed=2)
    abcd = tuple(np.asarray(x, float) for x in (sys.A, sys.B, sys.C, sys.D))
    st = parse_blk([[-1, 0]] * 2)
    m0 = freqresp(abcd, [0.43], method="direct")[0]
    bnd, info = mussv(m0, [[-1, 0]] * 2)
    d, g = info.dl[0], info.g[0]
    assert bnd[0] < 1e-3 and np.abs(g).max() > 1e4
    got = centre_scaling(st, m0, d, g, 0.11749)
    assert got is not None
    dc, gc = got
    assert check_lmi(m0, dc, gc, 0.11749**2)[1]
    assert np.allclose(dc, np.diag(np.diag(dc))) and np.all(np.linalg.eigvalsh(dc) > 0)
