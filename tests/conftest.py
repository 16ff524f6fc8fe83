"""Shared test configuration: hypothesis profiles.

``ci`` (default): deterministic (derandomized), modest example counts, no deadline (CI machines
are noisy; speed lives in bench/).  ``soak``: long randomized campaigns.  Select with the
environment variable ``HYPOTHESIS_PROFILE``.
"""

from __future__ import annotations

import os

from hypothesis import HealthCheck, settings

from tests.reference.profile import CI_MAX_EXAMPLES

settings.register_profile(
    "ci",
    derandomize=True,
    max_examples=CI_MAX_EXAMPLES,
    deadline=None,
    print_blob=True,
    suppress_health_check=[HealthCheck.too_slow],
)
settings.register_profile(
    "soak",
    max_examples=20_000,
    deadline=None,
    print_blob=True,
    suppress_health_check=[HealthCheck.too_slow],
)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci"))
