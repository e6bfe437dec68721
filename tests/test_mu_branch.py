"""Branch and bound on the real blocks (ifl_nb.mu.branch) against an exact real μ.

The independent truth: for real scalar blocks at a fixed frequency, ``det(I - M Δ)`` is
affine in each δ_i, and the smallest destabilising box is reached with at most two δ_i
inside their interval (two real equations, Re and Im of the determinant).  Enumerating the
2-faces of the box — every pair (i, j), every sign pattern of the others — and solving the
bilinear ``a + b δ_i + c δ_j + e δ_i δ_j = 0`` on each, with bisection on the box size,
gives real μ exactly for a few blocks.  (Checked in development against 3000 random local
searches: none found a zero in a box 5 % smaller.)
"""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from ifl_nb.frequency import freqresp
from ifl_nb.mu import mussv, prove_mu_below, robust_stability
from ifl_nb.mu.branch import check_leaf
from ifl_nb.mu.problems import random_modal_lft
from ifl_nb.mu.structure import parse_blk


def _face_zero(m, k, faces):
    """A zero of det(I - M diag(δ)) on a 2-face of the box |δ_i| ≤ k, or None."""
    n = m.shape[0]
    nf = len(faces)
    base = np.zeros((nf, n))
    ii = np.array([f[0] for f in faces])
    jj = np.array([f[1] for f in faces])
    for t, (_, _, rest, s) in enumerate(faces):
        base[t, rest] = k * s
    dets = []
    for di, dj in ((0, 0), (1, 0), (0, 1), (1, 1)):
        dd = base.copy()
        dd[np.arange(nf), ii] = di
        dd[np.arange(nf), jj] = dj
        dets.append(np.linalg.det(np.eye(n)[None] - m[None] * dd[:, None, :]))
    a = dets[0]
    b = dets[1] - dets[0]
    c = dets[2] - dets[0]
    e = dets[3] - dets[1] - dets[2] + dets[0]
    # δ_i = -(a + c x)/(b + e x) is real  <=>  Im[(a + c x) conj(b + e x)] = 0, x = δ_j
    q0 = (a * b.conj()).imag
    q1 = (a * e.conj()).imag + (c * b.conj()).imag
    q2 = (c * e.conj()).imag
    disc = q1**2 - 4 * q2 * q0
    for sg in (1.0, -1.0):
        with np.errstate(all="ignore"):
            x = np.where(
                np.abs(q2) > 0, (-q1 + sg * np.sqrt(np.maximum(disc, 0))) / (2 * q2), -q0 / q1
            )
            y = -(a + c * x) / (b + e * x)
        good = (disc >= 0) & np.isfinite(x) & (np.abs(x) <= k) & (np.abs(y.real) <= k)
        good &= np.abs(y.imag) <= 1e-8 * (1 + np.abs(y))
        if good.any():
            return True
    return False


def exact_real_mu(m):
    """Real μ of M (scalar real blocks, complex M) by 2-face enumeration and bisection."""
    n = m.shape[0]
    faces = [
        (i, j, [r for r in range(n) if r not in (i, j)], np.array(s))
        for i, j in itertools.combinations(range(n), 2)
        for s in itertools.product((-1.0, 1.0), repeat=n - 2)
    ]
    hi = 1.0 / np.linalg.norm(m, 2)  # a box this small holds no zero
    while not _face_zero(m, hi, faces):
        hi *= 1.5
        assert hi < 1e6, "no zero found: real mu is 0"
    lo = hi / 1.5
    for _ in range(45):
        mid = 0.5 * (lo + hi)
        if _face_zero(m, mid, faces):
            hi = mid
        else:
            lo = mid
    return 1.0 / hi


N = 5
BLK = [[-1, 0]] * N


@pytest.fixture(scope="module")
def plant():
    return random_modal_lft(N, nmodes=8, seed=1)


@pytest.fixture(scope="module")
def m_gap(plant):
    """The frequency response at 0.093 rad/s, where the D,G bound is 3× real μ."""
    return freqresp((plant.A, plant.B, plant.C, plant.D), [0.09302], method="direct")[0]


