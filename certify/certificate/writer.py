"""The certificate writer: :class:`~certify.result.CheckResult` -> ``certify/certificate@1`` JSON.

Deterministic: sorted keys, fixed rules for every digit, no timestamps, a trailing newline.
Every enclosure is written outward (lower rounded down, upper rounded up) with at most
``DIGITS`` significant digits, and per endpoint with the largest digit count at which rounding
the generator's whole ball gives the same decimal: the written lower is then the best lower
bound of the true value at that many digits, so raising it by one unit in its last digit makes it
false (the corruption tests rely on this).  Grammar: proofs/certificate-format.md.
"""

from __future__ import annotations

import hashlib
import json
import math
import platform
from fractions import Fraction
from importlib import metadata
from typing import Any

from certify.certificate.hints import exp_bound_hint, norm_hint, qstr
from certify.numeric.balls import round_decimal
from certify.numeric.exact import closed_loop
from certify.result import CheckItem, CheckResult, Enclosure
from certify.spec.exprtree import Expr
from certify.spec.numbers import NumberText
from certify.spec.plant import QuantMode, QuantType, U0Constant, U0Expression, U0Samples
from certify.spec.u0eval import sup_evidence

__all__ = ["FORMAT", "DIGITS", "build_certificate", "to_json", "decimal_text", "plant_text"]

FORMAT = "certify/certificate@1"
#: Most significant digits written for an enclosure endpoint.
DIGITS = 34
_LIBRARIES = ("python-flint", "mpmath", "numpy", "scipy", "sympy")


def decimal_text(q: Fraction, up: bool, digits: int = DIGITS) -> str:
    """``q`` rounded outward (toward +inf when ``up``) to ``digits`` significant digits.

    Written as ``[-]d[.ddd]e<exp>`` (e.g. ``-1.25e-3``, ``2e0``) or ``0``: the grammar of
    proofs/certificate-format.md.
    """
    if q == 0:
        return "0"
    neg, n, e = round_decimal(q, digits, up)
    mant = str(n).rstrip("0")
    return f"{'-' if neg else ''}{mant[0]}{'.' + mant[1:] if len(mant) > 1 else ''}e{e}"


def _endpoint(lo: Fraction, hi: Fraction, up: bool) -> str:
    """The outward decimal of the ball [lo, hi] at the most digits on which the ball agrees."""
    edge = hi if up else lo
    if edge == 0 or lo == hi:
        return decimal_text(edge, up)
    for d in range(DIGITS, 0, -1):
        a, b = decimal_text(lo, up, d), decimal_text(hi, up, d)
        if a == b:
            return a
    return decimal_text(edge, up, 1)


def _interval(lo: Fraction | None, hi: Fraction | None) -> dict[str, str] | None:
    if lo is None or hi is None:
        return None
    return {"lower": _endpoint(lo, hi, False), "upper": _endpoint(lo, hi, True)}


def _sqrt_exact(q: Fraction) -> Fraction | None:
    a, b = math.isqrt(q.numerator), math.isqrt(q.denominator)
    return Fraction(a, b) if a * a == q.numerator and b * b == q.denominator else None


def exact_values(result: CheckResult) -> dict[str, Fraction]:
    """Constants that are exact rationals of the exact inputs, computed exactly.

    A ball around a short decimal (0.01 = Delta/2) cannot be written so that a one-unit nudge of
    its lower end is false; the exact value can.  Only identities are used (no rounding).
    """
    p, plant = result.params, result.plant
    q = plant.quantizer
    out = {"M_sigma": p["M_sigma"]}
    eps, sig, nu = p["epsilon"], p["sigma"], p["nu"]
    out["delta1"] = sig * eps / (1 + eps)
    out["delta2"] = min(nu, Fraction(1)) / (1 + eps)
    out["delta"] = min(out["delta1"], out["delta2"])
    root = _sqrt_exact(Fraction(plant.n))
    if q.type is QuantType.ABSTRACT:
        out["Delta_P"] = q.Delta
    elif q.mode is QuantMode.INPUT:
        out["Delta_P"] = q.Delta / 2
    elif root is not None:
        out["Delta_P"] = (root + 1) * q.Delta / 2
    nB = _sqrt_exact(sum((b * b for b in plant.B), Fraction(0)))
    nK = _sqrt_exact(sum((k * k for k in plant.K), Fraction(0)))
    if nB is not None:
        out["norm_B"] = nB
        out["Mbar1"] = 1 + plant.D * nB
    if nK is not None:
        out["norm_K"] = nK
    nX = _sqrt_exact(sum((x * x for x in plant.initial.X0), Fraction(0)))
    u0 = plant.initial.u0
    sup = (abs(u0.value) if isinstance(u0, U0Constant) else
           max(abs(x) for x in u0.u) if isinstance(u0, U0Samples) else None)
    if nX is not None and sup is not None:
        out["norm_initial"] = nX + sup
    return out


