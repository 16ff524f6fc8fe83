"""Closed-loop simulation (float estimates): plant, laws, schemes, outputs.

See docs/simulation.md.  Nothing here proves anything; it shows what the closed loop does.
"""

from __future__ import annotations

from certify.simulate.constants import SwitchingConstants, from_overrides, from_theorem
from certify.simulate.discretize import FloatPlant, float_plant, sample_u0
from certify.simulate.run import Scheme, Summary, Trajectories, simulate, summarize

__all__ = ["SwitchingConstants", "from_overrides", "from_theorem", "FloatPlant", "float_plant",
           "sample_u0", "Scheme", "Summary", "Trajectories", "simulate", "summarize"]
