"""``python -m orchestrator export-ssp WIRING OUT.ssp``: a wiring file as an SSP 1.0 archive.

The archive holds ``SystemStructure.ssd`` at its root (:mod:`orchestrator.formats.ssp_ssd`), the FMUs under
``resources/`` and, with ``--ssv``, one ``parameters/<component>.ssv`` per component instead of
inline parameter sets. With ``--osp`` it also holds ``OspSystemStructure.xml`` and an
``<Model>_OspModelDescription.xml`` beside each FMU (:mod:`orchestrator.formats.osp`), for OSP tools.
``OUT`` ending in ``.ssp`` gives a zip; any other ``OUT`` is written as an unpacked folder (which
libcosim, Ecos and ``python -m orchestrator run`` read as well). FMUs are built first if missing
or stale (by the wiring loader). Run it back with ``python -m orchestrator run OUT.ssp``.
Signals constant in time become input start values; a system with events or time-varying
signals is refused (:func:`ssp_expressible`).
"""
from __future__ import annotations

import os
import zipfile
from dataclasses import replace
from pathlib import Path
from typing import Dict, Union

from orchestrator.core.errors import BadInput
from orchestrator.formats.ssp_ssd import build_ssd
from orchestrator.formats.ssp_xml import SSD_NAME, to_bytes
from orchestrator.core.system import System


def fmu_sources(system: System) -> Dict[str, str]:
    """instance -> archive path ``resources/<file>.fmu``; one file per distinct FMU path."""
    by_path: Dict[Path, str] = {}
    taken = set()
    out = {}
    for inst, comp in system.components.items():
        if comp.path not in by_path:
            stem, k = comp.path.stem, 1
            name = f"{stem}.fmu"
            while name in taken:
                k += 1
                name = f"{stem}_{k}.fmu"
            taken.add(name)
            by_path[comp.path] = f"resources/{name}"
        out[inst] = by_path[comp.path]
    return out


def ssp_expressible(system: System) -> System:
    """``system`` as SSP 1.0 can express it: a signal column constant in time becomes the start
    value of the input it feeds (``factor * value + offset``). Events and time-varying signals
    cannot be expressed (SSP 1.0 has neither events nor time tables): BadInput, one line, rather
    than an archive that runs differently."""
    where = f"{system.path or system.name}"
    if system.events:
        names = ", ".join(e.name for e in system.events)
        raise BadInput(f"{where}: events ({names}): SSP 1.0 has no events; export-ssp refuses a system "
                       "with events (run it with python -m orchestrator run)")
    comps = dict(system.components)
    for f in system.feeds:
        table = system.signals[f.table]
        if not table.is_constant(f.column):
            raise BadInput(f"{where}: signal {f.table}.{f.column} (-> {f.dst}.{f.dst_var}) varies in time; "
                           "SSP 1.0 has no time tables, so export-ssp cannot express it")
        value = f.factor * table.columns[f.column][0] + f.offset
        vtype = comps[f.dst].model.variables[f.dst_var].type
        typed = {"Real": float, "Integer": lambda v: int(round(v)), "Boolean": bool}[vtype](value)
        comps[f.dst] = replace(comps[f.dst], parameters={**comps[f.dst].parameters, f.dst_var: typed})
    return replace(system, components=comps, signals={}, feeds=())


def archive_members(system: System, ssv: bool = False, osp: bool = False) -> Dict[str, Union[bytes, Path]]:
    """Archive path -> bytes (generated files) or Path (files copied as they are); signals and
    events as :func:`ssp_expressible` allows."""
    system = ssp_expressible(system)
    sources = fmu_sources(system)
    root, ssv_files = build_ssd(system, sources, ssv=ssv)
    members: Dict[str, Union[bytes, Path]] = {SSD_NAME: to_bytes(root), **ssv_files}
    for inst, comp in system.components.items():
        members[sources[inst]] = comp.path
    if osp:
        from orchestrator.formats.osp import osp_members
        members.update(osp_members(system, sources))
    return members


def export_ssp(system: System, out, ssv: bool = False, osp: bool = False) -> Path:
    """Write the SSP archive (``out`` ending in .ssp) or unpacked folder of a loaded ``system``
    (:func:`orchestrator.session.loading.load_wiring`); returns ``out``."""
    members = archive_members(system, ssv=ssv, osp=osp)
    out = Path(out)
    if out.suffix.lower() == ".ssp":
        _write_zip(out, members)
    else:
        _write_folder(out, members)
    return out


def _write_zip(out: Path, members: Dict[str, Union[bytes, Path]]) -> None:
    if out.parent and not out.parent.is_dir():
        raise BadInput(f"{out}: output folder {out.parent} does not exist")
    tmp = out.with_name(f".{out.name}.{os.getpid()}.tmp")
    with zipfile.ZipFile(tmp, "w", zipfile.ZIP_DEFLATED) as z:
        for name, data in members.items():
            if isinstance(data, Path):
                z.write(data, name)
            else:
                z.writestr(name, data)
    os.replace(tmp, out)


def _write_folder(out: Path, members: Dict[str, Union[bytes, Path]]) -> None:
    if out.exists() and not out.is_dir():
        raise BadInput(f"{out}: exists and is not a folder (name an .ssp file or a folder)")
    for name, data in members.items():
        target = out / name
        target.parent.mkdir(parents=True, exist_ok=True)
        target.write_bytes(data.read_bytes() if isinstance(data, Path) else data)
