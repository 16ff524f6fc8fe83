"""The hypothesis strategies: each wraps one generator of this package in ``@st.composite``
through :class:`~certify.strategies.source.DrawSource`, so hypothesis explores and shrinks the
same decisions a seeded campaign takes with :class:`~certify.strategies.source.RngSource`."""

from __future__ import annotations

from fractions import Fraction
from typing import Any

from hypothesis import strategies as st

from certify.spec.plant import Plant
from certify.strategies import docs as dk
from certify.strategies.certified import Constructed, draw_base_retrying, finish
from certify.strategies.source import DrawSource
from certify.strategies.systems import System, draw_system

__all__ = ["systems", "quantizers", "designs", "initial_conditions", "plant_docs", "plants",
           "certified_plants", "magnitudes"]


@st.composite
def systems(draw: Any, n: int | None = None, allow_lqr: bool = True) -> System:
    """Stabilizable (A, B) with a gain K, n = 1..6 (or the given n), exact rationals."""
    return draw_system(DrawSource(draw), n, allow_lqr=allow_lqr)


@st.composite
def quantizers(draw: Any, mode: str | None = None, uniform_only: bool = False) -> dk.Doc:
    """The ``quantizer`` object of a plant file: state or input mode, uniform or abstract."""
    return dk.draw_quantizer(DrawSource(draw), mode, uniform_only=uniform_only)


@st.composite
def designs(draw: Any, auto_share: int = 1) -> dk.Doc:
    """The ``design`` object: each of lambda, sigma, M_sigma, epsilon, nu "auto" or given."""
    return dk.draw_design(DrawSource(draw), auto_share=auto_share)


@st.composite
def magnitudes(draw: Any, lo_exp: int = dk.MAG_MIN_EXP, hi_exp: int = dk.MAG_MAX_EXP) -> Fraction:
    return dk.magnitude(DrawSource(draw), lo_exp, hi_exp)


@st.composite
def initial_conditions(draw: Any, n: int, D: Fraction) -> dk.Doc:
    """``initial``: X0 and u0 (number, samples or expression), magnitudes 1e-12 .. 1e6."""
    return dk.draw_initial(DrawSource(draw), n, D)


@st.composite
def plant_docs(draw: Any, n: int | None = None) -> dk.Doc:
    """Any valid plant document (certified or not: the check decides)."""
    src = DrawSource(draw)
    s = draw_system(src, n)
    D = Fraction(src.integer(1, 100), 20)
    return dk.make_doc(s, D, dk.draw_quantizer(src), dk.draw_design(src),
                       dk.draw_initial(src, s.n, D))


def plants(n: int | None = None) -> st.SearchStrategy[Plant]:
    """:func:`plant_docs` read into :class:`~certify.spec.plant.Plant` objects."""
    return plant_docs(n).map(dk.plant_from_doc)


@st.composite
def certified_plants(draw: Any, mode: str | None = None, n: int | None = None,
                     tightness: Fraction | None = None, n_max: int = 6,
                     D_max: Fraction = Fraction(5)) -> Constructed:
    """Plants certified by construction (:mod:`certify.strategies.certified`): n states (drawn
    in 1..n_max if None), D in [1/20, D_max]; ``.doc`` is the document, ``.tightness`` the
    fraction of the allowed Delta that was used."""
    src = DrawSource(draw)
    nn = n if n is not None else src.integer(1, n_max)
    return finish(draw_base_retrying(src, mode, nn, D_max), src, tightness)
