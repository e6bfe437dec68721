"""Method of centers for the D,G bound with full D and G blocks (repeated scalars).

The smallest ``β²`` certified by fixed ``(D, G)`` is the largest generalised eigenvalue of
the pencil ``(A(D, G), D)`` with ``A = Mᴴ D M + j(G M - Mᴴ G)``.  ``A`` and ``D`` are affine
in the real coordinates ``x`` of ``(D, G)``, so every sublevel set
``{x : λ D(x) - A(x) ≻ 0, D(x) ≻ 0}`` is convex: the generalised eigenvalue is quasiconvex
in ``(D, G)`` and has no local minimum other than the global one.  (The (T, Ĝ) coordinates
of :mod:`ifl_nb.mu.upper` are a diffeomorphic image of these, but there L-BFGS-B stalls on
ill-conditioned repeated-real problems: measured on the satellite's T11(0), 1.864 from the
Perron start against 0.262 from perturbed starts.)

Here the minimum is found by the method of centers (Boyd and El Ghaoui, "Method of centers
for minimizing generalized eigenvalues", Linear Algebra Appl. 188, 1993): for a level ``λ``
above the current value, Newton's method finds the analytic centre of

    φ_λ(x) = -log det(λ D - A) - log det D - log(ρ² - ‖x_G‖²),    tr D = n,

the level is lowered towards the value at that centre, and so on.  The trace normalises the
scale (the bound is homogeneous in (D, G)) and ``ρ`` bounds G (optima at infinity).  Newton
steps are damped as for self-concordant barriers, so every iterate stays strictly feasible;
the Hessian ``tr(S⁻¹ S_a S⁻¹ S_b)`` is assembled from one Gram matrix, because every basis
matrix maps to ``Z C_a Zᴴ`` with ``Z = [L⁻¹, L⁻¹ Mᴴ]`` (``S = L Lᴴ``) and a small ``C_a``.

The problem is solved in the coordinates of a block-diagonal start ``T0`` (``M̃ = T0 M T0⁻¹``,
``D = T0ᴴ D̃ T0``, ``G = T0ᴴ G̃ T0``), which makes ``D̃ = I`` the start.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sps

from .structure import REAL, BlockStructure

#: bound on the Frobenius norm of the normalised G̃ coordinates
G_RADIUS = 1.0e4
#: levels without a relative improvement of 1e-5 after which the descent stops
STALL = 30


@dataclass
class CentersResult:
    """Scalings found by :func:`centers_dg` (normalised units of the input matrix)."""

    d: np.ndarray  # block-diagonal Hermitian D ≻ 0 (n × n)
    g: np.ndarray  # Hermitian G on the real blocks (n × n)
    value: float  # λmax of the pencil at (D, G)
    iterations: int  # Newton steps in total
    history: list  # (Newton steps so far, value) after every centring


def _herm_basis(r: int) -> list[np.ndarray]:
    """Real basis of the r × r Hermitian matrices."""
    out = []
    for i in range(r):
        e = np.zeros((r, r), complex)
        e[i, i] = 1.0
        out.append(e)
    for i in range(r):
        for j in range(i):
            e = np.zeros((r, r), complex)
            e[i, j] = e[j, i] = 1.0
            out.append(e)
    for i in range(r):
        for j in range(i):
            e = np.zeros((r, r), complex)
            e[i, j] = 1j
            e[j, i] = -1j
            out.append(e)
    return out


class _Layout:
    """Real coordinates of (D̃, G̃) and the coefficient matrices C_a.

    Every coordinate ``a`` has a basis matrix ``E_a`` (D) or ``F_a`` (G) on one block; with
    ``Z = [U, V] = [L⁻¹, L⁻¹ Mᴴ]`` its part of ``L⁻¹ S_a L⁻ᴴ`` is ``Z C_a Zᴴ``, where ``C_a`` has
    ``λ e`` on UU and ``-e`` on VV (D) or ``-j e`` on UV and ``j e`` on VU (G).  ``C_a`` is stored
    on the list of distinct index pairs ``(i, j)`` of the 2n × 2n coordinates that any C_a
    touches (``pair_i``, ``pair_j``), as a sparse incidence matrix (coordinate × pair).
    """

    def __init__(self, struct: BlockStructure, use_g: bool = True):
        n = struct.n
        self.n = n
        self.blocks = []  # (slice, basis list, first coordinate) for D blocks
        self.gblocks = []  # same for G blocks
        k = 0
        for b in struct.blocks:
            basis = _herm_basis(b.size) if b.full_scaling else [np.eye(b.size, dtype=complex)]
            self.blocks.append((b.sl, basis, k))
            k += len(basis)
        self.nd = k
        if use_g:
            for b in struct.blocks:
                if b.kind == REAL:
                    basis = _herm_basis(b.size)
                    self.gblocks.append((b.sl, basis, k))
                    k += len(basis)
        self.nx = k
        self.ng = k - self.nd
        # scatter of x into D̃ and G̃ (flat n² index, coordinate, value)
        dpos, dpar, dval, gpos, gpar, gval = [], [], [], [], [], []
        self.tr = np.zeros(k)  # trace of each D coordinate (the normalisation tr D̃ = n)
        pairs: dict = {}
        rows, cols, vals, lams = [], [], [], []

        def pair(i, j):
            return pairs.setdefault((i, j), len(pairs))

        for blist, pos, par, val in (
            (self.blocks, dpos, dpar, dval),
            (self.gblocks, gpos, gpar, gval),
        ):
            is_d = blist is self.blocks
            for sl, basis, o in blist:
                s0 = sl.start
                for a, e in enumerate(basis):
                    ii, jj = np.nonzero(e)
                    for i, j in zip(ii, jj, strict=True):
                        pos.append((s0 + i) * n + s0 + j)
                        par.append(o + a)
                        val.append(e[i, j])
                        if is_d:
                            self.tr[o + a] += e[i, j].real if i == j else 0.0
                            terms = (
                                (s0 + i, s0 + j, e[i, j], True),
                                (n + s0 + i, n + s0 + j, -e[i, j], False),
                            )
                        else:
                            terms = (
                                (s0 + i, n + s0 + j, -1j * e[i, j], False),
                                (n + s0 + i, s0 + j, 1j * e[i, j], False),
                            )
                        for r, c, v, lam in terms:
                            rows.append(o + a)
                            cols.append(pair(r, c))
                            vals.append(v)
                            lams.append(lam)
        self._d = (np.array(dpos, int), np.array(dpar, int), np.array(dval, complex))
        self._g = (np.array(gpos, int), np.array(gpar, int), np.array(gval, complex))
        ij = np.array(list(pairs.keys()), int).reshape(-1, 2)
        self.pair_i, self.pair_j = ij[:, 0], ij[:, 1]
        self.inc_rows = np.array(rows, int)
        self.inc_cols = np.array(cols, int)
        self.inc_vals = np.array(vals, complex)
        self.inc_lam = np.array(lams, bool)
        self.npair = len(pairs)
        # D-only pairs (UU part) for the -log det D̃ barrier
        self.uu = (self.pair_i < n) & (self.pair_j < n)

    def _incidence_coo(self, lam: float) -> sps.csr_matrix:
        v = np.where(self.inc_lam, lam * self.inc_vals, self.inc_vals)
        return sps.csr_matrix((v, (self.inc_rows, self.inc_cols)), shape=(self.nx, self.npair))

    def incidence(self, lam: float) -> sps.csr_matrix:
        """The incidence matrix at level λ (cached: the Newton steps of a centring share λ).

        The CSR structure does not depend on λ: it is built once and only its data are
        refilled (the same arrays, hence the same products, as building it afresh).
        """
        cache = self.__dict__.setdefault("_inc_cache", {})
        hit = cache.get("lam")
        if hit is not None and hit[0] == lam:
            return hit[1]
        if "perm" not in cache:
            key = self.inc_rows * max(self.npair, 1) + self.inc_cols
            if len(np.unique(key)) == len(key):  # no duplicate entries: a pure permutation
                tmpl = sps.csr_matrix(
                    (np.arange(1, len(key) + 1, dtype=float), (self.inc_rows, self.inc_cols)),
                    shape=(self.nx, self.npair),
                )
                cache["perm"] = (tmpl.data.astype(int) - 1, tmpl.indices, tmpl.indptr)
            else:
                cache["perm"] = None
        if cache["perm"] is None:
            out = self._incidence_coo(lam)
        else:
            perm, indices, indptr = cache["perm"]
            v = np.where(self.inc_lam, lam * self.inc_vals, self.inc_vals)
            out = sps.csr_matrix(
                (v[perm], indices.copy(), indptr.copy()), shape=(self.nx, self.npair)
            )
        cache["lam"] = (lam, out)
        return out

    def incidence_uu(self) -> sps.csr_matrix:
        """``incidence(1.0)[:, uu]`` (the D-only pairs of the -log det D̃ barrier), cached."""
        cache = self.__dict__.setdefault("_inc_cache", {})
        if "uu" not in cache:
            cache["uu"] = self._incidence_coo(1.0)[:, self.uu]
        return cache["uu"]

    def dg(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        n = self.n
        out = []
        for pos, par, val in (self._d, self._g):
            w = x[par] * val
            flat = np.bincount(pos, weights=w.real, minlength=n * n) + 1j * np.bincount(
                pos, weights=w.imag, minlength=n * n
            )
            out.append(flat.reshape(n, n))
        return out[0], out[1]

    def coords(self, d: np.ndarray, g: np.ndarray) -> np.ndarray:
        """Coordinates of a (D̃, G̃) pair that lies in the span (least squares per block)."""
        x = np.zeros(self.nx)
        for sl, basis, o in self.blocks + self.gblocks:
            src = d if o < self.nd else g
            a = np.array([e.ravel() for e in basis]).T
            y = src[sl, sl].ravel()
            sol = np.linalg.lstsq(
                np.vstack([a.real, a.imag]), np.concatenate([y.real, y.imag]), rcond=None
            )[0]
            x[o : o + len(basis)] = sol
        return x


def _floor_blocks(lay: _Layout, d: np.ndarray) -> np.ndarray:
    """Hermitian D with each block's eigenvalues floored at 1e-12 of its largest.

    The optimum can need cond(D̃) ~ 1e13 (satellite T11), and ``T0ᴴ D̃ T0`` then loses
    positive definiteness to rounding; the returned D is always positive definite and the
    certificate is checked on it.
    """
    d = 0.5 * (d + d.conj().T)
    for sl, _basis, _o in lay.blocks:
        w, v = np.linalg.eigh(d[sl, sl])
        floor = 1e-12 * max(w[-1], 1e-300)
        if w[0] < floor:
            d[sl, sl] = (v * np.maximum(w, floor)) @ v.conj().T
    return d


def _pencil_max(a: np.ndarray, d: np.ndarray) -> float:
    return float(sla.eigh(a, d, eigvals_only=True)[-1])


def start_value(m: np.ndarray, t0: np.ndarray, g0: np.ndarray | None) -> float:
    """The D,G value ``λmax`` of :func:`centers_dg`'s start (β² in the units of ``m``):
    ``D = T0ᴴ T0``, ``G = T0ᴴ Ĝ0 T0`` (Ĝ0 zero if None), to choose between starts."""
    t0 = np.asarray(t0, complex)
    mt = sla.solve(t0.T, (t0 @ m).T).T
    g = np.zeros_like(mt) if g0 is None else np.asarray(g0, complex)
    return float(np.linalg.eigvalsh(_amat(mt, np.eye(len(mt)), g))[-1])


def _amat(m: np.ndarray, d: np.ndarray, g: np.ndarray) -> np.ndarray:
    gm = 1j * (g @ m)
    a = m.conj().T @ d @ m + gm + gm.conj().T
    return 0.5 * (a + a.conj().T)


class _Barrier:
    """φ_λ(x) = -w log det(λD̃ - A) - log det D̃ - log(ρ² - ‖x_G‖²) and its derivatives."""

    def __init__(self, lay: _Layout, m: np.ndarray, rho: float, weight: float = 1.0):
        self.lay = lay
        self.m = m
        self.mh = m.conj().T
        self.rho2 = rho * rho
        self.w = weight

    def value(self, x, lam):
        """φ_λ(x), +inf outside the domain."""
        lay = self.lay
        d, g = lay.dg(x)
        s = lam * d - _amat(self.m, d, g)
        xg = x[lay.nd :]
        r = self.rho2 - xg @ xg
        if r <= 0:
            return np.inf
        try:
            ls = np.linalg.cholesky(s)
            ld = np.linalg.cholesky(d)
        except np.linalg.LinAlgError:
            return np.inf
        val = -2.0 * self.w * np.log(np.diag(ls).real).sum()
        return float(val - 2.0 * np.log(np.diag(ld).real).sum() - np.log(r))

    def derivatives(self, x, lam):
        lay = self.lay
        n = lay.n
        d, g = lay.dg(x)
        s = lam * d - _amat(self.m, d, g)
        ls = np.linalg.cholesky(s)
        linv = sla.solve_triangular(ls, np.eye(n), lower=True)
        z = np.hstack([linv, linv @ self.mh])  # n × 2n
        k = z.conj().T @ z  # Gram matrix, 2n × 2n
        inc = lay.incidence(lam)
        pi, pj = lay.pair_i, lay.pair_j
        # tr(W_a) = Σ C_a[i, j] K[j, i];  tr(W_a W_b) = Σ C_a[i, j] K[j, k] C_b[k, l] K[l, i]
        grad = -self.w * (inc @ k[pj, pi]).real
        # X[a, b] = K[j_a, i_b] K[j_b, i_a]: one gather Q = K[j, i]; Xᵀ = Qᵀ ∘ Q is formed
        # directly (the same products, contiguous: no copy of Xᵀ in the sparse product)
        q = k[pj[:, None], pi[None, :]]
        xkt = q.T * q
        hess = self.w * (inc @ (inc @ xkt).T).real
        # -log det D̃: the same with K = D̃⁻¹ on the UU pairs
        uu = lay.uu
        dinv = np.linalg.inv(d)
        incu = lay.incidence_uu()
        iu, ju = pi[uu], pj[uu]
        grad -= (incu @ dinv[ju, iu]).real
        qd = dinv[ju[:, None], iu[None, :]]
        xdt = qd.T * qd
        hess += (incu @ (incu @ xdt).T).real
        # -log(ρ² - ‖x_G‖²)
        xg = x[lay.nd :]
        r = self.rho2 - xg @ xg
        grad[lay.nd :] += 2.0 * xg / r
        hess[lay.nd :, lay.nd :] += 2.0 * np.eye(len(xg)) / r + 4.0 * np.outer(xg, xg) / r**2
        return grad, hess


def _center(bar: _Barrier, x: np.ndarray, lam: float, maxit: int, tol: float):
    """Damped Newton for the analytic centre of level λ on {tr D̃ = n}."""
    c = bar.lay.tr
    cn = c / np.linalg.norm(c)
    nit = 0
    for _ in range(maxit):
        try:
            grad, hess = bar.derivatives(x, lam)
        except np.linalg.LinAlgError:  # x on the boundary to rounding: nothing to centre
            break
        # Newton step on the subspace c·dx = 0 (projected Hessian)
        p = np.eye(len(x)) - np.outer(cn, cn)
        hp = p @ hess @ p + np.outer(cn, cn) * max(np.trace(hess) / len(x), 1.0)
        gp = p @ grad
        try:
            dx = -np.linalg.solve(hp, gp)
        except np.linalg.LinAlgError:
            dx = -np.linalg.lstsq(hp, gp, rcond=None)[0]
        dx = p @ dx
        dec2 = float(-gp @ dx)
        nit += 1
        if dec2 <= 0 or not np.isfinite(dec2):
            break
        dec = np.sqrt(dec2)
        step = 1.0 if dec < 0.25 else 1.0 / (1.0 + dec)
        f0 = bar.value(x, lam)
        while step > 1e-8:
            xn = x + step * dx
            f1 = bar.value(xn, lam)
            if np.isfinite(f1) and f1 <= f0 - 0.25 * step * dec2:
                break
            step *= 0.5
        else:
            break
        x = xn
        if dec2 < tol:
            break
    return x, nit


def centers_dg(
    struct: BlockStructure,
    m: np.ndarray,
    t0: np.ndarray,
    g0: np.ndarray | None = None,
    *,
    use_g: bool = True,
    accuracy: float = 1e-7,
    theta: float = 0.7,
    maxouter: int = 5000,
    weight: float = 8.0,
    center_tol: float = 0.05,
    start_gap: float = 0.5,
) -> CentersResult:
    """Minimise the generalised eigenvalue of ``(A(D, G), D)`` by the method of centers.

    Parameters
    ----------
    struct : BlockStructure
    m : ndarray, shape (n, n)
        Padded matrix (any scale; normalised units are advisable).
    t0 : ndarray, shape (n, n)
        Block-diagonal invertible start scaling (``D = T0ᴴ T0``).
    g0 : ndarray, shape (n, n), optional
        Start ``Ĝ`` in the T0 coordinates (``G = T0ᴴ Ĝ T0``); zero if omitted.
    use_g : bool
        Include G (mixed/real structures); False gives the D-scaling bound.
    accuracy : float
        Relative accuracy target on the optimal ``β²``.
    theta : float
        Fraction of the gap (level − value at the centre) kept when the level is lowered.
    maxouter : int
        Limit on the number of levels (centrings).
    weight : float
        Weight of the ``log det(λD - A)`` term against the normalisation barriers (8 took
        the fewest Newton steps on the satellite's T11(0); 1, 16, 32 and 64 were slower).
    center_tol : float
        Newton decrement² at which a centring stops (approximate centres suffice).
    start_gap : float
        First level, relative to the start's value (small for a warm start: the centre of
        a wide first level lies far from a good start and the descent is repeated).

    Returns
    -------
    CentersResult
        ``d`` and ``g`` in the units of ``m`` (``λmax`` of their pencil is ``value``).
    """
    n = struct.n
    lay = _Layout(struct, use_g)
    rho = G_RADIUS * np.sqrt(n)
    t0 = np.array(t0, dtype=complex)
    mt = sla.solve(t0.T, (t0 @ m).T).T  # T0 M T0⁻¹
    bar = _Barrier(lay, mt, rho, weight)
    gstart = np.zeros((n, n), complex) if g0 is None or not use_g else g0
    x = lay.coords(np.eye(n, dtype=complex), gstart)
    if lay.ng and x[lay.nd :] @ x[lay.nd :] >= 0.25 * bar.rho2:
        x[lay.nd :] *= 0.5 * np.sqrt(bar.rho2) / np.linalg.norm(x[lay.nd :])
    d, g = lay.dg(x)
    val = _pencil_max(_amat(mt, d, g), d)
    best = (val, x.copy())
    lam = val + start_gap * max(abs(val), 1e-300)
    nit = 0
    hist: list = []
    nu = float(n + len(lay.blocks) + 1)  # barrier parameter (sizes of the log dets)
    for _ in range(maxouter):
        x, k = _center(bar, x, lam, 50, center_tol)
        nit += k
        d, g = lay.dg(x)
        val = _pencil_max(_amat(mt, d, g), d)
        if val < best[0]:
            best = (val, x.copy())
        gap = lam - val
        hist.append((nit, val))
        # the gap at a centre shrinks with the distance of the level to the optimum (by a
        # factor of order 1/ν): stop when ν·gap is below the accuracy target (a stopping
        # rule, not a proof of optimality; the bound itself is certified by its LMI)
        if nu * gap <= accuracy * max(abs(val), 1e-300) or gap <= 1e-13 * abs(val):
            break
        # stagnation: near extreme scalings (cond D ~ 1e13) rounding stops the progress
        # long before the rule above fires; a legitimate descent lowers the value by a
        # few per cent per level
        if len(hist) > STALL and best[0] > (1.0 - 1e-5) * min(h[1] for h in hist[:-STALL]):
            break
        lam = val + theta * gap
    val, x = best
    d, g = lay.dg(x)
    d = _floor_blocks(lay, t0.conj().T @ d @ t0)
    g = t0.conj().T @ g @ t0
    return CentersResult(d, 0.5 * (g + g.conj().T), val, nit, hist)


def to_params(sc, d: np.ndarray, g: np.ndarray) -> np.ndarray:
    """(D, G) in normalised units → the (log T, Ĝ) parameters of :class:`Scalings`.

    ``T`` is block lower triangular with positive diagonal and ``Tᴴ T = D`` (a Cholesky
    factor of the reversed block), ``Ĝ = T⁻ᴴ G T⁻¹``.
    """
    p = np.zeros(sc.np)
    n = sc.n
    t = np.zeros((n, n), complex)
    k = 0
    for b in sc.struct.blocks:
        sl = b.sl
        if not b.full_scaling:
            tb = np.sqrt(np.real(d[sl, sl][0, 0]))
            t[sl, sl] = tb * np.eye(b.size)
            p[k] = np.log(tb)
            k += 1
    for b, off in sc.rep:
        sl = b.sl
        r = b.size
        db = d[sl, sl][::-1, ::-1]
        lo = np.linalg.cholesky(0.5 * (db + db.conj().T))
        tb = lo[::-1, ::-1].conj().T  # lower triangular, tbᴴ tb = D_b
        t[sl, sl] = tb
        p[off : off + r] = np.log(np.real(np.diag(tb)))
        il = np.tril_indices(r, -1)
        m = len(il[0])
        p[off + r : off + r + m] = tb[il].real
        p[off + r + m : off + r * r] = tb[il].imag
    tinv = np.linalg.inv(t)
    gh = tinv.conj().T @ g @ tinv
    gh = 0.5 * (gh + gh.conj().T)
    if len(sc.gpos):
        p[sc.nx : sc.nx + len(sc.gpos)] = np.arcsinh(gh[sc.gpos, sc.gpos].real)
    for b, off in sc.grep:
        sl = b.sl
        r = b.size
        hb = gh[sl, sl]
        il = np.tril_indices(r, -1)
        m = len(il[0])
        p[off : off + r] = np.diag(hb).real
        p[off + r : off + r + m] = hb[il].real
        p[off + r + m : off + r * r] = hb[il].imag
    return p


#: Newton steps of :func:`centre_scaling`'s centring, and the Newton decrement² at which
#: it stops (an approximate centre is as good: the interval is then found exactly)
CENTRE_MAXITER = 50
CENTRE_TOL = 0.05


def centre_scaling(
    struct: BlockStructure, m: np.ndarray, d: np.ndarray, g: np.ndarray, beta: float
) -> tuple[np.ndarray, np.ndarray] | None:
    """The analytic centre of the D,G scalings that certify ``beta``, started from ``(d, g)``.

    Among the scalings with ``Mᴴ D M + j(G M - Mᴴ G) ≺ β² D`` the optimum of the bound lies
    on the boundary of the set for any β above it; the centre of the set (the minimiser of
    the barrier ``φ`` of :func:`centers_dg` at level β², normalised by ``tr D̃ = n`` in the
    coordinates of ``d``) is the one farthest from it, so a fixed scaling stays valid
    longest when ``M`` moves with ω.  Measured on a 2-parameter modal problem at 0.04 and
    0.07 rad/s (bound 0.1164 and 0.1172 against the covering's 0.1175): its certified
    interval was 8.7x and 4.1x as wide as the optimum's.

    Parameters
    ----------
    struct : BlockStructure
        Square structure of ``m`` (padded).
    m : ndarray, shape (n, n)
    d, g : ndarray
        A scaling that certifies ``beta`` strictly (``d`` block diagonal, positive definite).
    beta : float

    Returns
    -------
    (d, g) or None
        None when ``(d, g)`` does not certify ``beta`` strictly (no centre is sought).
    """
    n = struct.n
    try:
        t0 = np.linalg.cholesky(np.asarray(d, complex)).conj().T  # block upper triangular
    except np.linalg.LinAlgError:
        return None
    t0i = sla.solve_triangular(t0, np.eye(n), lower=False)
    mt = t0 @ m @ t0i
    ghat = t0i.conj().T @ np.asarray(g, complex) @ t0i
    use_g = any(b.kind == REAL for b in struct.blocks)
    lay = _Layout(struct, use_g)
    x = lay.coords(np.eye(n, dtype=complex), ghat if use_g else np.zeros((n, n), complex))
    # (an optimum can have a huge G, e.g. where real μ is 0: the ball holds the start)
    rho = max(G_RADIUS * np.sqrt(n), 2.0 * float(np.linalg.norm(x[lay.nd :])))
    bar = _Barrier(lay, mt, rho, 1.0)
    lam = float(beta) ** 2
    if not np.isfinite(bar.value(x, lam)):
        return None
    x, _ = _center(bar, x, lam, CENTRE_MAXITER, CENTRE_TOL)
    dc, gc = lay.dg(x)
    dc = t0.conj().T @ dc @ t0
    gc = t0.conj().T @ gc @ t0
    return 0.5 * (dc + dc.conj().T), 0.5 * (gc + gc.conj().T)
