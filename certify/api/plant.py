"""``certify.Plant``: a plant built in Python (numpy arrays, Fractions, strings), validated at
once exactly like a ``certify/plant@1`` file, with python-control interop.

Numbers keep their exact value (see :mod:`certify.spec.pyvalues`): pass ``Fraction(1, 3)`` or
``"1/3"`` for an exact third; a float is read by its shortest decimal text (``0.1`` is 1/10).
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from typing import Any

from certify.spec import plant as spec
from certify.spec.reader import FORMAT, read_plant

__all__ = ["Plant", "as_spec_plant"]


class Plant:
    """A plant dX/dt = A X + B U(t - D) with gain K (u = K X), quantizer, design, initial data.

    Parameters
    ----------
    A : array_like, n x n
    B : array_like, n (or n x 1): scalar input
    K : array_like, n (or 1 x n): the gain of u = K X, closed loop A + BK (the paper's
        convention; scipy's and python-control's ``lqr`` return the K of u = -K X)
    D : number, the input delay (> 0)
    quantizer : dict, ``{"mode": "state"|"input", "type": "uniform"|"abstract", "M", "Delta",
        ...}`` as in a plant file
    initial : dict, ``{"X0": [...], "u0": ...}``
    design : dict, optional; lambda, sigma, M_sigma, epsilon, nu, tau ("auto" or numbers) and
        mu0 (default: every parameter "auto" but mu0 = 1, tau = 1)
    name : str, optional
    simulation : dict, optional; ``{"horizon", "dt"}``

    Raises
    ------
    certify.SpecError
        A value of the wrong type or out of range, naming its field as a JSON pointer.

    Examples
    --------
    >>> import numpy as np, certify
    >>> p = certify.Plant(A=np.array([[-1.0, 1.0], [0.0, 1.0]]), B=[0, 1], K=[0, -3], D=1,
    ...                   quantizer={"mode": "state", "type": "uniform", "M": 2,
    ...                              "Delta": "1e-9"},
    ...                   initial={"X0": [10, 0], "u0": 10})
    >>> p.n, str(p.spec.D)
    (2, '1')
    """

    __slots__ = ("spec", "_doc")

    def __init__(self, A: Any, B: Any, K: Any, D: Any, quantizer: Mapping[str, Any],
                 initial: Mapping[str, Any], design: Mapping[str, Any] | None = None, *,
                 name: str = "", simulation: Mapping[str, Any] | None = None) -> None:
        doc: dict[str, Any] = {"format": FORMAT, "name": name, "A": A, "B": B, "K": K, "D": D,
                               "quantizer": quantizer,
                               "design": {} if design is None else design, "initial": initial}
        if simulation is not None:
            doc["simulation"] = simulation
        self.spec: spec.Plant = read_plant(doc, source="certify.Plant")
        self._doc = doc

    @property
    def n(self) -> int:
        return self.spec.n

    def __repr__(self) -> str:
        return f"certify.Plant(n={self.n}, theorem={self.spec.theorem}, name={self.spec.name!r})"

    @classmethod
    def from_statespace(cls, sys: Any, K: Any, D: Any, quantizer: Mapping[str, Any],
                        initial: Mapping[str, Any], design: Mapping[str, Any] | None = None, *,
                        name: str = "") -> Plant:
        """A plant from a python-control ``StateSpace`` (or any object with ``A`` and ``B``).

        ``sys.D`` is the feedthrough matrix, not the delay: pass the delay as ``D``.  A
        transfer function is converted with ``control.ss`` (needs the extra
        ``certify[control]``).  Only continuous-time, single-input systems.

        Examples
        --------
        >>> import numpy as np, certify
        >>> class SS:  # any object with A and B, e.g. control.ss(...)
        ...     A = np.array([[0.0, 1.0], [0.0, 0.0]]); B = np.array([[0.0], [1.0]]); dt = 0
        >>> p = certify.Plant.from_statespace(SS(), K=[-1, -2], D="1/10",
        ...     quantizer={"mode": "input", "type": "uniform", "M": 1, "Delta": "1e-6"},
        ...     initial={"X0": [1, 0], "u0": 0})
        >>> p.spec.theorem
        2
        """
        if not (hasattr(sys, "A") and hasattr(sys, "B")):
            try:
                import control
            except ImportError:
                raise TypeError("from_statespace: sys needs attributes A and B (a "
                                "python-control StateSpace); converting a "
                                f"{type(sys).__name__} needs python-control "
                                "(pip install 'certify[control]')") from None
            sys = control.ss(sys)
        dt = getattr(sys, "dt", 0)
        if dt not in (0, None):
            raise TypeError(f"from_statespace: a continuous-time system (dt = 0), not dt = {dt}")
        return cls(A=_array(sys.A), B=_array(sys.B), K=K, D=D, quantizer=quantizer,
                   initial=initial, design=design, name=name)


def _array(m: Any) -> Any:
    return m.tolist() if hasattr(m, "tolist") else m


def as_spec_plant(plant: Any, who: str) -> spec.Plant:
    """The validated plant behind a path, a dict, a :class:`Plant` or a read plant."""
    if isinstance(plant, Plant):
        return plant.spec
    if isinstance(plant, spec.Plant):
        return plant
    if isinstance(plant, (str, os.PathLike)):
        return read_plant(plant)
    if isinstance(plant, Mapping):
        return read_plant(plant)
    raise TypeError(f"{who}: plant must be a path (str or os.PathLike), a dict in the "
                    f"certify/plant@1 format or a certify.Plant, not {type(plant).__name__}")
