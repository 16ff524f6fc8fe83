"""The validated, exact description of one plant file (``certify/plant@1``).

Everything here is exact: rationals (:class:`fractions.Fraction`) read from the file's text.
Objects are frozen; build them only through :func:`certify.spec.reader.read_plant`.
"""

from __future__ import annotations

import enum
from fractions import Fraction
from typing import Final, Literal, TypeAlias

from certify.record import Record, field

__all__ = [
    "AUTO",
    "Auto",
    "Param",
    "QuantMode",
    "QuantType",
    "Floor",
    "Quantizer",
    "Design",
    "U0Constant",
    "U0Samples",
    "U0Expression",
    "U0",
    "Initial",
    "Simulation",
    "Plant",
    "Matrix",
    "Vector",
]

Auto: TypeAlias = Literal["auto"]
AUTO: Final[Auto] = "auto"
Param: TypeAlias = Fraction | Auto
Vector: TypeAlias = tuple[Fraction, ...]
Matrix: TypeAlias = tuple[tuple[Fraction, ...], ...]


class QuantMode(enum.Enum):
    """Which signal is quantized: Theorem 1 (state: X and u) or Theorem 2 (input: U)."""

    STATE = "state"
    INPUT = "input"

    @property
    def theorem(self) -> int:
        return 1 if self is QuantMode.STATE else 2


class QuantType(enum.Enum):
    UNIFORM = "uniform"  # eq. quantizer_simus: saturate at M, round to the step Delta
    ABSTRACT = "abstract"  # user-stated (M, Delta, M_hat) of P1-P3, recorded as an assumption


class Floor(enum.Enum):
    STANDARD = "standard"  # floor(h) = max{k : k <= h}
    PAPER = "paper"  # the paper's floor(h) = max{k : k < h} (differs at integers)


class Quantizer(Record):
    mode: QuantMode
    type: QuantType
    M: Fraction
    Delta: Fraction
    M_hat: Fraction | None
    floor: Floor
    layer: Fraction | None


class Design(Record):
    lam: Param  # lambda of eq. small_gain
    sigma: Param
    M_sigma: Param
    epsilon: Param
    nu: Param
    mu0: Fraction
    tau: Param  # "auto": certify.design_help.tau


class U0Constant(Record):
    value: Fraction


class U0Samples(Record):
    """Piecewise-linear u0 through (x_i, u_i); x strictly increasing from 0 to D."""

    x: Vector
    u: Vector


class U0Expression(Record):
    """An expression in ``x`` read by certify's own grammar (never evaluated as code)."""

    text: str
    tree: object = field(compare=False, repr=False)


U0: TypeAlias = U0Constant | U0Samples | U0Expression


class Initial(Record):
    X0: Vector
    u0: U0


class Simulation(Record):
    horizon: Fraction
    dt: Fraction
    overrides: tuple[tuple[str, Fraction], ...]  # sorted (name, value) pairs
    #: True when the file has no "simulation" section (horizon 20, dt = D/100).  The reader
    #: bounds ``steps`` by MAX_SIMULATION_STEPS only for a given section; a command that
    #: simulates a defaulted one (or changes the horizon) checks ``steps`` itself.
    defaulted: bool = False

    @property
    def steps(self) -> int:
        """Number of time steps, ceil(horizon / dt), computed exactly."""
        return -((-self.horizon) // self.dt)

    def override(self, name: str) -> Fraction | None:
        for k, v in self.overrides:
            if k == name:
                return v
        return None


class Plant(Record):
    name: str
    A: Matrix
    B: Vector
    K: Vector
    D: Fraction
    quantizer: Quantizer
    design: Design
    initial: Initial
    simulation: Simulation
    source: str  # file name as given (for messages)
    sha256: str  # of the file's bytes
    document: object = field(compare=False, repr=False)  # the parsed JSON, for the certificate
    text: str = field(default="", compare=False, repr=False)  # the file's text (read once)

    @property
    def n(self) -> int:
        return len(self.A)

    @property
    def theorem(self) -> int:
        return self.quantizer.mode.theorem
