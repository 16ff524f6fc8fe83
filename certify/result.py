"""The in-memory result of ``certify check``: constants, checks, verdict, evidence.

This is what the certificate writer (:mod:`certify.certificate`), the reports and the simulator
read.  Everything rigorous is stored exactly (Fractions); ``mid`` floats are for display only.
The evidence for the independent checker (:mod:`certify.evidence`) is here too, produced by the
steps that decided each claim: the writer only formats a CheckResult, so the exit code, the
reports and the certificate always say the same thing.
"""

from __future__ import annotations

import enum
from fractions import Fraction

from certify.design_help.note import PracticalNote
from certify.evidence import CheckEvidence
from certify.numeric.truth import Truth
from certify.record import Record
from certify.spec.plant import Plant

__all__ = ["Verdict", "Enclosure", "CheckItem", "CheckResult", "Basis"]


class Verdict(enum.Enum):
    CERTIFIED = "certified"
    NOT_CERTIFIED = "not-certified"
    INCONCLUSIVE = "inconclusive"

    @property
    def exit_code(self) -> int:
        return {Verdict.CERTIFIED: 0, Verdict.NOT_CERTIFIED: 1, Verdict.INCONCLUSIVE: 3}[self]


class Basis(enum.Enum):
    """How a check was decided."""

    EXACT = "exact"  # rational arithmetic
    BALL = "ball"  # Arb ball arithmetic with outward rounding
    ASSUMED = "assumed"  # a user-stated property (abstract quantizer), recorded as an assumption
    SKIPPED = "skipped"  # not decidable because an earlier hypothesis failed


class Enclosure(Record):
    """One constant of the paper: a rigorous [lower, upper] or a reason it is meaningless."""

    name: str
    paper_ref: str
    lower: Fraction | None
    upper: Fraction | None
    mid: float | None
    reason: str = ""  # non-empty iff not meaningful (then lower = upper = mid = None)
    exact: Fraction | None = None  # the exact value, when it is a rational of the exact inputs

    @property
    def meaningful(self) -> bool:
        return self.lower is not None


class CheckItem(Record):
    """One hypothesis of the theorem, decided three-valued.

    ``margin`` is an enclosure of (right side - left side) of the hypothesis written as
    ``left < right`` (positive margin: holds); None where a margin has no meaning (exact
    structural checks).
    """

    id: str
    paper_ref: str
    verdict: Truth
    basis: Basis
    detail: str
    margin_lower: Fraction | None = None
    margin_upper: Fraction | None = None


class CheckResult(Record):
    plant: Plant
    theorem: int
    params: dict[str, Fraction]  # every parameter used, exact (after "auto" choices)
    param_sources: dict[str, str]  # name -> "user" | "auto" | "derived"
    constants: dict[str, Enclosure]
    checks: tuple[CheckItem, ...]
    verdict: Verdict
    reason: str
    precision_bits: int
    evidence: CheckEvidence
    suggestions: tuple[str, ...] = ()
    notes: tuple[str, ...] = ()
    #: practicality notes (float estimates; they never change the verdict)
    practical: tuple[PracticalNote, ...] = ()
    #: each lever's estimated effect (certify.design_help.levers; filled by the CLI's reports
    #: and certify.check, not by run_check; not part of the certificate)
    advice: tuple[str, ...] = ()
    #: library name -> version, recorded by the check (the certificate's "libraries")
    libraries: tuple[tuple[str, str], ...] = ()

    def check(self, check_id: str) -> CheckItem:
        for c in self.checks:
            if c.id == check_id:
                return c
        raise KeyError(check_id)
