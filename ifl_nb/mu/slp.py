"""Frequency-free local search of the smallest destabilising real Δ (sequential LPs).

For real scalar parameters the loop closed with ``w_p = diag(δ) z_p`` has a pole at ``jω``
exactly when 1 is an eigenvalue of ``M(jω) diag(δ)``.  The smallest such δ in ``‖·‖∞`` is
the real stability margin; its inverse is the peak of real μ over frequency.  The crossing
search of :func:`ifl_nb.mu.analysis.real_crossing` moves the parameters between the box's
vertices only, but at the optimum one or two of them are generally inside their interval
(the optimum at its frequency lies on a 2-face of the box, ``det(I - M Δ)`` being affine in
each δ).  :func:`slp_crossing` moves all of them and ω together: each step linearises the
eigenvalue ``λ(δ, ω) = 1`` (first-order eigenvalue sensitivities, two real equations) and
solves the linear program

    minimise t   subject to   |δ_i + h_i| ≤ t,  Re/Im of  Σ ∂λ/∂δ_i h_i + ∂λ/∂ω dω = 0,
                              |h_i| ≤ r ‖δ‖∞,   |dω| ≤ 0.2 ω,

then finds the exact crossing of the new direction (Newton in ω on ``Im λ = 0``, confirmed
by a full eigen-decomposition).  A step is kept only when that verified crossing is at a
smaller ``‖δ‖∞``; the trust radius ``r`` shrinks otherwise.  Every value returned is a
verified crossing: a lower bound of μ with its Δ and frequency.

Measured (random modal LFTs, ``robust_stability`` without the certificate, 100-point grid):
61 parameters, 50 modes, seed 1, the lower bound 0.42952 → 0.48644 (+13 %); 6 parameters,
5 modes, seed 1, 0.083284 → 0.083405 (one parameter inside its interval).
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
from scipy.optimize import linprog

from .lower import eig_triples

__all__ = ["Crossing", "exact_crossing", "slp_crossing"]


@dataclass
class Crossing:
    """A verified imaginary-axis crossing: ``λ`` (real, > 0) is an eigenvalue of
    ``M(jω) diag(q)`` with ``‖q‖∞ = 1``, so ``Δ = diag(q) / λ`` puts a pole at ``jω``.

    Attributes
    ----------
    lam : float
        ``1/‖Δ‖∞``: the lower bound of μ it proves.
    omega : float
        Crossing frequency, rad/s.
    q : ndarray, shape (n,)
        Real direction, unit ∞-norm.
    x, y : ndarray
        Right and left eigenvectors of ``M(jω) diag(q)`` for ``λ``.
    steps : int
        Linear programs solved (:func:`slp_crossing`).
    """

    lam: float
    omega: float
    q: np.ndarray
    x: np.ndarray
    y: np.ndarray
    steps: int = 0


def exact_crossing(resolvent, q, omega: float, lam_ref: complex, newton: int = 40):
    """The crossing of direction ``q`` near ``omega``: Newton's method in ω on ``Im λ = 0``
    for the eigenvalue of ``M(jω) diag(q)`` nearest ``lam_ref`` (followed from step to
    step).  ``resolvent(ω)`` returns ``(M(jω), dM/dω)``.  Returns a :class:`Crossing` (its
    λ real to 1e-13 relative, and positive) or None."""
    q = np.asarray(q, float)
    w = float(omega)
    lam = complex(lam_ref)
    for _ in range(newton):
        if not np.isfinite(w) or w <= 0:
            return None
        m, dm = resolvent(w)
        ev, vl, vr = eig_triples(m * q[None, :])
        k = int(np.argmin(np.abs(ev - lam)))
        lam, x, y = ev[k], vr[:, k], vl[:, k]
        s = np.vdot(y, x)
        if abs(lam.imag) <= 1e-13 * abs(lam):
            if lam.real <= 0:
                return None
            return Crossing(float(lam.real), w, q.copy(), x, y)
        dl = np.vdot(y, (dm * q[None, :]) @ x) / s
        if dl.imag == 0:
            return None
        w = w - float(np.clip(lam.imag / dl.imag, -0.3 * w, 0.3 * w))
    return None


def slp_crossing(
    resolvent, start: Crossing, *, iters: int = 40, trust: float = 0.5, min_trust: float = 1e-4
) -> Crossing:
    """Improve a verified crossing by sequential linear programs (see the module docstring).

    Parameters
    ----------
    resolvent : callable
        ``resolvent(ω) -> (M(jω), dM/dω)`` of the square T11 of real scalar parameters.
    start : Crossing
        A verified crossing (e.g. from the vertex crossing search).
    iters : int
        Limit on the linear programs.
    trust : float
        First trust radius of the parameter steps, relative to ``‖δ‖∞``.
    min_trust : float
        The search stops when the trust radius falls below this.

    Returns
    -------
    Crossing
        The best verified crossing (``start`` when no step improved it).
    """
    best = start
    n = best.q.size
    steps = 0
    # the LP's fixed rows: |δ_i + h_i| ≤ t written as ±h_i - t ≤ ∓δ_i; variables (h, dω, t)
    a_ub = np.zeros((2 * n, n + 2))
    a_ub[:n, :n] = np.eye(n)
    a_ub[n:, :n] = -np.eye(n)
    a_ub[:, -1] = -1.0
    cost = np.zeros(n + 2)
    cost[-1] = 1.0
    for _ in range(iters):
        if trust < min_trust:
            break
        w = best.omega
        delta = best.q / best.lam  # M(jω) diag(δ) has the eigenvalue 1
        m, dm = resolvent(w)
        x, y = best.x, best.y
        s = np.vdot(y, x)
        g_d = np.conj(m.conj().T @ y) * x / s  # ∂λ/∂δ_i
        g_w = np.vdot(y, (dm * delta[None, :]) @ x) / s  # ∂λ/∂ω
        a_eq = np.zeros((2, n + 2))
        a_eq[0, :n], a_eq[1, :n] = g_d.real, g_d.imag
        a_eq[0, n], a_eq[1, n] = g_w.real, g_w.imag
        r = trust * np.abs(delta).max()
        bounds = [(-r, r)] * n + [(-0.2 * w, 0.2 * w), (0.0, None)]
        lp = linprog(
            cost,
            A_ub=a_ub,
            b_ub=np.r_[-delta, delta],
            A_eq=a_eq,
            b_eq=np.zeros(2),
            bounds=bounds,
            method="highs",
        )
        steps += 1
        if lp.status != 0:
            trust *= 0.5
            continue
        d_new = delta + lp.x[:n]
        top = np.abs(d_new).max()
        if top <= 0:
            trust *= 0.5
            continue
        cand = exact_crossing(resolvent, d_new / top, w + lp.x[n], 1.0 / top)
        if cand is None or cand.lam <= best.lam * (1 + 1e-10):
            trust *= 0.5
            continue
        best = cand
        trust = min(1.0, 1.5 * trust)
    return replace(best, steps=steps)  # (``start`` itself is left as given)
