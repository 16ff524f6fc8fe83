"""An independent 200-digit mpmath reimplementation of the paper's constants (tests only).

Written from the paper's equations directly, sharing no code with certify.constants: norms by
mpmath's SVD, every formula re-typed.  Used as the reference value each ball must contain.
"""

from __future__ import annotations

from fractions import Fraction

import mpmath
from mpmath import mp

DPS = 200


def mpq(q: Fraction | int) -> mpmath.mpf:
    q = Fraction(q)
    return mp.mpf(q.numerator) / q.denominator


def norm2(rows) -> mpmath.mpf:
    M = mp.matrix([[mpq(x) for x in r] for r in rows])
    s = mp.svd_r(M, compute_uv=False)
    return max(s[i] for i in range(len(s)))


def vnorm(v) -> mpmath.mpf:
    return mp.sqrt(sum(mpq(x) ** 2 for x in v))


def reference(A, B, K, D, theorem, lam, sigma, M_sigma, eps, nu, mu0, tau, M, Delta_P_mp, N0_mp):
    """All constants as mpf at DPS digits; Delta_P and N0 are given as mpf."""
    with mp.workdps(DPS):
        n = len(A)
        Acl = [[Fraction(A[i][j]) + Fraction(B[i]) * Fraction(K[j]) for j in range(n)]
               for i in range(n)]
        nA, nAcl, nB, nK = norm2(A), norm2(Acl), vnorm(B), vnorm(K)
        D_, lam_, sig, Ms, e, v, m0, ta, M_ = (mpq(x) for x in (D, lam, sigma, M_sigma, eps,
                                                                 nu, mu0, tau, M))
        r = {"norm_A": nA, "norm_Acl": nAcl, "norm_B": nB, "norm_K": nK}
        r["M1"] = nK * mp.exp(nA * D_) * max(1, D_ * nB) + 1
        r["M2"] = 1 / (nK * mp.exp(nAcl * D_) * max(1, D_ * nB) + 1)
        r["M3"] = nK * mp.exp(nA * D_) * (1 + nB * D_)
        r["Mbar1"] = 1 + D_ * nB
        r["small_gain_lhs"] = mp.exp(D_) / (1 + lam_) * (Ms / sig * nB + 1)
        phi = (1 + e) / (1 + lam_) * mp.exp(D_ * (v + 1))
        r["phi"] = phi
        vp = (1 + e) * phi / (1 - phi) * Ms / sig * nB
        r["varphi1"] = vp
        r["small_gain2_lhs"] = (1 + e) / (1 + lam_) * mp.exp(D_ * (v + 1)) * (
            Ms / sig * nB * (e + 1) + 1)
        a = 1 / (1 - phi) / (1 - vp)
        r["C0"] = max(a * mp.exp(D_), a * phi * Ms)
        r["C1"] = max(Ms / (1 - vp), (1 + e) * a * mp.exp(D_) * Ms / sig * nB)
        M0 = r["C0"] + r["C1"]
        r["M0"] = M0
        r["Mbar"] = r["M2"] / (r["M1"] * (1 + M0))
        Om = (1 + lam_) * (1 + M0) ** 2 * Delta_P_mp * r["M3"] / (r["M2"] * M_)
        r["Omega"] = Om
        d = min(sig * e / (1 + e), min(v, 1) / (1 + e))
        r["delta"] = d
        if Om / (1 + M0) > 0:
            r["T"] = -mp.log(Om / (1 + M0)) / d
            if Om > 0:
                r["rate"] = mp.log(Om) / r["T"]
                r["p"] = 2 - mp.log(Om) / (r["T"] * nA)
        if theorem == 1:
            r["threshold"] = r["M2"] / ((1 + M0) * max(r["M3"] * (1 + lam_) * (1 + M0),
                                                        2 * r["M1"]))
            mb3 = 1 / (m0 * (M_ * r["Mbar"] - 2 * Delta_P_mp))
            mb2 = r["Mbar1"] / r["M2"] * max(r["M2"] * M_ / Om * mp.exp(2 * nA * ta) * m0,
                                             r["M1"])
        else:
            r["threshold"] = r["M2"] / (r["M3"] * (1 + lam_) * (1 + M0) ** 2)
            mb3 = r["M3"] / (m0 * M_ * r["Mbar"])
            mb2 = r["Mbar1"] / r["M2"] * max(r["M2"] * M_ / (Om * r["M3"]) * mp.exp(2 * nA * ta)
                                             * m0, r["M1"])
        if mb3 > 0 and "p" in r:
            ex = 1 - r["rate"] / nA
            r["gamma"] = mb2 * max(mb3, 1) * mb3 ** ex
            if N0_mp > 0:
                r["t0_bound"] = max(0, mp.log(mb3 * N0_mp) / nA)
            E = max(1, mb3 * N0_mp)
            r["bound_coefficient"] = mb2 * max(E, N0_mp) * E ** ex
        r["Delta_P"] = Delta_P_mp
        r["norm_initial"] = N0_mp
        return r
