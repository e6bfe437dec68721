"""mussv against SLICOT AB13MD (slycot) and the repeated-real-scalar scalings."""

from __future__ import annotations

import numpy as np
import pytest
import slycot  # a dev dependency: missing it is a failure, not a skip

from ifl_nb.mu import mussv


def _ab13md(m, kinds):
    n = m.shape[0]
    itype = np.array([1 if k == "r" else 2 for k in kinds], dtype=int)
    return float(slycot.ab13md(m, np.ones(n, dtype=int), itype)[0])


@pytest.mark.parametrize(
    "n, seed, frac_real",
    [
        (4, 0, 1.0),
        (6, 1, 0.5),
        (8, 2, 1.0),
        (10, 3, 0.3),
        (12, 4, 1.0),
        (15, 5, 0.6),
        (20, 6, 1.0),
        (20, 7, 0.5),
    ],
)
def test_upper_not_above_ab13md(n, seed, frac_real):
    rng = np.random.default_rng(seed)
    m = rng.standard_normal((n, n)) + 1j * rng.standard_normal((n, n))
    kinds = ["r" if rng.random() < frac_real else "c" for _ in range(n)]
    blk = [[-1, 0] if k == "r" else [1, 0] for k in kinds]
    bnd, info = mussv(m, blk)
    ref = _ab13md(m, kinds)
    assert bnd[0] <= ref * (1 + 1e-6)
    assert bnd[1] <= bnd[0]
    assert not info.fallback[0]
    assert info.lmi_residual[0] <= info.lmi_tol


def test_repeated_real_full_scalings():
    # δ I_2 and δ I_3 (repeated reals) versus the same channels as independent scalars
    rng = np.random.default_rng(11)
    n = 6
    m = rng.standard_normal((n, n)) + 1j * rng.standard_normal((n, n))
    rep = [[-2, 0], [-3, 0], [1, 0]]
    ind = [[-1, 0]] * 5 + [[1, 0]]
    b_rep, info = mussv(m, rep)
    b_ind, _ = mussv(m, ind)
    # a repeated scalar is a special case of independent scalars: μ_rep ≤ μ_ind, and the
    # full D/G blocks make the upper bound at least as good
    assert b_rep[0] <= b_ind[0] * (1 + 1e-7)
    assert b_rep[1] <= b_rep[0]
    # the certificate: full (non-diagonal) D and G on the repeated blocks, LMI satisfied
    d, g = info.dr[0], info.g[0]
    assert np.abs(d[0, 1]) > 0 and np.abs(g[2, 3]) > 0
    beta = b_rep[0]
    lmi = m.conj().T @ d @ m + 1j * (g @ m - m.conj().T @ g.conj().T) - beta**2 * d
    s = 1 / np.sqrt(np.diag(d).real)
    assert np.linalg.eigvalsh(s[:, None] * lmi * s[None, :]).max() <= 1e-8 * beta**2
    # the lower-bound Δ is repeated: δ I on each repeated block
    delta = info.delta[0]
    if b_rep[1] > 0:
        assert np.allclose(delta[:2, :2], delta[0, 0] * np.eye(2))
        assert np.allclose(delta[2:5, 2:5], delta[2, 2] * np.eye(3))
        assert abs(delta[0, 0].imag) < 1e-14


@pytest.mark.slow
def test_upper_near_ab13md_on_the_cmg_spacecraft():
    # a hard, ill-conditioned case from the examples: the four-CMG spacecraft's T11 (85 real
    # scalar pairs; 63 on the corrected model) at 17.5 rad/s.  Newton alone stalled above
    # AB13MD's bound (0.30305 against 0.30263, +0.14 %); the method-of-centers polish of
    # the maximum (MussvOptions.polish) gives 0.30230 (-0.11 %).
    import warnings

    import control as ct

    from ifl_nb.examples import cmg_spacecraft as cm

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        models = cm.load()
    t11 = cm.uncertain_t11(models)
    m = np.asarray(ct.frequency_response(t11, [17.5], squeeze=False).complex)[:, :, 0]
    bnd, info = mussv(m, models.uncertain.blk)
    ref = _ab13md(m, ["r"] * m.shape[0])
    assert bnd[0] <= ref * (1 + 1e-3)
    assert info.lmi_residual[0] <= info.lmi_tol and not info.fallback[0]
    assert info.polished[0]
