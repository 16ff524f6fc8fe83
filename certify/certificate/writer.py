"""The certificate writer: :class:`~certify.result.CheckResult` -> ``certify/certificate@1`` JSON.

A pure formatting of the result: no file access, no arithmetic beyond writing numbers, no
verdict of its own.  Every claim, margin and piece of evidence (``hints``) was produced by the
step of the check that decided it (:mod:`certify.evidence`), so the certificate says what the
exit code and the reports say.

Deterministic: sorted keys, fixed rules for every digit, no timestamps, a trailing newline.
Every enclosure is written outward (lower rounded down, upper rounded up) with at most
``DIGITS`` significant digits, and per endpoint with the largest digit count at which rounding
the generator's whole ball gives the same decimal: the written lower is then the best lower
bound of the true value at that many digits, so raising it by one unit in its last digit makes it
false (the corruption tests rely on this).  Grammar: proofs/certificate-format.md.
"""

from __future__ import annotations

import json
from fractions import Fraction
from typing import Any

from certify.evidence import (
    CheckEvidence,
    DissipativeProof,
    ExpBoundEvidence,
    JordanChain,
    LyapunovProof,
    NormEvidence,
    PartitionProof,
    QMatrix,
    Witness,
)
from certify.numeric.balls import round_decimal
from certify.result import CheckItem, CheckResult, Enclosure
from certify.spec.digest import sha256_hex
from certify.spec.numbers import NumberText

__all__ = ["FORMAT", "DIGITS", "build_certificate", "to_json", "decimal_text", "plant_text"]

FORMAT = "certify/certificate@1"
#: Most significant digits written for an enclosure endpoint.
DIGITS = 34


def decimal_text(q: Fraction, up: bool, digits: int = DIGITS) -> str:
    """``q`` rounded outward (toward +inf when ``up``) to ``digits`` significant digits.

    Written as ``[-]d[.ddd]e<exp>`` (e.g. ``-1.25e-3``, ``2e0``) or ``0``: the grammar of
    proofs/certificate-format.md.
    """
    if q == 0:
        return "0"
    return _text(round_decimal(q, digits, up))


_Rounded = tuple[bool, int, int]  # (negative, n, e) of round_decimal at some digit count


def _text(r: _Rounded) -> str:
    neg, n, e = r
    mant = str(n).rstrip("0")
    return f"{'-' if neg else ''}{mant[0]}{'.' + mant[1:] if len(mant) > 1 else ''}e{e}"


def _reround(r: _Rounded, digits: int, up: bool) -> _Rounded:
    """The DIGITS-digit rounding ``r`` of some q, re-rounded (same direction) to ``digits``:
    the ``digits``-digit rounding of q itself, since the coarser decimal grid lies inside the
    finer one (no coarse point lies between q and its fine rounding)."""
    neg, n, e = r
    m, rem = divmod(n, 10 ** (DIGITS - digits))
    if (up != neg) and rem:  # away from zero for |q|
        m += 1
    if m == 10**digits:  # carry
        m, e = 10 ** (digits - 1), e + 1
    return neg, m, e


def _endpoint(lo: Fraction, hi: Fraction, up: bool) -> str:
    """The outward decimal of the ball [lo, hi] at the most digits on which the ball agrees."""
    edge = hi if up else lo
    if edge == 0 or lo == hi:
        return decimal_text(edge, up)
    if lo == 0 or hi == 0:  # "0" and a nonzero decimal never agree
        return decimal_text(edge, up, 1)
    rl, rh = round_decimal(lo, DIGITS, up), round_decimal(hi, DIGITS, up)
    # agreement at d digits implies agreement at fewer (the d-digit cell lies in the coarser
    # one), so the largest such d is found by bisection
    good, bad = 0, DIGITS + 1
    while bad - good > 1:
        d = (good + bad) // 2
        if _reround(rl, d, up) == _reround(rh, d, up):
            good = d
        else:
            bad = d
    return _text(_reround(rh if up else rl, max(good, 1), up))


def _interval(lo: Fraction | None, hi: Fraction | None) -> dict[str, str] | None:
    if lo is None or hi is None:
        return None
    return {"lower": _endpoint(lo, hi, False), "upper": _endpoint(lo, hi, True)}


def _constant(e: Enclosure) -> dict[str, Any]:
    out: dict[str, Any] = {"paper_ref": e.paper_ref}
    if not e.meaningful or e.lower is None or e.upper is None:
        return {**out, "lower": None, "upper": None, "mid": None, "reason": e.reason}
    iv = _interval(e.lower, e.upper) if e.exact is None else _interval(e.exact, e.exact)
    assert iv is not None
    mid = e.mid if e.mid is not None and e.mid == e.mid and abs(e.mid) != float("inf") else None
    return {**out, **iv, "mid": mid}


