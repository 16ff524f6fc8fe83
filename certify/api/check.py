"""``certify.check(plant)``: the verdict of Theorem 1 or 2, with notes and advice."""

from __future__ import annotations

from typing import Any

from certify.api.plant import as_spec_plant
from certify.record import replace
from certify.result import CheckResult

__all__ = ["check"]


def check(plant: Any, *, max_prec: int = 4096, advice: bool = False) -> CheckResult:
    """Decide every hypothesis of Theorem 1 (state) or 2 (input quantization) for ``plant``.

    Parameters
    ----------
    plant : str, os.PathLike, dict or certify.Plant
        A plant file's path, its content as a dict, or a :class:`certify.Plant`.
    max_prec : int
        Precision cap in bits (64 ... 65536).
    advice : bool
        Also estimate each lever's effect (quantizer step, M, K, D, tau) into ``advice``
        (float estimates, marked so; a few tenths of a second: a design search per lever).
        Default False: computed only when asked (``advice`` is then empty).

    Returns
    -------
    CheckResult
        ``verdict`` (:class:`certify.Verdict`), ``checks``, ``constants`` (rigorous
        enclosures), ``params`` (exact, after the "auto" choices), ``practical`` (notes),
        ``suggestions`` (from the failed hypotheses), ``advice`` (each lever's effect, with
        ``advice=True`` only).

    Raises
    ------
    certify.SpecError
        The plant is malformed (the message names the field).
    TypeError
        ``plant`` is not one of the accepted types.

    Examples
    --------
    >>> import certify
    >>> r = certify.check("examples/paper_theorem1_holds.json")
    >>> r.verdict, r.advice
    (<Verdict.CERTIFIED: 'certified'>, ())
    """
    from certify.check import run_check
    from certify.spec.limits import validate_precision_bits

    if isinstance(max_prec, bool) or not isinstance(max_prec, int):
        raise TypeError(f"check: max_prec must be an int, not {type(max_prec).__name__}")
    validate_precision_bits(max_prec, "max_prec")
    result = run_check(as_spec_plant(plant, "check"), prec_cap=max_prec)
    if advice:
        result = with_advice(result)
    return result


def with_advice(result: CheckResult, *, only_if_due: bool = False) -> CheckResult:
    """``result`` with each lever's estimated effect in ``advice``; ``only_if_due``: only when
    :func:`certify.advice.advice_is_due` (the default of ``certify check``'s text and of
    ``certify report``), else ``result`` itself."""
    from certify.advice import advice_is_due, lever_advice

    if only_if_due and not advice_is_due(result):
        return result
    return replace(result, advice=tuple(lever_advice(result)))
