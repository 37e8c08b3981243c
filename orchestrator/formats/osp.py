"""OSP-IS files: ``<Model>_OspModelDescription.xml`` per FMU and ``OspSystemStructure.xml`` per system.

Variable groups (OSP-IS 1.0, namespace :data:`NS_MD`) are found from the project's naming
contract (docs/interfaces.md), whatever the FMU:

* ``X_<src> Y_<src> Z_<src>`` -> ``Force`` group ``force_<src>``; ``K_<src> M_<src> N_<src>`` ->
  ``Torque`` group ``torque_<src>`` (the generalized load of one source, body axes about o);
* ``x y z`` -> ``LinearDisplacement``, ``phi theta psi`` -> ``AngularDisplacement``, ``u v w`` ->
  ``LinearVelocity``, ``p q r`` -> ``AngularVelocity`` (OSP-IS has no "Position" group).

A group holds the members the FMU has (in axis order), all of one causality; each variable
carries its unit, declared in ``UnitDefinitions``. OSP-IS reads a group's members as the x, y, z
components by position, so a typed group is written only when its members are the first one, two
or three axes; otherwise (``N_wind`` alone, ``psi`` alone) the members form a ``Generic`` group of
the same name. Groups appear in the order the OSP-IS 1.0 schema's ``VariableGroups`` sequence
requires (:data:`GROUP_ORDER`); :func:`check_model_description` checks a written file against
those rules. libcosim looks for the file named after the FMU's ``modelName`` and the OSP validator
after the FMU's file name: the build makes the two equal (``modelName`` = file stem).

``OspSystemStructure.xml`` (namespace :data:`NS_SS`, version 0.1) lists the simulators with
their parameters as ``InitialValues``, the step as ``BaseStepSize``, a ``VariableGroupConnection``
wherever every member of a source group is connected one-to-one, in order, to the members of a
destination group, a ``VariableConnection`` for every other connection, and a
``LinearTransformation`` function with two ``SignalConnection``s for a connection with factor or
offset. libcosim runs it with the same fixed-step (Jacobi-like) algorithm as an SSP.
"""
from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path
from typing import Dict, List, Optional, Tuple

from orchestrator.core.model import ModelInfo, read_model
from orchestrator.formats.ssp_xml import fmt_real, value_element
from orchestrator.core.system import Connection, System
from orchestrator.core.units import BASE, base_unit

NS_MD = "https://open-simulation-platform.com/OspModelDescription/1.0.0"
NS_SS = "http://opensimulationplatform.com/MSMI/OSPSystemStructure"
KINEMATIC = (("LinearDisplacement", "linear_displacement", ("x", "y", "z")),
             ("AngularDisplacement", "angular_displacement", ("phi", "theta", "psi")),
             ("LinearVelocity", "linear_velocity", ("u", "v", "w")),
             ("AngularVelocity", "angular_velocity", ("p", "q", "r")))
LOADS = (("Force", "force", ("X", "Y", "Z")), ("Torque", "torque", ("K", "M", "N")))
Group = Tuple[str, str, Tuple[str, ...]]   # (OSP-IS type, group name, variables)
#: the head of the OSP-IS 1.0 ``VariableGroupsType`` sequence (the groups this project writes)
GROUP_ORDER = ("Generic", "Force", "Torque", "Voltage", "Pressure", "LinearVelocity", "AngularVelocity",
               "Current", "VolumeFlowRate", "LinearDisplacement", "AngularDisplacement")
#: typed groups whose 1-3 members are read as the x, y, z components
AXIAL = frozenset(k for k, _, _ in KINEMATIC + LOADS)


def to_bytes(root: ET.Element) -> bytes:
    """``root`` (plain tags, ``xmlns`` as an attribute: a default namespace) serialized, indented."""
    ET.indent(root)
    return ET.tostring(root, encoding="UTF-8", xml_declaration=True)


def _uniform(model: ModelInfo, names: List[str]) -> bool:
    return len({model.variables[n].causality for n in names}) == 1


def variable_groups(model: ModelInfo) -> List[Group]:
    """The OSP-IS groups of ``model`` (see the module docstring)."""
    have = {n for n, v in model.variables.items() if v.type == "Real"
            and v.causality in ("input", "output")}
    groups: List[Group] = []
    for kind, name, members in KINEMATIC:
        found = [m for m in members if m in have]
        if found and _uniform(model, found):
            groups.append((_kind(kind, members, found), name, tuple(found)))
    sources = sorted({n.split("_", 1)[1] for n in have if "_" in n and n.split("_", 1)[0] in set("XYZKMN")})
    for src in sources:
        for kind, prefix, axes in LOADS:
            names = [f"{a}_{src}" for a in axes]
            found = [n for n in names if n in have]
            if found and _uniform(model, found):
                groups.append((_kind(kind, names, found), f"{prefix}_{src}", tuple(found)))
    return sorted(groups, key=lambda g: GROUP_ORDER.index(g[0]))


def _kind(kind: str, axes, found) -> str:
    """``kind`` when ``found`` are the first len(found) of ``axes`` (x; x, y; x, y, z), else Generic."""
    return kind if list(found) == list(axes[:len(found)]) else "Generic"


def _unit_definitions(parent: ET.Element, units: List[str]) -> None:
    defs = ET.SubElement(parent, "UnitDefinitions")
    for unit in units:
        u = ET.SubElement(defs, "Unit", name=unit)
        base = base_unit(unit)
        if base is not None:
            factor, exps = base
            attrs = {b: str(exps.get(b, 0)) for b in BASE}
            attrs.update(factor=fmt_real(factor), offset="0.0")
            ET.SubElement(u, "BaseUnit", attrs)


