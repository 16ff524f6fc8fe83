"""Generators of plants, quantizers, designs and initial conditions for tests and campaigns.

Public API (documented in docs/strategies.md).  Every generator is written once against a
:class:`Source` of decisions and runs two ways:

- as a **hypothesis strategy** (:func:`systems`, :func:`quantizers`, :func:`designs`,
  :func:`initial_conditions`, :func:`plant_docs`, :func:`plants`, :func:`certified_plants`):
  explored, shrunk and steered with ``hypothesis.target``;
- from a **seeded numpy generator** (:func:`rng_source` then :func:`draw_system`,
  :func:`draw_certified`, ...): a pure function of ``(seed, index)``, as campaigns need.

Hypothesis is imported only by the strategies themselves (``certify.strategies.hyp``), so a
campaign runs without it.
"""

from __future__ import annotations

from typing import Any

from certify.strategies.certified import (
    Constructed,
    ConstructionError,
    certified_delta,
    delta_ratio_upper,
    draw_certified,
)
from certify.strategies.docs import (
    doc_json,
    draw_design,
    draw_initial,
    draw_quantizer,
    draw_u0,
    draw_X0,
    make_doc,
    plant_from_doc,
    with_initial,
)
from certify.strategies.source import DrawSource, RngSource, Source, rng_source
from certify.strategies.systems import Gain, Similarity, System, draw_system
from certify.strategies.transform import (
    orthogonal_matrix,
    scale_initial,
    signed_permutation_matrix,
    transform_doc,
)

__all__ = [
    "Constructed", "ConstructionError", "DrawSource", "Gain", "RngSource", "Similarity",
    "Source", "System", "certified_delta", "certified_plants", "delta_ratio_upper", "designs",
    "doc_json", "draw_X0", "draw_certified", "draw_design", "draw_initial", "draw_quantizer",
    "draw_system", "draw_u0", "initial_conditions", "make_doc", "orthogonal_matrix",
    "plant_docs", "plant_from_doc", "plants", "quantizers", "rng_source", "scale_initial",
    "signed_permutation_matrix", "systems", "transform_doc", "with_initial",
]

_HYP = ("systems", "quantizers", "designs", "initial_conditions", "plant_docs", "plants",
        "certified_plants")


def __getattr__(name: str) -> Any:
    """The hypothesis strategies, imported on first use (hypothesis is a test dependency)."""
    if name in _HYP:
        from certify.strategies import hyp

        return getattr(hyp, name)
    raise AttributeError(f"module 'certify.strategies' has no attribute {name!r}")
