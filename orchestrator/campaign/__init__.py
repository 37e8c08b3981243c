"""Campaigns: many co-simulations of one wiring file in parallel on Dask (docs/campaigns.md).

``python -m orchestrator sweep CAMPAIGN [--workers N] [--scheduler ADDRESS] [--out DIR]``;
Python API :func:`run_campaign` (imported lazily, so the CLI parser stays light). Format and usage:
docs/campaigns.md.
"""
from __future__ import annotations

from orchestrator.campaign.cli import add_arguments, main

__all__ = ["add_arguments", "main", "run_campaign", "CampaignResult"]


def __getattr__(name: str):
    if name in ("run_campaign", "CampaignResult"):
        from orchestrator.campaign import sweep
        return getattr(sweep, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
