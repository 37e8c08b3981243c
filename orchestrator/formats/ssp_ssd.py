"""Build the SSP 1.0 ``SystemStructure.ssd`` (and ``.ssv`` parameter sets) of a :class:`System`.

What is written (every element with a literal prefix, see :mod:`orchestrator.formats.ssp_xml`):

* one flat ``ssd:System`` with one ``ssd:Component`` per instance, ``source`` = ``resources/<fmu>``;
* connectors: every variable used by a connection, typed (``<ssc:Real unit="m"/>`` etc.) from the
  FMU's modelDescription; the units are declared in ``ssd:Units`` with their SI base units;
* connections with ``ssc:LinearTransformation`` when factor/offset differ from 1/0, and
  ``suppressUnitConversion="true"`` when the two connectors' units differ (e.g. ``N m`` and
  ``N.m``, or a gain between dimensions): like our master, the importing tool must then pass the
  value through the transformation only, without a unit conversion of its own;
* parameters: per component ONE ``ssv:ParameterSet`` named :data:`PARAMETER_SET`, holding the
  component's final values (shared sets such as the sea state merged in, ``_deg`` keys already in
  radians). libcosim applies the first set of each component by default and Ecos applies sets by
  name, so one same-named set per component is what both apply. Inline by default, or one ``.ssv``
  file per component (``parameters/<component>.ssv``, referenced with ``source``);
* ``ssd:DefaultExperiment`` start/stop with the OSP ``FixedStepAlgorithm`` annotation giving the
  step (libcosimpy segfaults without it), plus our own annotation (ignored by other tools) with
  the master's algorithm and the recorded variables.
"""
from __future__ import annotations

import xml.etree.ElementTree as ET
from typing import Dict, Iterable, List, Optional, Tuple

from orchestrator.core.errors import BadInput
from orchestrator.core.model import ModelInfo
from orchestrator.formats.ssp_xml import (FMU_TYPE, IDENTIFIER, ORCH_ANNOTATION, OSP_ANNOTATION, SSP_VERSION,
                      fmt_real, identifier, q, sub, to_bytes, value_element)
from orchestrator.core.system import System
from orchestrator.core.units import base_unit

PARAMETER_SET = "parameters"
SSV_DIR = "parameters"


def connector_names(system: System) -> Dict[str, List[str]]:
    """instance -> variables used by connections, in first-use order."""
    out: Dict[str, List[str]] = {name: [] for name in system.components}
    for c in system.connections:
        for inst, var in ((c.src, c.src_var), (c.dst, c.dst_var)):
            if var not in out[inst]:
                out[inst].append(var)
    return out


def _check_identifier(name: str, what: str, where: str) -> None:
    if not IDENTIFIER.match(name):
        raise BadInput(f"{where}: {what} {name!r} is not an SSP identifier [A-Za-z_][A-Za-z0-9_]*")


def _connectors(comp_el: ET.Element, inst: str, model: ModelInfo, names: Iterable[str],
                where: str) -> None:
    names = list(names)
    if not names:
        return
    conns = sub(comp_el, "ssd:Connectors")
    for name in names:
        _check_identifier(name, f"variable of {inst}", where)
        var = model.variables[name]
        el = sub(conns, "ssd:Connector", name=name, kind=var.causality)
        sub(el, f"ssc:{var.type}", **({"unit": var.unit} if var.type == "Real" and var.unit else {}))


def parameter_set(name: str, values: Dict[str, object], where: str, units: Dict[str, str] = None) -> ET.Element:
    """An ``ssv:ParameterSet`` element holding typed ``values`` (Reals with their ``units``)."""
    pset = ET.Element(q("ssv:ParameterSet"), {"version": SSP_VERSION, "name": name})
    params = sub(pset, "ssv:Parameters")
    for key, value in values.items():
        try:
            vtype, text = value_element(value)
        except (TypeError, ValueError) as exc:
            raise BadInput(f"{where}: parameter {key}: {exc}") from None
        unit = (units or {}).get(key) if vtype == "Real" else None
        sub(sub(params, "ssv:Parameter", name=key), f"ssv:{vtype}", value=text, **({"unit": unit} if unit else {}))
    return pset


