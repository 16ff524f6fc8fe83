"""Generator-side hints that let the checker re-derive norms and eq. (expABK) exactly.

Nothing here decides anything: every hint is a proposal that the independent checker
(:mod:`certify.checker`) verifies in exact rational arithmetic, so a poor hint can only make the
checker reject, never accept something false.  Hints are computed with python-flint at
``HINT_PREC`` bits and float estimates; the exp_bound partition is sized against the checker's
own test (a tuning loop, like a SAT solver trimming its proof for drat-trim).

* 2-norm of M: an exact rational c with c^2 I - M^T M PSD, and a rational vector v (|Mv|/|v|
  is the lower bound).
* exp_bound TRUE: the spectral projector Pi of G = A + BK + sigma I at eigenvalue 0 (or 0), a
  Lyapunov matrix P of G - Pi with bounds c_lo I <= P <= c_hi I, a bound on |Pi|, and a
  partition of [0, T] into segments [h, count] (proofs/certificate-format.md).
* exp_bound FALSE: a time t and a vector v with |e^{Gt} v| > M_sigma |v|.
* -(G + G^T) >= 0 exactly (dissipative): ``{"dissipative": true}``, S = 1 at t = 0.
* imaginary-axis eigenvalues (e^{Gt} does not converge): ``{"lyapunov": {P, c_lo, c_hi}}``, one
  P for all t from the check's oscillatory evidence.
"""

from __future__ import annotations

import math
import warnings
from fractions import Fraction
from typing import Any

import mpmath
import numpy as np
import scipy.linalg
from flint import fmpq, fmpq_mat, fmpq_poly

from certify.checker import expbound
from certify.checker.exact import Mat, eye, fro2, is_psd, lin, matmul, tr
from certify.numeric.balls import lower_q, upper_q, workprec
from certify.numeric.norms import arb_mat_q, enclose_norm2

__all__ = ["HINT_PREC", "norm_hint", "exp_bound_hint", "qstr"]

HINT_PREC = 256
_MAX_STEPS = 60000
#: relative slack of the proved bound M' over the witness value (sets the margin's digits)
PROOF_SLACK = Fraction(1, 10**4)


def qstr(q: Fraction) -> str:
    """An exact rational as "p" or "p/q"."""
    return str(q)


def _dyadic(x: float | mpmath.mpf, bits: int) -> Fraction:
    """x rounded to a multiple of 2^-bits (x a float, or an mpf at the caller's precision)."""
    if isinstance(x, float):
        return Fraction(round(Fraction(x) * (1 << bits)), 1 << bits)
    with mpmath.workprec(bits + 64):
        return Fraction(int(mpmath.nint(x * mpmath.mpf(2) ** bits)), 1 << bits)


def _gram_psd(M: Mat, c: Fraction) -> bool:
    return is_psd(lin(eye(len(M[0]), c * c), matmul(tr(M), M), Fraction(-1)))


def norm_hint(M: tuple[tuple[Fraction, ...], ...]) -> dict[str, Any]:
    """Hint for the induced 2-norm |M|: {"upper": c, "vector": v}."""
    Mq: Mat = [list(r) for r in M]
    n = len(Mq[0])
    if all(x == 0 for r in Mq for x in r):
        return {"upper": "0", "vector": ["1"] + ["0"] * (n - 1)}
    with workprec(HINT_PREC):
        b = enclose_norm2(arb_mat_q(M))
        lo, hi = lower_q(b), upper_q(b)
    mid = (lo + hi) / 2
    c = hi
    for k in range(1, 21):  # a short exact value when the norm is a short decimal
        e = math.floor(math.log10(float(mid))) - k + 1
        cand = Fraction(round(mid / Fraction(10) ** e)) * Fraction(10) ** e
        if lo <= cand <= hi and _gram_psd(Mq, cand):
            c = cand
            break
    while not _gram_psd(Mq, c):  # hi is an upper bound of |M|; rounding can only be the cause
        c += c / (1 << 200)
    with mpmath.workdps(100):
        A = mpmath.matrix([[mpmath.mpf(x.numerator) / x.denominator for x in r] for r in Mq])
        ev, vec = mpmath.eigsy(A.T * A)
        j = max(range(n), key=lambda i: ev[i])
        v = [vec[i, j] for i in range(n)]
        big = max(v, key=abs)
        best = [_dyadic(x / big, 300) for x in v]
    for k in range(0, 12):  # an exact rational singular vector, when there is one
        vc = [Fraction(round(x * 10**k), 10**k) for x in best]
        mv = matmul(Mq, [[x] for x in vc])
        if any(vc) and fro2(mv) == c * c * sum((x * x for x in vc), Fraction(0)):
            best = vc
            break
    return {"upper": qstr(c), "vector": [qstr(x) for x in best]}


