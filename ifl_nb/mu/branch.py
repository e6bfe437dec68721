"""Branch and bound on the real blocks: upper bounds of real and mixed μ below the D,G bound.

The D,G bound is continuous in ``M``; real μ is not, and with lightly damped modes the D,G
bound can lie far above it (a 4-parameter random modal problem: 0.474 against an exact
0.439 at the peak; 0.775 against 0.346 at a single frequency of an 8-parameter one).  The
bound is tightened by splitting the box of the real block values.

For a box of the real blocks with centre ``C`` and half-widths ``R`` (complex blocks keep
their whole ball, radius ``1/β``) every Δ of the box is ``C + R Δ'`` with Δ' in the unit
structured ball, and

    det(I - M Δ) = det(I - M C) · det(I - M' Δ'),        M' = (I - M C)⁻¹ M R,

so the box holds no destabilising Δ when ``I - M C`` is regular and the D,G bound of ``M'``
is below 1.  :func:`prove_upper` splits the boxes that fail (halving the real block whose
radius the bound is most sensitive to) until every leaf is certified — then ``μ(M) < β`` —
or a node budget is spent; the first failing box and every 16th after it are searched for a
destabilising Δ, which disproves β.  Each leaf keeps its ``(D, G)``: :func:`check_leaf`
re-verifies it independently.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .stacked import supports, upper_stack
from .structure import REAL, BlockStructure
from .upper import Scalings, check_lmi, upper_bound

#: a leaf is accepted when its D,G value is at most 1 - LEAF_MARGIN (room for the rounding
#: of forming M' = (I - M C)⁻¹ M R)
LEAF_MARGIN = 1e-7
#: condition number of I - M C above which a box is split rather than certified
COND_MAX = 1e8


@dataclass
class Leaf:
    """One certified box of the real block values (in the units of Δ itself).

    Attributes
    ----------
    centre, radius : ndarray, shape (nreal,)
        Centre and half-width of each real block's interval, in ``blk`` order of the real
        blocks.
    d, g : ndarray, shape (n, n)
        Scalings with ``M'ᴴ D M' + j(G M' - M'ᴴ G) - D ≼ 0`` for the box's ``M'``.
    """

    centre: np.ndarray
    radius: np.ndarray
    d: np.ndarray
    g: np.ndarray
    params: np.ndarray | None = field(default=None, repr=False)


@dataclass
class BranchResult:
    """Result of :func:`prove_upper`.

    Attributes
    ----------
    proven : bool
        True when every box is certified: ``μ(M) < beta``.
    beta : float
        The bound that was tested.
    reason : str
        ``"proven"``, ``"budget"`` (node budget spent), ``"destabilising"`` (the lower-bound
        search inside a box found a destabilising Δ with max block norm ≤ 1/beta, so
        μ(M) ≥ beta: ``delta``) or ``"singular"`` (a box centre C makes ``I - M C``
        singular: the same conclusion, ``delta`` = C).
    nodes : int
        Boxes examined.
    solves : int
        D,G optimisations run (the other boxes were certified by their parent's scalings).
    leaves : list of Leaf
        The certified boxes (all of them when ``proven``).
    delta : ndarray or None
        Padded destabilising Δ (``det(I - M Δ) ≈ 0``, checked) when the search disproved
        ``beta``.
    """

    proven: bool
    beta: float
    reason: str
    nodes: int
    solves: int
    leaves: list = field(default_factory=list, repr=False)
    delta: np.ndarray | None = field(default=None, repr=False)


def real_blocks(st: BlockStructure):
    return [b for b in st.blocks if b.kind == REAL]


def box_matrices(st: BlockStructure, m: np.ndarray, beta: float, centre, radius):
    """``(I - M C)``, ``(I - M C)⁻¹ M`` and the diagonal of R for one box (padded M)."""
    n = st.n
    cdiag = np.zeros(n)
    rdiag = np.full(n, 1.0 / beta)
    for k, b in enumerate(real_blocks(st)):
        cdiag[b.sl] = centre[k]
        rdiag[b.sl] = radius[k]
    a = np.eye(n) - m * cdiag[None, :]
    return a, np.linalg.solve(a, m), rdiag


def check_leaf(st: BlockStructure, m: np.ndarray, beta: float, leaf: Leaf) -> bool:
    """Independent check of one leaf's certificate (padded ``M``).

    Rebuilds ``M'`` for the box and checks the D,G inequality at level 1 with
    :func:`ifl_nb.mu.upper.check_lmi`, and that ``I - M C`` is well conditioned.
    """
    a, n_mat, rdiag = box_matrices(st, m, beta, leaf.centre, leaf.radius)
    if np.linalg.cond(a) > COND_MAX:
        return False
    _, ok = check_lmi(n_mat * rdiag[None, :], leaf.d, leaf.g, 1.0)
    return bool(ok)


def _sensitivity(st, n_mat, rdiag, d, g, nreal):
    """d λmax / d log r_k of the D,G value for fixed (D, G), one entry per real block.

    With ``M' = N R`` and the top generalised eigenvector ``v`` of
    ``(M'ᴴ D M' + j(G M' - M'ᴴ G), D)``:
    ``∂λ/∂r_k = 2 Re(vᴴ E_k Nᴴ D M' v) - 2 Im(vᴴ G N E_k v)``, ``E_k`` the block's columns.
    """
    import scipy.linalg as sla

    mp = n_mat * rdiag[None, :]
    h = mp.conj().T @ d @ mp + 1j * (g @ mp - mp.conj().T @ g.conj().T)
    h = 0.5 * (h + h.conj().T)
    try:
        _, v = sla.eigh(h, d, subset_by_index=[h.shape[0] - 1, h.shape[0] - 1])
    except (np.linalg.LinAlgError, ValueError):
        return np.ones(nreal)
    v = v[:, 0]
    t1 = np.conj(v) * (n_mat.conj().T @ (d @ (mp @ v)))  # per column of N
    t2 = (v.conj() @ g @ n_mat) * v
    per_col = 2.0 * t1.real - 2.0 * t2.imag
    out = np.empty(nreal)
    for k, b in enumerate(real_blocks(st)):
        out[k] = rdiag[b.offset] * per_col[b.sl].sum()
    return out


def _delta_of(st: BlockStructure, centre, dprime, radius=None, beta=None):
    """Padded Δ = C + R Δ' of a box (Δ' None: the centre itself)."""
    n = st.n
    delta = np.zeros((n, n), complex)
    for k, b in enumerate(real_blocks(st)):
        delta[b.sl, b.sl] = centre[k] * np.eye(b.size)
    if dprime is not None:
        rdiag = np.full(n, 1.0 / beta)
        for k, b in enumerate(real_blocks(st)):
            rdiag[b.sl] = radius[k]
        delta = delta + rdiag[:, None] * dprime
    return delta


def _search_box(st, m, mp, beta, centre, radius, res):
    """A destabilising Δ of ``m`` inside the box (max block norm ≤ 1/β), or None."""
    from .lower import DET_TOL, certify, lower_bound

    try:
        lb = lower_bound(st, mp, ub=max(res.bound, 1.0) * 1.01)
    except (np.linalg.LinAlgError, ValueError):
        return None
    if lb.delta is None or lb.bound < 1.0:
        return None
    delta = _delta_of(st, centre, lb.delta, radius, beta)
    resid, bound = certify(st, m, delta)
    if resid <= DET_TOL and bound >= beta * (1 - 1e-9):
        return delta
    return None


def prove_upper(
    st: BlockStructure,
    m: np.ndarray,
    beta: float,
    *,
    p0: np.ndarray | None = None,
    max_nodes: int = 2000,
    accuracy: float = 1e-3,
    keep_leaves: bool = True,
    search_every: int = 16,
    leaf_level: float = 1.0 - LEAF_MARGIN,
    early_stop: bool = True,
    boxes: list[Leaf] | None = None,
) -> BranchResult:
    """Try to prove ``μ(M) < beta`` by branch and bound on the real blocks.

    Parameters
    ----------
    st : BlockStructure
        The structure; only its real blocks are split (complex blocks keep their ball).
    m : ndarray, shape (n, n)
        Padded square matrix (``st.pad(M)``).
    beta : float
        The bound to prove.
    p0 : ndarray, optional
        Warm start of the root's D,G optimisation (``UpperResult.params``).
    max_nodes : int
        Budget of boxes examined.
    accuracy : float
        Optimality target of each box's D,G optimisation (every leaf is certified by its own
        (D, G) whatever the value; the optimisation also stops as soon as the box is
        certified).  On a 61-block problem 1e-3 took 419 boxes in 18 s, 1e-4 425 in 23 s
        and 1e-2 555 in 18 s.
    keep_leaves : bool
        Keep the certificates of the leaves (memory: two n×n matrices per leaf).
    search_every : int
        Run the lower-bound search (:func:`ifl_nb.mu.lower.lower_bound`) on ``M'`` of the
        first box that fails (the root) and of every ``search_every``-th after it: a Δ'
        with ``μ``-lower ≥ 1 there gives the destabilising ``Δ = C + R Δ'`` of the
        original problem, which ends the search (``beta`` cannot be proven).  0: never.
    leaf_level : float
        A box is certified when its D,G value is at most this (≤ ``1 - LEAF_MARGIN``).  A
        lower level leaves each leaf's scaling room to stay valid at nearby frequencies
        (the whole-axis covering of :func:`ifl_nb.mu.analysis.robust_stability` proves
        its leaves at ``1 / (1 + cert_tol)``).
    early_stop : bool
        Stop each box's D,G optimisation as soon as it certifies the box (fastest proof);
        False: optimise it to ``accuracy`` (leaves with the most room below the level).
    boxes : list of Leaf, optional
        Start from this partition of the box instead of the whole box (e.g. the leaves of a
        proof at a nearby frequency, for the same ``beta``): each box is first tried with
        its own scalings.  The boxes must tile ``|δ| ≤ 1/beta`` (not checked).

    Returns
    -------
    BranchResult
    """
    if beta <= 0:
        raise ValueError("prove_upper: beta must be positive")
    reals = real_blocks(st)
    nreal = len(reals)
    sc = Scalings(st)
    rad0 = np.full(nreal, 1.0 / beta)
    if boxes:
        stack = [(b.centre, b.radius, (b.d, b.g), b.params) for b in boxes[::-1]]
    else:
        stack = [(np.zeros(nreal), rad0, None, p0)]
    if not 0.0 < leaf_level <= 1.0 - LEAF_MARGIN:
        raise ValueError(f"prove_upper: leaf_level must be in (0, 1 - {LEAF_MARGIN}]")
    if supports(sc):
        # 1 × 1 blocks: the boxes of a chunk solved at once by the stacked Newton solver
        def solve(mps, starts, target):
            return upper_stack(sc, mps, starts, accuracy=accuracy, target=target)

        chunk = BOX_CHUNK
    else:

        def solve(mps, starts, target):
            return [
                upper_bound(
                    sc,
                    mk,
                    None if not np.all(np.isfinite(pk)) else pk,
                    accuracy=accuracy,
                    newton=True,
                    target=None if target is None else float(tk),
                )
                for mk, pk, tk in zip(
                    mps, starts, target if target is not None else [None] * len(mps), strict=True
                )
            ]

        chunk = 1
    return _prove_chunks(
        st, sc, m, beta, stack, max_nodes, keep_leaves, search_every, leaf_level, early_stop,
        solve, chunk,
    )  # fmt: skip


def _children(st, n_mat, rdiag, res, centre, radius, nreal):
    """The two halves of a failed box along its most sensitive real block."""
    sens = _sensitivity(st, n_mat, rdiag, res.d, res.g, nreal)
    if not np.all(np.isfinite(sens)) or np.all(sens <= 0):
        sens = radius.copy()
    k = int(np.argmax(sens))
    half = 0.5 * radius[k]
    out = []
    for sgn in (1.0, -1.0):
        c2 = centre.copy()
        r2 = radius.copy()
        c2[k] += sgn * half
        r2[k] = half
        out.append((c2, r2, (res.d, res.g), res.params))
    return out


#: boxes solved together by the stacked Newton solver in :func:`prove_upper` (the last
#: ones pushed, so the tree is still explored depth first chunk by chunk)
BOX_CHUNK = 64


def _prove_chunks(
    st, sc, m, beta, stack, max_nodes, keep_leaves, search_every, leaf_level, early_stop,
    solve, chunk,
) -> BranchResult:  # fmt: skip
    """The loop of :func:`prove_upper`: up to ``chunk`` boxes from the top of ``stack`` at a
    time, their D,G optimisations by ``solve(matrices, warm starts, targets)``.

    Each box is first tried with its parent's scalings; the boxes of a chunk are examined
    before any of their children; the budget counts boxes examined.
    """
    nreal = len(real_blocks(st))
    thr = leaf_level**2
    nodes = solves = fails = 0
    leaves: list[Leaf] = []
    while stack:
        take = min(chunk, len(stack), max_nodes - nodes)
        if take <= 0:
            return BranchResult(False, beta, "budget", nodes, solves, leaves)
        batch = stack[-take:][::-1]
        del stack[-take:]
        pending = []
        for centre, radius, dg, p in batch:
            nodes += 1
            try:
                a, n_mat, rdiag = box_matrices(st, m, beta, centre, radius)
            except np.linalg.LinAlgError:
                return BranchResult(
                    False, beta, "singular", nodes, solves, leaves, _delta_of(st, centre, None)
                )
            mp = n_mat * rdiag[None, :]
            well = np.linalg.cond(a) <= COND_MAX
            if dg is not None and well and check_lmi(mp, dg[0], dg[1], thr)[1]:
                # the parent's scalings often certify a child outright
                if keep_leaves:
                    leaves.append(Leaf(centre, radius, dg[0], dg[1], p))
                continue
            pending.append((centre, radius, n_mat, rdiag, mp, p, well))
        if not pending:
            continue
        mps = np.stack([x[4] for x in pending])
        p0 = np.full((len(pending), sc.np), np.nan)
        for j, x in enumerate(pending):
            if x[5] is not None:
                p0[j] = x[5]
        target = np.full(len(pending), leaf_level - LEAF_MARGIN) if early_stop else None
        ups = solve(mps, p0, target)
        solves += len(pending)
        children = []
        for (centre, radius, n_mat, rdiag, mp, _, well), res in zip(pending, ups, strict=True):
            if res.bound <= leaf_level and not res.fallback and well:
                if keep_leaves:
                    leaves.append(Leaf(centre, radius, res.d, res.g, res.params))
                continue
            fails += 1
            if search_every and (fails - 1) % search_every == 0:
                delta = _search_box(st, m, mp, beta, centre, radius, res)
                if delta is not None:
                    return BranchResult(False, beta, "destabilising", nodes, solves, leaves, delta)
            if nreal == 0:
                return BranchResult(False, beta, "budget", nodes, solves, leaves)
            children.extend(_children(st, n_mat, rdiag, res, centre, radius, nreal))
        stack.extend(children[::-1])
    return BranchResult(True, beta, "proven", nodes, solves, leaves)


def prove_mu_below(m, blk, beta: float, *, max_nodes: int = 2000, **kw) -> BranchResult:
    """Prove ``μ(M) < beta`` by branch and bound on the real blocks of ``blk``.

    Parameters
    ----------
    m : array_like, shape (Σc, Σr)
        One complex matrix.
    blk : array_like of int, shape (nb, 2)
        Block structure (MATLAB notation, as in :func:`ifl_nb.mu.mussv`).
    beta : float
        The bound to prove.
    max_nodes : int
        Budget of boxes examined.
    **kw
        Passed to :func:`prove_upper` (``accuracy``, ``keep_leaves``, ``p0``).

    Returns
    -------
    BranchResult
        ``proven`` True: every box of the real blocks is certified by its own (D, G)
        (``leaves``, each re-checkable with :func:`check_leaf` on ``st.pad(m)``).
    """
    from .structure import parse_blk

    st = parse_blk(blk)
    m = np.asarray(m)
    if m.shape != (st.m_rows, st.m_cols):
        raise ValueError(
            f"prove_mu_below: M has shape {m.shape} but blk needs ({st.m_rows}, {st.m_cols})"
        )
    return prove_upper(st, st.pad(m), beta, max_nodes=max_nodes, **kw)
