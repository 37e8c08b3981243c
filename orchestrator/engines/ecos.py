"""Run an SSP system in Ecos (``ecospy``), the second independent engine of the cross-check.

``python -m orchestrator.engines.ecos SYSTEM --out results.csv --stop-time S --step H --var inst.var ...``
writes the same CSV as :mod:`orchestrator.engines.libcosim` (one row per step, from ``t0 + h``).
Ecos applies SSP parameter sets only by name: the export names every component's set
:data:`orchestrator.formats.ssp_ssd.PARAMETER_SET`, which is passed to ``init``. Needs the Debian package
``libtbb12``. Measured with ecospy 0.7.2: calling ``terminate()`` inside the ``with`` block makes the
process abort at exit ("corrupted double-linked list") with the ship FMUs; leaving the teardown
to the context manager does not, so this runner never calls it.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import List, Optional, Sequence, Tuple

from orchestrator.core.errors import BadInput, SimulationFailed
from orchestrator.engines.libcosim import run_engine_to_csv
from orchestrator.formats.ssp_ssd import PARAMETER_SET


def run_ecos(path, stop_time: float, step: float,
             variables: Sequence[str]) -> Tuple[List[str], List[List[float]]]:
    """(columns, rows) with rows ``[time, values...]`` after every step up to ``stop_time``."""
    from ecospy import EcosSimulation
    path = Path(path)
    n = int(round(stop_time / step))
    try:
        sim = EcosSimulation(step_size=step, ssp_path=str(path))
    except Exception as exc:  # noqa: BLE001 - ecospy raises bare Exception with the C++ message
        raise BadInput(f"{path}: Ecos cannot load it: {exc}") from None
    rows: List[List[float]] = []
    with sim:
        try:
            sim.init(parameter_set=PARAMETER_SET)
            ids = [v.replace(".", "::", 1) for v in variables]
            for _ in range(n):
                sim.step()
                rows.append([sim.get_time(), *[sim.get_real(i) for i in ids]])
        except Exception as exc:  # noqa: BLE001
            raise SimulationFailed(f"{path}: Ecos run failed after {len(rows)} steps: {exc}") from None
    return list(variables), rows


def main(argv: Optional[List[str]] = None) -> int:
    p = argparse.ArgumentParser(prog="python -m orchestrator.engines.ecos", description=__doc__.split("\n")[0])
    p.add_argument("system", help=".ssp or SSP folder")
    p.add_argument("--out", required=True)
    p.add_argument("--stop-time", type=float, required=True)
    p.add_argument("--step", type=float, required=True)
    p.add_argument("--var", action="append", required=True, help="inst.var (repeatable)")
    return run_engine_to_csv(run_ecos, p.parse_args(argv))


if __name__ == "__main__":
    sys.exit(main())
