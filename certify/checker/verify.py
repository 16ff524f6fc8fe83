"""Re-check a ``certify/certificate@1`` from its recorded plant, parameters and hints alone.

Order (the first failure is reported): format, plant hash, theorem, parameters, norm hints,
constants (the checker's own enclosure must lie inside the recorded [lower, upper]), checks (each
recorded true/false re-proved, each recorded margin containing the checker's), overall verdict.
Grammar and semantics: proofs/certificate-format.md.  Nothing here uses certify's numerics.
"""

from __future__ import annotations

import hashlib
import json
import re
from collections.abc import Callable
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

from . import expbound, u0expr
from .exact import Mat, charpoly, eye, fro2, hurwitz_poly, is_psd, lin, matmul, stabilizable, tr
from .rational import I, bmax, bmin, exp, exp_lower, log, sqrt

FORMAT = "certify/certificate@1"
MAX_BYTES = 1 << 24
CHECK_IDS = ("stabilizable", "hurwitz", "norm_A_positive", "norm_K_positive", "exp_bound",
             "small_gain", "phi_lt_1", "varphi1_lt_1", "small_gain2", "quantizer_P1",
             "quantizer_P2", "quantizer_P3", "M_gt_Delta", "delta_over_M", "Omega_lt_1")
PARAMS = ("lambda", "sigma", "M_sigma", "epsilon", "nu", "mu0", "tau", "M", "Delta", "M_hat", "D")
#: Largest |decimal exponent| read: certify records values up to 2^65536 ~ 1e19729 in magnitude.
MAX_DECIMAL_EXPONENT = 19800
_DEC = re.compile(r"([+-]?)([0-9]+)(?:\.([0-9]+))?(?:[eE]([+-]?[0-9]+))?", re.ASCII)
_RAT = re.compile(r"([+-]?[0-9]+) */ *([+-]?[0-9]+)", re.ASCII)


class Malformed(Exception):  # noqa: N818 - the checker's verdict word, not an error type
    """The file is not a certificate of this format."""


class Rejected(Exception):  # noqa: N818 - the checker's verdict word
    def __init__(self, item: str, message: str) -> None:
        super().__init__(f"{item}: {message}")
        self.item = item


@dataclass(frozen=True)
class Outcome:
    status: str  # "accepted" | "rejected" | "malformed"
    item: str
    message: str

    @property
    def exit_code(self) -> int:
        return {"accepted": 0, "rejected": 1, "malformed": 2}[self.status]


class _Num(str):
    """The text of a JSON number literal."""


def num(v: Any, where: str) -> Fraction:
    """An exact rational from a JSON number literal or a string "1/3", "0.5", "5e-1"."""
    if not isinstance(v, str) or len(v) > 2100:  # plant numbers: up to 2000 characters
        raise Malformed(f"{where}: expected a number, got {str(v)[:40]!r}")
    m = _RAT.fullmatch(v)
    if m and int(m[2]) != 0:
        return Fraction(int(m[1]), int(m[2]))
    m = _DEC.fullmatch(v)
    if not m or abs(int(m[4] or 0)) > MAX_DECIMAL_EXPONENT:
        raise Malformed(f"{where}: expected a number, got {v[:40]!r}")
    frac = m[3] or ""
    q = int(m[2] + frac) * Fraction(10) ** (int(m[4] or 0) - len(frac))
    return -q if m[1] == "-" else q


def _get(obj: Any, key: str, kind: type | tuple[type, ...], where: str) -> Any:
    if not isinstance(obj, dict) or key not in obj:
        raise Malformed(f"{where}/{key}: missing")
    v = obj[key]
    if not isinstance(v, kind) or isinstance(v, bool):
        raise Malformed(f"{where}/{key}: wrong type")
    return v


def _load(text: str) -> Any:
    def pairs(ps: list[tuple[str, Any]]) -> dict[str, Any]:
        d = dict(ps)
        if len(d) != len(ps):
            raise Malformed("duplicate key")
        return d

    def bad(name: str) -> Any:
        raise Malformed(f"non-finite number {name}")

    try:
        return json.loads(text, parse_float=_Num, parse_int=_Num, parse_constant=bad,
                          object_pairs_hook=pairs)
    except (ValueError, RecursionError) as exc:
        raise Malformed(f"not JSON: {exc}") from None


@dataclass
class _Plant:
    A: Mat
    B: list[Fraction]
    K: list[Fraction]
    D: Fraction
    q: dict[str, Any]
    design: dict[str, Any]
    X0: list[Fraction]
    u0: Any

    @property
    def n(self) -> int:
        return len(self.A)