@pytest.fixture(scope="module")
def mu_gap(m_gap):
    """Exact real μ at that frequency (shared by the tests that compare with it)."""
    return exact_real_mu(m_gap)


# 20 frequencies over the plant's modes: the D,G gap (peak at 0.093 rad/s, found by the peak
# refinement) is as large as on a 60-point grid (the same bounds to 1e-4)
OMEGA = np.logspace(-1.3, 2.3, 20)


@pytest.fixture(scope="module")
def plain(plant):
    """robust_stability without branch and bound (shared by the tests below)."""
    return robust_stability(plant, BLK, omega=OMEGA)


def test_exact_reference_is_a_zero_and_below_dg(m_gap, mu_gap):
    mu = mu_gap
    bnd, _ = mussv(m_gap, BLK)
    assert bnd[1] <= mu * (1 + 1e-6)  # our lower bound is a lower bound of the truth
    assert bnd[0] > 2.0 * mu  # the precondition of the next tests: D,G far above real μ


def test_proof_just_above_exact_mu(m_gap, mu_gap):
    mu = mu_gap
    beta = 1.02 * mu
    res = prove_mu_below(m_gap, BLK, beta, max_nodes=5000)
    assert res.proven and res.reason == "proven"
    st = parse_blk(BLK)
    mp = st.pad(m_gap)
    # every leaf's certificate re-checked, and the leaves tile the whole box |δ| ≤ 1/β
    assert all(check_leaf(st, mp, beta, leaf) for leaf in res.leaves)
    vol = sum(np.prod(2 * leaf.radius) for leaf in res.leaves)
    assert vol == pytest.approx((2 / beta) ** N, rel=1e-12)
    lo = np.min([leaf.centre - leaf.radius for leaf in res.leaves], axis=0)
    hi = np.max([leaf.centre + leaf.radius for leaf in res.leaves], axis=0)
    np.testing.assert_allclose(lo, -1 / beta, rtol=1e-12)
    np.testing.assert_allclose(hi, 1 / beta, rtol=1e-12)


def test_no_proof_below_exact_mu(m_gap, mu_gap):
    mu = mu_gap
    beta = 0.98 * mu
    res = prove_mu_below(m_gap, BLK, beta, max_nodes=400)
    assert not res.proven
    # the lower-bound search inside the boxes finds the destabilising Δ of the box
    assert res.reason == "destabilising"
    delta = np.diag(res.delta).real
    assert np.abs(delta).max() <= 1 / beta * (1 + 1e-9)
    assert 1 / np.abs(delta).max() <= mu * (1 + 1e-6)  # and it is no better than the truth
    sv = np.linalg.svd(np.eye(N) - m_gap @ np.diag(delta), compute_uv=False)
    assert sv[-1] <= 1e-8 * sv[0]
    # without the search the budget runs out (the search above found Δ in its first box:
    # 100 boxes without it are already 100 times that)
    res = prove_mu_below(m_gap, BLK, beta, max_nodes=100, search_every=0)
    assert not res.proven and res.reason == "budget"


def test_mixed_structure_sound_and_root_proof():
    rng = np.random.default_rng(3)
    m = rng.standard_normal((5, 5)) + 1j * rng.standard_normal((5, 5))
    blk = [[-1, 0], [-1, 0], [-1, 0], [1, 0], [1, 0]]
    bnd, _ = mussv(m, blk)
    root = prove_mu_below(m, blk, 1.001 * bnd[0], max_nodes=10)
    assert root.proven and root.nodes == 1
    # the lower bound's Δ is destabilising: nothing below it can ever be proven
    assert not prove_mu_below(m, blk, 0.99 * bnd[1], max_nodes=300).proven
    # the complex blocks keep their whole ball: every leaf of a proof certifies it
    res = prove_mu_below(m, blk, 0.5 * (bnd[0] + bnd[1]), max_nodes=3000)
    st = parse_blk(blk)
    assert all(check_leaf(st, st.pad(m), res.beta, leaf) for leaf in res.leaves)


