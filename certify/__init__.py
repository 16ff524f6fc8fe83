"""certify: rigorous certificates for switched predictor feedback under quantization.

Implements the hypotheses and constants of Theorems 1 and 2 of Koudohode & Bekiaris-Liberis,
*Simultaneous compensation of input delay and state/input quantization for linear systems via
switched predictor feedback*.
"""

from typing import TYPE_CHECKING, Any

from certify.errors import CertifyError, OutputError, SpecError
from certify.numeric.truth import Truth

if TYPE_CHECKING:
    from certify.check import run_check
    from certify.result import CheckResult, Verdict
    from certify.spec.plant import Plant
    from certify.spec.reader import read_plant

__version__ = "0.1.0"

__all__ = [
    "CertifyError",
    "CheckResult",
    "OutputError",
    "Plant",
    "SpecError",
    "Truth",
    "Verdict",
    "__version__",
    "read_plant",
    "run_check",
]


def __getattr__(name: str) -> Any:
    """Lazy public names: ``import certify`` (and so ``certify --help``) loads neither numpy nor
    flint until one of them is used."""
    if name == "Plant":
        from certify.spec.plant import Plant

        return Plant
    if name == "read_plant":
        from certify.spec.reader import read_plant

        return read_plant
    if name == "run_check":
        from certify.check import run_check

        return run_check
    if name in ("CheckResult", "Verdict"):
        from certify import result

        return getattr(result, name)
    raise AttributeError(f"module 'certify' has no attribute {name!r}")
