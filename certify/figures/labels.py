"""Axis and legend wording shared by every figure: one convention for time.

Time is in the plant's time unit (seconds in the paper's example), written ``time t (s)`` on
every time axis and ``t0 = ... s`` in every legend that marks the event time.
"""

from __future__ import annotations

__all__ = ["TIME_LABEL", "t0_label"]

#: the label of every time axis (matplotlib mathtext)
TIME_LABEL = r"time $t$ (s)"


def t0_label(t0: float) -> str:
    """The legend entry of the event time t0 (three significant digits, in seconds)."""
    return rf"$t_0 = {t0:.3g}$ s"
