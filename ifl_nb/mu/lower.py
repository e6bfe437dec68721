"""Lower bound of μ: a destabilising Δ, found by power iteration and a real-eigenvalue search.

Every lower bound returned here comes with a block-diagonal Δ (padded square form) for which
``I - M Δ`` is singular; the bound is ``1 / max_i ‖Δ_i‖``.  The search works on a
perturbation ``Q`` of unit block norms (real blocks in ``[-1, 1]``) and an eigenvalue
``λ`` of ``M Q``: ``Δ = Q / λ`` is destabilising when ``λ`` is real and positive (for purely
complex structures any ``λ`` works after a common phase rotation of the blocks).

* Power iteration (complex and mixed blocks): alternate ``x ← M Q x``, ``y ← Qᴴ Mᴴ y`` and
  re-align each block of ``Q`` with the first-order change of the Rayleigh quotient
  ``λ = yᴴ M Q x / yᴴ x`` (complex blocks rotate, real scalars take the sign that
  increases ``Re λ``).
* Real-eigenvalue search (real and mixed blocks, where power iteration alone does not give
  a real ``λ``): one variable (a real scalar, or the common phase of the complex blocks) is
  left free and solved by Newton's method for ``Im λ = 0``; the others are set to the vertex
  of the box that increases ``Re λ`` along the constraint (reduced gradient), and this is
  repeated while the bound improves.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla

from .structure import COMPLEX, FULL, REAL, BlockStructure, block_norms

#: relative tolerance of the singularity check σ_min(I - MΔ) ≤ tol (1 + σ̄(MΔ))
DET_TOL = 1e-8


@dataclass
class LowerResult:
    """Lower bound at one frequency (padded square problem)."""

    bound: float
    delta: np.ndarray | None  # padded destabilising Δ (None when bound == 0)
    q: np.ndarray | None  # unit perturbation (warm start)
    residual: float  # σ_min(I - MΔ) / (1 + σ̄(MΔ))
    iterations: int


class _Layout:
    """Index sets of the blocks for vectorised alignment."""

    def __init__(self, st: BlockStructure):
        self.st = st
        self.n = st.n
        self.r1 = np.array([b.offset for b in st.blocks if b.kind == REAL and b.size == 1], int)
        self.c1 = np.array([b.offset for b in st.blocks if b.kind == COMPLEX and b.size == 1], int)
        self.other = [b for b in st.blocks if b.size > 1 or b.kind == FULL]
        self.reals = [b for b in st.blocks if b.kind == REAL]
        self.has_complex = any(b.kind != REAL for b in st.blocks)
        self.simple = not self.other

    def align(self, x, yt, s, real_as_complex=False):
        """Q maximising Re(ỹᴴ Q x / s) over unit block norms."""
        n = self.n
        prod = np.conj(yt) * x / s
        q = np.zeros((n, n), dtype=complex)
        if len(self.c1):
            c = prod[self.c1]
            q[self.c1, self.c1] = _phase(np.conj(c))
        if len(self.r1):
            c = prod[self.r1]
            q[self.r1, self.r1] = _phase(np.conj(c)) if real_as_complex else _sign(c.real)
        ps = _phase(s)
        for b in self.other:
            sl = b.sl
            if b.kind == FULL:
                nx = np.linalg.norm(x[sl])
                ny = np.linalg.norm(yt[sl])
                if nx * ny == 0:
                    q[sl, sl] = np.eye(b.size)
                else:
                    q[sl, sl] = ps * np.outer(yt[sl], np.conj(x[sl])) / (nx * ny)
            else:
                c = np.sum(prod[sl])
                if b.kind == COMPLEX or real_as_complex:
                    val = _phase(np.conj(c))
                else:
                    val = _sign(np.array([c.real]))[0]
                q[sl, sl] = val * np.eye(b.size)
        return q

    def real_positions(self):
        """List of index arrays, one per real block."""
        return [np.arange(b.offset, b.offset + b.size) for b in self.reals]

    def complex_mask(self):
        mask = np.zeros(self.n, bool)
        for b in self.st.blocks:
            if b.kind != REAL:
                mask[b.sl] = True
        return mask


def _phase(z):
    z = np.asarray(z, dtype=complex)
    a = np.abs(z)
    out = np.ones_like(z)
    nz = a > 0
    out[nz] = z[nz] / a[nz]
    return out


def _sign(x):
    return np.where(np.asarray(x) >= 0, 1.0, -1.0)


def power_iteration(lay: _Layout, m, x, y, *, real_as_complex=False, maxit=200, tol=1e-10):
    """Alternating power iteration; returns (Q, λ estimate, x, y, iterations)."""
    yt = m.conj().T @ y
    s = np.vdot(y, x)
    if abs(s) < 1e-300:
        s = 1.0
    lam_old = np.inf
    q = lay.align(x, yt, s, real_as_complex)
    k = 0
    for it in range(1, maxit + 1):
        k = it
        xn = m @ (q @ x)
        nx = np.linalg.norm(xn)
        if nx == 0:
            break
        x = xn / nx
        y = q.conj().T @ yt
        ny = np.linalg.norm(y)
        if ny == 0:
            break
        y = y / ny
        yt = m.conj().T @ y
        s = np.vdot(y, x)
        if abs(s) < 1e-300:
            break
        q = lay.align(x, yt, s, real_as_complex)
        lam = np.vdot(yt, q @ x) / s
        if abs(lam - lam_old) <= tol * max(abs(lam), 1e-300):
            break
        lam_old = lam
    return q, x, y, k


def eig_triples(a):
    """Eigenvalues, left and right eigenvectors (``yᴴ a = λ yᴴ``) of a square matrix.

    The left vectors are the conjugated rows of ``V⁻¹`` (much cheaper than LAPACK's left
    eigenvectors, and exact for a diagonalisable ``a``).
    """
    w, vr = np.linalg.eig(a)
    try:
        vl = np.linalg.inv(vr).conj().T
    except np.linalg.LinAlgError:  # defective: LAPACK's left vectors, scaled to yᴴx = 1
        w, vl, vr = sla.eig(a, left=True, right=True)
        s = np.einsum("ij,ij->j", vl.conj(), vr)
        vl = vl / np.where(s == 0, 1.0, s).conj()[None, :]
    return w, vl, vr


def track_eigenvalue(a, lam, x, y, steps=3):
    """Refine an eigen-triple of ``a`` near ``lam`` by inverse iteration."""
    n = a.shape[0]
    shift = lam * (1 + 1e-10) + 1e-14
    try:
        lu = sla.lu_factor(a - shift * np.eye(n), check_finite=False)
    except (ValueError, np.linalg.LinAlgError):
        return lam, x, y
    for _ in range(steps):
        x = sla.lu_solve(lu, x, check_finite=False)
        x = x / np.linalg.norm(x)
        y = sla.lu_solve(lu, y, trans=2, check_finite=False)
        y = y / np.linalg.norm(y)
    s = np.vdot(y, x)
    if abs(s) < 1e-300:
        return lam, x, y
    lam_new = np.vdot(y, a @ x) / s
    if not np.isfinite(lam_new):
        return lam, x, y
    return lam_new, x, y


def certify(st: BlockStructure, m, delta):
    """Residual σ_min(I - MΔ) / (1 + σ̄(MΔ)) and the bound 1 / max block norm."""
    md = m @ delta
    sv = np.linalg.svd(np.eye(st.n) - md, compute_uv=False)
    res = sv[-1] / (1.0 + np.linalg.norm(md, 2))
    nrm = block_norms(st, delta).max()
    return res, (1.0 / nrm if nrm > 0 else 0.0)


def _real_search(lay: _Layout, m, q, lam, x, y, rounds=6, newton=12):
    """Make an eigenvalue of M Q real and positive with one free variable; improve the vertex.

    Returns (best bound, best Q, best λ) with λ real (or (0, None, None)).
    """
    reals = lay.real_positions()
    cmask = lay.complex_mask()
    best = (0.0, None, None)
    if not reals:
        return best
    q = q.copy()
    for _ in range(rounds):
        a = m @ q
        lam, x, y = track_eigenvalue(a, lam, x, y)
        yt = m.conj().T @ y
        s = np.vdot(y, x)
        # derivatives of λ with respect to each real block value and the complex phase
        prod = np.conj(yt) * x / s
        cr = np.array([prod[idx].sum() for idx in reals])
        cands: list[tuple[str, int]] = []
        if lay.has_complex:
            cands.append(("phase", -1))
        order = np.argsort(-np.abs(cr.imag))
        for j in order[:3]:
            cands.append(("real", int(j)))
        found = False
        for kind, j in cands:
            qq = q.copy()
            lm, xx, yy = lam, x, y
            ok = False
            for _it in range(newton):
                a = m @ qq
                lm, xx, yy = track_eigenvalue(a, lm, xx, yy, steps=2)
                if abs(lm.imag) <= 1e-12 * max(abs(lm), 1e-300):
                    ok = True
                    break
                ytt = m.conj().T @ yy
                ss = np.vdot(yy, xx)
                if kind == "real":
                    idx = reals[j]
                    dl = np.sum(np.conj(ytt[idx]) * xx[idx]) / ss
                    if dl.imag == 0:
                        break
                    v0 = qq[idx[0], idx[0]].real
                    v1 = np.clip(v0 - lm.imag / dl.imag, -1.0, 1.0)
                    if v1 == v0:
                        break
                    qq[idx, idx] = v1
                else:
                    qc = qq * cmask[None, :]
                    dl = 1j * np.vdot(ytt, qc @ xx) / ss
                    if dl.imag == 0:
                        break
                    dphi = -lm.imag / dl.imag
                    dphi = np.clip(dphi, -0.5, 0.5)
                    qq = qq + (np.exp(1j * dphi) - 1.0) * qc
            if ok and lm.real > 0:
                nrm = block_norms(lay.st, qq).max()
                val = lm.real / nrm
                if val > best[0] * (1 + 1e-12):
                    best = (val, qq, lm)
                    found = True
                    # reduced gradient at the new point: vertex for the other real blocks
                    ytt = m.conj().T @ yy
                    ss = np.vdot(yy, xx)
                    prod = np.conj(ytt) * xx / ss
                    cr2 = np.array([prod[idx].sum() for idx in reals])
                    if kind == "real":
                        cf = cr2[j]
                    else:
                        qc = qq * cmask[None, :]
                        cf = 1j * np.vdot(ytt, qc @ xx) / ss
                    if cf.imag != 0:
                        h = cr2.real - cf.real * cr2.imag / cf.imag
                    else:
                        h = cr2.real
                    qn = qq.copy()
                    for i, idx in enumerate(reals):
                        if kind == "real" and i == j:
                            continue
                        qn[idx, idx] = 1.0 if h[i] >= 0 else -1.0
                    q, lam, x, y = qn, lm, xx, yy
                    break
        if not found:
            break
    return best


def lower_bound(
    st: BlockStructure,
    m: np.ndarray,
    *,
    q0: np.ndarray | None = None,
    vecs: tuple[np.ndarray, np.ndarray] | None = None,
    ub: float | None = None,
    restarts: int = 0,
    seed: int = 0,
    maxit: int = 100,
    phases: int = 4,
    rounds: int = 3,
    polish: bool = True,
) -> LowerResult:
    """Lower bound of μ for one padded square matrix.

    Parameters
    ----------
    st : BlockStructure
    m : ndarray, shape (n, n)
    q0 : ndarray, optional
        Unit perturbation of a neighbouring frequency (warm start).
    vecs : (x, y), optional
        Starting output-side and left vectors (e.g. from the upper bound's singular vectors).
    ub : float, optional
        An upper bound of μ (limits the real-eigenvalue search); σ̄(M) when not given.
    restarts : int
        Number of extra random starts of the power iteration.
    phases : int
        Number of phase rotations of the relaxed complex solution rounded to real vertices.
    rounds : int
        Vertex-improvement rounds of the real-eigenvalue search per start.
    polish : bool
        Mixed structures: finish with a local (SLSQP) maximisation over all block values.
    """
    n = st.n
    lay = _Layout(st)
    if not np.any(m):
        return LowerResult(0.0, None, None, np.inf, 0)
    if ub is None or not np.isfinite(ub):
        ub = float(np.linalg.norm(m, 2))
    rng = np.random.default_rng(seed)
    starts = []
    if vecs is not None:
        starts.append(vecs)
    if vecs is None:
        u, _, _ = np.linalg.svd(m)
        starts.append((u[:, 0], u[:, 0]))
    for _ in range(restarts):
        starts.append(
            (
                rng.standard_normal(n) + 1j * rng.standard_normal(n),
                rng.standard_normal(n) + 1j * rng.standard_normal(n),
            )
        )
    best = [0.0, None, None, np.inf]
    total = 0

    def consider(delta, q):
        res, lb = certify(st, m, delta)
        if res <= DET_TOL and lb > best[0]:
            best[:] = [lb, delta, q, res]

    if not lay.reals:
        if q0 is not None:
            w, vl, vr = eig_triples(m @ q0)
            k = int(np.argmax(np.abs(w)))
            starts.insert(0, (vr[:, k], vl[:, k]))
        for x0, y0 in starts:
            q, x, y, k = power_iteration(lay, m, x0, y0, maxit=maxit)
            total += k
            w = np.linalg.eigvals(m @ q)
            k = int(np.argmax(np.abs(w)))
            lam = w[k]
            nq = block_norms(st, q).max()
            if abs(lam) == 0 or nq == 0 or abs(lam) / nq <= best[0]:
                continue
            consider(q * (abs(lam) / lam) / abs(lam), q)
        return LowerResult(best[0], best[1], best[2], best[3], total)

    # real or mixed: vertices of the real blocks from the relaxed complex solution, the mixed
    # power iteration and the warm start, each improved by the real-eigenvalue searches
    cands = []
    if q0 is not None:
        cands.append(q0)
    for x0, y0 in starts:
        qc, xc, yc, k = power_iteration(lay, m, x0, y0, real_as_complex=True, maxit=maxit)
        total += k
        q, x, y, k = power_iteration(lay, m, xc, yc, maxit=maxit)
        total += k
        cands.append(q)
        cmask = lay.complex_mask()
        for ph in np.exp(2j * np.pi * np.arange(phases) / max(phases, 1)):
            qr = qc * ph
            for b in lay.reals:
                v = qr[b.offset, b.offset]
                qr[b.sl, b.sl] = (1.0 if v.real >= 0 else -1.0) * np.eye(b.size)
            qr[:, ~cmask] = qr[:, ~cmask].real
            cands.append(qr)
    searched = set()
    for q in cands:
        nq = block_norms(st, q).max()
        if nq == 0:
            continue
        w, vl, vr = eig_triples(m @ q)
        # real eigenvalues of M Q directly
        isreal = np.abs(w.imag) <= 1e-10 * np.maximum(np.abs(w), 1e-300)
        for lam in w[isreal]:
            if lam.real != 0 and abs(lam.real) / nq > best[0]:
                consider(q / lam.real, q * np.sign(lam.real))
        if len(lay.r1):
            for sgn in (1.0, -1.0):
                # the search starts from the vertex of the scalar reals (and the other
                # blocks as they are): skip starts already searched
                qs = sgn * q
                key = (
                    tuple((qs[lay.r1, lay.r1].real >= 0).tolist()),
                    np.round(qs[:, lay.complex_mask()], 12).tobytes() if lay.has_complex else b"",
                )
                if key in searched:
                    continue
                searched.add(key)
                val, qb, lam = vertex_search(lay, m, sgn * q, ub, rounds=rounds)
                if qb is not None and val > best[0]:
                    consider(qb / lam.real, qb)
        if lay.has_complex:
            order = np.argsort(-(np.abs(w) - 0.5 * np.abs(w.imag)))
            for k in order[:1]:
                lam = w[k]
                qs = q
                if lam.real < 0:
                    qs, lam = -q, -lam
                val, qb, lb_lam = _real_search(lay, m, qs, lam, vr[:, k], vl[:, k])
                if qb is not None and val > best[0]:
                    consider(qb / lb_lam.real, qb)
    if lay.has_complex and polish:
        # mixed: local optimisation of all block values together (KKT point of the
        # max Re λ s.t. Im λ = 0 problem), from the best point and the mixed power iteration
        starts_p = []
        if best[2] is not None:
            starts_p.append((best[2], best[0]))
        for q in cands[:1] if q0 is None else cands[1:2]:
            w = np.linalg.eigvals(m @ q)
            k = int(np.argmax(w.real))
            if w[k].real > 0:
                starts_p.append((q, w[k]))
        for q, lam in starts_p:
            val, qb, lb_lam = slsqp_polish(lay, m, q, lam)
            if qb is not None and val > best[0]:
                consider(qb / lb_lam.real, qb)
    return LowerResult(best[0], best[1], best[2], best[3], total)


def _free_roots(w, kmat, s_free, lam_grid, lam_min, iters: int = 40):
    """Largest real λ > lam_min with ``s_j + 1/ψ_j(λ)`` real and in [-1, 1], for each j.

    ``ψ_j(λ) = Σ_k K[k, j] / (λ - w_k)`` is the resolvent entry of the rank-one update along
    the free coordinate ``j``.  Every sign change of ``Im 1/ψ_j`` on the grid is solved by
    the Illinois method, all brackets at once (vectorised); brackets that close on a pole
    of ``1/ψ_j`` rather than a root are rejected by the residual check.
    Returns a list of (λ, j, t).
    """
    psi = (1.0 / (lam_grid[:, None] - w[None, :])) @ kmat  # (ngrid, nj)
    with np.errstate(divide="ignore", invalid="ignore"):
        iv = 1.0 / psi
    g = np.sign(iv.imag)
    tt = s_free[None, :] + iv.real
    change = (g[:-1] * g[1:] < 0) & (np.minimum(abs(tt[:-1]), abs(tt[1:])) <= 1.5)
    change &= lam_grid[1:, None] > lam_min
    ib, jb = np.nonzero(change)
    if len(ib) == 0:
        return []
    lo = lam_grid[ib].copy()
    hi = lam_grid[ib + 1].copy()
    kc = kmat[:, jb].T  # (nbr, n)

    def inv(lam):
        with np.errstate(divide="ignore", invalid="ignore"):
            return 1.0 / np.sum(kc / (lam[:, None] - w[None, :]), axis=1)

    # Illinois (regula falsi with halving of the retained end), all brackets at once
    flo = inv(lo).imag
    fhi = inv(hi).imag
    lam = 0.5 * (lo + hi)
    side = np.zeros(len(lo), int)
    for _ in range(iters):
        with np.errstate(divide="ignore", invalid="ignore"):
            x = (lo * fhi - hi * flo) / (fhi - flo)
        bad = ~np.isfinite(x) | (x <= lo) | (x >= hi)
        x = np.where(bad, 0.5 * (lo + hi), x)
        fx = inv(x).imag
        left = np.sign(fx) == np.sign(flo)  # root in [x, hi]
        lo = np.where(left, x, lo)
        flo = np.where(left, fx, flo)
        hi = np.where(left, hi, x)
        fhi = np.where(left, fhi, fx)
        # the same end moved twice: halve the other end's value (superlinear again)
        fhi = np.where(left & (side == 1), 0.5 * fhi, fhi)
        flo = np.where(~left & (side == -1), 0.5 * flo, flo)
        side = np.where(left, 1, -1)
        done = (hi - lo <= 1e-15 * hi) | (fx == 0) | (np.abs(x - lam) <= 1e-15 * x)
        lam = x
        if np.all(done):
            break
    v = inv(lam)
    t = s_free[jb] + v.real
    ok = (lam > lam_min) & (np.abs(t) <= 1.0 + 1e-12) & (np.abs(v.imag) <= 1e-9 * (1 + np.abs(v)))
    ok &= np.isfinite(v)
    out = []
    for jj in np.unique(jb[ok]):
        sel = np.nonzero(ok & (jb == jj))[0]
        kbest = sel[np.argmax(lam[sel])]
        out.append((float(lam[kbest]), int(jj), float(np.clip(t[kbest], -1.0, 1.0))))
    return out


def vertex_search(lay: _Layout, m, q, ub, *, rounds: int = 3, ngrid: int = 200):
    """Real-eigenvalue search with one free real scalar block and the others at a vertex.

    For the perturbation ``Q`` (real 1×1 blocks at ±1, other blocks fixed), the eigenvalues of
    ``M Q(t)`` with coordinate ``j`` set to ``t`` satisfy ``t = s_j + 1/ψ_j(λ)`` (a rank-one
    update), so every real λ with ``t`` real in [-1, 1] is found by a 1-D root search on a grid
    of ``λ ∈ (0, ub]``, for all ``j`` at once from one eigendecomposition.  The best root then
    gives the reduced gradient along ``Im λ = 0``, whose signs are the next vertex.

    Returns
    -------
    (bound, Q, λ)  with ``Δ = Q / λ`` destabilising, or (0, None, None).
    """
    pos = lay.r1
    best = (0.0, None, None)
    if len(pos) == 0 or not np.isfinite(ub) or ub <= 0:
        return best
    q = q.copy()
    q[pos, pos] = _sign(q[pos, pos].real)
    lam_grid = np.linspace(ub * 1e-3, ub * (1 + 1e-6), ngrid)
    seen = set()
    for _ in range(rounds):
        key = tuple((q[pos, pos].real > 0).tolist())
        if key in seen:
            break
        seen.add(key)
        a = m @ q
        try:
            w, vr = np.linalg.eig(a)
            wm = np.linalg.solve(vr, m[:, pos])  # V⁻¹ m_j for the free candidates
        except np.linalg.LinAlgError:
            break
        kmat = vr[pos, :].T * wm  # K[k, j] = V[j, k] (V⁻¹ m_j)_k
        cand = []
        # real eigenvalues at the vertex itself
        for lam in w:
            if lam.real > 0 and abs(lam.imag) <= 1e-12 * abs(lam):
                cand.append((lam.real, -1, 0.0))
        with np.errstate(divide="ignore", invalid="ignore"):
            cand.extend(_free_roots(w, kmat, q[pos, pos].real, lam_grid, best[0]))
        if not cand:
            break
        lam, jj, t = max(cand, key=lambda c: c[0])
        qq = q.copy()
        if jj >= 0:
            qq[pos[jj], pos[jj]] = t
        if lam <= best[0] * (1 + 1e-12):
            break
        best = (lam, qq, complex(lam))
        if jj < 0:
            break
        # reduced gradient along Im λ = 0 (the free coordinate jj absorbs Im dλ)
        # eigenvectors at the root by inverse iteration from those of the vertex matrix
        k = int(np.argmin(np.abs(w - lam)))
        x0 = vr[:, k]
        y0 = np.linalg.solve(vr.conj().T, np.eye(len(w))[:, k])
        _, x, y = track_eigenvalue(m @ qq, complex(lam), x0, y0, steps=3)
        yt = m.conj().T @ y
        c = np.conj(yt[pos]) * x[pos] / np.vdot(y, x)
        cf = c[jj]
        if cf.imag == 0:
            break
        h = c.real - cf.real * c.imag / cf.imag
        qn = qq.copy()
        sgn = _sign(h)
        sgn[jj] = 1.0 if t >= 0 else -1.0
        qn[pos, pos] = sgn
        q = qn
    return best


def slsqp_polish(lay: _Layout, m, q, lam0, *, maxiter: int = 40):
    """Local maximisation of Re λ(M Q) subject to Im λ = 0 (SLSQP).

    Variables: the real block values in [-1, 1] and the phases of the complex blocks (full
    blocks keep their rank-one direction).  λ is tracked from ``lam0``.

    Returns (bound, Q, λ) or (0, None, None).
    """
    from scipy.optimize import minimize

    st = lay.st
    reals = lay.reals
    cplx = [b for b in st.blocks if b.kind != REAL]
    nr = len(reals)
    base = q.copy()

    def build(v):
        qq = base.copy()
        for i, b in enumerate(reals):
            qq[b.sl, b.sl] = v[i] * np.eye(b.size)
        for k, b in enumerate(cplx):
            qq[b.sl, b.sl] = base[b.sl, b.sl] * np.exp(1j * v[nr + k])
        return qq

    state = {"lam": complex(lam0), "v": None, "res": None}

    def evaluate(v):
        if state["v"] is not None and np.array_equal(v, state["v"]):
            return state["res"]
        qq = build(v)
        a = m @ qq
        w, vl, vr = eig_triples(a)
        k = int(np.argmin(np.abs(w - state["lam"])))
        lam = w[k]
        x, y = vr[:, k], vl[:, k]
        s = np.vdot(y, x)
        yt = m.conj().T @ y
        grad = np.empty(len(v), dtype=complex)
        for i, b in enumerate(reals):
            grad[i] = np.vdot(yt[b.sl], x[b.sl]) / s
        for kk, b in enumerate(cplx):
            grad[nr + kk] = 1j * np.vdot(yt[b.sl], qq[b.sl, b.sl] @ x[b.sl]) / s
        state.update(lam=lam, v=v.copy(), res=(lam, grad))
        return lam, grad

    v0 = np.concatenate(
        [
            np.array([base[b.offset, b.offset].real for b in reals]),
            np.zeros(len(cplx)),
        ]
    )
    bounds = [(-1.0, 1.0)] * nr + [(None, None)] * len(cplx)
    try:
        res = minimize(
            lambda v: -evaluate(v)[0].real,
            v0,
            jac=lambda v: -evaluate(v)[1].real,
            method="SLSQP",
            bounds=bounds,
            constraints=[
                {
                    "type": "eq",
                    "fun": lambda v: np.array([evaluate(v)[0].imag]),
                    "jac": lambda v: evaluate(v)[1].imag[None, :],
                }
            ],
            options={"maxiter": maxiter, "ftol": 1e-14},
        )
        v = res.x
    except (ValueError, np.linalg.LinAlgError):
        return 0.0, None, None
    qq = build(v)
    lam, _ = evaluate(v)
    # final exact tracking and a Newton clean-up of Im λ is left to the certificate check
    nrm = block_norms(st, qq).max()
    if lam.real <= 0 or nrm == 0 or abs(lam.imag) > 1e-9 * abs(lam):
        return 0.0, None, None
    return lam.real / nrm, qq, complex(lam.real)


def _largest_real_positive(a: np.ndarray) -> float:
    """Largest real positive eigenvalue of a real matrix (0 if none)."""
    ev = np.linalg.eigvals(a)
    ok = (np.abs(ev.imag) <= 1e-10 * np.maximum(np.abs(ev), 1e-300)) & (ev.real > 0)
    return float(ev.real[ok].max()) if np.any(ok) else 0.0


def zero_frequency_lower(
    st: BlockStructure, m0: np.ndarray, *, starts: int = 8, passes: int = 3, seed: int = 0
) -> tuple[float, np.ndarray | None]:
    """Real lower bound from the vertices of the real blocks for a REAL matrix ``M0``.

    For a real ``M0`` (e.g. ``T11(0)``) and real scalar blocks, ``det(I - t M0 Q)`` with
    ``Q`` a ±1 vertex is zero at ``t = 1/λ`` for each real positive eigenvalue ``λ`` of
    ``M0 Q`` (the exact root on the ray ``t Q``); since the determinant is multilinear in
    the scalar δ's its minimum over a box is at a vertex, so the first sign change occurs on a
    vertex ray.  Greedy sign flips from eigenvector-sign, all-ones and random starts maximise
    the largest real positive eigenvalue; complex and full blocks are left at zero (an
    admissible value).  Returns ``(bound, Δ)`` with padded ``Δ = Q / λ`` (certified with
    :func:`certify`), or ``(0.0, None)``.
    """
    reals = [b for b in st.blocks if b.kind == REAL]
    if not reals:
        return 0.0, None
    m0 = np.real(st.pad(m0))
    nb = len(reals)

    def qmat(s):
        d = np.zeros(st.n)
        for b, si in zip(reals, s, strict=True):
            d[b.sl] = si
        return d

    def val(s):
        return _largest_real_positive(m0 * qmat(s)[None, :])

    rng = np.random.default_rng(seed)
    cands = [np.ones(nb)]
    ev, vr = np.linalg.eig(m0)
    evl, vl = np.linalg.eig(m0.T)
    for k in np.argsort(-np.abs(ev))[:3]:
        # first-order sensitivity of eigenvalue k to each δ_b: Σ_{i∈b} y_i x_i
        j = int(np.argmin(np.abs(evl - ev[k])))
        prod = vl[:, j] * vr[:, k]
        sens = np.array([np.sum(prod[b.sl]) for b in reals])
        phase = np.exp(-1j * np.angle(ev[k]))
        cands.append(np.where((sens * phase).real >= 0, 1.0, -1.0))
    for _ in range(max(starts - len(cands), 0)):
        cands.append(rng.choice([-1.0, 1.0], nb))
    best, best_s = 0.0, None
    for s in cands:
        s = s.copy()
        v = val(s)
        for _ in range(passes):
            improved = False
            for i in range(nb):
                s[i] = -s[i]
                vn = val(s)
                if vn > v * (1 + 1e-12):
                    v, improved = vn, True
                else:
                    s[i] = -s[i]
            if not improved:
                break
        if v > best:
            best, best_s = v, s.copy()
    if best_s is None:
        return 0.0, None
    delta = np.diag(qmat(best_s) / best).astype(complex)
    res, bound = certify(st, m0.astype(complex), delta)
    if res > DET_TOL:
        return 0.0, None
    return bound, delta