def _shift(Acl: Mat, sigma: Fraction) -> Mat:
    return [[x + (sigma if i == j else 0) for j, x in enumerate(r)] for i, r in enumerate(Acl)]


def _projector(G: Mat) -> Mat | None:
    """Pi = q(G)/q(0), q = m/x, when 0 is a simple root of the minimal polynomial m; 0 when
    m(0) != 0; None when 0 is a multiple root."""
    n = len(G)
    F = fmpq_mat(n, n, [fmpq(x.numerator, x.denominator) for r in G for x in r])
    m = F.minpoly()
    c = m.coeffs()
    if c[0] != 0:
        return [[Fraction(0)] * n for _ in range(n)]
    if c[1] == 0:
        return None
    q = fmpq_poly(c[1:])
    Q = fmpq_mat(n, n)
    ident = fmpq_mat(n, n, [int(i == j) for i in range(n) for j in range(n)])
    for a in reversed(q.coeffs()):
        Q = Q * F + ident * a
    Q = Q * (1 / q.coeffs()[0])
    return [[Fraction(int(Q[i, j].p), int(Q[i, j].q)) for j in range(n)] for i in range(n)]


def _floatm(m: Mat) -> np.ndarray:
    return np.array([[float(x) for x in r] for r in m])


def _tail_parts(G: Mat, Pi: Mat) -> dict[str, Any] | None:
    n = len(G)
    Gh = _floatm(lin(G, Pi, Fraction(-1)))
    try:
        with warnings.catch_warnings():  # a float guess only: the checker's test decides
            warnings.simplefilter("ignore", RuntimeWarning)
            Pf = scipy.linalg.solve_continuous_lyapunov(Gh.T, -np.eye(n))
    except (np.linalg.LinAlgError, ValueError):
        return None
    Pf = (Pf + Pf.T) / 2
    w = np.linalg.eigvalsh(Pf)
    if not (np.all(np.isfinite(w)) and w[0] > 0):
        return None
    Pf = Pf / w[-1]
    P = [[_dyadic(Pf[i, j] if i <= j else Pf[j, i], 60) for j in range(n)] for i in range(n)]
    c_lo = _dyadic(w[0] / w[-1] * (1 - 1e-9), 80)
    c_hi = _dyadic(1 + 1e-9, 40)
    pn = Fraction(0)
    if any(x for r in Pi for x in r):
        pn = Fraction(norm_hint(tuple(tuple(r) for r in Pi))["upper"])
    return {"Pi": Pi, "pi_norm": pn, "P": P, "c_lo": c_lo, "c_hi": c_hi}


def _fnorm(m: np.ndarray) -> float:
    """Float value of the checker's 2-norm bound min(Frobenius, sqrt(|m|_1 |m|_inf))."""
    hold = math.sqrt(np.abs(m).sum(axis=1).max() * np.abs(m).sum(axis=0).max())
    return min(float(np.linalg.norm(m)), hold)


