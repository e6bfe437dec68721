"""Derivatives of the smoothed D,G objective used by the Newton optimiser.

The fast path for structures of 1 × 1 blocks (`_derivatives_unit`) is checked against the
general block-indicator formulas and against central finite differences of the objective
value (which is computed by a separate, derivative-free routine).
"""

import numpy as np
import pytest

from ifl_nb.mu.newton import NewtonDG
from ifl_nb.mu.structure import parse_blk
from ifl_nb.mu.upper import Scalings


@pytest.mark.parametrize(
    "blk",
    [[[-1, 0]] * 7, [[-1, 0]] * 3 + [[1, 0]] * 3, [[1, 0]] * 5],
    ids=["real", "mixed", "complex"],
)
@pytest.mark.parametrize("tau", [1.0, 1e-2])
def test_unit_derivatives_match_general_and_finite_differences(blk, tau):
    rng = np.random.default_rng(len(blk))
    st = parse_blk(blk)
    sc = Scalings(st)
    nd = NewtonDG(sc)
    assert nd.unit
    n = st.n
    m = rng.standard_normal((n, n)) + 1j * rng.standard_normal((n, n))
    p = 0.3 * rng.standard_normal(sc.np)
    val, lmax, grad, hess = nd._derivatives_unit(p, m, tau)
    val_g, _, grad_g, hess_g = nd._derivatives_general(p, m, tau)
    scale = np.abs(hess_g).max()
    assert abs(val - val_g) <= 1e-12 * abs(val_g)
    assert np.abs(grad - grad_g).max() <= 1e-11 * max(np.abs(grad_g).max(), 1.0)
    assert np.abs(hess - hess_g).max() <= 1e-11 * scale
    h = 1e-6
    eye = np.eye(sc.np)
    g_fd = np.array(
        [(nd.value(p + h * e, m, tau)[0] - nd.value(p - h * e, m, tau)[0]) / (2 * h) for e in eye]
    )

    def grad_at(x):
        return nd._derivatives_unit(x, m, tau)[2]

    h_fd = np.array([(grad_at(p + h * e) - grad_at(p - h * e)) / (2 * h) for e in eye])
    assert np.abs(g_fd - grad).max() <= 1e-6 * max(np.abs(grad).max(), 1.0)
    assert np.abs(h_fd - hess).max() <= 1e-5 * scale


def test_newton_reaches_complex_mu_of_three_blocks():
    """Complex μ with ≤ 3 scalar blocks equals the D-scaled σ̄: the optimiser must get there."""
    from ifl_nb.mu import mussv

    rng = np.random.default_rng(7)
    m = rng.standard_normal((3, 3)) + 1j * rng.standard_normal((3, 3))
    st = parse_blk([[1, 0]] * 3)
    nd = NewtonDG(Scalings(st))
    p = np.zeros(nd.np)
    scale = np.linalg.norm(m, 2)
    for tau in (1e-2, 1e-4, 1e-6, 1e-8):
        p, _ = nd.minimize(p, m / scale, tau, use_g=False)
    t = np.exp(p[:3])
    newton_value = np.linalg.norm(t[:, None] * m / t[None, :], 2)
    bnd, _ = mussv(m, [[1, 0]] * 3)
    assert abs(newton_value - bnd[0]) <= 1e-6 * bnd[0]
    assert abs(bnd[0] - bnd[1]) <= 1e-6 * bnd[0]


def test_newton_option_on_a_small_structure():
    """``MussvOptions(newton=True)`` on 3 blocks (where L-BFGS-B is the default): every value
    a certified bound (its own scalings satisfy the D,G inequality), close to L-BFGS-B's;
    a value other than True/False/None is refused."""
    from ifl_nb.frequency import freqresp
    from ifl_nb.mu import MussvOptions, mussv
    from ifl_nb.mu.problems import random_modal_lft
    from ifl_nb.mu.upper import check_lmi

    sys = random_modal_lft(3, 5, seed=1)
    w = np.logspace(-1.5, 2, 25)
    blk = [[-1, 0]] * 3
    fast, info = mussv(sys, blk, omega=w, opts=MussvOptions(newton=True, lower=False))
    ref, _ = mussv(sys, blk, omega=w, opts=MussvOptions(newton=False, lower=False))
    m = freqresp(sys, w)
    for k in range(w.size):
        assert check_lmi(m[k], info.dl[k], info.g[k], (fast[k, 0] * (1 + 1e-9)) ** 2)[1]
    assert np.all(fast[:, 0] <= ref[:, 0] * 1.05)
    assert np.max(fast[:, 0]) == pytest.approx(np.max(ref[:, 0]), rel=5e-3)
    with pytest.raises(ValueError, match="newton"):
        MussvOptions(newton="yes")
