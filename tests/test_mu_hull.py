"""Vertex zero exclusion (``ifl_nb.mu.hull``) against independent truth.

- Two real scalars: real μ in closed form (``det(I - M diag(x, y)) = 0`` is one complex
  equation in two real unknowns: a quadratic in ``x``), so a proof must succeed just above
  it and can never succeed just below.
- Intervals: every leaf box's vertex values, computed from ``M(jω)`` directly
  (``tests/referee.py``), lie strictly on one side of a line through 0 at frequencies
  sampled inside the proof's interval, and not just outside it.
- The certified analysis against the ray referee (``tests/referee.py``) on a 6-parameter
  problem where the D,G box proofs alone left the margin interval 150 % wide.
"""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from cases import lifting_body_pitch_cut
from referee import abcd as state_matrices
from referee import alpha, referee_margin, separated, square_margin, vertex_values

from ifl_nb.frequency import freqresp
from ifl_nb.mu import robust_stability
from ifl_nb.mu.hull import arc_gap, hull_proof, hull_prove
from ifl_nb.mu.hull import vertex_values as hull_vertex_values
from ifl_nb.mu.problems import random_modal_lft


def exact_real_mu_2(m: np.ndarray) -> float:
    """Real μ of a complex 2 × 2 matrix for two real scalars, in closed form.

    ``1 - m11 x - m22 y + det(M) x y = 0``: ``y = (1 - m11 x) / (m22 - det(M) x)`` is real
    exactly where ``Im[(1 - m11 x) conj(m22 - det(M) x)] = 0``, a quadratic in ``x``.
    """
    m11, m22, dm = m[0, 0], m[1, 1], np.linalg.det(m)
    q2 = (m11 * np.conj(dm)).imag
    q1 = -(np.conj(dm) + m11 * np.conj(m22)).imag
    q0 = np.conj(m22).imag
    best = np.inf
    for x in np.roots([q2, q1, q0]):
        if abs(x.imag) > 1e-12 * max(1.0, abs(x)):
            continue
        x = x.real
        y = (1 - m11 * x) / (m22 - dm * x)
        best = min(best, max(abs(x), abs(y.real)))
    return 0.0 if not np.isfinite(best) else 1.0 / best


def test_vertex_values_are_the_determinants():
    rng = np.random.default_rng(3)
    m = rng.normal(size=(4, 4)) + 1j * rng.normal(size=(4, 4))
    centre, radius = rng.uniform(-1, 1, 4), rng.uniform(0.1, 1, 4)
    got = hull_vertex_values(m, centre[None], radius[None])[0]
    assert np.allclose(got, vertex_values(m, centre, radius), rtol=1e-12, atol=1e-12)


@pytest.mark.parametrize("seed", range(12))
def test_two_real_scalars_proven_just_above_exact_mu_and_never_below(seed):
    rng = np.random.default_rng(seed)
    mu = 0.0
    while mu == 0.0:  # (no real singular Δ at all for some matrices)
        m = rng.normal(size=(2, 2)) + 1j * rng.normal(size=(2, 2))
        mu = exact_real_mu_2(m)
    above = hull_prove(m, mu * 1.01, max_nodes=4000)
    assert above.proven
    # its leaves tile the box |δ| ≤ 1/β (volumes add up, all inside)
    vol = np.prod(2 * above.radii, axis=1).sum()
    assert vol == pytest.approx((2 / (mu * 1.01)) ** 2, rel=1e-12)
    assert np.all(np.abs(above.centres) + above.radii <= 1 / (mu * 1.01) * (1 + 1e-12))
    # below: a singular Δ lies inside the box, no partition can exclude it
    assert not hull_prove(m, mu * 0.99, max_nodes=4000).proven


@pytest.fixture(scope="module")
def six():
    sys = random_modal_lft(6, 5, seed=1)
    return sys, state_matrices(sys)