def _check(c: CheckItem) -> dict[str, Any]:
    return {"id": c.id, "paper_ref": c.paper_ref, "verdict": c.verdict.value,
            "basis": c.basis.value, "detail": c.detail,
            "margin": _interval(c.margin_lower, c.margin_upper)}


def _dump_doc(v: Any) -> str:
    """The parsed plant document back to JSON text, numbers exactly as they were written."""
    if isinstance(v, NumberText):
        return str(v)
    if isinstance(v, dict):
        return "{" + ", ".join(f"{json.dumps(k)}: {_dump_doc(x)}" for k, x in v.items()) + "}"
    if isinstance(v, list):
        return "[" + ", ".join(_dump_doc(x) for x in v) + "]"
    return json.dumps(v)


def plant_text(result: CheckResult) -> tuple[str, str]:
    """The plant file's text as the reader read it, else (a plant built in memory) its
    canonical form."""
    if result.plant.text:
        return result.plant.text, "file"
    return _dump_doc(result.plant.document) + "\n", "canonical"


def _mat(m: QMatrix) -> list[list[str]]:
    return [[str(x) for x in r] for r in m]


def _vec(v: tuple[Fraction, ...]) -> list[str]:
    return [str(x) for x in v]


def _norm(e: NormEvidence) -> dict[str, Any]:
    return {"upper": str(e.upper), "vector": _vec(e.vector)}


def _exp_bound(e: ExpBoundEvidence) -> dict[str, Any]:
    up: dict[str, Any] | None = None
    if isinstance(e.upper, DissipativeProof):
        up = {"dissipative": True}
    elif isinstance(e.upper, LyapunovProof):
        up = {"lyapunov": {"P": _mat(e.upper.P), "c_lo": str(e.upper.c_lo),
                           "c_hi": str(e.upper.c_hi)}}
    elif isinstance(e.upper, PartitionProof):
        p = e.upper
        up = {"Pi": _mat(p.Pi), "pi_norm": str(p.pi_norm), "P": _mat(p.P), "c_lo": str(p.c_lo),
              "c_hi": str(p.c_hi), "segments": [[str(h), c] for h, c in p.segments]}
    low: dict[str, Any] | None = None
    if isinstance(e.lower, Witness):
        low = {"t": str(e.lower.t), "v": _vec(e.lower.v)}
    elif isinstance(e.lower, JordanChain):
        low = {"jordan": {"c": None if e.lower.c is None else str(e.lower.c),
                          "v": _vec(e.lower.v)}}
    return {"upper": up, "lower": low}


def _hints(ev: CheckEvidence) -> dict[str, Any]:
    out: dict[str, Any] = {"norm_A": _norm(ev.norm_A), "norm_Acl": _norm(ev.norm_Acl),
                           "exp_bound": _exp_bound(ev.exp_bound)}
    if ev.u0_sup is not None:
        out["u0_sup"] = {"breaks": _vec(ev.u0_sup.breaks), "at": str(ev.u0_sup.at)}
    return out


def build_certificate(result: CheckResult) -> dict[str, Any]:
    """The certificate as a JSON-ready dict (see proofs/certificate-format.md)."""
    from certify import __version__

    text, text_is = plant_text(result)
    sha = (result.plant.sha256 if text_is == "file"
           else sha256_hex(text.encode("utf-8")))
    return {
        "format": FORMAT,
        "plant": {"text": text, "text_is": text_is, "sha256": sha,
                  "file_sha256": result.plant.sha256},
        "theorem": result.theorem,
        "params": {k: str(v) for k, v in result.params.items()},
        "param_sources": dict(result.param_sources),
        "constants": {k: _constant(e) for k, e in result.constants.items()},
        "checks": [_check(c) for c in result.checks],
        "verdict": result.verdict.value,
        "reason": result.reason,
        "precision_bits": result.precision_bits,
        "digits": DIGITS,
        "tool": {"name": "certify", "version": __version__},
        "libraries": dict(result.libraries),
        "hints": _hints(result.evidence),
        "notes": list(result.notes),
        "practical": [{"id": n.id, "message": n.message,
                       "numbers": {k: _finite(v) for k, v in sorted(n.numbers.items())}}
                      for n in result.practical],
        "suggestions": list(result.suggestions),
    }


def _finite(v: float) -> float | str:
    """A practicality number for JSON (informational): 12 digits, or "inf" / "-inf"."""
    if v != v or v in (float("inf"), float("-inf")):
        return "nan" if v != v else ("inf" if v > 0 else "-inf")
    return float(f"{v:.12g}")


def to_json(result: CheckResult) -> str:
    """Deterministic certificate text: sorted keys, 1-space indent, ASCII, trailing newline."""
    return json.dumps(build_certificate(result), sort_keys=True, indent=1, ensure_ascii=True,
                      allow_nan=False) + "\n"