def _plant(doc: Any) -> _Plant:
    """The fields of a certify/plant@1 document (validated by the generator's reader)."""
    if not isinstance(doc, dict) or doc.get("format") != "certify/plant@1":
        raise Rejected("plant", "not a certify/plant@1 document")
    try:
        A = [[num(x, "A") for x in r] for r in doc["A"]]
        flat = [r[0] if isinstance(r, list) else r for r in doc["B"]]
        K = doc["K"][0] if isinstance(doc["K"][0], list) else doc["K"]
        q, ini = doc["quantizer"], doc["initial"]
        p = _Plant(A, [num(x, "B") for x in flat], [num(x, "K") for x in K], num(doc["D"], "D"),
                   q, doc["design"], [num(x, "X0") for x in ini["X0"]], ini["u0"])
    except (KeyError, TypeError, IndexError, Malformed) as exc:
        raise Rejected("plant", f"not a valid plant: {exc}") from None
    if any(len(r) != p.n for r in A) or len(p.B) != p.n or len(p.K) != p.n:
        raise Rejected("plant", "A, B, K have inconsistent shapes")
    return p


def _norm2(m: Mat, hint: Any, name: str) -> I:
    """|m| from a hint: c^2 I - m^T m >= 0 (LDL^T) and |m v| / |v| <= |m|."""
    where = f"hints/{name}"
    c = num(_get(hint, "upper", str, where), where)
    v = [num(x, where) for x in _get(hint, "vector", list, where)]
    if len(v) != len(m[0]):
        raise Malformed(f"{where}/vector: wrong length")
    if c < 0 or not is_psd(lin(eye(len(m), c * c), matmul(tr(m), m), Fraction(-1))):
        raise Rejected(where, "upper bound not proved: c^2 I - M^T M is not PSD")
    nv = sum((x * x for x in v), Fraction(0))
    if nv == 0:
        raise Rejected(where, "zero vector")
    lo = sqrt(I(fro2(matmul(m, [[x] for x in v])) / nv)).v[0]
    return I(min(lo, c), c)


