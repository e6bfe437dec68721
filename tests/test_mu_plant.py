"""μ robust stability of a two-mass-spring plant against an independent parameter search."""

from __future__ import annotations

import control
import numpy as np
import pytest

from ifl_nb.mu import nominal_performance, robust_performance, robust_stability

M1, M2, K0 = 1.0, 1.0, 1.0
VAR = 0.2  # ±20 % on m1, m2 and k
# lead-type controller from the position of mass 2 to the force on mass 1 (u = -K(s) y)
KC = control.tf([0.127, 0.127 * (1.66 + 0.0205), 0.127 * 1.66 * 0.0205], [1, 0.893, 0.193])


def physical_loop(m1, m2, k):
    """Closed loop built directly from the physical parameters (the independent model)."""
    a = np.array(
        [[0, 0, 1, 0], [0, 0, 0, 1], [-k / m1, k / m1, 0, 0], [k / m2, -k / m2, 0, 0]], float
    )
    b = np.array([[0], [0], [1 / m1], [0]])
    c = np.array([[0, 1, 0, 0]])
    return control.feedback(control.ss(a, b, c, 0) * KC, 1)


def lft_t11():
    """Hand-built LFT: w_i = δ_i z_i, with m = m0 (1 + 0.2 δ) and k = k0 (1 + 0.2 δ)."""
    # states x1, x2, v1, v2 ; inputs w1 w2 w3 u ; outputs z1 z2 z3 y
    # spring force on mass 1: -(k0 (x1 - x2) + w3);  m0 a = F - w  and  z = 0.2 (F - w)
    a = np.array([[0, 0, 1, 0], [0, 0, 0, 1], [-K0 / M1, K0 / M1, 0, 0], [K0 / M2, -K0 / M2, 0, 0]])
    bw = np.array([[0, 0, 0], [0, 0, 0], [-1 / M1, 0, -1 / M1], [0, -1 / M2, 1 / M2]])
    bu = np.array([[0], [0], [1 / M1], [0]])
    f1 = np.array([-K0, K0, 0, 0])  # spring force on mass 1 from the states
    cz = VAR * np.vstack([f1, -f1, [K0, -K0, 0, 0]])
    dzw = VAR * np.array([[-1, 0, -1], [0, -1, 1], [0, 0, 0]])
    dzu = VAR * np.array([[1], [0], [0]])
    cy = np.array([[0, 1, 0, 0]])
    ctrl = control.ss(KC)
    ac, bc, cc, dc = (np.asarray(x) for x in (ctrl.A, ctrl.B, ctrl.C, ctrl.D))
    acl = np.block([[a - bu @ dc @ cy, -bu @ cc], [bc @ cy, ac]])
    bcl = np.vstack([bw, np.zeros((ac.shape[0], 3))])
    ccl = np.hstack([cz - dzu @ dc @ cy, -dzu @ cc])
    return control.ss(acl, bcl, ccl, dzw)


def _physical_acl(params):
    """Closed-loop A matrices for a stack of physical parameter sets (N, 3), from the model."""
    ctrl = control.ss(KC)
    ac, bc, cc, dc = (np.asarray(x) for x in (ctrl.A, ctrl.B, ctrl.C, ctrl.D))
    m1, m2, k = params[:, 0], params[:, 1], params[:, 2]
    nc = ac.shape[0]
    a = np.zeros((len(params), 4 + nc, 4 + nc))
    a[:, 0, 2] = a[:, 1, 3] = 1.0
    a[:, 2, 0], a[:, 2, 1] = -k / m1, k / m1
    a[:, 3, 0], a[:, 3, 1] = k / m2, -k / m2
    a[:, 2, 1] -= dc[0, 0] / m1  # u = -(Cc xc + Dc x2) acts on mass 1
    a[:, 2, 4:] = -cc[0][None, :] / m1[:, None]
    a[:, 4:, 1] = bc[:, 0]
    a[:, 4:, 4:] = ac
    return a


def _max_real(params):
    return np.linalg.eigvals(_physical_acl(params)).real.max(axis=1)


def grid_margin(n_edge=13, smax=4.99, nscale=250):
    """Exhaustive search over the surface of the parameter box for the destabilising scale.

    Every direction on a grid of the cube surface is scanned in the scale ``s`` (parameters
    ``p0 (1 + 0.2 s d)``); the smallest scale with a closed-loop pole in the right half plane
    is refined by bisection.
    """
    lin = np.linspace(-1, 1, n_edge)
    d = np.array(np.meshgrid(lin, lin, lin)).reshape(3, -1).T
    d = d[np.max(np.abs(d), axis=1) == 1]
    first = np.full(len(d), np.inf)
    for s in np.linspace(smax / nscale, smax, nscale):
        unstable = _max_real(1 + VAR * s * d) >= 0
        new = unstable & ~np.isfinite(first)
        first[new] = s
    i = int(np.argmin(first))
    lo, hi = first[i] - smax / nscale, first[i]
    for _ in range(50):
        mid = 0.5 * (lo + hi)
        if _max_real((1 + VAR * mid * d[i])[None, :])[0] >= 0:
            hi = mid
        else:
            lo = mid
    return hi, d[i], smax / nscale


