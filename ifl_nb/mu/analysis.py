"""Robust stability, robust performance and nominal performance from μ.

Conventions (see the seed's section 8.1): ``sys`` is the closed loop from the uncertainty
inputs ``w_p`` (and disturbances ``w``) to the uncertainty outputs ``z_p`` (and criteria
``z``); the normalised uncertainty closes ``w_p = Δ z_p`` with ``‖Δ_i‖ ≤ 1``.  The seed
writes ``w_p = -Δ z_p``; the admissible set is symmetric, so μ is the same and the
destabilising Δ for that convention is the negative of the one reported here.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from types import SimpleNamespace

import control
import numpy as np
from scipy.optimize import minimize_scalar

from ifl_nb.frequency import freqresp
from ifl_nb.threads import blas_one_thread, one_blas_thread

from .engine import MussvInfo, MussvOptions, mussv
from .lower import eig_triples, track_eigenvalue, zero_frequency_lower
from .structure import REAL, block_norms, delta_blocks, parse_blk


@dataclass
class RobustStabilityResult:
    """Result of :func:`robust_stability`.

    Attributes
    ----------
    mu_upper, mu_lower : float
        Peak of the μ upper bound and of the lower bound over frequency.  With
        ``axis_certified`` the upper bound holds on the whole frequency axis (see
        ``intervals``); else it is the peak over the evaluated frequencies.
    margin_lower, margin_upper : float
        Bounds on the stability margin ``1/μ``: every admissible Δ scaled by less than
        ``margin_lower`` keeps the loop stable; the Δ below (of size ``margin_upper``)
        destabilises it.  ``margin_upper`` is inf when no destabilising Δ was found.
    critical_frequency : float
        Frequency (rad/s) at which ``delta`` puts a closed-loop pole on the imaginary axis;
        ``inf`` when ``delta`` makes the loop ill-posed (``I - D Δ`` singular, ``D`` the
        feedthrough of T11: a pole passes through infinity).
    peak_frequency : float
        Frequency (rad/s) of the peak of the upper bound: the highest point evaluated (grid,
        refinement, ω = 0 and the certificate's own points).  With the whole-axis
        certificate ``mu_upper`` is the certified bound, at or above that point's value.
    delta : ndarray or None
        Smallest destabilising perturbation found, ``(Σr) × (Σc)``, max block norm
        ``1/mu_lower``, loop ``w_p = Δ z_p``.
    delta_blocks : list or None
        Block values of ``delta`` in ``blk`` order.
    closed_loop_pole : complex
        The closed-loop pole nearest to ``j·critical_frequency`` when the loop is closed with
        ``delta`` (its real part is ~0); ``complex(inf)`` for an ill-posed loop.
    robustly_stable : bool or None
        True when ``mu_upper < 1``, False when ``mu_lower >= 1``, None in between.
    omega : ndarray
        Frequency grid (rad/s), including the refinement points.
    bounds : ndarray, shape (nw, 2)
        μ upper and lower bounds on ``omega`` (for plotting).
    info : MussvInfo
        Certificates on the grid.
    branch : BranchSummary or None
        What the branch and bound on the real blocks proved (``bnb_gap`` given), else None.
    nominally_stable : bool
        The loop itself is stable (μ presumes it).  When it is not, the result holds the grid
        bounds only and ``robustly_stable`` is False whatever μ says.
    spectral_abscissa : float
        Largest real part of the loop's poles (after ``remove_hidden``), 1/s.
    hidden_modes_removed : int
        Marginal modes no Δ channel excites or sees, removed first (``remove_hidden``).
    intervals : ndarray, shape (k, 3)
        The whole-axis certificate (``certify=True``): contiguous tiles ``(ω_lo, ω_hi, β)``
        covering [0, ∞) (``ω_hi`` of the last is inf) with μ(T11(jω)) ≤ β for EVERY ω in
        each tile, not only at evaluated frequencies: one D,G scaling per tile satisfies
        the D,G inequality on the whole tile, proved by the imaginary eigenvalues of a
        Hamiltonian matrix (:mod:`ifl_nb.mu.certificate`).  Empty when not computed.
    axis_certified : bool
        The tiles cover the whole axis.  Then ``mu_upper`` is the largest β of the tiles
        (so ``margin_lower`` and ``robustly_stable`` hold for every frequency, ω = 0 and
        ω → ∞ included); otherwise ``mu_upper`` is the peak over the evaluated frequencies
        only.
    certificate_points : int
        Frequencies solved by the covering in addition to the grid and ω = 0.
    interval_scalings : list
        Per tile, ``(ω, dl, dr, g)``: the frequency where its scaling was solved and the
        scaling, which satisfies ``Mᴴ dl M + j(g M - Mᴴ gᴴ) - β² dr ≺ 0`` on the whole tile
        (M = T11(jω), β the tile's).  A tile proven by branch and bound (``certify_bnb``)
        has ``(ω, None, None, leaves)`` instead: boxes of the real blocks that tile
        ``|δ| ≤ 1/β``, each with its own (D, G); one proven by vertex zero exclusion
        ``(ω, None, "hull", boxes)``, ``(centre, radius)`` pairs of δ tiling the box, each
        box's vertex values ``det(I - M diag(v))`` in an open half-plane on the whole tile
        (see ``_tile_scaling`` and :mod:`ifl_nb.mu.hull`).

    The destabilising perturbation in the seed's loop convention ``w_p = -Δ z_p`` is
    :attr:`seed_delta` (``-delta``): close it with :meth:`ifl_nb.ifl.UncertainPlant.close`
    or :func:`ifl_nb.simulation.close_delta`.
    """

    mu_upper: float
    mu_lower: float
    margin_lower: float
    margin_upper: float
    critical_frequency: float
    peak_frequency: float
    delta: np.ndarray | None
    delta_blocks: list | None
    closed_loop_pole: complex
    robustly_stable: bool | None
    omega: np.ndarray
    bounds: np.ndarray
    info: MussvInfo = field(repr=False)
    branch: BranchSummary | None = None
    nominally_stable: bool = True
    spectral_abscissa: float = float("nan")
    hidden_modes_removed: int = 0
    intervals: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)), repr=False)
    axis_certified: bool = False
    certificate_points: int = 0
    interval_scalings: list = field(default_factory=list, repr=False)

    @property
    def seed_delta(self) -> np.ndarray | None:
        """``delta`` in the seed's convention ``w_p = -Δ z_p`` (None when none was found)."""
        return None if self.delta is None else -np.asarray(self.delta)


@dataclass
class BranchSummary:
    """Branch and bound of :func:`robust_stability` (see :mod:`ifl_nb.mu.branch`).

    Attributes
    ----------
    beta : float
        The peak of the upper bound afterwards: μ < beta at every frequency evaluated
        (grid, refinement points, ω = 0), by a proof or by the D,G bound.
    dg_peak : float
        The peak of the D,G bound before the branch and bound.
    target : float
        The bound aimed at, ``mu_lower / (1 - bnb_gap)``.
    reached : bool
        True when ``beta <= target``: the gap asked for was reached.
    omega : ndarray
        Frequencies (rad/s) whose D,G bound was replaced by a branch-and-bound bound.
    values : ndarray
        The bound proven at each of them.
    nodes : int
        Boxes examined in all (every one a D,G evaluation).
    """

    beta: float
    dg_peak: float
    target: float
    reached: bool
    omega: np.ndarray
    values: np.ndarray
    nodes: int


@dataclass
class RobustPerformanceResult:
    """Result of :func:`robust_performance`.

    Attributes
    ----------
    mu_upper, mu_lower : float
        Peak of μ with the performance block appended.
    peak_frequency : float
        rad/s.
    robust_performance : bool or None
        True when ``mu_upper < 1``, False when ``mu_lower >= 1``, None in between.
    blk : ndarray
        Augmented block structure (the performance block last).
    omega, bounds, info
        Grid, bounds and certificates.
    """

    mu_upper: float
    mu_lower: float
    peak_frequency: float
    robust_performance: bool | None
    blk: np.ndarray
    omega: np.ndarray
    bounds: np.ndarray
    info: MussvInfo = field(repr=False)


@dataclass
class NominalPerformanceResult:
    """Result of :func:`nominal_performance`.

    Attributes
    ----------
    hinf_norm : float
        Peak of σ̄ of the (scaled) performance channel over frequency (refined); inf when
        the loop is unstable.
    peak_frequency : float
        rad/s.
    nominal_performance : bool
        ``hinf_norm < 1``.
    omega, sigma_max : ndarray
        Grid and σ̄ on it.
    stable : bool
        The loop is nominally stable.
    """

    hinf_norm: float
    peak_frequency: float
    nominal_performance: bool
    omega: np.ndarray
    sigma_max: np.ndarray
    stable: bool = True


# --------------------------------------------------------------------------------------
@dataclass
class _Single:
    delta: np.ndarray
    dg: tuple | None = None


def _check_ss(sys, who: str, *, require_stable: bool = True):
    if not isinstance(sys, control.StateSpace):
        raise TypeError(f"{who}: sys must be a control.StateSpace, got {type(sys).__name__}")
    if control.isdtime(sys, strict=True):
        raise ValueError(f"{who}: only continuous-time systems are supported")
    a = np.asarray(sys.A, float)
    if a.size and require_stable:
        ev = np.linalg.eigvals(a)
        if np.max(ev.real) >= 0:
            raise ValueError(
                f"{who}: the nominal closed loop is not stable (largest real part of the "
                f"poles {np.max(ev.real):.4g}); μ analysis needs a stabilised loop"
            )


def default_grid(sys, n: int = 300) -> np.ndarray:
    """Log-spaced grid covering the poles of ``sys`` plus its lightly damped modal frequencies.

    Parameters
    ----------
    sys : control.StateSpace
    n : int
        Number of log-spaced points.
    """
    a = np.asarray(sys.A, float)
    ev = np.linalg.eigvals(a) if a.size else np.array([-1.0])
    mag = np.abs(ev)
    mag = mag[mag > 0]
    if mag.size == 0:
        mag = np.array([1.0])
    lo, hi = mag.min() / 10.0, mag.max() * 10.0
    grid = np.logspace(np.log10(lo), np.log10(hi), n)
    # lightly damped modes: their peaks can be narrower than the grid spacing
    zeta = -ev.real / np.maximum(np.abs(ev), 1e-300)
    modes = np.abs(ev.imag[(zeta < 0.2) & (ev.imag > 0)])
    return np.unique(np.concatenate([grid, modes]))


def _grid(sys, omega) -> np.ndarray:
    """``omega`` sorted (default: :func:`default_grid`); refused when empty or not finite."""
    if omega is None:
        return default_grid(sys)
    om = np.sort(np.atleast_1d(np.asarray(omega, float)))
    if om.size == 0:
        raise ValueError("omega: no frequencies given (an empty grid)")
    if not np.all(np.isfinite(om)) or np.any(om < 0):
        raise ValueError(f"omega: frequencies must be finite and >= 0 rad/s, got {om}")
    return om


def _local_maxima(y: np.ndarray, k: int) -> np.ndarray:
    """Indices of the k largest local maxima of y (end points included)."""
    n = len(y)
    if n < 3:
        return np.argsort(-y)[:k]
    is_max = np.zeros(n, bool)
    is_max[1:-1] = (y[1:-1] >= y[:-2]) & (y[1:-1] >= y[2:])
    is_max[0] = y[0] >= y[1]
    is_max[-1] = y[-1] >= y[-2]
    idx = np.nonzero(is_max)[0]
    return idx[np.argsort(-y[idx])][:k]


def _refine_peak(fun, omega, i, maxiter: int = 30):
    """Maximise fun(ω) in log ω between the neighbours of grid point i."""
    lo = np.log(omega[max(i - 1, 0)])
    hi = np.log(omega[min(i + 1, len(omega) - 1)])
    if i == 0:
        lo = lo - (hi - lo)
    if i == len(omega) - 1:
        hi = hi + (hi - lo)
    if hi <= lo:
        return omega[i], fun(omega[i])
    res = minimize_scalar(
        lambda x: -fun(np.exp(x)),
        bounds=(lo, hi),
        method="bounded",
        options={"xatol": 1e-6 * max(1.0, abs(lo)), "maxiter": maxiter},
    )
    return float(np.exp(res.x)), -float(res.fun)


def _dm_domega(a, b, c, w):
    """M(jω) and dM/dω for a state-space model."""
    n = a.shape[0]
    r = np.linalg.solve(1j * w * np.eye(n) - a, np.column_stack([b]))
    m = c @ r
    dm = -1j * (c @ np.linalg.solve(1j * w * np.eye(n) - a, r))
    return m, dm


class Resolvent:
    """``M(jω) = C (jωI - A)⁻¹ B + D`` and ``dM/dω`` of one realisation, evaluated many times.

    When ``A`` is diagonalisable with a well-conditioned eigenvector matrix
    (``cond(V) ≤ condmax``), ``M = C V diag(1/(jω - λ)) V⁻¹ B + D`` costs O(n·p·q) per
    frequency instead of two dense solves of the n-state system; otherwise the dense
    solves are used.
    """

    def __init__(self, a, b, c, d, condmax: float = 1e8):
        self.a, self.b, self.c, self.d = a, b, c, d
        self.lam = None
        n = a.shape[0]
        if n:
            lam, v = np.linalg.eig(a)
            with np.errstate(all="ignore"):
                cond = np.linalg.cond(v)
            if np.isfinite(cond) and cond <= condmax:
                self.lam = lam
                self.cv = c @ v
                self.wb = np.linalg.solve(v, b)

    @classmethod
    def of(cls, sys) -> Resolvent:
        """The resolvent of a state-space system (real A, complex B and C for the solves)."""
        return cls(
            np.asarray(sys.A, float),
            np.asarray(sys.B, float) + 0j,
            np.asarray(sys.C, float) + 0j,
            np.asarray(sys.D, float),
        )

    def __call__(self, w: float):
        """``(M(jω), dM/dω)``."""
        if self.lam is None:
            m, dm = _dm_domega(self.a, self.b, self.c, w)
            return m + self.d, dm
        r = 1.0 / (1j * w - self.lam)
        m = (self.cv * r[None, :]) @ self.wb + self.d
        dm = -1j * ((self.cv * (r * r)[None, :]) @ self.wb)
        return m, dm


#: :func:`real_crossing` stops following a crossing below this fraction of its start
#: frequency (ω → 0 is covered by the zero-frequency search of :func:`robust_stability`)
CROSSING_FLOOR = 1e-3


def real_crossing(
    sys, blk, q, omega0, lam0=None, *, rounds: int = 12, newton: int = 30, resolvent=None
):
    """Smallest scaling of a real-block direction that puts a pole on the imaginary axis.

    For a perturbation direction ``q`` (``(Σr) × (Σc)``, unit block norms), the loop with
    ``ρ q`` has a pole at ``jω`` when ``1/ρ`` is a real eigenvalue of ``M(jω) q``.  Starting
    at ``omega0``, ω is solved by Newton's method for ``Im λ(ω) = 0``; the real scalar blocks
    are then moved to the vertex given by the reduced gradient along that curve (ω absorbs
    ``Im dλ``), as long as the crossing improves.

    ``resolvent`` (a :class:`Resolvent` of ``sys``) is reused between calls when given.

    Returns
    -------
    (lam, omega, q) : the real eigenvalue ``λ = 1/ρ`` (0 when none found), its frequency
    (rad/s) and the direction.
    """
    st = parse_blk(blk)
    if resolvent is None:
        resolvent = Resolvent.of(sys)
    # index of each real 1×1 block in the rows of q / columns of M
    rpos_r, rpos_c = [], []
    r0 = c0 = 0
    for blkk in st.blocks:
        if blkk.kind == REAL and blkk.size == 1:
            rpos_r.append(r0)
            rpos_c.append(c0)
        r0 += blkk.rows
        c0 += blkk.cols
    rpos_r = np.array(rpos_r, int)
    rpos_c = np.array(rpos_c, int)

    def eig_near(w, qq, lam_ref):
        m, dm = resolvent(w)
        ev, vl, vr = eig_triples(m @ qq)
        if lam_ref is None:
            score = np.abs(ev) - 10 * np.abs(ev.imag) - 10 * np.maximum(-ev.real, 0)
            k = int(np.argmax(score))
        else:
            k = int(np.argmin(np.abs(ev - lam_ref)))
        return ev[k], vr[:, k], vl[:, k], m, dm

    def newton_w(w, qq, lam_ref):
        # the eigenvalue is followed from one ω to the next by inverse iteration (one LU of
        # M q instead of its whole eigen-decomposition); a converged one is confirmed by
        # the full decomposition, so the crossing returned is the same as without tracking
        lam, x, y, tracked = lam_ref, None, None, False
        for _ in range(newton):
            if not tracked:
                lam, x, y, m, dm = eig_near(w, qq, lam)
            else:
                m, dm = resolvent(w)
                lam, x, y = track_eigenvalue(m @ qq, lam, x, y, steps=2)
            s = np.vdot(y, x)
            dl = np.vdot(y, dm @ qq @ x) / s
            if abs(lam.imag) <= 1e-13 * abs(lam):
                if tracked:
                    lam, x, y, m, dm = eig_near(w, qq, lam)
                    s = np.vdot(y, x)
                    dl = np.vdot(y, dm @ qq @ x) / s
                    if abs(lam.imag) > 1e-13 * abs(lam):
                        tracked = False  # not confirmed: go on with full decompositions
                        continue
                return lam, w, x, y, m, dl
            tracked = True
            if dl.imag == 0:
                break
            step = -lam.imag / dl.imag
            step = np.clip(step, -0.3 * w, 0.3 * w)
            w = w + step
            if w <= omega_floor:
                break
        return None

    # a crossing that walks below this fraction of its start frequency is left to the ω = 0
    # search (the steps in ω are at most 30 %, so following it there costs most of the
    # budget: the Shuttle's starts near 0.01 rad/s took a quarter of its analysis)
    omega_floor = CROSSING_FLOOR * omega0
    best = (0.0, omega0, q)
    qq = q.copy()
    lam_ref = lam0
    w = omega0
    seen = set()
    for _ in range(rounds):
        key = tuple(np.sign(qq[rpos_r, rpos_c].real).tolist())
        if key in seen:
            break
        seen.add(key)
        out = newton_w(w, qq, lam_ref)
        if out is None:
            break
        lam, w, x, y, m, dl = out
        if lam.real <= best[0] * (1 + 1e-12):
            break
        best = (float(lam.real), float(w), qq.copy())
        if len(rpos_r) == 0 or dl.imag == 0:
            break
        yt = m.conj().T @ y
        s = np.vdot(y, x)
        cder = np.conj(yt[rpos_r]) * x[rpos_c] / s
        h = cder.real - dl.real * cder.imag / dl.imag
        qn = qq.copy()
        qn[rpos_r, rpos_c] = np.where(h >= 0, 1.0, -1.0)
        qq = qn
        lam_ref = lam
    return best


def closed_loop_poles(sys, delta) -> np.ndarray:
    """Poles of the loop ``w_p = Δ z_p`` closed around ``sys`` (``A + B Δ (I - D Δ)⁻¹ C``)."""
    a = np.asarray(sys.A, float)
    b = np.asarray(sys.B)
    c = np.asarray(sys.C)
    d = np.asarray(sys.D)
    if a.size == 0:  # a static gain has no poles (its Δ makes I - D Δ singular)
        return np.array([], dtype=complex)
    k = delta @ np.linalg.inv(np.eye(d.shape[0]) - d @ delta)
    return np.linalg.eigvals(a + b @ k @ c)


@one_blas_thread
def robust_stability(
    sys,
    blk,
    omega=None,
    *,
    opts: MussvOptions | None = None,
    refine: bool = True,
    npeaks: int = 2,
    ndirs: int = 12,
    grid_accuracy: float | None = 1e-3,
    bnb_gap: float | None = None,
    bnb_nodes: int = 2000,
    remove_hidden: bool = False,
    certify: bool = False,
    cert_tol: float = 1e-2,
    cert_max_points: int = 600,
    certify_bnb: bool | None = None,
    cert_bnb_nodes: int = 300,
    on_point=None,
) -> RobustStabilityResult:
    """Robust stability of the closed loop T11 against the normalised Δ.

    Parameters
    ----------
    sys : control.StateSpace
        Nominally stable closed loop from ``w_p`` to ``z_p`` (T11).
    blk : array_like of int, shape (nb, 2)
        Block structure (MATLAB notation); e.g. ``[[-1, 0]] * npv`` for ``npv`` real
        parameters.
    omega : array_like, optional
        Frequency grid, rad/s (default: :func:`default_grid`).
    opts : MussvOptions, optional
    refine : bool
        Refine the real lower bound by the imaginary-axis crossing search, and (without
        ``certify``) the peaks by a local search in ω (both bounds).
    npeaks : int
        Number of grid maxima of each bound that are refined.
    ndirs : int
        Number of real-block vertex patterns tried in the imaginary-axis crossing search.
    grid_accuracy : float or None
        Optimality target of the upper bound on the grid and during the peak search
        (``MussvOptions.accuracy``); the refined peaks are then evaluated with
        ``opts.accuracy``.  Every grid value is a certified bound either way; a coarser
        target only makes it less tight (by about this relative amount in β², e.g.
        ≤ 0.05 % in μ at 1e-3 on a 61-real-block problem), at half the cost.  None: use
        ``opts.accuracy`` everywhere.
    bnb_gap : float, optional
        Structures with real blocks: tighten the peak of the upper bound by branch and bound
        on the real blocks (:func:`ifl_nb.mu.branch.prove_upper`) towards
        ``mu_lower / (1 - bnb_gap)``: every evaluated frequency whose D,G bound is above the
        target is proven below it, the target rising along a ladder of 8 steps up to the
        D,G peak when a frequency's proof exceeds ``bnb_nodes`` boxes.  The D,G bound of
        real μ can lie well above it with many real parameters and lightly damped modes
        (random modal problems: gaps of 7 % with 4 parameters, 16-30 % with 16-61).  The
        cost grows quickly with the number of real blocks: seconds up to ~30 blocks, tens
        of seconds per frequency and per rung at 61.  None (default): no branch and bound.
    bnb_nodes : int
        Box budget of each frequency's proof.
    remove_hidden : bool
        First remove the marginal modes that no Δ channel excites or sees (neutral states
        of vehicle models; :func:`ifl_nb.analysis.remove_hidden_marginal_modes`).
    certify : bool
        Certify the upper bound on the whole frequency axis (``intervals``,
        ``axis_certified``): from the grid's scalings and ω = 0, intervals on which each
        scaling proves ``μ ≤ β`` are found exactly (Hamiltonian eigenvalues), with ``β`` the
        grid's peak × (1 + ``cert_tol``), raised only where a new frequency's own bound
        exceeds it; the gaps are filled by solving new frequencies (both bounds), chosen
        adaptively (their lower bound is computed too unless every block is real).  This
        replaces the local peak search in ω of both bounds.
    cert_tol : float
        Relative margin of the certified β above the bounds of the solved frequencies
        (larger: wider intervals, fewer frequencies, a looser bound).
    cert_max_points : int
        Budget of new frequencies of the covering (``axis_certified`` False when spent).
        Where the covering creeps (lightly damped modes) it buys slack, a 2 % higher
        target, but only in the second half of this budget
        (``ifl_nb.mu.certificate.STALL_AFTER``).
    certify_bnb : bool or None
        With ``certify``, on square structures with real blocks: aim the covering at the
        best lower bound × (1 + ``cert_tol``) instead of the grid's D,G peak, and prove a
        new frequency whose D,G bound is above the covering's bound by branch and bound on
        the real blocks, every leaf box with its own realisation and D,G scaling, valid on
        an interval found exactly as for one scaling (:class:`ifl_nb.mu.certificate.
        BoxProof`); the target rises only where that fails: to the lowest of
        ``BOX_RUNGS`` claims between the failed one and the frequency's D,G bound that is
        proven there, or to the D,G bound.  The D,G bound of real
        parameters near lightly damped modes can lie several times above μ (a 3-parameter
        modal problem: 0.205 against 0.037 at 0.11 rad/s): this closes that gap for every
        frequency.  ``mu_upper`` is then the covering's bound, and the upper bounds in
        ``bounds`` are the tiles' where lower.  Real scalar blocks only, at most
        ``ifl_nb.mu.hull.HULL_MAX_N`` of them: each claim is first proven by vertex zero
        exclusion (:func:`ifl_nb.mu.hull.hull_proof`: the mapping theorem on boxes of δ,
        valid on a frequency interval found from the vertex loops' poles), and at the
        critical frequency before the covering starts (often one proof holds on the whole
        axis); the D,G boxes only where that fails.  None (default): on for structures with
        at most ``BNB_AUTO_BLOCKS`` real blocks, or at most ``HULL_MAX_N`` real scalars
        with ``2ⁿ N³ ≤ HULL_EIG_WORK`` (N states; the vertex proofs need the same).
        ``bench/bench_gap.py``: margin intervals of 0.50 % on 2-12 parameters in 0.7-3.4 s,
        where the D,G covering alone gave up to 633 % and the D,G boxes up to 144 %.
    cert_bnb_nodes : int
        Box budget of each frequency's branch and bound in ``certify_bnb``.
    on_point : callable, optional
        ``on_point(omega, upper, lower)`` as each frequency of the grid is solved (live
        charts; the peak search, ω = 0 and the covering are not reported).  Only
        observes: the result is the same with or without it.

    Returns
    -------
    RobustStabilityResult
        For a loop that is not nominally stable: the grid bounds only, ``robustly_stable``
        False and ``nominally_stable`` False.
    """
    _check_ss(sys, "robust_stability", require_stable=False)
    n_hidden = 0
    if remove_hidden:
        from ifl_nb.analysis import remove_hidden_marginal_modes

        sys, n_hidden = remove_hidden_marginal_modes(sys)
    if bnb_gap is not None and not 0 < bnb_gap < 1:
        raise ValueError(f"robust_stability: bnb_gap must be in (0, 1), got {bnb_gap}")
    blk = np.asarray(blk)
    st = parse_blk(blk)
    if sys.noutputs != st.m_rows or sys.ninputs != st.m_cols:
        raise ValueError(
            f"robust_stability: sys has {sys.noutputs} outputs and {sys.ninputs} inputs but "
            f"blk needs {st.m_rows} outputs (z_p) and {st.m_cols} inputs (w_p)"
        )
    a_sys = np.asarray(sys.A, float)
    alpha = float(np.max(np.linalg.eigvals(a_sys).real)) if a_sys.size else -np.inf
    if alpha >= 0:
        return _unstable_result(sys, blk, omega, opts, alpha, n_hidden)
    opts = MussvOptions() if opts is None else opts
    om = _grid(sys, omega)
    opts_grid = opts
    if grid_accuracy is not None and grid_accuracy > opts.accuracy:
        opts_grid = replace(opts, accuracy=float(grid_accuracy))
    bnd, info = mussv(sys, blk, omega=om, opts=opts_grid, on_point=on_point)
    a, b, c, d = (np.asarray(x, float) for x in (sys.A, sys.B, sys.C, sys.D))
    # zero frequency belongs to the axis too: for a nominally stable loop T11(0) =
    # D - C A⁻¹ B (used below, and first as the start of the continuation pass)
    m0 = None
    if a.shape[0] > 0:
        try:
            m0 = d - c @ np.linalg.solve(a, b)
        except np.linalg.LinAlgError:
            m0 = None
        if m0 is not None and not np.all(np.isfinite(m0)):
            m0 = None
    warm0 = info.warm[0] if info.warm else (None, None)
    if m0 is not None and om[0] > 0 and opts.upper and any(bk.full_scaling for bk in st.blocks):
        p0 = _continue_from_zero(
            st, (a, b, c, d), m0, om, bnd, info, replace(opts_grid, lower=False)
        )
        warm0 = (p0, warm0[1])

    best = _Best.from_grid(om, bnd, info)
    extra = _Extra()
    ev = _Evaluator(st, (a, b, c, d), om, info, opts_grid, opts)
    cert = certify and opts.upper
    if refine and not cert:
        _refine_peaks(ev, om, bnd, info, st, best, extra, npeaks, opts_grid is not opts)
    if refine and any(bk.kind == REAL for bk in st.blocks):
        _crossing_search(sys, blk, st, om, bnd, info, best, ndirs)
        if st.all_real and st.square and st.n <= VERTEX_RAYS_MAX:
            _vertex_rays(sys, st, bnd, best)
    zero = None
    if m0 is not None:
        zero = _zero_frequency(st, m0, om, opts, warm0, best, extra)
    if refine and st.all_real and st.square and all(bk.size == 1 for bk in st.blocks):
        _slp_polish(sys, st, om, bnd, info, best)
    if any(bk.kind == REAL for bk in st.blocks) and np.any(d != 0):
        _infinite_frequency(st, d, opts, best)
    cov = None
    if cert:
        nreal = sum(bk.kind == REAL for bk in st.blocks)
        if certify_bnb is None:
            from .hull import HULL_EIG_WORK, HULL_MAX_N

            scalars = st.all_real and all(bk.size == 1 for bk in st.blocks)
            cheap = 2.0**nreal * a.shape[0] ** 3 <= HULL_EIG_WORK
            certify_bnb = 0 < nreal <= BNB_AUTO_BLOCKS or (
                scalars and nreal <= HULL_MAX_N and cheap
            )
        box = cert_bnb_nodes if certify_bnb and st.square and nreal else None
        abcd = (a, b, c, d)
        cov = _certify_axis(
            st, abcd, om, bnd, info, zero, ev, best, extra, cert_tol, cert_max_points, box
        )
        if refine and not st.all_real and best.lo_v > 0:
            _refine_lower(ev, om, best, extra)
        if refine and st.all_real and st.square and all(bk.size == 1 for bk in st.blocks):
            _cover_lower(sys, st, ev, om, bnd, cov, best, extra, cert_tol)
        if cov.certified and box is not None:  # the covering's bound, below the D,G values
            best.up_v = cov.beta
        elif cov.certified:  # the bound is the covering's; its frequency stays the pointwise peak's
            best.up_v = max(best.up_v, cov.beta)
    extra_w, extra_b = extra.w, extra.b
    up_w, up_v, lo_w, lo_v, lo_delta = best.up_w, best.up_v, best.lo_w, best.lo_v, best.lo_delta
    om_all, b_all = _merge_points(om, bnd, extra_w, extra_b)
    if cov is not None and cov.certified and (cov.boxes.get("proofs") or cov.boxes.get("hull")):
        # every point lies in a tile: μ there is at most the tile's bound
        iv = cov.intervals
        k = np.clip(np.searchsorted(iv[:, 0], om_all, side="right") - 1, 0, len(iv) - 1)
        raw = b_all[:, 0].copy()
        b_all[:, 0] = np.minimum(raw, iv[k, 2])
        # the peak: the critical frequency when a tile of the largest bound holds it (one
        # tile may hold the whole axis); else of the points at the largest clipped bound,
        # the one whose own bound is largest
        top_tiles = iv[iv[:, 2] >= iv[:, 2].max() * (1 - 1e-12)]
        if lo_v > 0 and np.any((top_tiles[:, 0] <= lo_w) & (lo_w <= top_tiles[:, 1])):
            up_w = float(lo_w)
        else:
            top = np.nanmax(b_all[:, 0])
            at_top = np.flatnonzero(b_all[:, 0] >= top * (1 - 1e-12))
            up_w = float(om_all[int(at_top[np.nanargmax(raw[at_top])])])
    branch = None
    if bnb_gap is not None and opts.upper and lo_v > 0:
        if any(bk.kind == REAL for bk in st.blocks):
            branch, better = _branch_peak(
                st, (a, b, c, d), m0, om_all, b_all, lo_v, bnb_gap, bnb_nodes
            )
            if better is not None:
                lo_w, lo_v, lo_delta = better[0], better[1], st.unpad_delta(better[2])
            if branch is not None:
                iu = int(np.nanargmax(b_all[:, 0]))
                up_w, up_v = float(om_all[iu]), float(b_all[iu, 0])
    # keep the bounds consistent: the peak of the upper bound is at least the best lower
    up_v = max(up_v, lo_v)
    if lo_delta is not None and np.isinf(lo_w):
        # ill-posed at the bound: I - DΔ singular, a closed-loop pole passes through infinity
        pole, blocks = complex(np.inf, 0.0), _blocks_orig(st, lo_delta)
    elif lo_delta is not None:
        poles = closed_loop_poles(sys, lo_delta)
        pole = (
            complex(poles[np.argmin(np.abs(poles - 1j * lo_w))]) if poles.size else complex(np.nan)
        )
        blocks = _blocks_orig(st, lo_delta)
    else:
        pole, blocks = complex(np.nan, np.nan), None
    stable = True if up_v < 1 else (False if lo_v >= 1 else None)
    return RobustStabilityResult(
        mu_upper=float(up_v),
        mu_lower=float(lo_v),
        margin_lower=(1.0 / up_v if up_v > 0 else np.inf),
        margin_upper=(1.0 / lo_v if lo_v > 0 else np.inf),
        critical_frequency=float(lo_w),
        peak_frequency=float(up_w),
        delta=lo_delta,
        delta_blocks=blocks,
        closed_loop_pole=pole,
        robustly_stable=stable,
        omega=om_all,
        bounds=b_all,
        info=info,
        branch=branch,
        nominally_stable=True,
        spectral_abscissa=alpha,
        hidden_modes_removed=n_hidden,
        intervals=cov.intervals if cov is not None else np.zeros((0, 3)),
        axis_certified=bool(cov is not None and cov.certified),
        certificate_points=len(cov.new_points) if cov is not None else 0,
        interval_scalings=[_tile_scaling(p) for p in cov.scalings] if cov is not None else [],
    )


def _certify_axis(st, abcd, om, bnd, info, zero, ev, best, extra, tol, max_points, box=None):
    """The whole-axis covering of :func:`robust_stability` (see ``certify``).

    ``box``: None, or the node budget of the branch and bound of ``certify_bnb``: the
    covering then aims at the best lower bound × (1 + tol), and a new frequency whose D,G
    bound is above the covering's target is proven below it by branch and bound on the
    real blocks (:func:`ifl_nb.mu.certificate.box_proof`) before the target is raised.
    """
    from .branch import BranchResult
    from .centers import centre_scaling
    from .certificate import box_proof, cover_axis, make_scaling, response, with_modal_form
    from .hull import HULL_EIG_WORK, HULL_MAX_N, hull_proof
    from .lower import certify as certify_delta

    with blas_one_thread():
        abcd = with_modal_form(abcd)
    pts = []
    with blas_one_thread():
        for k, w in enumerate(om):
            if np.isfinite(bnd[k, 0]) and not info.fallback[k]:
                pts.append(make_scaling(abcd, float(w), info.dl[k], info.dr[k], info.g[k]))
        if zero is not None:
            pts.append(make_scaling(abcd, 0.0, *zero[:3]))
    top = max((p.beta for p in pts if p is not None), default=np.nan)
    grid_top = float(np.nanmax(bnd[:, 0]))
    if zero is not None:
        grid_top = max(grid_top, float(zero[3]))
    target = min(top, grid_top) * (1.0 + tol)
    if box is not None and best.lo_v > 0:
        # (not below it: a grid that misses a sharp peak has D,G values under the lower bound)
        target = best.lo_v * (1.0 + tol)
    deltas = {}
    boxes = {"nodes": 0, "proofs": 0, "failed": 0, "rungs": 0, "fresh": 0, "hull": 0}
    proofs: list = []  # BoxProofs so far (the nearest in ω of the same claim starts the next)
    # real scalar parameters only, few of them: vertex zero exclusion (ifl_nb.mu.hull) first
    hull = (
        box is not None
        and st.all_real
        and all(bk.size == 1 for bk in st.blocks)
        and st.n <= HULL_MAX_N
        and 2.0**st.n * abcd[0].shape[0] ** 3 <= HULL_EIG_WORK
    )
    hull_failed: set = set()

    loop = SimpleNamespace(A=abcd[0], B=abcd[1], C=abcd[2], D=abcd[3])

    def hull_attempt(w, claim, retries=3):
        """A vertex proof of ``claim`` at ``w`` with a certified interval around it, or
        None (each (ω, claim) tried once).  A proof refused by a destabilising vertex gives
        the smallest destabilising scale on its ray as a better lower bound, and the proof
        is tried again just above it."""
        if not hull or (w, claim) in hull_failed:
            return None
        with blas_one_thread():
            proof, res = hull_proof(abcd, w, claim, tol)
        boxes["nodes"] += res.nodes
        if proof is not None:
            lo, hi = proof.interval()
            if lo < w < hi or (w == 0.0 and lo == 0.0 < hi):
                boxes["hull"] += 1
                return proof
        hull_failed.add((w, claim))
        if res.unstable is not None and retries > 0:
            with blas_one_thread():
                got = _ray_crossing(loop, res.unstable, 1e-3, 1.0)
            if got is not None:
                t, wc, delta = got
                val = 1.0 / (t * np.max(np.abs(res.unstable)))
                best.offer_lower(wc, val, st.unpad_delta(delta), strict=True)
                if best.lo_v * (1.0 + tol) > claim:
                    return hull_attempt(w, best.lo_v * (1.0 + tol), retries - 1)
        return None

    def attempt(w, claim, nodes, start=None):
        """One box proof of ``claim`` at ``w``, counted; kept for later starts if proven."""
        hp = hull_attempt(w, claim)
        if hp is not None:
            return hp, BranchResult(True, claim, "proven", 0, 0)
        with blas_one_thread():
            proof, res = box_proof(abcd, st, w, claim, tol, max_nodes=nodes, start=start)
        boxes["nodes"] += res.nodes
        if proof is not None:
            boxes["proofs"] += 1
            proofs.append(proof)
        return proof, res

    def solve(w, level):
        bb, inf = ev(w, "cert")
        bb = bb[0]
        deltas[w] = inf.delta[0]
        sc = make_scaling(abcd, w, *inf.dg)
        if box is None or sc is None or sc.beta * (1.0 + tol) <= level:
            return sc, bb
        claim = level
        for _ in range(2):
            near = [p for p in proofs if p.claim == claim]
            lw = np.log(max(w, 1e-300))
            start = (
                min(near, key=lambda p: abs(np.log(max(p.omega, 1e-300)) - lw)) if near else None
            )
            proof, res = attempt(w, claim, box, start)
            if proof is None and res.reason == "budget" and start is not None and BOX_FRESH_BUDGET:
                # an inherited partition grows from proof to proof (boxes split for earlier
                # frequencies stay split): a fresh search fits this frequency
                # (see BOX_FRESH_BUDGET)
                boxes["fresh"] += 1
                proof, res = attempt(w, claim, BOX_FRESH_BUDGET * box)
            if proof is not None:
                return proof, bb
            if res.delta is None:
                break
            # a destabilising Δ inside the box: a better lower bound; try just above it
            m = response(abcd, np.array([w]))[0]
            _, val = certify_delta(st, st.pad(m), res.delta)
            best.offer_lower(w, float(val), st.unpad_delta(res.delta), strict=True)
            claim = max(claim, val * (1.0 + tol))
            if claim >= sc.beta * (1.0 + tol):
                break
        top = sc.beta * (1.0 + tol)
        if proof is None and res.reason == "budget" and top > claim * (1.0 + 2.0 * tol):
            # a failed proof would give this frequency's tile the D,G bound (several times
            # real μ near lightly damped modes): prove the rungs between the claim and it
            for k in range(1, BOX_RUNGS + 1):
                proof, res = attempt(w, claim * (top / claim) ** (k / (BOX_RUNGS + 1)), box)
                if proof is not None:
                    boxes["rungs"] += 1
                    return proof, bb
                if res.reason != "budget":
                    break
        boxes["failed"] += 1
        return sc, bb

    centre = None
    if st.square and st.n == st.m_rows and st.n <= CENTRE_MAX_N:

        def centre(p, level):
            dl, _, g = p.raw
            m = response(abcd, np.array([p.omega]))[0]
            with blas_one_thread():
                dg = centre_scaling(st, m, dl, g, level)
            return None if dg is None else make_scaling(abcd, p.omega, dg[0], dg[0], dg[1])

    if hull:
        # the claim at the critical frequency: often proven on the whole axis at once
        w0 = float(best.lo_w) if best.lo_v > 0 else float(om[0])
        w0 = w0 if np.isfinite(w0) else float(om[-1])
        hp = hull_attempt(w0, target)
        if hp is not None:
            pts.append(hp)
            target = max(target, hp.claim)
    cov = cover_axis(abcd, pts, solve, tol=tol, max_points=max_points, target=target, centre=centre)
    cov.boxes = boxes
    for w, bb in cov.new_points:
        extra.add(w, bb)
        if box is None:
            best.offer_upper(w, float(bb[0]))
        best.offer_lower(w, float(bb[1]), deltas[w])
    return cov


def _tile_scaling(p) -> tuple:
    """``(ω, dl, dr, g)`` of a tile's D,G scaling; ``(ω, None, None, leaves)`` for a tile
    proven by branch and bound (``leaves``: :class:`ifl_nb.mu.branch.Leaf` boxes of the
    real blocks, in units of Δ (centre ``C``, half-widths ``R``), each with ``(D, G)``
    satisfying the D,G inequality at level 1 for ``(I - M C)⁻¹ M R`` on the whole tile);
    ``(ω, None, "hull", boxes)`` for a tile proven by vertex zero exclusion
    (:mod:`ifl_nb.mu.hull`; ``boxes``: ``(centre, radius)`` pairs of δ tiling
    ``|δ| ≤ 1/β``, each box's vertex values ``det(I - M(jω) diag(v))`` in an open
    half-plane at every ω of the tile)."""
    from .certificate import BoxProof
    from .hull import HullProof

    if isinstance(p, HullProof):
        return (p.omega, None, "hull", p.leaves)
    if isinstance(p, BoxProof):
        return (p.omega, None, None, p.boxes)
    return (p.omega, *p.raw)


@dataclass
class _Best:
    """The running peaks of :func:`robust_stability`: best upper bound (ω, value) and best
    lower bound (ω, value, destabilising Δ)."""

    up_w: float
    up_v: float
    lo_w: float
    lo_v: float
    lo_delta: np.ndarray | None

    @classmethod
    def from_grid(cls, om, bnd, info) -> _Best:
        iu = int(np.nanargmax(bnd[:, 0]))
        il = int(np.nanargmax(bnd[:, 1]))
        lo_v = float(bnd[il, 1])
        return cls(
            float(om[iu]),
            float(bnd[iu, 0]),
            float(om[il]),
            lo_v,
            info.delta[il] if lo_v > 0 else None,
        )

    def offer_upper(self, w: float, v: float) -> None:
        if v > self.up_v:
            self.up_w, self.up_v = float(w), float(v)

    def offer_lower(self, w: float, v: float, delta, strict: bool = False) -> None:
        if v > (self.lo_v * (1 + 1e-12) if strict else self.lo_v):
            self.lo_w, self.lo_v, self.lo_delta = float(w), float(v), delta


@dataclass
class _Extra:
    """Evaluation points off the grid (refined peaks, ω = 0) and their bounds."""

    w: list = field(default_factory=list)
    b: list = field(default_factory=list)

    def add(self, w: float, bounds) -> None:
        self.w.append(w)
        self.b.append(bounds)

    def merge(self, w: float, bounds) -> None:
        """Add a point, or tighten the bounds of the one already at ``w``."""
        if w not in self.w:
            self.add(w, bounds)
            return
        k = self.w.index(w)
        old = np.asarray(self.b[k], float)
        self.b[k] = np.array([min(old[0], bounds[0]), max(old[1], bounds[1])])


class _Evaluator:
    """μ bounds at one frequency, warm started from the nearest frequency already solved.

    Modes: ``"up"`` the upper bound only at grid accuracy (peak search), ``"grid"`` both
    bounds at grid accuracy, ``"full"`` both bounds at full accuracy (refined peaks).
    """

    def __init__(self, st, abcd, om, info, opts_grid, opts):
        self.st, self.abcd, self.om, self.info = st, abcd, om, info
        self.modes = {
            "up": replace(opts_grid, lower=False),
            "grid": opts_grid,
            "full": opts,
            # covering points: the lower bound too, except for purely real structures (the
            # fixed-frequency power iteration is weak there; the crossing search is not)
            "cert": replace(opts_grid, lower=False) if st.all_real else opts_grid,
        }
        self.solved: dict[float, tuple] = {}

    def __call__(self, w: float, mode: str = "up"):
        from .engine import mussv_stack

        om, info = self.om, self.info
        k = int(np.argmin(np.abs(np.log(om) - np.log(w))))
        start, dist = (info.warm[k] if info.warm else (None, None)), abs(np.log(om[k] / w))
        for wv, st_w in self.solved.items():
            if abs(np.log(wv / w)) < dist:
                start, dist = st_w, abs(np.log(wv / w))
        with blas_one_thread():
            m = freqresp(self.abcd, [w], method="direct")
            res = mussv_stack(self.st, m, self.modes[mode], start)
        if res["warm"]:
            self.solved[w] = res["warm"][0]
        out = _Single(self.st.unpad_delta(res["delta"]))
        if mode == "cert":
            dp, gp = res["d"][0], res["g"][0]
            out.dg = (self.st.left(dp), self.st.right(dp), self.st.g_orig(gp))
        return res["bounds"], out


def _refine_peaks(ev, om, bnd, info, st, best: _Best, extra: _Extra, npeaks, coarse_grid):
    """Local search in ω of the upper bound's peaks (both bounds evaluated there at full
    accuracy) and of the lower bound's grid maxima (mixed and complex structures); with a
    coarse grid accuracy, grid points whose coarse bound exceeds the refined peaks are
    re-evaluated at full accuracy (``bnd`` and ``info`` updated in place)."""
    cache: dict[float, tuple] = {}

    def upper_at(w):
        if w not in cache:
            cache[w] = ev(w)
        return cache[w][0][0, 0]

    cands = set(_local_maxima(bnd[:, 0], npeaks).tolist())
    cands |= set(_local_maxima(bnd[:, 1], npeaks).tolist())
    peaks = [_refine_peak(upper_at, om, i)[0] for i in sorted(cands)]
    full: dict[float, tuple] = {}

    def lower_at(w):
        if w not in full:
            full[w] = ev(w, "grid")
        return full[w][0][0, 1]

    for w in peaks:
        full[w] = ev(w, "full")
    # (purely real structures: real μ is discontinuous at a fixed frequency, and the
    # imaginary-axis crossing search is the search in ω that works there)
    for i in _local_maxima(bnd[:, 1], npeaks) if not st.all_real else ():
        if bnd[i, 1] > 0:
            _refine_peak(lower_at, om, int(i), maxiter=20)
    if coarse_grid:
        top = max(float(full[w][0][0, 0]) for w in peaks) if peaks else -np.inf
        for w in [w for w in full if w not in peaks]:
            if full[w][0][0, 0] > top:
                bb, inf = ev(w, "full")
                if bb[0, 1] < full[w][0][0, 1]:
                    bb[0, 1], inf = full[w][0][0, 1], full[w][1]
                full[w] = (bb, inf)
        for i in np.nonzero(bnd[:, 0] > top)[0][: npeaks * 4]:
            bb, inf = ev(float(om[i]), "full")
            bnd[i, 0] = min(bnd[i, 0], bb[0, 0])
            if bb[0, 1] > bnd[i, 1]:
                bnd[i, 1] = bb[0, 1]
                info.delta[i] = inf.delta[0]
                info.delta_blocks[i] = delta_blocks(st, st_pad_delta(st, inf.delta[0]))
        iu = int(np.nanargmax(bnd[:, 0]))
        best.up_w, best.up_v = float(om[iu]), float(bnd[iu, 0])
        il = int(np.nanargmax(bnd[:, 1]))
        best.offer_lower(float(om[il]), float(bnd[il, 1]), info.delta[il])
    for w, (bb, inf) in full.items():
        extra.add(w, bb[0])
        best.offer_upper(w, float(bb[0, 0]))
        best.offer_lower(w, float(bb[0, 1]), inf.delta[0])


def _refine_lower(ev, om, best: _Best, extra: _Extra, maxiter: int = 20) -> None:
    """Local search in ω of the best lower bound after the covering (complex and mixed
    structures; the covering solves frequencies to certify the upper bound, not to find the
    lower bound's peak): between its neighbours among all frequencies solved so far.  On a
    lightly damped mode the lower bound at the nearest solved frequency can be 1 % below
    its peak (a rank-one T11 with ζ = 1e-4, where μ is exact at every frequency)."""
    ws = np.unique(np.r_[om, [w for w in extra.w if w > 0]])
    ws = ws[ws > 0]
    if ws.size < 2 or best.lo_w <= 0 or not np.isfinite(best.lo_w):
        return
    i = int(np.argmin(np.abs(np.log(ws) - np.log(best.lo_w))))
    seen: dict[float, tuple] = {}

    def lower_at(w):
        if w not in seen:
            seen[w] = ev(w, "grid")
        return seen[w][0][0, 1]

    _refine_peak(lower_at, ws, i, maxiter=maxiter)
    for w, (bb, inf) in seen.items():
        extra.add(w, bb[0])
        best.offer_lower(w, float(bb[0, 1]), inf.delta[0])


#: starts of the sequential-LP search of :func:`_slp_polish`: the best Δ so far and the
#: grid's largest local maxima of the lower bound.  Measured on random_modal_lft(61, 50, 1)
#: (100-point grid): the best start gave 0.4864, the fifth grid maximum (0.1375 at
#: 0.091 rad/s) 0.5389; eight starts took 2.8 s
SLP_STARTS = 8


def _slp_polish(sys, st, om, bnd, info, best: _Best) -> None:
    """Real scalar parameters: move destabilising Δs off the box's vertices and ω with
    them (:func:`ifl_nb.mu.slp.slp_crossing`, sequential linear programs on the eigenvalue
    sensitivities), from the best Δ so far and from the vertex crossings
    (:func:`real_crossing`) of the grid's largest lower-bound maxima; each verified
    crossing at a smaller ‖Δ‖ is offered as a better lower bound."""
    starts = []
    if best.lo_delta is not None and best.lo_v > 0 and best.lo_w > 0:
        starts.append((np.real(np.diag(np.asarray(best.lo_delta))) * best.lo_v, best.lo_w, None))
    for i in _local_maxima(bnd[:, 1], SLP_STARTS):
        if bnd[i, 1] > 0 and om[i] > 0 and info.delta[i] is not None:
            q = np.real(np.diag(np.asarray(info.delta[i]))) * bnd[i, 1]
            starts.append((q, om[i], bnd[i, 1]))
    _slp_from(sys, st, starts[:SLP_STARTS], best)


def _slp_from(sys, st, starts, best: _Best) -> None:
    """The sequential-LP crossing search from each start ``(q, ω, λ)``: ``q`` the real
    diagonal of a destabilising direction scaled by its lower bound, ``λ`` that bound at the
    fixed frequency ``ω`` (its vertex crossing, :func:`real_crossing`, is solved first), or
    None for a Δ that is already a crossing at ``ω``."""
    from .slp import exact_crossing, slp_crossing

    res = Resolvent.of(sys)
    blk = [[-1, 0]] * st.n
    with blas_one_thread():
        for q, w, lam0 in starts:
            top = np.abs(q).max() if np.all(np.isfinite(q)) else 0.0
            if top <= 0:
                continue
            q, lam = q / top, 1.0 / top
            if lam0 is not None:  # a fixed-frequency Δ: its vertex crossing first
                lam, w, qq = real_crossing(sys, blk, np.diag(q).astype(complex), w, lam0,
                                           resolvent=res)  # fmt: skip
                if lam <= 0:
                    continue
                q = np.real(np.diag(qq))
            start = exact_crossing(res, q, w, lam)
            if start is None:
                continue
            out = slp_crossing(res, start)
            best.offer_lower(out.omega, out.lam, np.diag(out.q / out.lam), strict=True)


#: after the covering of an all-real structure of scalars: the covering's (and grid's)
#: largest upper-bound maxima above the lower bound that get a full-accuracy lower bound
#: and a sequential-LP start (:func:`_cover_lower`)
COVER_LOWER_PEAKS = 4


def _cover_lower(sys, st, ev, om, bnd, cov, best: _Best, extra: _Extra, tol: float) -> None:
    """Lower bounds where the covering found the upper bound high (all-real structures).

    The covering solves its new frequencies for the upper bound only, and a grid's lower
    bounds are at grid accuracy, whose D,G vectors start the fixed-frequency search worse
    than a converged scaling's.  Measured on the four-CMG spacecraft's T11 (63 real pairs)
    at 1347 rad/s, between the 14 points of notebook 04's grid: lower bound 0.273 at
    accuracy 1e-3, 0.679 at 1e-7, above the analysis' 0.640 at 432.8 rad/s.  The
    ``COVER_LOWER_PEAKS`` largest local maxima of the upper bound over every solved
    frequency that exceed the lower bound by more than ``tol`` are solved at full accuracy
    and their Δs start :func:`_slp_from`."""
    new = [(w, bb) for w, bb in cov.new_points if w > 0 and np.isfinite(w)]
    ws = np.r_[om, [w for w, _ in new]]
    up = np.r_[bnd[:, 0], [bb[0] for _, bb in new]]
    order = np.argsort(ws)
    ws, up = ws[order], up[order]
    ok = np.isfinite(up) & (ws > 0)
    ws, up = ws[ok], up[ok]
    if ws.size == 0:
        return
    iv = np.asarray(cov.intervals, float).reshape(-1, 3)
    if len(iv):
        # where a tile proves less than the point's own D,G bound (vertex or box proofs),
        # the tile's bound is the one to beat
        k = np.clip(np.searchsorted(iv[:, 0], ws, side="right") - 1, 0, len(iv) - 1)
        inside = (iv[k, 0] <= ws) & (ws <= iv[k, 1])
        up = np.where(inside, np.minimum(up, iv[k, 2]), up)
    peaks = [i for i in _local_maxima(up, 2 * COVER_LOWER_PEAKS) if up[i] > best.lo_v * (1 + tol)]
    starts = []
    for i in peaks[:COVER_LOWER_PEAKS]:
        w = float(ws[i])
        bb, inf = ev(w, "full")
        lam = float(bb[0, 1])
        # the point is already listed (grid or covering): keep one row, the tighter bounds
        k = np.flatnonzero(om == w)
        if k.size:
            bnd[k[0], 0] = min(bnd[k[0], 0], bb[0, 0])
            bnd[k[0], 1] = max(bnd[k[0], 1], lam)
        else:
            extra.merge(w, bb[0])
        best.offer_lower(w, lam, inf.delta[0])
        if lam > 0 and inf.delta[0] is not None:
            starts.append((np.real(np.diag(np.asarray(inf.delta[0]))) * lam, w, lam))
    _slp_from(sys, st, starts, best)


def _crossing_search(sys, blk, st, om, bnd, info, best: _Best, ndirs: int) -> None:
    """Real directions: a destabilising Δ with ω free (imaginary-axis crossing search from
    the lower-bound Δ of the grid points, one per vertex pattern of the real blocks)."""
    il = int(np.nanargmax(bnd[:, 1]))
    dirs, keys = [], set()
    order = [il] + list(np.argsort(-bnd[:, 0]))
    cand = ([best.lo_delta * best.lo_v] if best.lo_delta is not None else []) + [
        info.delta[i] * bnd[i, 1] for i in order if bnd[i, 1] > 0
    ]
    for q in cand:
        qr = _round_real(st, q)
        key = tuple(np.sign(np.diag(st_pad_delta(st, qr)).real).astype(int).tolist())
        if key in keys:
            continue
        keys.add(key)
        dirs.append((q, qr))
        if len(dirs) >= ndirs:
            break
    mstack = info_stack(sys, om)
    res = Resolvent.of(sys)
    # a crossing at ω with a unit direction gives at most the μ upper bound there: only
    # intervals near frequencies whose upper bound exceeds 0.9 × the best lower bound can
    # improve it (widened by one grid point on each side)
    hot = bnd[:, 0] > 0.9 * best.lo_v
    hot = hot | np.r_[hot[1:], False] | np.r_[False, hot[:-1]]
    keep = hot[:-1] | hot[1:]
    for q, qr in dirs:
        for q2 in (q, qr):
            for lam0, w0 in _crossing_starts(mstack, om, q2, 2, keep):
                lam, w, qq = real_crossing(sys, blk, q2, w0, lam0, resolvent=res)
                if lam <= 0:
                    continue
                delta = qq / lam
                val = 1.0 / block_norms(st, st_pad_delta(st, delta)).max()
                best.offer_lower(w, val, delta, strict=True)


#: structures with at most this many real blocks get the branch and bound in the whole-axis
#: certificate by default (``certify_bnb=None``)
BNB_AUTO_BLOCKS = 6

#: a box proof of the covering that spends its budget is tried at this many claims between
#: its claim and the frequency's D,G bound (geometric), the lowest proven giving the tile's
#: bound, instead of the D,G bound itself (a random modal LFT with 4 parameters, seed 3, at
#: 0.0907 rad/s: exact real μ 0.0093, D,G 0.048, no proof of 0.0232 within 300 boxes)
BOX_RUNGS = 3

#: a box proof started from a neighbour's partition that spends its budget is tried again
#: from the whole box with this many times the budget, before the rungs.  Inherited
#: partitions only grow (boxes split for earlier frequencies stay split); measured with
#: ``bench/bench_gap.py`` (``cert_tol=5e-3``): 4 parameters seed 3 73 % -> 47 %, 6 seed 2
#: 156 % -> 128 %, 6 seed 3 113 % -> 76 %, 6 seed 1 29 % -> 31 % (against the same budget
#: for the fresh try), at up to 1.7x the time.  0 turns the second try off.
BOX_FRESH_BUDGET = 2

#: structures of at most this many (padded) rows get the analytic-centre scaling of
#: :func:`ifl_nb.mu.centers.centre_scaling` for every D,G scaling of the covering (the
#: wider of its interval and the optimum's is kept).  Measured on ``random_modal_lft``
#: with 10 states, ``robust_stability(certify=True)``: 2 parameters seed 2 (40-point grid,
#: cert_tol 5e-3) 138 -> 105 frequencies; 3 parameters seeds 1 and 3 (20 points, 1e-2)
#: 83 -> 78 and 153 -> 132.  Keeping the centre's interval whatever its width: 287, 86, 139
CENTRE_MAX_N = 16

#: pure-real scalar structures up to this many blocks also get the vertex-ray search of
#: :func:`_vertex_rays` (2**n rays).  Found needed on the lifting body's pitch loop with two
#: parameters: the grid's lower bounds gave no start near the vertex Δ that destabilises it
#: at 6.345 (pole at ±5.90j); the crossing search returned a margin of 241.
VERTEX_RAYS_MAX = 6


def _ray_crossing(sys, v: np.ndarray, t_lo: float, t_hi: float, nscan: int = 48):
    """The smallest scale ``t`` in ``(t_lo, t_hi]`` at which the loop closed with
    ``Δ = t diag(v)`` has a pole on the imaginary axis (a geometric scan, then bisection),
    verified by its poles: ``(t, ω, Δ)``, or None (stable on the scan, or the first
    instability is a pole through infinity)."""

    def unstable(t):
        try:
            poles = closed_loop_poles(sys, np.diag(t * v))
        except np.linalg.LinAlgError:  # I - DΔ singular: an infinite pole
            return True
        return bool(poles.size) and float(np.max(poles.real)) >= 0

    prev = 0.0
    for t in np.geomspace(t_lo, t_hi, nscan):
        if not unstable(t):
            prev = t
            continue
        lo, hi = prev, t
        for _ in range(60):
            mid = 0.5 * (lo + hi)
            lo, hi = (lo, mid) if unstable(mid) else (mid, hi)
            if hi - lo <= 1e-12 * hi:
                break
        try:
            poles = closed_loop_poles(sys, np.diag(hi * v))
        except np.linalg.LinAlgError:
            return None
        k = int(np.argmax(poles.real))
        if abs(poles[k].real) > 1e-6 * max(1.0, abs(poles[k])):
            return None  # not a crossing through the axis (a pole through infinity)
        return hi, abs(float(poles[k].imag)), np.diag(hi * v).astype(complex)
    return None


def _vertex_rays(sys, st, bnd, best: _Best, nscan: int = 48) -> None:
    """Frequency-free lower bound along the vertices of the real box: for every sign pattern
    ``v`` the smallest scale ``t`` at which the loop closed with ``Δ = t diag(v)`` has a pole
    on the imaginary axis (a scan of ``t`` over a geometric grid from half the margin the
    grid's D,G bounds suggest, then bisection); a found Δ is verified by its poles."""
    import itertools

    top = float(np.nanmax(bnd[:, 0]))
    if not np.isfinite(top) or top <= 0:
        return
    n = st.n
    t_lo = 0.5 / top
    t_hi = 1.0 / best.lo_v if best.lo_v > 0 else 1e3 / top
    if t_hi <= t_lo:
        return
    with blas_one_thread():
        for signs in itertools.product((1.0, -1.0), repeat=n):
            got = _ray_crossing(sys, np.array(signs), t_lo, t_hi, nscan)
            if got is not None:
                best.offer_lower(got[1], 1.0 / got[0], got[2], strict=True)
                t_hi = min(t_hi, got[0])


def _zero_frequency(st, m0, om, opts, warm0, best: _Best, extra: _Extra):
    """ω = 0: both certified bounds (every structure), and for real blocks a real pole
    crossing through s = 0 searched on the vertex rays of T11(0).  Returns the scalings
    ``(dl, dr, g, bound)`` at ω = 0 (None when ω = 0 is on the grid)."""
    out = None
    if om[0] > 0:
        from .engine import mussv_stack

        with blas_one_thread():
            res0 = mussv_stack(st, m0[None].astype(complex), opts, warm0)
        b0 = res0["bounds"][0]
        dp, gp = res0["d"][0], res0["g"][0]
        if not res0["fallback"][0]:
            out = (st.left(dp), st.right(dp), st.g_orig(gp), float(b0[0]))
        extra.add(0.0, b0)
        best.offer_upper(0.0, float(b0[0]))
        best.offer_lower(0.0, float(b0[1]), st.unpad_delta(res0["delta"])[0], strict=True)
    if any(bk.kind == REAL for bk in st.blocks):
        val0, delta0 = zero_frequency_lower(st, m0, seed=opts.seed)
        if delta0 is not None:
            best.offer_lower(0.0, float(val0), st.unpad_delta(delta0), strict=True)
    return out


def _infinite_frequency(st, d, opts, best: _Best) -> None:
    """ω → ∞: ``M(j∞) = D`` is real.  A real Δ with ``I - D Δ`` singular makes the loop
    ill-posed (a closed-loop pole passes through infinity into the right half plane), so
    the vertex-ray bound of the real matrix D (:func:`ifl_nb.mu.lower.zero_frequency_lower`)
    is a lower bound of μ on the axis, offered at ω = ∞.  Measured on
    ``random_modal_lft(2, 3, seed=2)``: 0.1187 at ω = ∞ against 0.1169 at ω = 0."""
    val, delta = zero_frequency_lower(st, np.asarray(d, float), seed=opts.seed)
    if delta is not None:
        best.offer_lower(np.inf, float(val), st.unpad_delta(delta), strict=True)


def _unstable_result(sys, blk, omega, opts, alpha: float, n_hidden: int):
    """Grid bounds of a loop that is not nominally stable: never robustly stable."""
    om = _grid(sys, omega)
    bnd, info = mussv(sys, np.asarray(blk), omega=om, opts=MussvOptions() if opts is None else opts)
    iu, il = int(np.nanargmax(bnd[:, 0])), int(np.nanargmax(bnd[:, 1]))
    up, lo = float(bnd[iu, 0]), float(bnd[il, 1])
    return RobustStabilityResult(
        mu_upper=up,
        mu_lower=lo,
        margin_lower=1.0 / up if up > 0 else np.inf,
        margin_upper=1.0 / lo if lo > 0 else np.inf,
        critical_frequency=float(om[il]),
        peak_frequency=float(om[iu]),
        delta=info.delta[il] if lo > 0 else None,
        delta_blocks=info.delta_blocks[il] if lo > 0 and info.delta_blocks else None,
        closed_loop_pole=complex(np.nan),
        robustly_stable=False,
        omega=om,
        bounds=bnd,
        info=info,
        nominally_stable=False,
        spectral_abscissa=alpha,
        hidden_modes_removed=n_hidden,
    )


def _merge_points(om, bnd, extra_w, extra_b):
    """The grid and the extra evaluation points, sorted in ω (a new bounds array)."""
    if not extra_w:
        return om, bnd.copy()
    om_all = np.concatenate([om, extra_w])
    b_all = np.vstack([bnd, np.array(extra_b)])
    order = np.argsort(om_all)
    return om_all[order], b_all[order]


def _branch_peak(st, abcd, m0, om_all, b_all, lo_v, gap, max_nodes, steps: int = 8):
    """Lower the peak of ``b_all[:, 0]`` (in place) by branch and bound; see ``bnb_gap``.

    Frequencies are proven in decreasing order of their D,G bound at the current target
    ``T``; when one fails (budget), ``T`` moves one rung up the geometric ladder from
    ``lo_v / (1 - gap)`` to the D,G peak (frequencies proven before stay proven: their μ is
    below the old, smaller T).  When the search inside a box finds a destabilising Δ, the
    lower bound rises to it (``b_all[:, 1]`` too) and the ladder starts again from the new
    target.

    Returns
    -------
    (BranchSummary or None, (ω, bound, padded Δ) or None)  the second: a better lower bound.
    """
    from .branch import prove_upper
    from .lower import certify

    top = float(np.nanmax(b_all[:, 0]))
    dg_peak = top
    target = lo_v / (1.0 - gap)
    if top <= target:
        return None, None
    ladder = target * (top / target) ** (np.arange(steps + 1) / steps)
    rung = 0
    proven: dict[int, float] = {}
    nodes = 0
    better = None
    a, b, c, d = abcd
    with blas_one_thread():
        for i in np.argsort(-b_all[:, 0]):
            if rung == steps or b_all[i, 0] <= ladder[rung]:
                break
            w = float(om_all[i])
            if w == 0.0:
                if m0 is None:
                    break
                m = m0.astype(complex)
            else:
                m = freqresp((a, b, c, d), [w], method="direct")[0]
            mp = st.pad(m)
            while rung < steps and b_all[i, 0] > ladder[rung]:
                res = prove_upper(st, mp, float(ladder[rung]), max_nodes=max_nodes)
                nodes += res.nodes
                if res.proven:
                    proven[int(i)] = float(ladder[rung])
                    break
                if res.delta is not None:
                    resid, val = certify(st, mp, res.delta)
                    if val > lo_v:
                        lo_v = val
                        better = (w, val, res.delta)
                        b_all[i, 1] = max(b_all[i, 1], val)
                        target = lo_v / (1.0 - gap)
                        if target >= top:
                            rung = steps
                            break
                        ladder = target * (top / target) ** (np.arange(steps + 1) / steps)
                        rung = 0
                        continue
                rung += 1
    idx = np.array(sorted(proven), int)
    for i in idx:
        b_all[i, 0] = min(b_all[i, 0], proven[i])
    summary = BranchSummary(
        beta=float(np.nanmax(b_all[:, 0])),
        dg_peak=dg_peak,
        target=float(target),
        reached=bool(np.nanmax(b_all[:, 0]) <= target * (1 + 1e-12)),
        omega=om_all[idx].copy(),
        values=b_all[idx, 0].copy(),
        nodes=int(nodes),
    )
    return summary, better


def _continue_from_zero(st, abcd, m0, om, bnd, info, opts) -> np.ndarray:
    """Second pass of the upper bound over the grid, warm started from ω = 0 (in place).

    For full D/G blocks a cold start can end far above the optimum where a neighbour's
    solution does not (measured on the satellite's T11: 1.69 from the Perron start at
    0.01 rad/s, 0.2532 continued from ω = 0, where the cold start works, 0.2546).  The
    grid is re-solved in ascending order from the ω = 0 solution and every frequency keeps
    the smaller of its two certified bounds.  Returns the upper-bound parameters of the
    ω = 0 solution (the start of the full-accuracy evaluation there).
    """
    from .engine import mussv_stack

    a, b, c, d = abcd
    with blas_one_thread():
        r0 = mussv_stack(st, m0[None].astype(complex), opts)
        res = mussv_stack(
            st, freqresp((a, b, c, d), om, method="direct"), opts, (r0["warm"][0][0], None)
        )
    better = np.nonzero(res["bounds"][:, 0] < bnd[:, 0])[0]
    for i in better:
        bnd[i, 0] = info.bounds[i, 0] = res["bounds"][i, 0]
        info.dl[i] = st.left(res["d"][i])
        info.dr[i] = st.right(res["d"][i])
        info.g[i] = st.g_orig(res["g"][i])
        info.lmi_residual[i] = res["lmi"][i]
        info.fallback[i] = res["fallback"][i]
        info.upper_iterations[i] += res["uit"][i]
        if info.warm:
            info.warm[i] = (res["warm"][i][0], info.warm[i][1])
    return r0["warm"][0][0]


def info_stack(sys, om):
    """Frequency response stack of a state-space model on a grid (rad/s)."""
    with blas_one_thread():
        return freqresp((sys.A, sys.B, sys.C, sys.D), om, method="direct")


def _round_real(st, q):
    """Real scalar blocks of a unit direction moved to the nearest vertex (±1)."""
    qp = st_pad_delta(st, q)
    for b in st.blocks:
        if b.kind == REAL:
            v = qp[b.offset, b.offset].real
            qp[b.sl, b.sl] = (1.0 if v >= 0 else -1.0) * np.eye(b.size)
    return st.unpad_delta(qp)


def _crossing_starts(mstack, om, q, k, keep=None):
    """Grid intervals where an eigenvalue of M(jω) q crosses the positive real axis.

    Eigenvalues are matched between neighbouring grid points by proximity; a sign change of
    the imaginary part with a positive real part is a crossing.  ``keep`` (one flag per
    grid interval) restricts the search.  Returns up to ``k`` (eigenvalue, ω) starts,
    largest real part first.
    """
    if len(om) < 2:
        return []
    if keep is None:
        keep = np.ones(len(om) - 1, bool)
    pts = np.zeros(len(om), bool)
    pts[:-1] |= keep
    pts[1:] |= keep
    ev = np.zeros((len(om), mstack.shape[1]), complex)
    if np.any(pts):
        ev[pts] = np.linalg.eigvals(mstack[pts] @ q)  # (nw, n)
    a, b = ev[:-1], ev[1:]
    near = np.argmin(np.abs(a[:, :, None] - b[:, None, :]), axis=2)  # (nw-1, n)
    bm = np.take_along_axis(b, near, axis=1)
    cross = (np.sign(a.imag) * np.sign(bm.imag) < 0) & (a.real > 0) & (bm.real > 0)
    cross &= keep[:, None]
    ii, jj = np.nonzero(cross)
    if len(ii) == 0:
        return []
    val = 0.5 * (a[ii, jj].real + bm[ii, jj].real)
    order = np.argsort(-val)[:k]
    out = []
    for o in order:
        i = ii[o]
        # linear interpolation of the crossing frequency in log ω
        t = abs(a[i, jj[o]].imag) / (abs(a[i, jj[o]].imag) + abs(bm[i, jj[o]].imag))
        w0 = float(np.exp((1 - t) * np.log(om[i]) + t * np.log(om[i + 1])))
        out.append((complex(val[o]), w0))
    return out


def st_pad_delta(st, delta):
    """Embed an original ``(Σr) × (Σc)`` Δ in the padded square form."""
    out = np.zeros((st.n, st.n), complex)
    out[st.pcol[:, None], st.prow[None, :]] = delta
    return out


def _blocks_orig(st, delta):
    return delta_blocks(st, st_pad_delta(st, delta))


def _channels(sys, chans, who):
    """Resolve (outputs, inputs) given as names or indices."""
    if not (isinstance(chans, tuple | list) and len(chans) == 2):
        raise ValueError(
            f"{who}: perf_channels must be (performance outputs, performance inputs), each a "
            "list of signal names or indices"
        )
    outs, ins = chans

    def resolve(items, names, kind):
        idx = []
        for it in np.atleast_1d(items).tolist():
            if isinstance(it, str):
                if it not in names:
                    raise ValueError(f"{who}: unknown {kind} {it!r}; available: {names}")
                idx.append(names.index(it))
            else:
                if not 0 <= int(it) < len(names):
                    raise ValueError(f"{who}: {kind} index {it} out of range 0..{len(names) - 1}")
                idx.append(int(it))
        return idx

    return (
        resolve(outs, list(sys.output_labels), "output"),
        resolve(ins, list(sys.input_labels), "input"),
    )


def robust_performance(
    sys,
    blk,
    perf_channels,
    omega=None,
    *,
    w_scale=None,
    z_scale=None,
    opts: MussvOptions | None = None,
    refine: bool = True,
    npeaks: int = 2,
) -> RobustPerformanceResult:
    """Robust performance: μ of the closed loop with a full complex performance block.

    Parameters
    ----------
    sys : control.StateSpace
        Nominally stable closed loop ``[z_p; z] = [[T11, T12], [T21, T22]] [w_p; w]``.
    blk : array_like of int
        Block structure of the parameter uncertainty (the ``w_p``/``z_p`` channels).
    perf_channels : (outputs, inputs)
        The performance outputs ``z`` and disturbance inputs ``w`` (names or indices); all
        other outputs / inputs, in their order, are the uncertainty channels.
    omega : array_like, optional
        rad/s.
    w_scale, z_scale : float or array_like, optional
        Seed 8.1's scaling: each disturbance input multiplied by its maximum magnitude,
        each performance output divided by its maximum allowable value (default 1).

    Returns
    -------
    RobustPerformanceResult
    """
    _check_ss(sys, "robust_performance")
    zo, wi = _channels(sys, perf_channels, "robust_performance")
    po = [i for i in range(sys.noutputs) if i not in zo]
    pi = [i for i in range(sys.ninputs) if i not in wi]
    st = parse_blk(blk)
    if len(po) != st.m_rows or len(pi) != st.m_cols:
        raise ValueError(
            f"robust_performance: {len(po)} uncertainty outputs and {len(pi)} uncertainty "
            f"inputs remain, but blk needs {st.m_rows} and {st.m_cols}"
        )
    blk_rp = np.vstack([np.asarray(blk, int).reshape(-1, 2), [[len(wi), len(zo)]]])
    a = np.asarray(sys.A, float)
    b = np.asarray(sys.B, float)[:, pi + wi]
    c = np.asarray(sys.C, float)[po + zo, :]
    d = np.asarray(sys.D, float)[np.ix_(po + zo, pi + wi)]
    cin = np.concatenate([np.ones(len(pi)), _scale(w_scale, len(wi), "w_scale")])
    cout = np.concatenate([np.ones(len(po)), 1.0 / _scale(z_scale, len(zo), "z_scale")])
    b, c, d = b * cin, c * cout[:, None], d * cin * cout[:, None]
    sysr = control.ss(a, b, c, d)
    opts = MussvOptions() if opts is None else opts
    om = _grid(sys, omega)
    bnd, info = mussv(sysr, blk_rp, omega=om, opts=opts)
    iu = int(np.nanargmax(bnd[:, 0]))
    up_w, up_v = float(om[iu]), float(bnd[iu, 0])
    lo_v = float(np.nanmax(bnd[:, 1]))
    extra_w, extra_b = [], []
    if refine:
        cache = {}

        def upper_at(w):
            if w not in cache:
                with blas_one_thread():
                    m = freqresp((a, b, c, d), [w], method="direct")
                cache[w] = mussv(m, blk_rp, opts=opts)[0]
            return cache[w][0, 0]

        for i in _local_maxima(bnd[:, 0], npeaks):
            w, v = _refine_peak(upper_at, om, int(i))
            if v > up_v:
                up_w, up_v = w, v
        for w, bb in cache.items():
            extra_w.append(w)
            extra_b.append(bb[0])
            lo_v = max(lo_v, float(bb[0, 1]))
    up_v = max(up_v, lo_v)
    om_all, b_all = _merge_points(om, bnd, extra_w, extra_b)
    ok = True if up_v < 1 else (False if lo_v >= 1 else None)
    return RobustPerformanceResult(
        mu_upper=up_v,
        mu_lower=lo_v,
        peak_frequency=up_w,
        robust_performance=ok,
        blk=blk_rp,
        omega=om_all,
        bounds=b_all,
        info=info,
    )


def _scale(x, n: int, what: str) -> np.ndarray:
    v = np.broadcast_to(np.asarray(1.0 if x is None else x, float), (n,)).copy()
    if not np.all(np.isfinite(v)) or np.any(v <= 0):
        raise ValueError(f"{what} must be positive and finite, got {x!r}")
    return v


def nominal_performance(
    sys, perf_channels=None, omega=None, *, w_scale=None, z_scale=None
) -> NominalPerformanceResult:
    """H∞ norm of the scaled performance channel (T22) by a frequency sweep and refinement.

    Seed 8.1: nominal performance holds when ``|| diag(1/z_scale) T22 diag(w_scale) ||∞ < 1``.

    Parameters
    ----------
    sys : control.StateSpace
        Nominally stable closed loop.
    perf_channels : (outputs, inputs), optional
        Performance outputs and disturbance inputs (names or indices); the whole system when
        omitted.
    omega : array_like, optional
        rad/s (default: :func:`default_grid`).
    w_scale, z_scale : float or array_like, optional
        Maximum magnitude of each disturbance, maximum allowable value of each performance
        output (default 1).

    An unstable loop has an infinite norm (``stable`` False, ``nominal_performance`` False).
    """
    _check_ss(sys, "nominal_performance", require_stable=False)
    a = np.asarray(sys.A, float)
    b = np.asarray(sys.B, float)
    c = np.asarray(sys.C, float)
    d = np.asarray(sys.D, float)
    if perf_channels is not None:
        zo, wi = _channels(sys, perf_channels, "nominal_performance")
        b, c, d = b[:, wi], c[zo, :], d[np.ix_(zo, wi)]
    b = b * _scale(w_scale, b.shape[1], "w_scale")
    d = d * _scale(w_scale, d.shape[1], "w_scale")
    zs = _scale(z_scale, c.shape[0], "z_scale")
    c, d = c / zs[:, None], d / zs[:, None]
    stable = a.size == 0 or bool(np.max(np.linalg.eigvals(a).real) < 0)
    om = _grid(sys, omega)
    fr = freqresp((a, b, c, d), om, method="direct")
    sig = np.linalg.norm(fr, 2, axis=(1, 2))

    def smax(w):
        return float(np.linalg.norm(freqresp((a, b, c, d), [w], method="direct")[0], 2))

    best_w, best = float(om[np.argmax(sig)]), float(sig.max())
    for i in _local_maxima(sig, 3):
        w, v = _refine_peak(smax, om, int(i))
        if v > best:
            best_w, best = w, v
    # the feedthrough bounds the norm from below at infinite frequency
    dn = float(np.linalg.norm(d, 2)) if d.size else 0.0
    if dn > best:
        best_w, best = np.inf, dn
    if not stable:
        best = float("inf")
    return NominalPerformanceResult(
        hinf_norm=best,
        peak_frequency=best_w,
        nominal_performance=bool(stable and best < 1),
        omega=om,
        sigma_max=sig,
        stable=stable,
    )
