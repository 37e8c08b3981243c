"""Checks of written OSP-IS files against the rules of the OSP-IS 1.0 standard (no XSD needed).

:func:`check_model_description` for ``<model>_OspModelDescription.xml``,
:func:`check_system_structure` for ``OspSystemStructure.xml``; each returns a list of problems,
empty when the file is valid. The tests run them on every file the project writes.
"""
from __future__ import annotations

import xml.etree.ElementTree as ET
from typing import Dict, List

from orchestrator.core.model import ModelInfo
from orchestrator.formats.osp import AXIAL, GROUP_ORDER, NS_MD, NS_SS

def check_model_description(root: ET.Element, model: ModelInfo) -> List[str]:
    """Problems of an ``OspModelDescription`` against the OSP-IS 1.0 rules (empty: valid).

    Root element, namespace and version; ``UnitDefinitions`` before ``VariableGroups``; groups in
    the schema's sequence order, each named (names unique); typed axial groups with 1 to 3
    members; every member a variable of the FMU, one causality per group, with a declared unit
    equal to the FMU's.
    """
    tag = lambda e: e.tag.rpartition("}")[2]  # noqa: E731
    problems: List[str] = []
    if root.tag != f"{{{NS_MD}}}OspModelDescription" or root.get("version") != "1.0":
        problems.append(f"root {root.tag!r} version {root.get('version')!r}: expected OspModelDescription 1.0 in {NS_MD}")
    children = [tag(c) for c in root]
    if children not in (["VariableGroups"], ["UnitDefinitions", "VariableGroups"], ["UnitDefinitions"], []):
        problems.append(f"children {children}: expected [UnitDefinitions] VariableGroups")
    units = {u.get("name") for u in root.iter(f"{{{NS_MD}}}Unit")}
    order, names = [], set()
    for group in root.iter(f"{{{NS_MD}}}VariableGroups"):
        for g in group:
            kind, name = tag(g), g.get("name")
            order.append(GROUP_ORDER.index(kind) if kind in GROUP_ORDER else -1)
            if not name or name in names:
                problems.append(f"{kind} group name {name!r} missing or repeated")
            names.add(name)
            problems += _check_members(kind, name, list(g), model, units)
    if order != sorted(order) or -1 in order:
        problems.append(f"groups out of the OSP-IS sequence order: {order}")
    return problems


def _check_members(kind: str, name: str, members, model: ModelInfo, units) -> List[str]:
    out = []
    refs = [m.get("ref") for m in members]
    if kind in AXIAL and not 1 <= len(refs) <= 3:
        out.append(f"{kind} {name}: {len(refs)} members (1 to 3 allowed)")
    if not refs:
        out.append(f"{kind} {name}: no members")
    known = [r for r in refs if r in model.variables]
    out += [f"{kind} {name}: {r!r} is not a variable of {model.model_name}" for r in refs if r not in model.variables]
    if len({model.variables[r].causality for r in known}) > 1:
        out.append(f"{kind} {name}: members of different causality")
    for m in members:
        ref, unit = m.get("ref"), m.get("unit")
        if ref in model.variables and unit != model.variables[ref].unit:
            out.append(f"{kind} {name}: {ref} unit {unit!r} differs from the FMU's {model.variables[ref].unit!r}")
        if unit and unit not in units:
            out.append(f"{kind} {name}: unit {unit!r} not in UnitDefinitions")
    return out



#: children of OspSystemStructure in schema order (all optional but Simulators)
SYSTEM_ORDER = ("StartTime", "BaseStepSize", "Algorithm", "Simulators", "Functions", "Connections")


def check_system_structure(root: ET.Element, groups: Dict[str, Dict[str, tuple]]) -> List[str]:
    """Problems of an ``OspSystemStructure`` (``groups``: simulator -> group name -> (kind, size)).

    Root, namespace and version 0.1; children in schema order with Simulators present; every
    simulator named once with a source; every VariableGroupConnection joins two declared groups of
    one kind and size.
    """
    tag = lambda e: e.tag.rpartition("}")[2]  # noqa: E731
    problems: List[str] = []
    if root.tag != f"{{{NS_SS}}}OspSystemStructure" or root.get("version") != "0.1":
        problems.append(f"root {root.tag!r} version {root.get('version')!r}: expected OspSystemStructure 0.1")
    kids = [tag(c) for c in root]
    if "Simulators" not in kids or [SYSTEM_ORDER.index(k) for k in kids if k in SYSTEM_ORDER] != \
            sorted(SYSTEM_ORDER.index(k) for k in kids if k in SYSTEM_ORDER) or set(kids) - set(SYSTEM_ORDER):
        problems.append(f"children {kids}: expected the order {list(SYSTEM_ORDER)}")
    sims = [s.get("name") for s in root.iter(f"{{{NS_SS}}}Simulator")]
    if len(sims) != len(set(sims)) or any(not s.get("source") for s in root.iter(f"{{{NS_SS}}}Simulator")):
        problems.append("simulators must be named once each and have a source")
    for conn in root.iter(f"{{{NS_SS}}}VariableGroupConnection"):
        ends = [(e.get("simulator"), e.get("name")) for e in conn]
        found = [groups.get(s, {}).get(n) for s, n in ends]
        if len(ends) != 2 or None in found or found[0] != found[1]:
            problems.append(f"VariableGroupConnection {ends}: groups missing or of different kind/size {found}")
    return problems
