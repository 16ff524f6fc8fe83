"""What would make a check pass, and what each lever would change (estimates, marked so).

The cheap suggestions of every check are in :mod:`certify.design_help.suggestions`; the
estimate of each lever's effect is :mod:`certify.design_help.levers`, imported only when
:func:`lever_advice` is called, so that a check that shows no advice -- the certificate,
``--format md``, ``--no-advice`` -- never loads it.
"""

from __future__ import annotations

from certify.design_help.suggestions import sign_flip_hint, suggestions_for
from certify.result import CheckResult, Verdict

__all__ = ["suggestions_for", "lever_advice", "sign_flip_hint", "advice_is_due"]


def lever_advice(r: CheckResult) -> list[str]:
    """Every lever with its estimated effect, ranked (see :mod:`certify.design_help.levers`)."""
    from certify.design_help.levers import lever_advice as advise

    return advise(r)


def advice_is_due(r: CheckResult) -> bool:
    """Whether ``certify check`` shows the advice by default (text format): the verdict is not
    "certified", or a practicality note fires (a certified design that is impractical)."""
    return r.verdict is not Verdict.CERTIFIED or bool(r.practical)
