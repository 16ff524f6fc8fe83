"""The plant and quantizer as read, typeset: matrices as LaTeX math, user text kept raw."""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction

from certify.report.escape import Trusted
from certify.report.numbers import rational
from certify.spec.plant import Plant, U0Constant, U0Expression, U0Samples

__all__ = ["PlantView", "Row", "plant_view", "matrix_tex"]


@dataclass(frozen=True)
class Row:
    """One line of a two-column table: a label and a value, each either trusted math or text."""

    label: Trusted  # LaTeX math source
    math: Trusted | None = None  # value as LaTeX math (certify-generated)
    text: str | None = None  # value as text (may be user text: escaped by the renderer)
    code: str | None = None  # value as verbatim text (user expression: escaped as code)


@dataclass(frozen=True)
class PlantView:
    matrices: Trusted  # one display-math line: A = [..], B = [..], K = [..], D = ..
    quantizer: tuple[Row, ...]
    initial: tuple[Row, ...]


def _q(x: Fraction) -> str:
    return rational(x).tex


def matrix_tex(rows: tuple[tuple[Fraction, ...], ...]) -> Trusted:
    body = r" \\ ".join(" & ".join(_q(x) for x in row) for row in rows)
    return Trusted(r"\begin{bmatrix} " + body + r" \end{bmatrix}")


def _u0(p: Plant) -> Row:
    u0 = p.initial.u0
    label = Trusted(r"u_0(x)")
    if isinstance(u0, U0Constant):
        return Row(label, math=Trusted(_q(u0.value)))
    if isinstance(u0, U0Samples):
        pts = ", ".join(f"({_q(x)}, {_q(u)})" for x, u in zip(u0.x, u0.u, strict=True))
        return Row(Trusted(r"u_0\ \text{(piecewise linear through)}"), math=Trusted(pts))
    if isinstance(u0, U0Expression):
        return Row(label, code=u0.text)
    raise TypeError(f"unknown u0 {type(u0).__name__}")


def plant_view(p: Plant) -> PlantView:
    A = matrix_tex(p.A)
    B = matrix_tex(tuple((b,) for b in p.B))
    K = matrix_tex((p.K,))
    mats = Trusted(f"A = {A},\\quad B = {B},\\quad K = {K},\\quad D = {_q(p.D)}")
    q = p.quantizer
    mode = "state (Theorem 1: X and u quantized)" if q.mode.value == "state" else \
        "input (Theorem 2: U quantized)"
    kind = ("uniform: saturate at M, round to the step Delta, eq. (quantizer_simus)"
            if q.type.value == "uniform" else "abstract: (M, Delta, M_hat) stated by the user "
            "(an assumption)")
    rows = [Row(Trusted(r"\text{mode}"), text=mode), Row(Trusted(r"\text{type}"), text=kind),
            Row(Trusted("M"), math=Trusted(_q(q.M))), Row(Trusted(r"\Delta"),
                                                          math=Trusted(_q(q.Delta)))]
    if q.M_hat is not None:
        rows.append(Row(Trusted(r"\hat{M}"), math=Trusted(_q(q.M_hat))))
    rows.append(Row(Trusted(r"\text{floor}"),
                    text="standard (max k <= h)" if q.floor.value == "standard"
                    else "the paper's (max k < h)"))
    if q.layer is not None:
        rows.append(Row(Trusted(r"\text{layer}"), math=Trusted(_q(q.layer))))
    X0 = matrix_tex(tuple((x,) for x in p.initial.X0))
    init = (Row(Trusted("X_0"), math=X0), _u0(p))
    return PlantView(mats, tuple(rows), init)