def test_the_interval_of_a_proof_holds_inside_and_ends_where_it_fails(six):
    """6 parameters, claim 0.24 % above the analysis's lower bound (peak near the
    0.1 rad/s mode): the proof at 0.1 rad/s holds from 0 to just below a second mode; at
    sampled frequencies inside, every leaf's vertex values are separated from 0; 1 % past
    the upper end, some leaf's are not (the interval is not cut short by the test)."""
    _, abcd = six
    proof, res = hull_proof(abcd, 0.1, 0.0836, 5e-3)
    assert proof is not None and res.proven
    lo, hi = proof.interval()
    assert lo <= 0.1 < hi < np.inf
    ws = np.r_[np.linspace(lo, hi, 160)[1:-1], hi * (1 - 1e-4)]
    for mk in freqresp(abcd, ws, method="direct"):
        assert all(separated(vertex_values(mk, c, r)) for c, r in proof.leaves)
    mk = freqresp(abcd, [hi * 1.01], method="direct")[0]
    assert not all(separated(vertex_values(mk, c, r)) for c, r in proof.leaves)


def test_a_claim_below_a_destabilising_delta_is_refused(six):
    """Below the size of a destabilising Δ the proof is refused at every frequency (budget
    spent, or a vertex whose closed loop is unstable), whatever the vertex values there."""
    sys, abcd = six
    delta = np.full(6, 1.0 / 0.0830)
    # check the premise independently: some vertex of the box |δ| ≤ 1/0.0830 destabilises
    verts = [np.where(np.array(s) > 0, 1.0, -1.0) * delta for s in np.ndindex(*(2,) * 6)]
    assert max(alpha(sys, v) for v in verts) > 0
    for w in (0.0, 0.05, 0.1, 0.5, 2.0):
        proof, _ = hull_proof(abcd, w, 0.0830, 5e-3, max_nodes=500)
        assert proof is None


def test_arc_gap_matches_the_separation_test():
    rng = np.random.default_rng(5)
    for _ in range(200):
        k = rng.integers(2, 9)
        f = rng.normal(size=k) + 1j * rng.normal(size=k)
        f = f * np.exp(1j * rng.uniform(0, 2 * np.pi))
        if abs(arc_gap(f) - np.pi) < 1e-9:
            continue
        assert (arc_gap(f) > np.pi) == separated(f)


def test_six_parameters_certified_within_one_percent_of_the_referee():
    """``random_modal_lft(6, 5, seed=2)``: with the D,G box proofs alone the certified
    margin interval was [9.75, 24.39] (150 % wide, 40 s); the vertex proofs close it to
    ``cert_tol`` and every tile is checked from M(jω) at sampled frequencies."""
    sys = random_modal_lft(6, 5, seed=2)
    res = robust_stability(sys, [[-1, 0]] * 6, certify=True, cert_tol=5e-3)
    assert res.axis_certified
    assert res.margin_upper / res.margin_lower - 1 <= 0.01
    ref = referee_margin(sys, 6, samples=200)
    assert res.margin_lower <= ref * (1 + 1e-9)
    assert res.margin_upper <= ref * (1 + 2e-3)
    # the destabilising Δ at the upper end is real: past it the loop is unstable
    delta = np.diag(res.delta).real
    assert alpha(sys, delta * (1 + 1e-4)) > 0
    a = state_matrices(sys)
    rng = np.random.default_rng(2)
    kinds = {dr if isinstance(dr, str) else "dg" for (_, _, dr, _) in res.interval_scalings}
    assert "hull" in kinds
    for (lo, hi, beta), (w0, _, dr, boxes) in zip(
        res.intervals, res.interval_scalings, strict=True
    ):
        assert beta <= res.mu_upper * (1 + 1e-12)
        if not isinstance(dr, str):
            continue
        # the leaves reach the edge of the box |δ| ≤ 1/β, and no further
        edge = max(np.max(np.abs(c) + r) for c, r in boxes)
        assert edge == pytest.approx(1 / beta, rel=1e-12)
        top = hi if np.isfinite(hi) else 1e3
        ws = np.r_[w0, lo + (top - lo) * rng.random(20), np.geomspace(max(lo, 1e-3), top, 20)]
        for mk in freqresp(a, ws, method="direct"):
            assert all(separated(vertex_values(mk, c, r)) for c, r in boxes)


