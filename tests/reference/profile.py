"""Example counts that scale with the active hypothesis profile.

A test that needs fewer examples than the profile's default states its count for the ``ci``
profile; ``examples(n)`` returns exactly n under ``ci`` and proportionally more under ``soak``, so
the long profile raises every test, not only those that take the default.
"""

from __future__ import annotations

from hypothesis import settings

__all__ = ["examples"]

#: max_examples of the ``ci`` profile (tests/conftest.py)
CI_MAX_EXAMPLES = 50


def examples(ci_count: int) -> int:
    """``ci_count`` under the ci profile, scaled by the active profile's max_examples."""
    return max(1, ci_count * settings().max_examples // CI_MAX_EXAMPLES)
