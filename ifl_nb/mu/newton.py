"""Newton's method on the smoothed maximum eigenvalue (scalar-scaling structures).

For block structures whose D scaling is a scalar per block (scalar real / complex blocks
and full blocks) and whose G is a scalar per real block, the smoothed objective

    f_τ(x, γ) = τ log Σ_k exp(λ_k(F) / τ),   F = M̂ᴴM̂ + j(ĜM̂ - M̂ᴴĜ),
    M̂ = T M T⁻¹,  T = exp(Σ_b x_b E_b),  Ĝ = diag(sinh γ_i)

has an exact Hessian from the spectral second-derivative formula

    D²f[P, Q] = Σ_kj φ''_kj A^P_kk A^Q_jj + Σ_{k≠j} (w_k - w_j)/(λ_k - λ_j) Re(A^P_kj A^Q_jk)
                + ⟨Σ_k w_k v_k v_kᴴ, ∂²F[P, Q]⟩,

with ``A^P = Vᴴ (∂F/∂P) V``, ``w`` the softmax weights and ``φ''`` the Hessian of
log-sum-exp.  Pairs of eigenvalues with negligible weights are dropped (exactly zero terms
to rounding).  A damped Newton iteration with backtracking on ``f_τ`` is run for a
decreasing sequence of ``τ``; it converges in a few steps per level, which makes the D,G
bound cheap enough for sweeps of hundreds of frequencies with 60+ real blocks.
"""

from __future__ import annotations

import numpy as np

from .upper import LOG_T_BOUND, Scalings

#: Newton iterations per smoothing level.  40 was too few on the four-CMG spacecraft's T11
#: (85 real blocks) at 17.5 rad/s: the 2.7e-5 level needs 48 steps, and a level cut off
#: early leaves the sharper levels stalled (0.3610 against AB13MD's 0.3545; 0.3547 with
#: 100).  Levels that converge stop on the Newton decrement, so the cap costs nothing there.
LEVEL_MAXITER = 100


