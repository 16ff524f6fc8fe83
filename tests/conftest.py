"""Shared test configuration: hypothesis profiles; a cold enclosure memo per test.

``ci`` (default): deterministic (derandomized), modest example counts, no deadline (CI machines
are noisy; speed lives in bench/).  ``soak``: long randomized campaigns.  Select with the
environment variable ``HYPOTHESIS_PROFILE``.
"""

from __future__ import annotations

import os
import sys
from collections.abc import Iterator

import pytest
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


@pytest.fixture(autouse=True)
def _cold_enclosure_memo() -> Iterator[None]:
    """Each test starts with certify's process-wide memo of sup |e^{Ft}| enclosures empty, so
    what a test counts (sweeps, checker calls) does not depend on the tests run before it."""
    exp_bound = sys.modules.get("certify.constants.exp_bound")
    if exp_bound is not None:
        exp_bound.forget_enclosures()
    yield