def _constants(p: _Plant, prm: dict[str, Fraction], nA: I, nAcl: I,
               theorem: int, u0_hint: Any = None) -> dict[str, I | None]:
    """Every constant of the theorem, eqs. (M1)-(T), (M0), (phi and psy), gamma, t0, ..."""
    out: dict[str, I | None] = {}
    one, two = I(1), I(2)

    def put(name: str, f: Callable[[], I], lo: Callable[[], I] | None = None) -> None:
        try:  # lo: a lower bound, "_name_lo", only where f fails (beyond exp's range)
            out[name] = f()
        except (ZeroDivisionError, ValueError, TypeError):  # TypeError: a dependency is None
            out[name] = None
            if lo is not None:
                put(f"_{name}_lo", lo)

    def g(name: str) -> I:
        v = out[name]
        if v is None:
            raise ValueError(name)
        return v

    lam, sig, Ms, eps, nu = (I(prm[k]) for k in ("lambda", "sigma", "M_sigma", "epsilon", "nu"))
    mu0, tau, M, D = I(prm["mu0"]), I(prm["tau"]), I(prm["M"]), I(prm["D"])
    nB = sqrt(I(sum((b * b for b in p.B), Fraction(0))))
    nK = sqrt(I(sum((k * k for k in p.K), Fraction(0))))
    out.update(norm_A=nA, norm_B=nB, norm_K=nK, norm_Acl=nAcl, M_sigma=Ms)
    half = I(prm["Delta"] / 2)
    kind, mode = p.q.get("type"), p.q.get("mode")
    put("Delta_P", lambda: I(prm["Delta"]) if kind == "abstract" else
        (sqrt(I(p.n)) + one) * half if mode == "state" else half)
    put("norm_initial", lambda: sqrt(I(sum((x * x for x in p.X0), Fraction(0))))
        + _u0_sup(p.u0, u0_hint, D))
    mx, ms, ope = bmax(one, D * nB), Ms / sig * nB, one + eps
    put("_eAD", lambda: exp(nA * D))  # "_" names: intermediates, None when exp refuses
    put("_eD", lambda: exp(D))
    put("_e2", lambda: exp(two * nA * tau))
    put("M1", lambda: nK * g("_eAD") * mx + one)
    put("M2", lambda: _recip_exp(nK * mx, nAcl * D))
    put("M3", lambda: nK * g("_eAD") * (one + nB * D))
    put("Mbar1", lambda: one + D * nB)
    put("small_gain_lhs", lambda: g("_eD") / (one + lam) * (ms + one),
        lambda: I(exp_lower(D.v[0])) / (one + lam) * (ms + one))
    put("phi", lambda: ope / (one + lam) * exp(D * (nu + one)),
        lambda: ope / (one + lam) * I(exp_lower((D * (nu + one)).v[0])))
    put("varphi1", lambda: ope / (one - g("phi")) * g("phi") * ms)
    put("small_gain2_lhs", lambda: g("phi") * (ms * ope + one))
    put("inv", lambda: one / ((one - g("phi")) * (one - g("varphi1"))))
    put("C0", lambda: bmax(g("inv") * g("_eD"), g("inv") * g("phi") * Ms))
    put("C1", lambda: bmax(Ms / (one - g("varphi1")), ope * g("inv") * g("_eD") * ms))
    put("M0", lambda: g("C0") + g("C1"))
    put("Mbar", lambda: g("M2") / (g("M1") * (one + g("M0"))))
    put("Omega", lambda: (one + lam) * (one + g("M0")) * (one + g("M0")) * g("Delta_P")
        * g("M3") / (g("M2") * M), lambda: (one + lam) * (one + g("M0")) * (one + g("M0"))
        * g("Delta_P") * g("M3") / (I(g("M2").v[1]) * M))  # M2 <= its upper end
    put("delta1", lambda: sig * eps / ope)
    put("delta2", lambda: bmin(nu, one) / ope)
    put("delta", lambda: bmin(g("delta1"), g("delta2")))
    put("T", lambda: -log(g("Omega") / (one + g("M0"))) / g("delta"))
    put("rate", lambda: log(g("Omega")) / g("T"))
    put("expo", lambda: one - g("rate") / nA)
    put("p", lambda: one + g("expo"))
    if theorem == 1:
        put("threshold", lambda: g("M2") / ((one + g("M0")) * bmax(
            g("M3") * (one + lam) * (one + g("M0")), two * g("M1"))))
        put("Mbar2", lambda: g("Mbar1") / g("M2") * bmax(
            g("M2") * M / g("Omega") * g("_e2") * mu0, g("M1")))
        put("Mbar3", lambda: one / (mu0 * (M * g("Mbar") - two * g("Delta_P"))))
    else:
        put("threshold", lambda: g("M2") / (g("M3") * (one + lam) * (one + g("M0"))
                                            * (one + g("M0"))))
        put("Mbar2", lambda: g("Mbar1") / g("M2") * bmax(
            g("M2") * M / (g("Omega") * g("M3")) * g("_e2") * mu0, g("M1")))
        put("Mbar3", lambda: g("M3") / (mu0 * M * g("Mbar")))
    put("gamma", lambda: g("Mbar2") * bmax(g("Mbar3"), one) * exp(g("expo") * log(g("Mbar3"))))
    # t0 = max(0, ln(Mbar3 N0)/|A|) = ln(E)/|A| with E = max(1, Mbar3 N0): finite at N0 = 0
    put("E", lambda: bmax(one, g("Mbar3") * g("norm_initial")))
    put("t0_bound", lambda: log(g("E")) / nA)
    put("bound_paper_t0", lambda: g("gamma") * _pow(g("norm_initial"), g("p")))
    put("bound_coefficient", lambda: g("Mbar2") * bmax(g("E"), g("norm_initial"))
        * exp(g("expo") * log(g("E"))))
    return out


def _recip_exp(c: I, x: I) -> I:
    """1 / (c e^x + 1), c >= 0; beyond exp's range [0, 1 / (c e^(2^20) + 1)]: refutes only."""
    try:
        return I(1) / (c * exp(x) + I(1))
    except ValueError:
        return I(0, (I(1) / (c * I(exp_lower(x.v[0])) + I(1))).v[1])


def _pow(x: I, p: I) -> I:
    """x^p for x >= 0 and p > 0 (0^p = 0, so N0 = 0 gives the bound 0)."""
    if x.v[0] > 0:
        return exp(p * log(x))
    if p.v[0] <= 0 or x.v[0] < 0:
        raise ValueError("x^p needs x >= 0 and p > 0")
    return I(0) if x.v[1] == 0 else I(0, exp(p * log(I(x.v[1]))).v[1])