def _partition(G: Mat, M: Fraction, parts: dict[str, Any],
               safety: float) -> tuple[list[list[Any]], bool]:
    """Float sizing of the checker's second-order interval test (expbound.proved), and whether
    it reached the tail test (if not, the exact proof is not worth attempting)."""
    n = len(G)
    Gf, Pif = _floatm(G), _floatm(parts["Pi"])
    Mf = float(M)
    g = float(expbound._norm(G)) * (1 + 1e-12)
    kappa = math.sqrt(float(parts["c_hi"] / parts["c_lo"])) * (1 + 1e-12)
    pin = float(parts["pi_norm"])
    GG = Gf + Gf.T
    E = np.eye(n)
    hs: list[int] = []
    jmin = max(0, math.ceil(math.log2(g * 1.001))) if g > 0 else 0
    j = jmin
    cache: dict[int, np.ndarray] = {}
    reached = False
    for _ in range(_MAX_STEPS):
        if pin + kappa * _fnorm(E - Pif) * (1 + 1e-9) + 1e-15 < Mf:
            reached = True
            break
        j = max(j - 1, jmin)
        while True:
            h = 2.0**-j
            nE = _fnorm(E) * (1 + 1e-9)  # the checker's 2-norm bound, not the 2-norm
            egh = math.exp(g * h)
            r = h * h / 2 * g * g * egh * nE
            s0 = (Mf - r) ** 2 - h * h * np.linalg.norm(Gf @ E) ** 2
            ete = E.T @ E
            lam = max(np.linalg.eigvalsh(ete)[-1], np.linalg.eigvalsh(ete + h * E.T @ GG @ E)[-1])
            if s0 - lam > safety * Mf * Mf or j >= 40:
                break
            j += 1
        if j >= 40:
            break
        if j not in cache:
            cache[j] = scipy.linalg.expm(Gf * 2.0**-j)
        E = E @ cache[j]
        hs.append(j)
    segs: list[list[Any]] = []
    for jj in hs:
        if segs and segs[-1][0] == jj:
            segs[-1][1] += 1
        else:
            segs.append([jj, 1])
    return [[Fraction(1, 1 << jj), c] for jj, c in segs], reached


def _witness(G: Mat, seed: Fraction | None) -> tuple[dict[str, Any], Fraction] | None:
    """(t, v) and a rational w with |e^{Gt} v| >= w |v| (checked by the checker's own test)."""
    with np.errstate(all="ignore"):  # float search only: overflow just drops a candidate
        return _witness_search(G, seed)


def _witness_search(G: Mat, seed: Fraction | None) -> tuple[dict[str, Any], Fraction] | None:
    Gf = _floatm(G)
    n = len(G)
    cands: list[tuple[float, float]] = []
    S = scipy.linalg.expm(Gf * 0.05)
    E = np.eye(n)
    for k in range(601):  # t = 0, 0.05, ..., 30 by stepping (one expm)
        cands.append((float(np.linalg.norm(E, 2)), 0.05 * k))
        E = E @ S
    E = scipy.linalg.expm(Gf * 32.0)
    for k in range(5, 9):  # t = 32, ..., 256 by squaring
        if np.all(np.isfinite(E)):
            cands.append((float(np.linalg.norm(E, 2)), 2.0**k))
        E = E @ E
    if seed is not None:
        cands.append((float(np.linalg.norm(scipy.linalg.expm(Gf * float(seed)), 2)),
                      float(seed)))
    best: tuple[float, float] | None = None
    for val, t in cands:
        if np.isfinite(val) and (best is None or val > best[0] * (1 + 1e-13)):
            best = (val, t)
    if best is None:
        return None
    val, t = best
    E = scipy.linalg.expm(Gf * t)
    _, _, vt = np.linalg.svd(E)
    tq = _dyadic(t, 20)
    v = [_dyadic(float(x), 60) for x in vt[0]]
    ws = [Fraction(round(val * 10**6), 10**6)] + [_dyadic(val * (1 - rel), 60)
                                                  for rel in (1e-12, 1e-9, 1e-6, 1e-3)]
    for w in ws:
        if w > 0 and any(v) and expbound.refuted(G, w, tq, v, strict=False):
            return {"t": qstr(tq), "v": [qstr(x) for x in v]}, w
    return None


