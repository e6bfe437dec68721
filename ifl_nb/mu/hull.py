"""Zero exclusion by the mapping theorem: a box of real scalar parameters that keeps
``I - M(jω) Δ`` regular, proven from its vertices, on a whole frequency interval.

For ``n`` real scalar blocks ``Δ = diag(δ)``, ``f(δ) = det(I - M diag(δ))`` is affine in each
``δ_i`` (column ``i`` of ``I - M Δ`` is ``e_i - δ_i M e_i``).  A function affine in each
coordinate is, at any point of a box, a convex combination of its values at the box's
vertices (one coordinate at a time), so ``f(box) ⊂ conv{f(v)}`` (the mapping theorem of
Zadeh and Desoer, used with box splitting by de Gaston and Safonov, 1988).  When the vertex
values lie in an open half-plane through 0, i.e. their angles fit in an open arc shorter
than π, no δ of the box makes ``I - M Δ`` singular.  A box that fails is split in two and
the halves tried (branch and bound); the leaves tile the box ``|δ_i| ≤ 1/β``.  On problems
with few real parameters this needs a handful of boxes where the D,G bound of each box
(:mod:`ifl_nb.mu.branch`) needs thousands: near lightly damped modes that bound is several
times real μ.

The angles are known on a whole frequency range.  With the realisation
``M(s) = C (sI - A)⁻¹ B + D`` and a vertex ``V = diag(v)``,

    f(v, s) = det(I - D V) · det(sI - A_V) / det(sI - A),   A_V = A + B V (I - D V)⁻¹ C,

so with A_V stable ``arg f(v, jω) = arg det(I - D V) + Σ_k atan((ω - Im λ_k)/(-Re λ_k))
- (the same sum over the eigenvalues of A)``: a continuous branch of the angle, every
``atan`` term increasing in ω.  The last sum is common to all vertices and drops out of
the arc condition.  On ``[a, b]`` each vertex's angle ``α_v`` lies in
``[α_v(a), α_v(b)]``, so ``max_v α_v(b) - min_v α_v(a) < π`` proves the box on all of
``[a, b]``; :meth:`HullProof.interval` marches such pieces outwards from the solved
frequency.  A vertex whose closed loop ``A_V`` is not stable is itself a destabilising Δ
(the nominal loop being stable, some point of the segment to it puts a pole on jω): the
box cannot be proven.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

#: angle (rad) kept below π by the arc conditions (rounding of the eigenvalues and angles)
ARC_MARGIN = 1e-6
#: largest number of real parameters the vertex test is used for (2^n vertices per box)
HULL_MAX_N = 12
#: vertex values one proof at one frequency may evaluate: 2000 boxes of 6 parameters,
#: 31 of 12 (a failed proof costs ~1 s at 12 parameters)
HULL_WORK = 2000 * 64
#: and at most this many boxes (a failed proof of 2 parameters: ~0.06 s)
HULL_NODES_MAX = 2000
#: the vertex loops' poles of one leaf cost 2ⁿ eigenvalue problems of the N states: the
#: covering uses vertex proofs only while 2ⁿ N³ is at most this (~1 s per leaf: 8
#: parameters with 100 states, 12 with 40)
HULL_EIG_WORK = 3e8
#: boxes tested together (one batched determinant)
HULL_CHUNK = 128
#: the angle of a vertex value from the eigenvalues must agree with the direct
#: determinant's to this (rad), or the proof is refused
ANGLE_CHECK = 1e-6
#: a vertex value smaller than this times its Hadamard bound is treated as zero: LU's
#: rounding error is about n·eps times that bound, so above it the angle is known to
#: ~1e-7 rad (< ARC_MARGIN); boxes near a singular Δ are split, never passed on noise
DET_FLOOR = 1e-8


def vertex_signs(n: int) -> np.ndarray:
    """The ``2ⁿ × n`` sign patterns of the vertices of an n-box, in the order of
    ``itertools.product((-1, 1), repeat=n)`` (the first coordinate varies slowest)."""
    bits = (np.arange(2**n)[:, None] >> np.arange(n - 1, -1, -1)[None, :]) & 1
    return 2.0 * bits - 1.0


def _matrices_at(m: np.ndarray, v: np.ndarray) -> np.ndarray:
    """``I - M diag(v)`` for every row ``v`` of ``v`` (any leading shape)."""
    return np.eye(m.shape[0]) - m * v[..., None, :]


def _vertex_matrices(m: np.ndarray, centres: np.ndarray, radii: np.ndarray) -> np.ndarray:
    """``I - M diag(v)`` at every vertex of each box, shape ``(k, 2ⁿ, n, n)``."""
    n = m.shape[0]
    return _matrices_at(m, centres[:, None, :] + radii[:, None, :] * vertex_signs(n)[None])


def vertex_values(m: np.ndarray, centres: np.ndarray, radii: np.ndarray) -> np.ndarray:
    """``det(I - M diag(v))`` at every vertex of each box.

    Parameters
    ----------
    m : ndarray, shape (n, n)
        Complex matrix.
    centres, radii : ndarray, shape (k, n)
        Boxes ``centre ± radius``.

    Returns
    -------
    ndarray, shape (k, 2ⁿ)
        Vertex values in the order of :func:`vertex_signs`.
    """
    return np.linalg.det(_vertex_matrices(m, centres, radii))


def arc_gap(f: np.ndarray, scale: np.ndarray | None = None) -> np.ndarray:
    """Largest angular gap (rad) between the values of each row of ``f`` (``2π`` for one
    value): more than π exactly when the row's convex hull excludes 0.

    ``scale`` (same shape as ``f``): each value's Hadamard bound; a value below
    ``DET_FLOOR`` times it is rounding noise (its angle is not known) and the row's gap is
    0.  Without it, only exact zeros count.
    """
    th = np.sort(np.angle(f), axis=-1)
    gaps = np.diff(np.concatenate([th, th[..., :1] + 2 * np.pi], axis=-1), axis=-1)
    out = gaps.max(axis=-1)
    small = np.abs(f) <= (0.0 if scale is None else DET_FLOOR * scale)
    return np.where(small.any(axis=-1), 0.0, out)


def hadamard(mats: np.ndarray) -> np.ndarray:
    """Hadamard bound ``Π_i ‖column i‖`` of each matrix of a stack (the scale of its
    determinant's rounding error, relative to ``eps``)."""
    return np.prod(np.linalg.norm(mats, axis=-2), axis=-1)


def _butterfly(a: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    """Apply, along each of the last n axes of ``a`` (length 2), ``(g0, g1) -> (g0 +
    lo_i g1, g0 + hi_i g1)``; ``lo``, ``hi`` of shape (k, n) broadcast over a leading axis."""
    n = lo.shape[-1]
    lead = a.ndim - n
    for i in range(n):
        ax = lead + i
        g0 = np.take(a, 0, axis=ax)
        g1 = np.take(a, 1, axis=ax)
        shape = (lo.shape[0],) + (1,) * (n - 1)
        a = np.stack([g0 + lo[:, i].reshape(shape) * g1, g0 + hi[:, i].reshape(shape) * g1], ax)
    return a


class _Multiaffine:
    """``f(δ) = det(I - M diag(δ))`` on the box ``|δ_i| ≤ R_i`` as a polynomial affine in
    each ``t_i = δ_i / R_i``: its 2ⁿ coefficients from the box's vertex values (a
    Walsh-Hadamard transform), so that the vertex values of any sub-box are one O(n 2ⁿ)
    transform instead of 2ⁿ determinants.

    Rounding: the vertex values of the whole box come from LU (error about ``n·eps`` times
    their Hadamard bounds); the coefficients inherit at most the sum of those errors, and
    each evaluation adds at most ``4n·eps`` times the same transform applied to
    ``|coefficients|`` and ``|t|`` (n complex multiply-adds, the rounding of ``t`` itself
    included).  :meth:`values` returns that bound with the values; a
    vertex value below it (or below ``DET_FLOOR`` times its own Hadamard bound) has an
    unknown angle and fails its box (:func:`arc_gap`).
    """

    def __init__(self, m: np.ndarray, radius: np.ndarray):
        n = m.shape[0]
        self.n, self.radius = n, np.asarray(radius, float)
        self.signs = s = vertex_signs(n)
        f0 = np.empty(len(s), complex)
        h0 = np.empty(len(s))
        step = max(1, 2**18 // (n * n))  # vertex matrices of one chunk within ~4 MB
        for k in range(0, len(s), step):
            mats = _matrices_at(m, self.radius * s[k : k + step])
            f0[k : k + step] = np.linalg.det(mats)
            h0[k : k + step] = hadamard(mats)
        eps = np.finfo(float).eps
        self.coef = self._to_coefficients(f0.reshape((2,) * n))
        self.abs_coef = np.abs(self.coef)
        self.err0 = float(np.sum(n * eps * h0 + 2 * n * eps * np.abs(f0)))
        # column norms of I - M diag(δ): ‖e_i - δ_i m_i‖² = 1 - 2 Re(m_ii) δ_i + ‖m_i‖² δ_i²
        self.mii = np.real(np.diag(m))
        self.mcol = np.sum(np.abs(m) ** 2, axis=0)

    @staticmethod
    def _to_coefficients(f: np.ndarray) -> np.ndarray:
        """Per axis ``(f(t_i = -1), f(t_i = +1)) -> (g0, g1)`` with ``f = g0 + t_i g1``."""
        for ax in range(f.ndim):
            lo = np.take(f, 0, axis=ax)  # t_i = -1
            hi = np.take(f, 1, axis=ax)  # t_i = +1
            f = np.stack([0.5 * (hi + lo), 0.5 * (hi - lo)], ax)
        return f

    def values(self, centres: np.ndarray, radii: np.ndarray):
        """Vertex values of the boxes ``centres ± radii`` (units of δ, inside the box),
        shape (k, 2ⁿ) in the order of :func:`vertex_signs`, their Hadamard bounds and the
        rounding bound of each box (k,)."""
        n = self.n
        k = centres.shape[0]
        lo = (centres - radii) / self.radius
        hi = (centres + radii) / self.radius
        full = np.broadcast_to(self.coef, (k,) + self.coef.shape)
        f = _butterfly(full, lo, hi).reshape(k, -1)
        alo, ahi = np.abs(lo), np.abs(hi)
        absf = _butterfly(np.broadcast_to(self.abs_coef, full.shape), alo, ahi).reshape(k, -1)
        eps = np.finfo(float).eps
        err = self.err0 + 4 * n * eps * absf.max(axis=1)
        v = centres[:, None, :] + radii[:, None, :] * self.signs[None]
        col = 1.0 - 2.0 * self.mii * v + self.mcol * v**2
        scale = np.prod(np.sqrt(np.maximum(col, 0.0)), axis=-1)
        return f, scale, err


@dataclass
class HullResult:
    """Result of :func:`hull_prove` at one frequency.

    Attributes
    ----------
    proven : bool
        Every leaf box's vertex values exclude 0: ``μ(M) < beta``.
    reason : str
        ``"proven"`` or ``"budget"``.
    nodes : int
        Boxes examined.
    centres, radii : ndarray, shape (k, n)
        The leaf boxes (in the units of δ), tiling ``|δ_i| ≤ 1/beta`` when proven.
    unstable : ndarray or None
        Set by :func:`hull_proof`: a leaf vertex δ whose closed loop is not stable (a
        destabilising Δ inside the box, which refused the proof).
    """

    proven: bool
    reason: str
    nodes: int
    centres: np.ndarray
    radii: np.ndarray
    unstable: np.ndarray | None = None


def hull_prove(
    m: np.ndarray, beta: float, *, max_nodes: int | None = None, poly=None
) -> HullResult:
    """Prove ``μ(M) < beta`` for ``n`` real scalar blocks by vertex zero exclusion.

    Parameters
    ----------
    m : ndarray, shape (n, n)
        Complex matrix (the real scalar blocks in order).
    beta : float
        The bound to prove (box ``|δ_i| ≤ 1/beta``).
    max_nodes : int, optional
        Budget of boxes examined (default ``HULL_WORK / 2ⁿ``, from 16 to
        ``HULL_NODES_MAX``).
    poly : _Multiaffine, optional
        ``det(I - M diag(δ))`` on the box ``|δ_i| ≤ 1/beta`` (built when not given): every
        box's vertex values come from it by one transform.

    Returns
    -------
    HullResult
        A failed box is split at the middle of the parameter whose vertex values differ
        most between its two faces.
    """
    m = np.asarray(m, complex)
    n = m.shape[0]
    if beta <= 0 or not np.isfinite(beta):
        raise ValueError("hull_prove: beta must be positive and finite")
    s = vertex_signs(n)
    if max_nodes is None:
        max_nodes = min(HULL_NODES_MAX, max(16, HULL_WORK // len(s)))
    stack = [(np.zeros(n), np.full(n, 1.0 / beta))]
    if poly is None or not np.array_equal(poly.radius, stack[0][1]):
        poly = _Multiaffine(m, stack[0][1])
    leaves_c, leaves_r = [], []
    nodes = 0
    # (one chunk's vertex values and their transforms within ~64 MB)
    chunk = max(1, min(HULL_CHUNK, 2**21 // len(s)))
    while stack:
        take = min(chunk, len(stack), max_nodes - nodes)
        if take <= 0:
            return HullResult(False, "budget", nodes, np.zeros((0, n)), np.zeros((0, n)))
        batch = stack[-take:]
        del stack[-take:]
        nodes += take
        c = np.array([b[0] for b in batch])
        r = np.array([b[1] for b in batch])
        f, scale, err = poly.values(c, r)
        # a value below the transform's rounding bound has an unknown angle: zero
        scale = np.maximum(scale, err[:, None] / DET_FLOOR)
        ok = arc_gap(f, scale) > np.pi + ARC_MARGIN
        for k in np.nonzero(ok)[0]:
            leaves_c.append(c[k])
            leaves_r.append(r[k])
        for k in np.nonzero(~ok)[0]:
            spread = np.array(
                [np.abs(f[k, s[:, i] > 0] - f[k, s[:, i] < 0]).sum() for i in range(n)]
            )
            i = int(np.argmax(spread))
            for sgn in (1.0, -1.0):
                c2, r2 = c[k].copy(), r[k].copy()
                r2[i] *= 0.5
                c2[i] += sgn * r2[i]
                stack.append((c2, r2))
    return HullResult(True, "proven", nodes, np.array(leaves_c), np.array(leaves_r))


@dataclass
class _BoxAngles:
    """Per vertex of one box: the constant part of the angle and the closed-loop poles."""

    const: np.ndarray  # (K,) arg det(I - D V) plus the lift chosen at the solved frequency
    re: np.ndarray  # (K, N) -Re λ > 0
    im: np.ndarray  # (K, N) Im λ

    def at(self, w: float) -> np.ndarray:
        if np.isinf(w):
            return self.const + 0.5 * np.pi * self.re.shape[1]
        return self.const + np.arctan((w - self.im) / self.re).sum(axis=1)


def _box_angles(
    abcd, poly: _Multiaffine, omega: float, common: float, centre, radius
) -> _BoxAngles | np.ndarray | None:
    """The vertex angles of one box from its vertex closed loops; the vertex (an array of
    δ) when its loop is not stable; None when ``I - D V`` is singular or the angles
    disagree with the vertex values of ``det(I - M(jω) V)`` (from ``poly``)."""
    a, b, c, d = abcd[:4]
    n, ns = d.shape[0], a.shape[0]
    s = vertex_signs(n)
    verts = centre[None, :] + radius[None, :] * s
    kappa = np.empty(len(verts))
    lam = np.empty((len(verts), ns), complex)
    step = max(1, 2**19 // max(1, ns * ns + n * n))  # vertex loops of one chunk ~8 MB
    for k0 in range(0, len(verts), step):
        v = verts[k0 : k0 + step]
        idv = np.eye(n)[None] - d[None] * v[:, None, :]
        kap = np.linalg.det(idv)
        if not np.all(np.isfinite(kap)) or np.any(kap == 0.0):
            return None
        kappa[k0 : k0 + step] = kap
        if not ns:
            continue
        x = np.linalg.solve(idv, np.broadcast_to(c, (len(v),) + c.shape))
        ev = np.linalg.eigvals(a[None] + (b[None] * v[:, None, :]) @ x)
        bad = np.flatnonzero(~np.all(ev.real < 0, axis=1))
        if bad.size:
            return v[bad[0]]
        lam[k0 : k0 + step] = ev
    re, im = -lam.real, lam.imag
    const = np.where(kappa < 0, np.pi, 0.0)
    ang = _BoxAngles(const, re, im)
    # a check against the determinants themselves (``common``: the angle of det(jωI - A))
    f = poly.values(centre[None, :], radius[None, :])[0][0]
    diff = np.angle(np.exp(1j * (ang.at(omega) - common - np.angle(f))))
    if not np.all(np.abs(diff) < ANGLE_CHECK):
        return None
    # lift: all angles at ω0 within one arc shorter than π, around its midpoint
    th = np.angle(np.exp(1j * ang.at(omega)))
    order = np.sort(th)
    gaps = np.diff(np.r_[order, order[0] + 2 * np.pi])
    j = int(np.argmax(gaps))
    start = order[(j + 1) % len(order)]  # first angle after the widest gap
    lifted = start + np.mod(th - start, 2 * np.pi)
    ang.const = ang.const + (lifted - ang.at(omega))
    return ang


def _reach(angs: list[_BoxAngles], w0: float, up: bool) -> float:
    """The farthest ω from ``w0`` (upwards or downwards) such that on every piece marched
    the boxes' arc conditions hold: ``max α(b) - min α(a) < π`` on each piece ``[a, b]``."""
    lim = np.pi - ARC_MARGIN

    def ok(lo, hi):
        return all(np.max(g.at(hi)) - np.min(g.at(lo)) < lim for g in angs)

    if up and ok(w0, np.inf):
        return np.inf
    if not up and ok(0.0, w0):
        return 0.0
    x = w0
    h = 1e-3
    base = max(w0, 1e-12)
    for _ in range(200):
        if h < 1e-9:
            break
        y = x + h * base if up else max(x - h * base, 0.0)
        if ok(x, y) if up else ok(y, x):
            x = y
            if not up and x == 0.0:
                return 0.0
            if up and ok(x, np.inf):
                return np.inf
            h *= 2.0
        else:
            h *= 0.25
    return x


@dataclass
class HullProof:
    """A vertex zero-exclusion proof of ``μ(M(jω)) < claim`` at ``omega`` and the interval
    around it on which every leaf box stays proven (see the module docstring).

    Attributes
    ----------
    omega, claim, beta : float
        Frequency (rad/s), the proven bound and ``claim / (1 + tol)`` (as for
        :class:`ifl_nb.mu.certificate.BoxProof`).
    centres, radii : ndarray, shape (k, n)
        The leaf boxes of δ (real scalar blocks in order), tiling ``|δ_i| ≤ 1/claim``.
    nodes : int
        Boxes examined.
    lo, hi : float
        The certified interval (rad/s).
    """

    omega: float
    claim: float
    beta: float
    centres: np.ndarray
    radii: np.ndarray
    nodes: int = 0
    lo: float = np.nan
    hi: float = np.nan
    angles: list = field(default_factory=list, repr=False)

    @property
    def leaves(self) -> list:
        return list(zip(self.centres, self.radii, strict=True))

    def interval(self) -> tuple[float, float]:
        """The certified interval around ``omega``: marched outwards from it on pieces on
        which every leaf's vertex angles provably stay within an arc shorter than π
        (computed once)."""
        if np.isnan(self.lo):
            self.lo = _reach(self.angles, self.omega, up=False)
            self.hi = _reach(self.angles, self.omega, up=True)
        return self.lo, self.hi


def hull_proof(
    abcd, omega: float, claim: float, tol: float, *, max_nodes: int | None = None
) -> tuple[HullProof | None, HullResult]:
    """Vertex zero-exclusion proof of ``μ(M(jω)) < claim`` at ``omega``, with the vertex
    closed loops that give its frequency interval.

    Parameters
    ----------
    abcd : tuple
        ``(A, B, C, D)`` of ``M(s)`` (real, A stable), the real scalar blocks in order.
    omega : float
        Frequency, rad/s.
    claim : float
        The bound to prove.
    tol : float
        ``beta = claim / (1 + tol)`` (the value compared with the covering's target).
    max_nodes : int, optional
        Budget of boxes (:func:`hull_prove`).

    Returns
    -------
    (HullProof or None, HullResult)
        None when the boxes could not be proven within the budget, or a leaf's vertex loop
        is not stable (that vertex is a destabilising Δ: ``HullResult.unstable``).
    """
    from ifl_nb.frequency import freqresp

    a, b, c, d = (np.asarray(x) for x in abcd[:4])
    m0 = freqresp((a, b, c, d), [omega], method="direct")[0]
    poly = _Multiaffine(np.asarray(m0, complex), np.full(d.shape[0], 1.0 / claim))
    res = hull_prove(m0, claim, max_nodes=max_nodes, poly=poly)
    if not res.proven:
        return None, res
    ev0 = np.linalg.eigvals(a) if a.shape[0] else np.zeros(0, complex)
    common = float(np.arctan((omega - ev0.imag) / -ev0.real).sum()) if ev0.size else 0.0
    angs = []
    for cen, rad in zip(res.centres, res.radii, strict=True):
        g = _box_angles((a, b, c, d), poly, omega, common, cen, rad)
        if isinstance(g, np.ndarray):
            res.unstable = g
            return None, res
        if g is None:
            return None, res
        angs.append(g)
    proof = HullProof(
        float(omega), float(claim), float(claim) / (1.0 + tol), res.centres, res.radii,
        nodes=res.nodes, angles=angs,
    )  # fmt: skip
    return proof, res
