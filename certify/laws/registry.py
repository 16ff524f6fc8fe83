"""The four laws by name, with the integer codes the simulation kernels dispatch on."""

from __future__ import annotations

import enum
from dataclasses import dataclass

from certify.laws import fixed, switched_input, switched_state, unquantized

__all__ = ["Law", "LawInfo", "LAWS"]


class Law(enum.IntEnum):
    """Kernel codes; names are the CLI's ``--law`` values."""

    UNQUANTIZED = unquantized.CODE
    FIXED = fixed.CODE
    SWITCHED_STATE = switched_state.CODE
    SWITCHED_INPUT = switched_input.CODE


@dataclass(frozen=True)
class LawInfo:
    law: Law
    cli_name: str
    paper_ref: str
    switched: bool  # zoom out, event t0, zoom in
    quantizes_measurements: bool  # q1, q2 applied to X and u (Theorem 1, Figs. 3-4)


LAWS: tuple[LawInfo, ...] = (
    LawInfo(Law.UNQUANTIZED, "unquantized", unquantized.PAPER_REF, False, False),
    LawInfo(Law.FIXED, "fixed", fixed.PAPER_REF, False, True),
    LawInfo(Law.SWITCHED_STATE, "switched-state", switched_state.PAPER_REF, True, True),
    LawInfo(Law.SWITCHED_INPUT, "switched-input", switched_input.PAPER_REF, True, False),
)