def _constant(e: Enclosure, exact: Fraction | None) -> dict[str, Any]:
    out: dict[str, Any] = {"paper_ref": e.paper_ref}
    if not e.meaningful or e.lower is None or e.upper is None:
        return {**out, "lower": None, "upper": None, "mid": None, "reason": e.reason}
    if exact is not None and not e.lower <= exact <= e.upper:
        raise ArithmeticError(f"{e.name}: exact value {exact} outside its ball")  # a bug
    iv = _interval(e.lower, e.upper) if exact is None else _interval(exact, exact)
    assert iv is not None
    mid = e.mid if e.mid is not None and e.mid == e.mid and abs(e.mid) != float("inf") else None
    return {**out, **iv, "mid": mid}


def _check(c: CheckItem, exact: dict[str, Fraction], M: Fraction,
           exp_margin: tuple[Fraction, Fraction] | None, exp_carried: bool) -> dict[str, Any]:
    margin = _interval(c.margin_lower, c.margin_upper)
    if c.id == "exp_bound":  # the margin the certificate's own evidence proves (a superset)
        margin = None if exp_margin is None else _interval(*exp_margin)
    if c.id == "M_gt_Delta" and margin is not None and "Delta_P" in exact:
        margin = _interval(M - exact["Delta_P"], M - exact["Delta_P"])
    verdict, detail = c.verdict.value, c.detail
    if c.id == "exp_bound" and verdict == "true" and not exp_carried:
        # proved by check's own sweep, but no evidence the checker reads reaches M_sigma: the
        # certificate claims only what it can carry
        verdict, margin = "unknown", None
        detail += ("; proved by certify check, but this certificate's evidence cannot carry "
                   "the proof (M_sigma very close to the supremum?)")
    return {"id": c.id, "paper_ref": c.paper_ref, "verdict": verdict,
            "basis": c.basis.value, "detail": detail, "margin": margin}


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
    """The plant file's text when it still has the recorded SHA-256, else its canonical form."""
    plant = result.plant
    try:
        with open(plant.source, "rb") as fh:
            data = fh.read()
        if hashlib.sha256(data).hexdigest() == plant.sha256:
            return data.decode("utf-8"), "file"
    except (OSError, UnicodeDecodeError):
        pass
    return _dump_doc(plant.document) + "\n", "canonical"


def _versions() -> dict[str, str]:
    out = {"python": platform.python_version()}
    for lib in _LIBRARIES:
        try:
            out[lib] = metadata.version(lib)
        except metadata.PackageNotFoundError:
            out[lib] = "absent"
    return out


def _witness(result: CheckResult) -> Fraction | None:
    ev = result.evidence.get("exp_bound")
    w = ev.get("witness_t") if isinstance(ev, dict) else None
    try:
        return Fraction(str(w)) if w is not None else None
    except (ValueError, ZeroDivisionError):
        return None


def build_certificate(result: CheckResult) -> dict[str, Any]:
    """The certificate as a JSON-ready dict (see proofs/certificate-format.md)."""
    plant = result.plant
    text, text_is = plant_text(result)
    Acl = closed_loop(plant.A, plant.B, plant.K)
    exp_item = next((c for c in result.checks if c.id == "exp_bound"), None)
    hints: dict[str, Any] = {"norm_A": norm_hint(plant.A), "norm_Acl": norm_hint(Acl)}
    hints["exp_bound"], exp_margin = exp_bound_hint(
        Acl, result.params["sigma"], result.params["M_sigma"],
        exp_item.verdict.value if exp_item is not None else "unknown", _witness(result),
        result.evidence.get("exp_bound"))
    u0 = plant.initial.u0
    if isinstance(u0, U0Expression) and isinstance(u0.tree, Expr):
        ev = sup_evidence(u0.tree, plant.D, result.precision_bits)
        hints["u0_sup"] = {"breaks": [qstr(b) for b in ev.breaks], "at": qstr(ev.at)}
    from certify import __version__

    exact = exact_values(result)
    carried = hints["exp_bound"]["upper"] is not None
    checks = [_check(c, exact, result.params["M"], exp_margin, carried) for c in result.checks]
    verdict, reason = result.verdict.value, result.reason
    if verdict == "certified" and any(c["verdict"] == "unknown" for c in checks):
        verdict = "inconclusive"
        reason = ("certify check proved every hypothesis, but the proof of exp_bound does not "
                  "fit this certificate's evidence; a slightly larger M_sigma gives a "
                  "verifiable certificate")

    return {
        "format": FORMAT,
        "plant": {"text": text, "text_is": text_is,
                  "sha256": hashlib.sha256(text.encode("utf-8")).hexdigest(),
                  "file_sha256": plant.sha256},
        "theorem": result.theorem,
        "params": {k: qstr(v) for k, v in result.params.items()},
        "param_sources": dict(result.param_sources),
        "constants": {k: _constant(e, exact.get(k)) for k, e in result.constants.items()},
        "checks": checks,
        "verdict": verdict,
        "reason": reason,
        "precision_bits": result.precision_bits,
        "digits": DIGITS,
        "tool": {"name": "certify", "version": __version__},
        "libraries": _versions(),
        "hints": hints,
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