def _u0_sup(u0: Any, hint: Any, D: I) -> I:
    if isinstance(u0, dict):
        return I(max(abs(num(x, "u0")) for x in u0["u"]))
    if isinstance(u0, str) and not isinstance(u0, _Num) and not _RAT.fullmatch(u0) \
            and not _DEC.fullmatch(u0):  # an expression in x: the pieces of hints/u0_sup
        breaks = [num(b, "breaks") for b in _get(hint, "breaks", list, "/hints/u0_sup")]
        if len(breaks) > 10001 or len(u0) > 1000:
            raise Malformed("/hints/u0_sup/breaks: too many (or u0 too long)")
        at = num(_get(hint, "at", str, "/hints/u0_sup"), "at")
        return u0expr.sup_abs(u0, D.v[0], breaks, at)
    return I(abs(num(u0, "u0")))


def _params(cert: dict[str, Any], p: _Plant) -> dict[str, Fraction]:
    raw = _get(cert, "params", dict, "")
    prm = {k: num(_get(raw, k, str, "/params"), f"/params/{k}") for k in PARAMS}
    fixed = {"D": p.D, "M": p.q.get("M"), "Delta": p.q.get("Delta"), "M_hat": p.q.get("M_hat"),
             **{k: p.design.get(k) for k in ("lambda", "sigma", "M_sigma", "epsilon", "nu")},
             "mu0": p.design.get("mu0", "1"), "tau": p.design.get("tau", "1")}
    for k, v in fixed.items():
        stated = v if isinstance(v, Fraction) else None if v in (None, "auto") else num(v, k)
        if stated is not None and stated != prm[k]:
            raise Rejected(f"params/{k}", f"{prm[k]} differs from the plant's {v}")
    for k in PARAMS:
        if prm[k] <= 0:
            raise Rejected(f"params/{k}", "must be > 0")
    return prm


def _interval(v: Any, where: str) -> I | None:
    if v is None:
        return None
    lo, hi = num(_get(v, "lower", str, where), where), num(_get(v, "upper", str, where), where)
    if lo > hi:
        raise Rejected(where, "lower > upper")
    return I(lo, hi)


def _contains(rec: I, mine: I | None, where: str) -> None:
    if mine is None:
        raise Rejected(where, "the checker cannot re-derive this value")
    if not (rec.v[0] <= mine.v[0] and mine.v[1] <= rec.v[1]):
        raise Rejected(where, f"recorded [{_show(rec.v[0])}, {_show(rec.v[1])}] does not "
                              f"contain the checker's [{_show(mine.v[0])}, {_show(mine.v[1])}]")


def _show(q: Fraction) -> str:
    """``q`` to 17 digits for a message; ~2^k beyond a float's range (float() would raise)."""
    k = q.numerator.bit_length() - q.denominator.bit_length()
    return f"{float(q):.17g}" if k < 1000 else f"{'-' if q < 0 else ''}~2^{k}"


def _truth(m: I | None) -> bool | None:
    """Decision of left < right from an enclosure of right - left."""
    if m is None:
        return None
    return True if m.v[0] > 0 else False if m.v[1] <= 0 else None


