"""``load_wiring(path)``: a JSON wiring file or an SSP system, with FMUs named by built name.

The formats layer reads files but never builds; this is where the two meet: a component whose
``fmu`` is a name (``"hull"``) is resolved by :func:`orchestrator.fmubuild.build.ensure_built`, which
builds a missing or stale FMU first. JSON goes to :func:`orchestrator.formats.wiring.load_json`,
``.ssp``/``.ssd``/SSP folders to :func:`orchestrator.formats.ssp_import.load_ssp`; both apply the same
checks (ssp/README.md).
"""
from __future__ import annotations

from pathlib import Path

from orchestrator.core.system import System
from orchestrator.fmubuild.build import ensure_built
from orchestrator.formats.ssp_import import is_ssp, load_ssp
from orchestrator.formats.wiring import load_json


def load_wiring(path) -> System:
    """Read, validate and resolve the system at ``path`` (JSON wiring file or SSP)."""
    path = Path(path)
    if path.suffix.lower() in (".ssp", ".ssd") or path.is_dir() or is_ssp(path):
        return load_ssp(path, ensure_built)
    return load_json(path, ensure_built)