class NewtonDG:
    """Smoothed D,G objective with gradient and Hessian for a simple block structure."""

    def __init__(self, sc: Scalings):
        if not sc.simple:
            raise ValueError("NewtonDG needs scalar D and G blocks")
        self.sc = sc
        n = sc.n
        self.n = n
        self.nb = sc.nsd
        s = np.zeros((sc.nsd, n))
        s[sc.sd_index, np.arange(n)] = 1.0
        self.S = s  # block indicator (nb × n)
        self.gpos = sc.gpos
        self.ng = len(sc.gpos)
        self.np = sc.np
        self.gmax = float(np.arcsinh(1.0e6))
        # every block 1 × 1: the block indicator is the identity and the Hessian terms
        # reduce to n × n matrix products (no n × n × r tensors)
        self.unit = self.nb == n

    def _parts(self, p, m):
        sc = self.sc
        t = sc.tvec(p)
        mh = t[:, None] * m / t[None, :]
        gam = p[sc.nx :]
        gd = np.zeros(self.n)
        gd[self.gpos] = np.sinh(gam)
        f = mh.conj().T @ mh
        if self.ng:
            h = 1j * (gd[:, None] * mh)
            f = f + h + h.conj().T
        return mh, gd, gam, f

    def value(self, p, m, tau):
        _, _, _, f = self._parts(p, m)
        lam = np.linalg.eigvalsh(f)
        lmax = lam[-1]
        return lmax + tau * np.log(np.sum(np.exp((lam - lmax) / tau))), lmax

    def derivatives(self, p, m, tau):
        """(value, λmax, gradient, Hessian) of the smoothed objective."""
        if self.unit:
            return self._derivatives_unit(p, m, tau)
        return self._derivatives_general(p, m, tau)

    def _spectral(self, f, tau):
        """Eigen-decomposition, softmax weights and the divided differences of f_τ."""
        n = self.n
        lam, v = np.linalg.eigh(f)
        lmax = lam[-1]
        e = np.exp((lam - lmax) / tau)
        z = e.sum()
        val = lmax + tau * np.log(z)
        w = e / z
        act = np.nonzero(w > 1e-15)[0]
        r = len(act)
        wk = w[act]
        lk = lam[act]
        dl = lk[:, None] - lam[None, :]  # r × n
        with np.errstate(divide="ignore", invalid="ignore"):
            gmat = (wk[:, None] - w[None, :]) / dl
        close = np.abs(dl) <= 1e-12 * max(abs(lmax), 1e-300)
        gmat[close] = (wk[:, None] * np.ones((1, n)))[close] / tau
        gmat[np.arange(r), act] = 0.0
        # ordered pairs: (k, j) with j inactive also appears as (j, k): double those
        mult = np.full(n, 2.0)
        mult[act] = 1.0
        return val, lmax, v, act, wk, gmat * mult[None, :]

    def _derivatives_unit(self, p, m, tau):
        """Derivatives for structures of 1 × 1 blocks only (D and G diagonal).

        Same quantities as :meth:`_derivatives_general` with the block indicator equal to
        the identity, so that the second-derivative terms are n × n matrix products.
        """
        n, nb, ng = self.n, self.nb, self.ng
        mh, gd, gam, f = self._parts(p, m)
        val, lmax, v, act, wk, gmat = self._spectral(f, tau)
        r = len(act)
        c = np.conj
        wm = mh @ v  # W = M̂ V
        hm = mh.conj().T @ wm  # M̂ᴴ M̂ V
        qm = mh.conj().T @ (gd[:, None] * v)  # M̂ᴴ Ĝ V
        va, wa, ha, qa = v[:, act], wm[:, act], hm[:, act], qm[:, act]
        cva, cwa = c(va), c(wa)
        # A^P_kj = v_kᴴ (∂F/∂x_i) v_j for the D parameters x_i, as an (n, r, n) array
        x1 = 2.0 * cwa + 1j * gd[:, None] * cva
        x2 = -c(ha) - 1j * c(qa) - 1j * gd[:, None] * cwa
        amat = np.empty((self.np, r, n), complex)
        amat[:nb] = x1[:, :, None] * wm[:, None, :]
        amat[:nb] += x2[:, :, None] * v[:, None, :]
        amat[:nb] += cva[:, :, None] * (1j * qm - hm)[:, None, :]
        if ng:
            ch = np.cosh(gam)
            gp = self.gpos
            amat[nb:] = (1j * ch)[:, None, None] * (
                cva[gp][:, :, None] * wm[gp][:, None, :] - cwa[gp][:, :, None] * v[gp][:, None, :]
            )
        diag = amat[:, np.arange(r), act].real  # np × r
        grad = diag @ wk
        af = amat.reshape(self.np, r * n)
        hess = (af.conj() @ (af * gmat.reshape(1, -1)).T).real
        hess += (diag * wk[None, :]) @ diag.T / tau - np.outer(grad, grad) / tau
        # second derivatives of F contracted with P = Σ w_k v_k v_kᴴ
        gva = gd[:, None] * va
        qk = wa - 1j * gva  # M̂ v_k - j Ĝ v_k
        pk = mh.conj().T @ qk
        qw = c(qk) * wk[None, :]
        y = mh * (qw @ va.T)
        dd = np.sum(qw * wa + c(pk) * wk[None, :] * va, axis=1)
        pv = (cva * wk[None, :]) @ va.T  # Σ_k w_k v̄_k v_kᵀ
        t2 = mh * ((cwa * wk[None, :]) @ va.T)
        c12 = np.diag(dd - 0j) - y - y.T
        c12 += np.diag(np.sum(wk[None, :] * np.abs(wa) ** 2, axis=1)) - t2 - t2.T
        c12 += (mh.conj().T @ mh) * pv
        hess[:nb, :nb] += 2.0 * c12.real
        if ng:
            xm = -(mh * pv)
            xm[np.arange(n), np.arange(n)] += np.sum(wk[None, :] * cva * wa, axis=1)
            xbg = -2.0 * xm[gp, :].imag.T * ch[None, :]
            hess[:nb, nb:] += xbg
            hess[nb:, :nb] += xbg.T
            xgg = -2.0 * np.sum(cva[gp] * wa[gp] * wk[None, :], axis=1).imag * np.sinh(gam)
            hess[nb + np.arange(ng), nb + np.arange(ng)] += xgg
        hess = 0.5 * (hess + hess.T)
        return val, lmax, grad, hess

    def _derivatives_general(self, p, m, tau):
        n, nb, ng = self.n, self.nb, self.ng
        mh, gd, gam, f = self._parts(p, m)
        val, lmax, v, act, wk, gmat = self._spectral(f, tau)
        r = len(act)
        vk = v[:, act]  # n × r
        # building blocks (all eigenvectors j, active k)
        wm = mh @ v  # W = M̂ V
        hm = mh.conj().T @ wm  # H = M̂ᴴ M̂ V
        gv = gd[:, None] * v  # Ĝ V
        qm = mh.conj().T @ gv  # Q = M̂ᴴ Ĝ V
        wa, va, ha, gva, qa = wm[:, act], vk, hm[:, act], gv[:, act], qm[:, act]
        # per-position tensor a[i, k, j] for the D parameters
        c = np.conj
        a = (
            2.0 * c(wa)[:, :, None] * wm[:, None, :]
            - c(va)[:, :, None] * hm[:, None, :]
            - c(ha)[:, :, None] * v[:, None, :]
            + 1j
            * (
                c(gva)[:, :, None] * wm[:, None, :]
                - c(qa)[:, :, None] * v[:, None, :]
                - c(wa)[:, :, None] * gv[:, None, :]
                + c(va)[:, :, None] * qm[:, None, :]
            )
        )
        amat = np.empty((self.np, r, n), complex)
        amat[:nb] = (self.S @ a.reshape(n, r * n)).reshape(nb, r, n)
        if ng:
            ch = np.cosh(gam)
            gp = self.gpos
            ag = 1j * (
                c(va[gp])[:, :, None] * wm[gp][:, None, :]
                - c(wa[gp])[:, :, None] * v[gp][:, None, :]
            )
            amat[nb:] = ch[:, None, None] * ag
        # gradient: Σ_k w_k A_p[k, k]
        diag = amat[:, np.arange(r), act].real  # np × r
        grad = diag @ wk
        # spectral part of the Hessian (divided differences from _spectral)
        af = amat.reshape(self.np, r * n)
        hess = (af.conj() @ (af * gmat.reshape(1, -1)).T).real
        hess += (diag * wk[None, :]) @ diag.T / tau - np.outer(grad, grad) / tau
        # second derivatives of F contracted with P = Σ w_k v_k v_kᴴ
        mhv = mh  # alias
        qk = wa - 1j * gva  # q_k = M̂ v_k - j Ĝ v_k
        pk = mhv.conj().T @ qk  # M̂ᴴ q_k
        # R[i, b, k] = Σ_{l∈b} M̂_il V_lk
        rt = np.einsum("il,bl,lk->ibk", mhv, self.S, va, optimize=True)
        ew = self.S.T[:, :, None] * wa[:, None, :]  # [i∈b] W_ik
        dt = ew - rt  # (∂_b M̂ v_k)_i
        qw = c(qk) * wk[None, :]
        y = self.S @ np.einsum("ik,ibk->ib", qw, rt)  # Y[c, b]
        dd = self.S @ np.sum(qw * wa + c(pk) * wk[None, :] * va, axis=1)
        c1 = 2.0 * (np.diag(dd) - y - y.T).real
        c2 = 2.0 * np.einsum("ibk,ick,k->bc", c(dt), dt, wk, optimize=True).real
        hess[:nb, :nb] += c1 + c2
        if ng:
            gp = self.gpos
            # (b, γ_i): cosh γ_i Σ_k w_k (-2) Im(V̄_ik (∂_b M̂ v_k)_i)
            xbg = -2.0 * np.einsum("ik,ibk,k->bi", c(va[gp]), dt[gp], wk).imag * ch[None, :]
            hess[:nb, nb:] += xbg
            hess[nb:, :nb] += xbg.T
            # (γ_i, γ_i): sinh γ_i Σ_k w_k (-2) Im(V̄_ik W_ik)
            xgg = -2.0 * np.sum(c(va[gp]) * wa[gp] * wk[None, :], axis=1).imag * np.sinh(gam)
            hess[nb + np.arange(ng), nb + np.arange(ng)] += xgg
        hess = 0.5 * (hess + hess.T)
        return val, lmax, grad, hess

    def clip(self, p):
        sc = self.sc
        p = p.copy()
        p[: sc.nsd] = np.clip(p[: sc.nsd], -LOG_T_BOUND, LOG_T_BOUND)
        p[sc.nx :] = np.clip(p[sc.nx :], -self.gmax, self.gmax)
        return p

    def minimize(self, p, m, tau, *, maxiter=LEVEL_MAXITER, use_g=True, stop=None):
        """Modified Newton on f_τ with a backtracking line search; returns (p, iterations).

        ``stop``: return as soon as the exact λmax falls to or below it.

        The Hessian's eigenvalues are replaced by their absolute values, floored at
        ``1e-6`` of the largest (the objective is not convex in (log t, γ), and the
        uniform scaling of D is an exact null direction), and the step is capped at unit
        length (a factor e in the D entries).  A Levenberg-Marquardt damping relative to the
        largest eigenvalue is avoided on purpose: at small τ the Hessian is very
        ill-conditioned (curvature ~1/τ across the active eigenvalue cluster, O(1) along
        it) and such a damping turns the steps along the cluster into tiny gradient steps.
        """
        nvar = self.np if use_g else self.nb
        it = 0
        for k in range(1, maxiter + 1):
            it = k
            val, lmax, g, h = self.derivatives(p, m, tau)
            if stop is not None and lmax <= stop:
                break
            g = g[:nvar]
            h = h[:nvar, :nvar]
            hv, hu = np.linalg.eigh(h)
            hd = np.maximum(np.abs(hv), 1e-6 * max(float(np.abs(hv).max()), 1e-300))
            gu = hu.T @ g
            # Newton decrement: stop when the predicted decrease is below the smoothing
            if float(np.sum(gu**2 / hd)) < 0.2 * tau:
                break
            step = -hu @ (gu / hd)
            sn = float(np.linalg.norm(step))
            if sn > 1.0:
                step *= 1.0 / sn
            dec0 = -float(g @ step)
            alpha = 1.0
            accepted = False
            for _ in range(30):
                pn = p.copy()
                pn[:nvar] = p[:nvar] + alpha * step
                pn = self.clip(pn)
                vn, _ = self.value(pn, m, tau)
                if vn <= val - 1e-4 * alpha * dec0:
                    accepted = True
                    break
                alpha *= 0.3
            if not accepted:
                break
            p = pn
        return p, it
