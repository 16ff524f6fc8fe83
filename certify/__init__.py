"""certify: rigorous certificates for switched predictor feedback under quantization.

Implements the hypotheses and constants of Theorems 1 and 2 of Koudohode & Bekiaris-Liberis,
*Simultaneous compensation of input delay and state/input quantization for linear systems via
switched predictor feedback*.  The Python API (docs/api.md): :class:`Plant`, :func:`check`,
:func:`simulate`; :func:`read_plant` and :func:`run_check` are the lower-level steps.
"""

import sys
import types
from collections.abc import Callable
from typing import TYPE_CHECKING, Any

from certify.errors import CertifyError, OutputError, SpecError
from certify.numeric.truth import Truth

if TYPE_CHECKING:
    from certify.api.plant import Plant
    from certify.check import run_check
    from certify.result import CheckResult, Verdict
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
    "check",
    "read_plant",
    "run_check",
    "simulate",
]


def __getattr__(name: str) -> Any:
    """Lazy public names: ``import certify`` (and so ``certify --help``) loads neither numpy nor
    flint until one of them is used."""
    if name == "Plant":
        from certify.api.plant import Plant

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


class _Package(types.ModuleType):
    """``certify.check`` and ``certify.simulate`` are the API functions (docs/api.md), although
    the package also has submodules of those names (``certify/check.py``, ``certify/simulate/``).

    The functions win on attribute access (a property on the module's class is looked up before
    the module's ``__dict__``); importing a submodule stores it aside instead of replacing the
    function.  The submodules stay importable by name (``from certify.check import run_check``).
    """

    @property
    def check(self) -> Callable[..., Any]:
        from certify.api.check import check

        return check

    @check.setter
    def check(self, submodule: object) -> None:
        self.__dict__["_submodule_check"] = submodule

    @property
    def simulate(self) -> Callable[..., Any]:
        from certify.api.simulate import simulate

        return simulate

    @simulate.setter
    def simulate(self, submodule: object) -> None:
        self.__dict__["_submodule_simulate"] = submodule


sys.modules[__name__].__class__ = _Package
