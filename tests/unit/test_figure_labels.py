"""One time-axis convention in every figure: certify.figures.labels.TIME_LABEL and t0_label."""

from __future__ import annotations

import ast
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from certify.figures.labels import TIME_LABEL, t0_label
from certify.figures.norm_bounds import norm_bounds_figure
from certify.validate import ValidationCurves

CERTIFY = Path(__file__).resolve().parents[2] / "certify"
FIGURES = CERTIFY / "figures"


def _xlabel_args(path: Path) -> list[ast.expr]:
    """The first argument of every ``.set_xlabel(...)`` call in ``path``."""
    return [node.args[0] for node in ast.walk(ast.parse(path.read_text(encoding="utf-8")))
            if isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute)
            and node.func.attr == "set_xlabel" and node.args]


def test_every_figure_module_labels_time_with_the_one_constant() -> None:
    """The figure modules plot against time only: each x label is the shared constant."""
    seen = 0
    for path in sorted(FIGURES.glob("*.py")):
        for arg in _xlabel_args(path):
            seen += 1
            assert isinstance(arg, ast.Name) and arg.id == "TIME_LABEL", \
                f"{path.name}:{arg.lineno}: x label not TIME_LABEL"
    assert seen >= 4, "the scan found too few x labels: wrong root?"


def test_no_other_module_writes_its_own_time_label() -> None:
    """Figures outside certify/figures/ (campaign, tuning) have non-time x axes; none spells
    out a time label of its own."""
    for path in sorted(CERTIFY.rglob("*.py")):
        for arg in _xlabel_args(path):
            if isinstance(arg, ast.Constant) and isinstance(arg.value, str):
                text = arg.value.replace(" ", "")
                assert "$t$" not in text and "t[s]" not in text and "time" not in \
                    text.lower(), f"{path.relative_to(CERTIFY)}:{arg.lineno}: {arg.value!r}"


def test_the_validate_figure_uses_the_convention(monkeypatch: pytest.MonkeyPatch) -> None:
    """The norm-bounds figure, drawn: its x label and its t0 legend entry."""
    from matplotlib.figure import Figure

    seen: list[tuple[str, list[str]]] = []
    original = Figure.savefig

    def record(self: Figure, *args: Any, **kwargs: Any) -> None:
        for ax in self.axes:
            seen.append((ax.get_xlabel(), [t.get_text() for t in self.legends[0].get_texts()]))
        original(self, *args, **kwargs)

    monkeypatch.setattr(Figure, "savefig", record)
    t = np.linspace(0.0, 10.0, 101)
    curves = ValidationCurves(t=t, norm=np.exp(-t), printed_bound=None, corrected_bound=None,
                              mu_M_Mbar=None, switch_times=(), zoom_in_times=(), t0=2.5)
    norm_bounds_figure(curves, 1, fmt="pdf")
    assert seen == [(TIME_LABEL, [r"$|X(t)|+\|u(t)\|_\infty$ (simulated)", t0_label(2.5)])]


def test_the_convention_itself() -> None:
    assert TIME_LABEL == r"time $t$ (s)"
    assert t0_label(2.5) == r"$t_0 = 2.5$ s" and t0_label(1 / 3) == r"$t_0 = 0.333$ s"