def model_description(model: ModelInfo) -> ET.Element:
    """The ``OspModelDescription`` element of ``model``."""
    root = ET.Element("OspModelDescription", xmlns=NS_MD, version="1.0")
    groups = variable_groups(model)
    units = sorted({model.variables[v].unit for _, _, vs in groups for v in vs if model.variables[v].unit})
    if units:
        _unit_definitions(root, units)
    vg = ET.SubElement(root, "VariableGroups")
    for kind, name, members in groups:
        g = ET.SubElement(vg, kind, name=name)
        for m in members:
            unit = model.variables[m].unit
            ET.SubElement(g, "Variable", {"ref": m, **({"unit": unit} if unit else {})})
    return root


def description_name(model: ModelInfo) -> str:
    """``<modelName>_OspModelDescription.xml`` (the name libcosim looks for)."""
    return f"{model.model_name}_OspModelDescription.xml"


def write_osp_model_description(fmu_path, out_dir: Optional[Path] = None) -> Path:
    """Write ``<modelName>_OspModelDescription.xml`` beside ``fmu_path`` (or in ``out_dir``)."""
    fmu_path = Path(fmu_path)
    model = read_model(fmu_path)
    out = (Path(out_dir) if out_dir else fmu_path.parent) / description_name(model)
    tmp = out.with_name(f".{out.name}.tmp")
    tmp.write_bytes(to_bytes(model_description(model)))
    tmp.replace(out)
    return out


def group_connections(system: System) -> Tuple[List[Tuple[str, str, str, str]], List[Connection]]:
    """([(src, src group, dst, dst group)], connections not covered by a group connection)."""
    plain = {(c.src, c.src_var, c.dst, c.dst_var): c for c in system.connections
             if (c.factor, c.offset) == (1.0, 0.0)}
    covered = set()
    pairs = []
    groups = {n: variable_groups(c.model) for n, c in system.components.items()}
    for src, sgroups in groups.items():
        for kind, sname, svars in sgroups:
            for dst, dgroups in groups.items():
                for dkind, dname, dvars in dgroups:
                    keys = [(src, a, dst, b) for a, b in zip(svars, dvars)]
                    if dst != src and kind == dkind and len(svars) == len(dvars) \
                            and all(k in plain for k in keys):
                        pairs.append((src, sname, dst, dname))
                        covered.update(keys)
    rest = [c for c in system.connections if (c.src, c.src_var, c.dst, c.dst_var) not in covered]
    return pairs, rest


def _simulators(root: ET.Element, system: System, sources: Dict[str, str]) -> None:
    sims = ET.SubElement(root, "Simulators")
    for inst, comp in system.components.items():
        sim = ET.SubElement(sims, "Simulator", name=inst, source=sources[inst])
        if comp.parameters:
            ivs = ET.SubElement(sim, "InitialValues")
            for var, value in comp.parameters.items():
                vtype, text = value_element(value)
                iv = ET.SubElement(ivs, "InitialValue", variable=var)
                ET.SubElement(iv, vtype, value=text)


def _endpoint(parent: ET.Element, tag: str, **attrs: str) -> None:
    ET.SubElement(parent, tag, attrs)


def system_structure(system: System, sources: Dict[str, str]) -> ET.Element:
    """The ``OspSystemStructure`` element of ``system`` (FMU paths ``sources`` per instance)."""
    root = ET.Element("OspSystemStructure", xmlns=NS_SS, version="0.1")
    ET.SubElement(root, "StartTime").text = fmt_real(system.experiment.start)
    ET.SubElement(root, "BaseStepSize").text = fmt_real(system.experiment.step)
    ET.SubElement(root, "Algorithm").text = "fixedStep"
    _simulators(root, system, sources)
    pairs, rest = group_connections(system)
    linear = [c for c in rest if (c.factor, c.offset) != (1.0, 0.0)]
    if linear:
        funcs = ET.SubElement(root, "Functions")
        for k, c in enumerate(linear):
            ET.SubElement(funcs, "LinearTransformation", name=f"lt{k}",
                          factor=fmt_real(c.factor), offset=fmt_real(c.offset))
    conns = ET.SubElement(root, "Connections")
    for src, sname, dst, dname in pairs:
        g = ET.SubElement(conns, "VariableGroupConnection")
        _endpoint(g, "VariableGroup", simulator=src, name=sname)
        _endpoint(g, "VariableGroup", simulator=dst, name=dname)
    for c in rest:
        if c in linear:
            continue
        v = ET.SubElement(conns, "VariableConnection")
        _endpoint(v, "Variable", simulator=c.src, name=c.src_var)
        _endpoint(v, "Variable", simulator=c.dst, name=c.dst_var)
    for k, c in enumerate(linear):
        for port, inst, var in (("in", c.src, c.src_var), ("out", c.dst, c.dst_var)):
            s = ET.SubElement(conns, "SignalConnection")
            _endpoint(s, "Variable", simulator=inst, name=var)
            _endpoint(s, "Signal", function=f"lt{k}", name=port)
    return root


def osp_members(system: System, sources: Dict[str, str]) -> Dict[str, bytes]:
    """Archive path -> bytes: ``OspSystemStructure.xml`` and one model description per FMU."""
    out = {"OspSystemStructure.xml": to_bytes(system_structure(system, sources))}
    for inst, comp in system.components.items():
        folder = sources[inst].rpartition("/")[0]
        name = f"{folder}/{description_name(comp.model)}" if folder else description_name(comp.model)
        out[name] = to_bytes(model_description(comp.model))
    return out

