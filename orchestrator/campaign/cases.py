"""Expand a campaign into cases and map its keys onto the base system's parameters.

Cases: the list/range parameters combine as a full product (``itertools.product`` in file order,
the last parameter varying fastest) or zip; each grid point is repeated ``runs`` times, draw ``j``
of every random parameter being the same at every grid point (common random numbers, so grid points
compare pairwise). Case ids ``case_000``, ``case_001``, ... follow that order, so the same file
always gives the same ids with the same values (this is what resume relies on).

Keys: ``instance.variable`` or ``parameter_set.variable`` as in ``--set``
(:mod:`orchestrator.session.overrides`): a set key reaches every component bound to that set (unless
the component sets the variable itself, which wins as in the wiring file) — e.g.
``sea_state.wave_seed`` changes the seed of hull and environment together; an instance key of a
variable such a shared set gives is refused.
"""
from __future__ import annotations

import itertools
from dataclasses import dataclass
from typing import Any, Dict, List, Sequence, Tuple

import numpy as np

from orchestrator.core.errors import BadInput
from orchestrator.session.overrides import apply_overrides, raw_doc, target_keys
from orchestrator.core.system import System
from orchestrator.campaign.spec import Campaign, Sweep


@dataclass(frozen=True)
class Case:
    case_id: str
    values: Dict[str, Any]        # campaign key -> value (as written: degrees for _deg keys)
    overrides: Dict[str, Any]     # "inst.var" -> value, for orchestrator.session.runner.run


def draw(sweep: Sweep, n: int) -> Tuple[Any, ...]:
    """``n`` reproducible draws of a random parameter (numpy default_rng with its seed)."""
    d = sweep.draw or {}
    rng = np.random.default_rng(d["seed"])
    if d["distribution"] == "uniform":
        return tuple(float(v) for v in rng.uniform(d["low"], d["high"], n))
    if d["distribution"] == "normal":
        return tuple(float(v) for v in rng.normal(d["mean"], d["std"], n))
    return tuple(int(v) for v in rng.integers(int(d["low"]), int(d["high"]), n, endpoint=True))


def grid_points(campaign: Campaign) -> List[Dict[str, Any]]:
    grid = [s for s in campaign.sweeps if not s.random]
    if not grid:
        return [{}]
    if campaign.combine == "zip":
        rows = zip(*(s.values for s in grid))
    else:
        rows = itertools.product(*(s.values for s in grid))
    return [dict(zip((s.key for s in grid), row)) for row in rows]


def case_values(campaign: Campaign) -> List[Dict[str, Any]]:
    """Varied values of every case, in case order (keys in file order)."""
    randoms = [s for s in campaign.sweeps if s.random]
    draws = {s.key: draw(s, campaign.runs) for s in randoms}
    out = []
    for point in grid_points(campaign):
        for j in range(campaign.runs):
            merged = {**point, **{k: v[j] for k, v in draws.items()}}
            out.append({s.key: merged[s.key] for s in campaign.sweeps})
    return out


def _no_overlap(keys: Dict[str, Sequence[str]], where: str) -> None:
    """Two campaign entries must not set the same variable (one would silently win)."""
    seen: Dict[str, str] = {}
    for entry, targets in keys.items():
        for t in targets:
            if t in seen:
                raise BadInput(f"{where}: {entry}: sets {t}, which {seen[t]} sets already")
            seen[t] = entry


def _overrides(mapping: Dict[str, Sequence[str]], values: Dict[str, Any]) -> Dict[str, Any]:
    return {t: values[k] for k, ts in mapping.items() for t in ts}


def _check(system: System, overrides: Dict[str, Any], keys: Dict[str, Sequence[str]],
           values: Dict[str, Any], where: str) -> None:
    """Apply the overrides once (types, names); a failure names the campaign entry and value."""
    try:
        apply_overrides(system, overrides)
    except BadInput as exc:
        text = str(exc)
        bad = next((k for k, ts in keys.items() if any(text.startswith(f"--set {t}:") for t in ts)), "")
        entry = f"parameters.{bad} = {values[bad]!r}" if bad in values else f"set.{bad}"
        raise BadInput(f"{where}: {entry}: {text.partition(': ')[2]}") from None


def expand(campaign: Campaign, system: System) -> List[Case]:
    """All cases of ``campaign`` with their overrides, each checked against ``system``."""
    where = campaign.where
    raw = raw_doc(system)
    fixed_keys = {k: target_keys(system, k, f"{where}: set.{k}", raw) for k in campaign.fixed}
    sweep_keys = {s.key: target_keys(system, s.key, f"{where}: parameters.{s.key}", raw)
                  for s in campaign.sweeps}
    _no_overlap({**{f"set.{k}": v for k, v in fixed_keys.items()},
                 **{f"parameters.{k}": v for k, v in sweep_keys.items()}}, where)
    fixed = _overrides(fixed_keys, campaign.fixed)
    rows = case_values(campaign)
    width = max(3, len(str(len(rows) - 1)))
    cases = []
    for i, values in enumerate(rows):
        overrides = {**fixed, **_overrides(sweep_keys, values)}
        _check(system, overrides, {**fixed_keys, **sweep_keys}, values, where)
        cases.append(Case(f"case_{i:0{width}d}", values, overrides))
    return cases