def _exp_bound(p: _Plant, prm: dict[str, Fraction], ev: Any, margin: I | None) -> bool | None:
    """eq. (expABK) from the evidence: "upper" proves S <= M - margin.lower (S the sup of
    |e^{(A+BK+sigma I)t}|), "lower" shows S > M - margin.upper; without a margin, M itself."""
    n, M, where = p.n, prm["M_sigma"], "checks/exp_bound/margin"
    G = [[p.A[i][j] + p.B[i] * p.K[j] + (prm["sigma"] if i == j else 0) for j in range(n)]
         for i in range(n)]
    up, lo = ev.get("upper"), ev.get("lower")

    def mat(key: str) -> Mat:
        m = [[num(x, key) for x in r] for r in _get(up, key, list, "/hints/exp_bound/upper")]
        if len(m) != n or any(len(r) != n for r in m):
            raise Malformed(f"/hints/exp_bound/upper/{key}: not {n} x {n}")
        return m

    def prove(bound: Fraction) -> bool:
        if up is None:
            return False
        if isinstance(up, dict) and up.get("dissipative") is True:  # S = 1 exactly
            return bound >= 1 and expbound.dissipative(G)
        if isinstance(up, dict) and "lyapunov" in up:  # one P for all t (no convergence)
            ly = up["lyapunov"]
            P = [[num(x, "P") for x in r] for r in _get(ly, "P", list, "/hints/exp_bound")]
            c_lo, c_hi = (num(_get(ly, k, str, "/hints/exp_bound/lyapunov"), k)
                          for k in ("c_lo", "c_hi"))
            return (len(P) == n and all(len(r) == n for r in P)
                    and expbound.lyapunov(G, P, c_lo, c_hi, bound))
        segs = [(num(h, "h"), int(c)) for h, c in _get(up, "segments", list, "exp_bound")]
        if len(segs) > 10000 or any(c > 10**6 for _, c in segs):
            raise Malformed("/hints/exp_bound/upper/segments: too many")
        data = {"Pi": mat("Pi"), "P": mat("P"), "segments": segs,
                **{k: num(_get(up, k, str, "/hints/exp_bound/upper"), k)
                   for k in ("pi_norm", "c_lo", "c_hi")}}
        return expbound.proved(G, bound, data)

    def refute(bound: Fraction, strict: bool = True) -> bool:
        if lo is None:
            return False
        if isinstance(lo, dict) and "jordan" in lo:  # S = inf exactly: false for every bound
            jc = _get(lo, "jordan", dict, "/hints/exp_bound/lower")
            c = None if jc.get("c") is None else num(jc["c"], "c")
            return expbound.jordan(G, c, [num(x, "v") for x in _get(jc, "v", list, "jordan")])
        t = num(_get(lo, "t", str, "/hints/exp_bound/lower"), "t")
        v = [num(x, "v") for x in _get(lo, "v", list, "/hints/exp_bound/lower")]
        return t >= 0 and len(v) == n and expbound.refuted(G, bound, t, v, strict)

    if margin is None:
        return True if prove(M) else False if refute(M) else None
    if not prove(M - margin.v[0]):
        raise Rejected(where, "the evidence does not prove S <= M_sigma - margin.lower")
    if not refute(M - margin.v[1], strict=False):
        raise Rejected(where, "the witness does not show S >= M_sigma - margin.upper")
    return True if margin.v[0] >= 0 else False if margin.v[1] < 0 else None


def _check_truths(p: _Plant, prm: dict[str, Fraction], k: dict[str, I | None],
                  hints: dict[str, Any], exp_margin: I | None
                  ) -> dict[str, tuple[bool | None, I | None]]:
    n = p.n
    Acl = [[p.A[i][j] + p.B[i] * p.K[j] for j in range(n)] for i in range(n)]
    L = num(p.q["layer"], "layer") if "layer" in p.q else Fraction(0)
    uniform = p.q.get("type") == "uniform"
    p3 = 0 < prm["M_hat"] < (prm["Delta"] - L) / 2 if uniform else True

    def sub(a: str, b: str | I) -> I | None:
        x, y = k.get(a), (k.get(b) if isinstance(b, str) else b)
        return None if x is None or y is None else x - y

    ratio = None if k["Delta_P"] is None else k["Delta_P"] / I(prm["M"])

    def above(name: str) -> bool | None:  # not enclosed (beyond exp's range): refuted if the
        lo = k.get(f"_{name}_lo")  # lower bound from e^x >= e^(2^20) is >= 1 (put's lo)
        return False if lo is not None and lo.v[0] >= 1 else None
    return {
        "stabilizable": (stabilizable(p.A, p.B), None),
        "hurwitz": (hurwitz_poly(charpoly(Acl)), None),
        "norm_A_positive": (any(x != 0 for r in p.A for x in r), None),
        "norm_K_positive": (any(x != 0 for x in p.K), None),
        "exp_bound": (_exp_bound(p, prm, _get(hints, "exp_bound", dict, "/hints"), exp_margin),
                      None),
        "small_gain": (above("small_gain_lhs"), sub("one", "small_gain_lhs")),
        "phi_lt_1": (above("phi"), sub("one", "phi")),
        "varphi1_lt_1": (None, sub("one", "varphi1")),  # small_gain2's lhs >= phi:
        "small_gain2": (above("phi"), sub("one", "small_gain2_lhs")),
        "quantizer_P1": (True, None), "quantizer_P2": (True, None), "quantizer_P3": (p3, None),
        "M_gt_Delta": (None, sub("M", "Delta_P")),
        "delta_over_M": (None, None if ratio is None else sub("threshold", ratio)),
        "Omega_lt_1": (above("Omega"), sub("one", "Omega")),
    }


