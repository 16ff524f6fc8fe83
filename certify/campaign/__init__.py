"""``certify campaign``: the paper's claims confronted with many simulated trajectories.

Cases are pure functions of (seed, index) (:mod:`certify.campaign.cases`), evaluated by
``certify check`` + ``certify validate`` (:mod:`certify.campaign.evaluate`), run in shards on
local processes or dask (:mod:`certify.campaign.executors`), logged crash-safely
(:mod:`certify.campaign.store`); violations are shrunk (:mod:`certify.campaign.shrink`) and
everything is summarized (:mod:`certify.campaign.summary`).  See docs/campaign.md.
"""

from __future__ import annotations

from certify.campaign.cases import Profile
from certify.campaign.executors import Executor
from certify.campaign.runner import CampaignOptions, CampaignResult, run_campaign

__all__ = ["CampaignOptions", "CampaignResult", "Executor", "Profile", "run_campaign"]