def test_a_peak_at_infinite_frequency_is_found_and_certified():
    """``random_modal_lft(2, 3, seed=2)``: μ peaks at ω = ∞, where ``I - D Δ`` turns
    singular (the loop is ill-posed and a pole passes through infinity).  The lower bound
    of the grid and ω = 0 was 0.1169; the vertex proof refused the covering's target above
    it (a vertex loop is unstable), and the covering spent its budget uncertified.  With
    ω = ∞ evaluated the margin interval is certified within ``cert_tol``; the Δ is checked
    from the state-space data directly."""
    sys = random_modal_lft(2, 3, seed=2)
    res = robust_stability(sys, [[-1, 0]] * 2, certify=True, cert_tol=5e-3)
    assert res.axis_certified
    assert np.isinf(res.critical_frequency) and np.isinf(res.closed_loop_pole.real)
    delta = np.diag(res.delta).real
    d = np.asarray(sys.D, float)
    assert abs(np.linalg.det(np.eye(2) - d @ np.diag(delta))) < 1e-10
    assert np.max(np.abs(delta)) == pytest.approx(res.margin_upper, rel=1e-9)
    # just past it the loop is unstable (the pole is back from infinity), just short stable
    assert alpha(sys, delta * (1 + 1e-3)) > 0
    assert alpha(sys, delta * 0.99) < 0
    assert res.margin_upper / res.margin_lower - 1 <= 0.01
    ref = referee_margin(sys, 2, samples=300)
    assert res.margin_lower <= ref * (1 + 1e-9)
    assert res.margin_upper <= ref * (1 + 2e-3)


def test_the_lifting_body_two_parameter_cut_is_certified_by_vertex_proofs():
    """A problem we did not generate: two pitch-loop parameters of the lifting body
    (``tests/test_mu_boxcover.py`` has it with the D,G boxes), whose destabilising Δ is a
    vertex of the box.  With the vertex proofs the certified margin interval is within
    ``cert_tol`` and brackets the referee's destabilising scale."""
    part = lifting_body_pitch_cut()
    r = part.real
    assert part.n_pairs == 2 and r.axis_certified
    assert any(isinstance(x[2], str) for x in r.interval_scalings)
    lo, hi = square_margin(part.T11)
    assert r.margin_lower <= hi * (1 + 1e-12)
    assert r.margin_upper <= hi * (1 + 1e-3)
    # (the covering aims at the lower bound × (1 + cert_tol): the width is cert_tol)
    assert r.margin_upper / r.margin_lower - 1 <= 0.01 * (1 + 1e-9)
    assert abs(r.closed_loop_pole.real) < 1e-6


@pytest.mark.parametrize("n", [1, 3, 6, 9])
def test_sub_box_vertex_values_by_the_transform_equal_the_determinants(n):
    """The vertex values of any sub-box, from the coefficients of det(I - M diag(δ)) (one
    transform of the whole box's vertex values), equal the determinants computed directly
    (tests/referee.py); the rounding bound returned covers the difference; the Hadamard
    bounds equal the column-norm products of the vertex matrices."""
    from ifl_nb.mu.hull import _Multiaffine

    rng = np.random.default_rng(n)
    m = rng.standard_normal((n, n)) + 1j * rng.standard_normal((n, n))
    big = rng.uniform(0.5, 2.0, n)
    poly = _Multiaffine(m, big)
    c = rng.uniform(-0.4, 0.4, (7, n)) * big
    r = np.minimum(rng.uniform(0.01, 0.6, (7, n)) * big, big - np.abs(c))
    f, scale, err = poly.values(c, r)
    for k in range(len(c)):
        ref = vertex_values(m, c[k], r[k])
        assert np.abs(f[k] - ref).max() <= err[k] + 1e-13 * np.abs(ref).max()
        assert np.abs(f[k] - ref).max() <= 1e-12 * np.abs(ref).max()
        v = c[k] + r[k] * np.array(list(itertools.product((-1.0, 1.0), repeat=n)))
        cols = np.linalg.norm(np.eye(n)[None] - m[None] * v[:, None, :], axis=1)
        np.testing.assert_allclose(scale[k], np.prod(cols, axis=1), rtol=1e-12)
