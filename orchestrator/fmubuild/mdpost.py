"""Post-processing of a pythonfmu modelDescription.xml (pythonfmu 0.7 cannot write these itself).

* ``UnitDefinitions`` and ``unit`` attributes on Real variables, from the trailing ``[unit]`` of
  each description (:mod:`orchestrator.core.units`).
* ``dependencies=""`` on every ``ModelStructure/Outputs/Unknown`` when the wrapper class says
  ``direct_feedthrough = False`` (outputs are states: no output depends directly on an input).
  Without the attribute FMI 2 means "depends on all inputs", which is what pythonfmu writes.
"""
from __future__ import annotations

import xml.etree.ElementTree as ET
from typing import Dict

from defusedxml.ElementTree import fromstring

from orchestrator.core.units import base_unit, unit_of


def _fmt(x: float) -> str:
    return repr(float(x))


def add_units(root: ET.Element) -> Dict[str, str]:
    """Add ``unit`` to Real variables and a matching ``UnitDefinitions``; returns {variable: unit}."""
    units: Dict[str, str] = {}
    for sv in root.iter("ScalarVariable"):
        real = sv.find("Real")
        unit = unit_of(sv.get("description"))
        if real is None or unit is None:
            continue
        real.set("unit", unit)
        units[sv.get("name")] = unit
    old = root.find("UnitDefinitions")
    if old is not None:
        root.remove(old)
    if not units:
        return units
    defs = ET.Element("UnitDefinitions")
    for unit in sorted(set(units.values())):
        el = ET.SubElement(defs, "Unit", name=unit)
        base = base_unit(unit)
        if base is not None:
            factor, exps = base
            attrs = {k: str(v) for k, v in exps.items()}
            if factor != 1.0:
                attrs["factor"] = _fmt(factor)
            ET.SubElement(el, "BaseUnit", attrs)
    # FMI 2 order: CoSimulation/ModelExchange, UnitDefinitions, TypeDefinitions, ...
    children = list(root)
    pos = 0
    for i, child in enumerate(children):
        if child.tag in ("CoSimulation", "ModelExchange"):
            pos = i + 1
    root.insert(pos, defs)
    return units


def set_no_feedthrough(root: ET.Element) -> int:
    """Write ``dependencies=""`` on every Outputs/Unknown; returns how many were marked."""
    outputs = root.find("ModelStructure/Outputs")
    n = 0
    if outputs is not None:
        for unk in outputs.findall("Unknown"):
            unk.set("dependencies", "")
            unk.attrib.pop("dependenciesKind", None)
            n += 1
    return n


def postprocess(xml_bytes: bytes, direct_feedthrough: bool, source_hash: str) -> bytes:
    """Return the rewritten modelDescription.xml (units, feedthrough, source hash annotation)."""
    root = fromstring(xml_bytes)
    add_units(root)
    if not direct_feedthrough:
        set_no_feedthrough(root)
    root.set("generationTool", f"pythonfmu 0.7.0 + orchestrator.fmubuild.build (sources {source_hash[:16]})")
    ET.indent(root)
    return ET.tostring(root, encoding="UTF-8", xml_declaration=True)
