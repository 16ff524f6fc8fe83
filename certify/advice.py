"""What would make a check pass, and what each lever would change (estimates, marked so).

The work is in :mod:`certify.design_help.levers` and :mod:`certify.design_help.suggestions`
(the cheap part every check runs); this module keeps the names the check uses.
"""

from __future__ import annotations

from certify.design_help.levers import lever_advice
from certify.design_help.suggestions import sign_flip_hint, suggestions_for

__all__ = ["suggestions_for", "lever_advice", "sign_flip_hint"]