def test_prove_rejects_wrong_shape():
    with pytest.raises(ValueError, match="prove_mu_below"):
        prove_mu_below(np.eye(3), BLK, 1.0)


def test_robust_stability_gap_closed(plant, plain):
    om = OMEGA
    assert plain.branch is None
    assert plain.mu_upper > 1.3 * plain.mu_lower  # D,G alone: a large gap here
    rs = robust_stability(plant, BLK, omega=om, bnb_gap=0.02)
    assert rs.branch is not None and rs.branch.reached
    assert (rs.mu_upper - rs.mu_lower) / rs.mu_upper <= 0.02 + 1e-12
    assert rs.mu_lower == pytest.approx(plain.mu_lower, rel=1e-9)
    assert rs.mu_upper == pytest.approx(rs.branch.beta, rel=1e-12)
    # soundness against the exact real μ at the frequencies whose bound was lowered
    for w in rs.branch.omega[rs.branch.omega > 0][:4]:
        m = freqresp((plant.A, plant.B, plant.C, plant.D), [w], method="direct")[0]
        assert exact_real_mu(m) <= rs.mu_upper
    with pytest.raises(ValueError, match="bnb_gap"):
        robust_stability(plant, BLK, omega=om, bnb_gap=1.5)


def test_branch_raises_a_weak_lower_bound(plant, plain):
    """Given half the lower bound, the box search finds a destabilising Δ and raises it."""
    from ifl_nb.mu import closed_loop_poles
    from ifl_nb.mu.analysis import _branch_peak

    st = parse_blk(BLK)
    a, b, c, d = (np.asarray(x, float) for x in (plant.A, plant.B, plant.C, plant.D))
    m0 = d - c @ np.linalg.solve(a, b)
    b_all = plain.bounds.copy()
    weak = 0.5 * plain.mu_lower
    summary, better = _branch_peak(st, (a, b, c, d), m0, plain.omega, b_all, weak, 0.02, 300)
    assert better is not None
    w, val, delta = better
    assert weak < val <= plain.mu_upper * (1 + 1e-9)
    dd = st.unpad_delta(delta)
    assert np.abs(dd).max() == pytest.approx(1 / val, rel=1e-9)
    # closing the loop with it puts a pole on the imaginary axis at w
    poles = closed_loop_poles(plant, dd)
    assert np.min(np.abs(poles - 1j * w)) <= 1e-6 * max(1.0, w)
    # and no bound is proven below a destabilising Δ
    assert summary.beta >= val


def test_batched_and_box_by_box_proofs_agree(m_gap, mu_gap, monkeypatch):
    """Structures of 1 x 1 blocks solve their boxes in chunks (stacked Newton); others one
    box at a time.  Forced onto the box-by-box loop, the same problem gives the same
    verdicts at 1.02 and 0.98 x the exact real μ, and both proofs tile the box with leaves
    that re-check."""
    import ifl_nb.mu.branch as br

    st = parse_blk(BLK)
    mp = st.pad(m_gap)
    out = {}
    for batched in (True, False):
        if not batched:
            monkeypatch.setattr(br, "supports", lambda sc: False)
        up = prove_mu_below(m_gap, BLK, 1.02 * mu_gap, max_nodes=5000)
        down = prove_mu_below(m_gap, BLK, 0.98 * mu_gap, max_nodes=400)
        assert up.proven and not down.proven and down.reason == "destabilising"
        assert all(check_leaf(st, mp, up.beta, leaf) for leaf in up.leaves)
        vol = sum(np.prod(2 * leaf.radius) for leaf in up.leaves)
        assert vol == pytest.approx((2 / up.beta) ** N, rel=1e-12)
        out[batched] = up.nodes
    # the same tree up to the order of the solves (a box's scalings may differ slightly)
    assert 0.5 <= out[True] / out[False] <= 2.0