def _bindings(comp_el: ET.Element, comp, ssv: bool, ssv_files: Dict[str, bytes], where: str) -> None:
    inst, values = comp.name, dict(comp.parameters)
    if not values:
        return
    units = {n: v.unit for n, v in comp.model.variables.items() if v.type == "Real" and v.unit}
    pset = parameter_set(PARAMETER_SET, values, f"{where}: components.{inst}", units)
    binds = sub(comp_el, "ssd:ParameterBindings")
    if ssv:
        rel = f"{SSV_DIR}/{inst}.ssv"
        sub(binds, "ssd:ParameterBinding", source=rel)
        ssv_files[rel] = to_bytes(pset)
    else:
        sub(sub(binds, "ssd:ParameterBinding"), "ssd:ParameterValues").append(pset)


def _same_unit(system: System, c) -> bool:
    """Both ends declare the same unit text (else our master's no-conversion rule must be kept)."""
    a = system.components[c.src].model.variables[c.src_var]
    b = system.components[c.dst].model.variables[c.dst_var]
    return a.type != "Real" or a.unit == b.unit


def _units(root: ET.Element, models: Iterable[Tuple[ModelInfo, List[str]]]) -> None:
    units = sorted({m.variables[v].unit for m, names in models for v in names
                    if m.variables[v].type == "Real" and m.variables[v].unit})
    if not units:
        return
    el = sub(root, "ssd:Units")
    for unit in units:
        u = sub(el, "ssc:Unit", name=unit)
        base = base_unit(unit)
        attrs = {} if base is None else {k: str(e) for k, e in base[1].items()}
        if base is not None and base[0] != 1.0:
            attrs["factor"] = fmt_real(base[0])
        sub(u, "ssc:BaseUnit", **attrs)


def _experiment(root: ET.Element, system: System) -> None:
    exp = system.experiment
    de = sub(root, "ssd:DefaultExperiment", startTime=fmt_real(exp.start), stopTime=fmt_real(exp.stop))
    ann = sub(sub(de, "ssd:Annotations"), "ssc:Annotation", type=OSP_ANNOTATION)
    sub(sub(ann, "osp:Algorithm"), "osp:FixedStepAlgorithm", baseStepSize=fmt_real(exp.step))


def build_ssd(system: System, sources: Dict[str, str], ssv: bool = False,
              where: Optional[str] = None) -> Tuple[ET.Element, Dict[str, bytes]]:
    """(root element of the SSD, {archive path: .ssv bytes}); ``sources``: instance -> FMU path."""
    where = where or str(system.path or system.name)
    root = ET.Element(q("ssd:SystemStructureDescription"),
                      {"version": SSP_VERSION, "name": identifier(system.name)})
    sys_el = sub(root, "ssd:System", name=identifier(system.name))
    elements = sub(sys_el, "ssd:Elements")
    names = connector_names(system)
    ssv_files: Dict[str, bytes] = {}
    for inst, comp in system.components.items():
        _check_identifier(inst, "component name", where)
        comp_el = sub(elements, "ssd:Component", name=inst, type=FMU_TYPE, source=sources[inst])
        _connectors(comp_el, inst, comp.model, names[inst], where)
        _bindings(comp_el, comp, ssv, ssv_files, where)
    if system.connections:
        conns = sub(sys_el, "ssd:Connections")
        for c in system.connections:
            el = sub(conns, "ssd:Connection", startElement=c.src, startConnector=c.src_var,
                     endElement=c.dst, endConnector=c.dst_var,
                     suppressUnitConversion=None if _same_unit(system, c) else "true")
            if (c.factor, c.offset) != (1.0, 0.0):
                sub(el, "ssc:LinearTransformation", factor=fmt_real(c.factor), offset=fmt_real(c.offset))
    _units(root, [(system.components[i].model, n) for i, n in names.items()])
    _experiment(root, system)
    ann = sub(sub(root, "ssd:Annotations"), "ssc:Annotation", type=ORCH_ANNOTATION)
    exp = sub(ann, "orch:Experiment", algorithm=system.experiment.algorithm)
    rec = sub(exp, "orch:Record")  # ssc:Annotation allows one child element
    for inst, var in system.record:
        sub(rec, "orch:Variable", name=f"{inst}.{var}")
    return root, ssv_files
