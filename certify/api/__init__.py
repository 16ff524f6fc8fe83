"""The Python API: :class:`Plant`, :func:`check`, :func:`simulate` (documented in docs/api.md)."""

from certify.api.check import check
from certify.api.plant import Plant
from certify.api.simulate import SimulationRun, simulate

__all__ = ["Plant", "check", "simulate", "SimulationRun"]