@pytest.fixture(scope="module")
def rs():
    t11 = lft_t11()
    assert np.max(t11.poles().real) < 0
    return robust_stability(t11, [[-1, 0]] * 3, omega=np.logspace(-2, 1.5, 120))


def test_lft_matches_physical_model():
    # the LFT closed with a real Δ gives the poles of the physically perturbed loop
    t11 = lft_t11()
    from ifl_nb.mu.analysis import closed_loop_poles

    for d in ([0.3, -0.7, 0.5], [-1, 1, 1]):
        p_lft = np.sort_complex(closed_loop_poles(t11, np.diag(d)))
        p_phys = np.sort_complex(physical_loop(*(1 + VAR * np.array(d))).poles())
        assert np.allclose(p_lft, p_phys, atol=1e-8)


def test_margin_matches_grid_search(rs):
    margin, direction, step = grid_margin()
    assert 1.0 < margin < 4.99  # robust to ±20 %, not to much more
    # certified upper bound: no Δ smaller than 1/μ_upper destabilises
    assert rs.margin_lower <= margin * (1 + 1e-9)
    # the destabilising Δ found is as small as the exhaustive search's (within its grid)
    assert rs.margin_upper <= margin * (1 + 1e-6) + step
    assert rs.margin_upper >= margin * (1 - 1e-6) - 0.02 * margin
    assert rs.mu_upper >= rs.mu_lower


def test_delta_puts_pole_on_axis(rs):
    d = np.array(rs.delta_blocks, float)
    assert np.max(np.abs(d)) == pytest.approx(rs.margin_upper, rel=1e-9)
    poles = physical_loop(*(1 + VAR * d)).poles()
    wc = rs.critical_frequency
    assert np.min(np.abs(poles - 1j * wc)) < 1e-6 * max(wc, 1.0)
    assert abs(rs.closed_loop_pole.real) < 1e-6 * max(wc, 1.0)
    assert rs.closed_loop_pole.imag == pytest.approx(wc, rel=1e-6)


def test_nominal_and_robust_performance():
    t11 = lft_t11()
    # performance channel: from a force disturbance (same input as w3 column) to z3
    sys = control.ss(t11.A, t11.B, t11.C, t11.D)
    # nominal performance of the (1,1) channel from a fine sweep
    npf = nominal_performance(sys, ([0], [0]))
    w = np.logspace(-3, 2, 20000)
    sweep = control.frequency_response(sys, w).magnitude[0, 0].max()
    assert npf.hinf_norm >= sweep * (1 - 1e-9)
    assert npf.hinf_norm == pytest.approx(sweep, rel=1e-3)
    # robust performance: blocks 2,3 real, channel 1 the performance channel; μ_RP ≥ both
    # the bounds compared are peaks, refined off the grid (25 points: the same peaks as 100)
    grid = np.logspace(-2, 1.5, 25)
    rp = robust_performance(sys, [[-1, 0]] * 2, ([0], [0]), omega=grid)
    t11_23 = control.ss(t11.A, t11.B[:, 1:], t11.C[1:], t11.D[1:, 1:])
    rs2 = robust_stability(t11_23, [[-1, 0]] * 2, omega=grid)
    assert rp.mu_upper >= npf.hinf_norm * (1 - 1e-6)
    assert rp.mu_upper >= rs2.mu_lower * (1 - 1e-6)
    assert rp.mu_upper >= rp.mu_lower


def test_grid_accuracy_only_loosens_the_grid_not_the_peak(rs):
    """robust_stability searches at grid_accuracy=1e-3 and evaluates the peaks at full
    accuracy: the peak must match a run at full accuracy everywhere, and the coarse grid
    values are certified bounds no tighter than the full-accuracy ones."""
    t11 = lft_t11()
    w = np.logspace(-2, 1.5, 120)
    exact = robust_stability(t11, [[-1, 0]] * 3, omega=w, grid_accuracy=None)
    assert rs.mu_upper == pytest.approx(exact.mu_upper, rel=1e-6)
    assert rs.mu_lower == pytest.approx(exact.mu_lower, rel=1e-6)
    assert rs.mu_upper == pytest.approx(float(np.max(rs.bounds[:, 0])), rel=1e-12)
    # the full-accuracy grid values: the full-accuracy run's own grid solve is
    # mussv(t11, blk, omega=w) at the default options (not modified afterwards for scalar
    # blocks), so it is not solved a second time
    fine = exact.info.bounds
    coarse = rs.info.bounds[:, 0]
    # both are certified; the full-accuracy value is a local optimum, which a coarse solve
    # can undercut by a little (measured: 2.1e-6 at 1.61 rad/s), never by much
    assert np.all(coarse >= fine[:, 0] * (1 - 1e-5))
    assert np.all(coarse <= fine[:, 0] * (1 + 1e-2))