def _short_up(q: Fraction, digits: int = 8) -> Fraction:
    """A short decimal >= q."""
    e = math.floor(math.log10(float(q))) - digits + 1
    unit = Fraction(10) ** e
    return math.ceil(q / unit) * unit


def _lyapunov(G: Mat, osc: Any) -> tuple[dict[str, Any], Fraction] | None:
    """The check's oscillatory evidence (a P for all t, proofs/exp-bound-evidence.md) as the
    checker's ``lyapunov`` hint, with the bound it proves (re-checked here first)."""
    if not isinstance(osc, dict) or "P" not in osc:
        return None
    P = [[Fraction(x) for x in r] for r in osc["P"]]
    c_lo, c_hi, bound = (Fraction(osc[k]) for k in ("c_lo", "c_hi", "bound"))
    if not expbound.lyapunov(G, P, c_lo, c_hi, bound):
        return None
    return {"P": [[qstr(x) for x in r] for r in P], "c_lo": qstr(c_lo),
            "c_hi": qstr(c_hi)}, bound


def exp_bound_hint(Acl: tuple[tuple[Fraction, ...], ...], sigma: Fraction, M_sigma: Fraction,
                   verdict: str, witness: Fraction | None = None,
                   check_evidence: Any = None
                   ) -> tuple[dict[str, Any], tuple[Fraction, Fraction] | None]:
    """Evidence for eq. (expABK) and the margin interval [M - M', M - w] it supports.

    ``upper``: a proof that S = sup |e^{Gt}| <= M' (M' = M when the verdict is true and M is
    within PROOF_SLACK of S, else about S (1 + PROOF_SLACK)); ``lower``: a witness S > w.
    """
    G = _shift([list(r) for r in Acl], sigma)
    M = M_sigma
    if expbound.dissipative(G):
        # S = 1 exactly, at t = 0 (no partition can prove a bound attained at t = 0 itself)
        e1 = [qstr(Fraction(int(i == 0))) for i in range(len(G))]
        return ({"upper": {"dissipative": True}, "lower": {"t": "0", "v": e1}},
                (M - 1, M - 1))
    lower = _witness(G, witness)
    Pi = _projector(G)
    parts = _tail_parts(G, Pi) if Pi is not None else None
    upper: dict[str, Any] | None = None
    bound: Fraction | None = None
    if parts is not None and lower is not None:
        w = lower[1]
        targets = [_short_up(w * (1 + PROOF_SLACK * 100**k)) for k in range(3)]
        if verdict == "true":
            targets = sorted({min(t, M) for t in targets} | {M})
        # the largest target is the easiest: when even its float sizing cannot reach the tail
        # within the step budget, no target will (and the exact test would run all the steps)
        sized: dict[tuple[Fraction, float], tuple[list[list[Any]], bool]] = {}

        def sizing(target: Fraction, safety: float) -> tuple[list[list[Any]], bool]:
            if (target, safety) not in sized:
                sized[target, safety] = _partition(G, target, parts, safety)
            return sized[target, safety]

        hopeless = not sizing(max(targets), 1e-9)[1]
        for target in [] if hopeless else targets:
            for safety in (1e-9, 1e-6):
                segs, reached = sizing(target, safety)
                if reached and expbound.proved(G, target, {**parts, "segments": segs}):
                    bound = target
                    break
            if bound is not None:
                break
        if bound is not None:
            upper = {
                "Pi": [[qstr(x) for x in r] for r in parts["Pi"]],
                "pi_norm": qstr(parts["pi_norm"]),
                "P": [[qstr(x) for x in r] for r in parts["P"]],
                "c_lo": qstr(parts["c_lo"]), "c_hi": qstr(parts["c_hi"]),
                "segments": [[qstr(h), c] for h, c in segs],
            }
    if upper is None and isinstance(check_evidence, dict):
        ly = _lyapunov(G, check_evidence.get("oscillatory"))
        if ly is not None:
            upper, bound = {"lyapunov": ly[0]}, ly[1]
    ev = {"upper": upper, "lower": None if lower is None else lower[0]}
    margin = None if bound is None or lower is None else (M - bound, M - lower[1])
    return ev, margin