def _check(cert: dict[str, Any]) -> None:
    if _get(cert, "format", str, "") != FORMAT:
        raise Malformed(f"/format: not {FORMAT}")
    pl = _get(cert, "plant", dict, "")
    text = _get(pl, "text", str, "/plant")
    if hashlib.sha256(text.encode("utf-8")).hexdigest() != _get(pl, "sha256", str, "/plant"):
        raise Rejected("plant/sha256", "the plant text does not have the recorded SHA-256")
    p = _plant(_load(text))
    theorem = int(num(_get(cert, "theorem", str, ""), "/theorem"))
    if theorem not in (1, 2):
        raise Malformed("/theorem: 1 or 2")
    if theorem != (1 if p.q.get("mode") == "state" else 2):
        raise Rejected("theorem", f"Theorem {theorem} does not match the quantizer mode")
    prm = _params(cert, p)
    hints = _get(cert, "hints", dict, "")
    n = p.n
    Acl = [[p.A[i][j] + p.B[i] * p.K[j] for j in range(n)] for i in range(n)]
    nA = _norm2(p.A, _get(hints, "norm_A", dict, "/hints"), "norm_A")
    nAcl = _norm2(Acl, _get(hints, "norm_Acl", dict, "/hints"), "norm_Acl")
    k = _constants(p, prm, nA, nAcl, theorem, hints.get("u0_sup"))
    consts = _get(cert, "constants", dict, "")
    for name, rec in sorted(consts.items()):
        if name not in k or name in ("inv", "expo", "E") or name.startswith("_"):
            raise Malformed(f"/constants/{name}: unknown constant")
        r = _interval(rec, f"constants/{name}") if rec.get("lower") is not None else None
        if r is not None:
            _contains(r, k[name], f"constants/{name}")
    k["one"], k["M"] = I(1), I(prm["M"])
    recs = _get(cert, "checks", list, "")
    by_id = {_get(c, "id", str, "/checks"): c for c in recs}
    if len(by_id) != len(recs) or set(by_id) - set(CHECK_IDS):
        raise Malformed("/checks: duplicate or unknown check ids")
    em = by_id.get("exp_bound", {}).get("margin")
    truths = _check_truths(p, prm, k, hints, None if em is None else
                           _interval(em, "checks/exp_bound/margin"))
    verdicts = []
    for cid in CHECK_IDS:
        if cid not in by_id:
            raise Rejected(f"checks/{cid}", "hypothesis missing from the certificate")
        rec, (exact, margin) = by_id[cid], truths[cid]
        v = _get(rec, "verdict", str, f"/checks/{cid}")
        if v not in ("true", "false", "unknown"):
            raise Malformed(f"/checks/{cid}/verdict: {v}")
        mine = exact if margin is None else _truth(margin)
        if cid.startswith("quantizer_") and p.q.get("type") == "abstract" and \
                rec.get("basis") != "assumed":
            raise Rejected(f"checks/{cid}", "an abstract quantizer's property must be 'assumed'")
        if (v == "true" and mine is not True) or (v == "false" and mine is not False):
            got = {True: "true", False: "false", None: "not decided"}[mine]
            why = ("" if cid != "exp_bound" or mine is not None else " (its hints do not reach "
                   "M_sigma: a value within ~1e-5 of the supremum may need a slightly larger one)")
            raise Rejected(f"checks/{cid}", f"recorded {v}, the checker finds {got}{why}")
        if rec.get("margin") is not None and cid != "exp_bound":
            _contains(_interval(rec["margin"], f"checks/{cid}/margin") or I(0), margin,
                      f"checks/{cid}/margin")
        verdicts.append(v)
    blank = any(isinstance(r, dict) and r.get("lower") is None for r in consts.values())
    expect = "not-certified" if "false" in verdicts else (  # certified states every constant
        "inconclusive" if "unknown" in verdicts or blank else "certified")
    if _get(cert, "verdict", str, "") != expect:
        raise Rejected("verdict", f"recorded {cert['verdict']}, the checks support {expect}")


def verify_bytes(data: bytes) -> Outcome:
    """Accepted / rejected (first failing item) / malformed."""
    try:
        if len(data) > MAX_BYTES:
            raise Malformed("file too large")
        cert = _load(data.decode("utf-8"))
        if not isinstance(cert, dict):
            raise Malformed("not a JSON object")
        _check(cert)
    except Rejected as exc:
        return Outcome("rejected", exc.item, str(exc))
    except (Malformed, UnicodeDecodeError) as exc:
        return Outcome("malformed", "", str(exc))
    except (ValueError, TypeError, KeyError, IndexError, AttributeError) as exc:
        return Outcome("malformed", "", f"unexpected structure: {type(exc).__name__}: {exc}")
    return Outcome("accepted", "", "every recorded claim is re-derived")
