"""u0 expressions: certify's own small grammar (never eval / sympify).  See parse_u0."""

from __future__ import annotations

from fractions import Fraction

from certify.errors import SpecError

__all__ = ["parse_u0"]


def parse_u0(text: str, source: str, pointer: str, D: Fraction) -> object:
    """Parse ``text`` as an expression in x on [0, D]; raise SpecError when it is not one."""
    raise SpecError(source, pointer, repr(text)[:60],
                    "a number or piecewise-linear samples (expressions arrive with issue 5)")
