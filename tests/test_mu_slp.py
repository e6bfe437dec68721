"""The frequency-free lower bound of real μ by sequential linear programs (ifl_nb.mu.slp).

Checked against the closed loop written out independently (tests/referee.py): the Δ it
returns puts a pole on the imaginary axis at its frequency, and its ‖Δ‖∞ is no larger than
the smallest destabilising scale a ray search of the parameter box finds.
"""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from referee import abcd, alpha, referee_margin

from ifl_nb.mu import robust_stability
from ifl_nb.mu.analysis import Resolvent, default_grid, real_crossing
from ifl_nb.mu.problems import random_modal_lft
from ifl_nb.mu.slp import exact_crossing, slp_crossing

N = 6  # random_modal_lft(6, 5, seed=1): real μ peaks at 0.18 rad/s, not at ω = 0


@pytest.fixture(scope="module")
def problem():
    sys = random_modal_lft(N, 5, seed=1)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        res = robust_stability(sys, [[-1, 0]] * N, default_grid(sys, 60))
    return sys, res


def _pole_on_axis(sys, delta, omega):
    a, b, c, d = abcd(sys)
    acl = a + b @ delta @ np.linalg.solve(np.eye(len(delta)) - d @ delta, c)
    p = np.linalg.eigvals(acl)
    return p[np.argmin(np.abs(p - 1j * omega))]


def test_slp_moves_off_the_vertices_and_beats_the_vertex_crossing(problem):
    sys, _ = problem
    blk = [[-1, 0]] * N
    res = Resolvent.of(sys)
    # the vertex crossing search from the all-ones direction near the peak
    lam0, w0, q0 = real_crossing(sys, blk, np.eye(N, dtype=complex), 0.18)
    assert lam0 > 0
    q = np.real(np.diag(q0))
    start = exact_crossing(res, q / np.abs(q).max(), w0, lam0)
    assert start is not None and start.lam == pytest.approx(lam0, rel=1e-9)
    assert np.all(np.abs(start.q) == 1.0)  # a vertex
    out = slp_crossing(res, start)
    assert out.lam > start.lam * (1 + 1e-4)
    assert np.any(np.abs(out.q) < 1 - 1e-6)  # a parameter inside its interval
    delta = np.diag(out.q / out.lam)
    pole = _pole_on_axis(sys, delta, out.omega)
    assert abs(pole.real) < 1e-8 and pole.imag == pytest.approx(out.omega, rel=1e-8)
    # just inside the scale the loop is stable, just outside it is not (the crossing is real)
    assert alpha(sys, np.diag(delta) * (1 - 1e-3)) < 0 <= alpha(sys, np.diag(delta) * (1 + 1e-3))


def test_robust_stability_lower_bound_beats_the_ray_referee(problem):
    """The margin's upper end (1/μ_lower) is no larger than the referee's ray search, and
    its Δ is verified on the closed loop."""
    sys, r = problem
    ref = referee_margin(sys, N, 200)
    assert r.margin_upper <= ref * (1 + 1e-9)
    pole = _pole_on_axis(sys, np.asarray(r.delta), r.critical_frequency)
    assert abs(pole.real) < 1e-8 * max(1.0, r.critical_frequency)
    assert abs(pole.imag - r.critical_frequency) < 1e-8 * max(1.0, r.critical_frequency)
    assert np.max(np.abs(np.diag(np.asarray(r.delta)))) == pytest.approx(r.margin_upper)


def test_the_covering_peaks_raise_the_lower_bound_of_a_coarse_grid(monkeypatch):
    """16 real parameters (no vertex proofs) on an 8-point grid: the covering's
    full-accuracy lower bounds at its upper-bound maxima start the sequential-LP search,
    which finds a smaller destabilising Δ than the grid's starts, at another mode; the Δ
    is verified on the closed loop written out independently (tests/referee.py)."""
    import ifl_nb.mu.analysis as an

    sys = random_modal_lft(16, 10, seed=2)
    om = default_grid(sys, 8)
    found = {}
    for k in (0, an.COVER_LOWER_PEAKS):
        monkeypatch.setattr(an, "COVER_LOWER_PEAKS", k)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            found[k] = robust_stability(sys, [[-1, 0]] * 16, om, certify=True)
    off, on = found[0], found[an.COVER_LOWER_PEAKS]
    assert on.axis_certified and off.axis_certified
    assert on.mu_lower > off.mu_lower * 1.05
    assert on.mu_lower <= on.mu_upper
    delta = np.asarray(on.delta)
    assert np.max(np.abs(np.diag(delta))) == pytest.approx(on.margin_upper, rel=1e-9)
    pole = _pole_on_axis(sys, delta, on.critical_frequency)
    assert abs(pole.real) < 1e-8 and pole.imag == pytest.approx(on.critical_frequency, rel=1e-8)
    # just inside its scale the loop is stable: the crossing is the first one on that ray
    assert alpha(sys, np.diag(delta) * (1 - 1e-3)) < 0 <= alpha(sys, np.diag(delta) * (1 + 1e-3))
    # one row per frequency: the re-solved peaks do not duplicate their points
    assert np.unique(on.omega).size == on.omega.size
