"""Translate an SSP 1.0 ``SystemStructure.ssd`` into a wiring document (the JSON wiring format).

Supported (what :mod:`orchestrator.formats.ssp_export` writes and what libcosim/Ecos read): one flat
``ssd:System`` of FMU components, typed or untyped connectors, connections between component
connectors with an optional ``ssc:LinearTransformation``, parameter bindings with inline or
``.ssv`` parameter sets (applied in document order, later values win, as SSP specifies), the
default experiment with the OSP ``FixedStepAlgorithm`` step. The algorithm and the recorded
variables are our own annotation's if present, else ``jacobi`` (the semantics of OSP's fixed-step
algorithm) and every output.

Refused with :class:`~orchestrator.core.errors.BadInput` (message: file, element, what is wrong):
missing/wrong namespace prefixes (libcosim and Ecos match the literal ``ssd:``/``ssc:``/``ssv:``
prefixes), a missing or non-1.x ``version``, nested systems, signal dictionaries, system-level
connectors, connections to undeclared connectors, components that are not FMUs or whose FMU is
not in the SSP folder, other transformations, ``prefix`` on parameter bindings.
"""
from __future__ import annotations

from pathlib import Path
from typing import Any, Dict, List, Optional, Tuple
import xml.etree.ElementTree as ET

from orchestrator.core.errors import BadInput
from orchestrator.formats.ssp_safe import inside, read_xml_file
from orchestrator.formats.ssp_xml import (FMU_TYPE, NS, OLD_ORCH_NS, ORCH_ANNOTATION, OSP_ANNOTATION, VERSION_PATTERN,
                      identifier, parse_value, q)

PREFIXED = ("ssd", "ssc", "ssv")
VALUE_TYPES = ("Real", "Integer", "Boolean", "String")


def check_prefixes(root: ET.Element, prefixes: Dict[str, str], where: str) -> None:
    """Root ``ssd:SystemStructureDescription``; SSP namespaces bound to their literal prefixes."""
    for prefix in PREFIXED:
        bound = prefixes.get(NS[prefix])
        if bound is not None and bound != prefix:
            how = "the default namespace" if bound == "" else f"prefix {bound!r}"
            raise BadInput(f"{where}: namespace {NS[prefix]} is bound to {how}; SSP files must use "
                           f"the literal prefix {prefix}: (libcosim and Ecos match prefixed names)")
    if root.tag != q("ssd:SystemStructureDescription"):
        raise BadInput(f"{where}: root element is {root.tag!r}, expected ssd:SystemStructureDescription "
                       f"with xmlns:ssd=\"{NS['ssd']}\" (missing namespace prefixes?)")


def _one(parent: ET.Element, tag: str, where: str, required: bool = True) -> Optional[ET.Element]:
    found = parent.findall(q(tag))
    if len(found) > 1:
        raise BadInput(f"{where}: more than one {tag}")
    if not found and required:
        raise BadInput(f"{where}: missing {tag}")
    return found[0] if found else None


def _number(el: ET.Element, attr: str, where: str, default: Optional[float] = None) -> Optional[float]:
    text = el.get(attr)
    if text is None:
        return default
    try:
        return float(text)
    except ValueError:
        raise BadInput(f"{where}: {attr}={text!r} is not a number") from None


def parameter_set(pset: ET.Element, where: str) -> Dict[str, Any]:
    """Typed values of an ``ssv:ParameterSet`` element."""
    if pset.tag != q("ssv:ParameterSet"):
        raise BadInput(f"{where}: expected ssv:ParameterSet, found {pset.tag!r}")
    values: Dict[str, Any] = {}
    params = _one(pset, "ssv:Parameters", where, required=False)
    for p in [] if params is None else params.findall(q("ssv:Parameter")):
        name = p.get("name")
        entry = f"{where}: parameter {name}"
        typed = [c for c in p if c.tag in {q(f"ssv:{t}") for t in VALUE_TYPES}]
        if not name or len(typed) != 1:
            raise BadInput(f"{entry}: needs a name and one of ssv:{', ssv:'.join(VALUE_TYPES)}")
        vtype = typed[0].tag.rpartition("}")[2]
        try:
            values[name] = parse_value(vtype, typed[0].get("value", ""))
        except ValueError as exc:
            raise BadInput(f"{entry}: {exc}") from None
    return values


def _bindings(comp: ET.Element, base: Path, where: str) -> Dict[str, Any]:
    values: Dict[str, Any] = {}
    binds = _one(comp, "ssd:ParameterBindings", where, required=False)
    for k, b in enumerate([] if binds is None else binds.findall(q("ssd:ParameterBinding"))):
        entry = f"{where}: ParameterBinding[{k}]"
        if b.get("prefix"):
            raise BadInput(f"{entry}: prefix={b.get('prefix')!r} is not supported")
        if b.get("source"):
            path = inside(base, b.get("source"), entry)
            if not path.is_file():
                raise BadInput(f"{entry}: parameter file {b.get('source')!r} not found")
            pset, _ = read_xml_file(path, f"{entry} ({b.get('source')})")
        else:
            pv = _one(b, "ssd:ParameterValues", entry)
            pset = _one(pv, "ssv:ParameterSet", entry)
        values.update(parameter_set(pset, entry))
    return values


def _connectors(comp: ET.Element, where: str) -> Dict[str, Tuple[str, Optional[str]]]:
    out: Dict[str, Tuple[str, Optional[str]]] = {}
    conns = _one(comp, "ssd:Connectors", where, required=False)
    for c in [] if conns is None else conns.findall(q("ssd:Connector")):
        name, kind = c.get("name"), c.get("kind")
        if not name or not kind:
            raise BadInput(f"{where}: a Connector needs name and kind")
        types = [t.tag.rpartition("}")[2] for t in c if t.tag.startswith(f"{{{NS['ssc']}}}")
                 and t.tag.rpartition("}")[2] in VALUE_TYPES + ("Enumeration", "Binary")]
        out[name] = (kind, types[0] if types else None)
    return out


def component(comp: ET.Element, base: Path, where: str) -> Tuple[str, Dict[str, Any], Dict]:
    """(name, wiring entry, connectors) of one ``ssd:Component``."""
    name = comp.get("name") or ""
    entry = f"{where}: Component {name or '(unnamed)'}"
    if not name:
        raise BadInput(f"{entry}: missing name")
    if comp.get("type", FMU_TYPE) != FMU_TYPE:
        raise BadInput(f"{entry}: type {comp.get('type')!r} is not supported (only FMUs)")
    source = comp.get("source")
    if not source:
        raise BadInput(f"{entry}: missing source")
    fmu = inside(base, source, entry)
    if fmu.suffix.lower() != ".fmu" or not fmu.is_file():
        raise BadInput(f"{entry}: unknown FMU {source!r}: no such .fmu file in the SSP")
    spec = {"fmu": str(fmu), "parameters": _bindings(comp, base, entry)}
    return name, spec, _connectors(comp, entry)


def connection(c: ET.Element, k: int, connectors: Dict[str, Dict], where: str) -> Dict[str, Any]:
    ends = {}
    entry = f"{where}: Connection[{k}] ({c.get('startElement')}.{c.get('startConnector')} -> " \
            f"{c.get('endElement')}.{c.get('endConnector')})"
    for side in ("start", "end"):
        elem, conn = c.get(f"{side}Element"), c.get(f"{side}Connector")
        if not elem:
            raise BadInput(f"{entry}: connectors of the system itself are not supported (flat system)")
        if elem not in connectors:
            raise BadInput(f"{entry}: unknown component {elem!r}")
        if conn not in connectors[elem]:
            raise BadInput(f"{entry}: connector {elem}.{conn} is not declared in the component's ssd:Connectors")
        ends[side] = f"{elem}.{conn}"
    out: Dict[str, Any] = {"from": ends["start"], "to": ends["end"]}
    for t in c:
        if t.tag == q("ssc:LinearTransformation"):
            out["factor"] = _number(t, "factor", f"{entry}: LinearTransformation", 1.0)
            out["offset"] = _number(t, "offset", f"{entry}: LinearTransformation", 0.0)
        elif t.tag.startswith(f"{{{NS['ssc']}}}") and t.tag.endswith("Transformation"):
            raise BadInput(f"{entry}: {t.tag.rpartition('}')[2]} is not supported (only LinearTransformation)")
    return out


def experiment(root: ET.Element, where: str) -> Dict[str, Any]:
    exp: Dict[str, Any] = {"algorithm": "jacobi"}
    de = _one(root, "ssd:DefaultExperiment", where, required=False)
    if de is not None:
        for key, attr in (("start", "startTime"), ("stop", "stopTime")):
            value = _number(de, attr, f"{where}: DefaultExperiment")
            if value is not None:
                exp[key] = value
        for ann in de.iter(q("ssc:Annotation")):
            if ann.get("type") == OSP_ANNOTATION:
                for alg in ann.iter(f"{{{NS['osp']}}}FixedStepAlgorithm"):
                    exp["step"] = _number(alg, "baseStepSize", f"{where}: osp:FixedStepAlgorithm")
    anns = _one(root, "ssd:Annotations", where, required=False)
    for ann in [] if anns is None else anns.findall(q("ssc:Annotation")):
        if ann.get("type") == ORCH_ANNOTATION:
            for e in _orch(ann, "Experiment"):
                exp["algorithm"] = e.get("algorithm", exp["algorithm"])
    return exp


def recorded(root: ET.Element) -> Optional[List[str]]:
    """``inst.var`` names of our annotation's ``orch:Record``, or None (record all outputs)."""
    anns = root.find(q("ssd:Annotations"))
    for ann in [] if anns is None else anns.findall(q("ssc:Annotation")):
        if ann.get("type") == ORCH_ANNOTATION:
            for rec in _orch(ann, "Record"):
                return [v.get("name", "") for v in rec if v.tag.endswith("}Variable")]
    return None


def _orch(ann: ET.Element, tag: str) -> List[ET.Element]:
    """Our annotation's ``tag`` elements, in the current namespace or an older one."""
    return [e for ns in (NS["orch"],) + OLD_ORCH_NS for e in ann.iter(f"{{{ns}}}{tag}")]


def ssd_to_wiring(ssd: Path, where: str) -> Dict[str, Any]:
    """The wiring document of the SSD at ``ssd`` (FMU paths absolute); see the module docstring."""
    root, prefixes = read_xml_file(ssd, where)
    check_prefixes(root, prefixes, where)
    version = root.get("version")
    if version is None or not VERSION_PATTERN.match(version):
        raise BadInput(f"{where}: ssd:SystemStructureDescription version={version!r}; expected \"1.0\"")
    system = _one(root, "ssd:System", where)
    elements = _one(system, "ssd:Elements", f"{where}: System", required=False)
    components: Dict[str, Dict] = {}
    connectors: Dict[str, Dict] = {}
    for el in [] if elements is None else list(elements):
        if el.tag != q("ssd:Component"):
            kind = el.tag.rpartition("}")[2]
            raise BadInput(f"{where}: System: {kind} elements are not supported (flat system of FMU components only)")
        name, spec, conns = component(el, ssd.parent, where)
        if name in components:
            raise BadInput(f"{where}: Component {name}: defined twice")
        components[name], connectors[name] = spec, conns
    if not components:
        raise BadInput(f"{where}: System has no components")
    conns_el = _one(system, "ssd:Connections", f"{where}: System", required=False)
    conns = [connection(c, k, connectors, where)
             for k, c in enumerate([] if conns_el is None else conns_el.findall(q("ssd:Connection")))]
    name = identifier(root.get("name") or system.get("name") or ssd.stem)
    doc = {"name": name, "experiment": experiment(root, where), "components": components,
           "connections": conns, "x-connectors": connectors}
    record = recorded(root)
    if record:
        doc["record"] = record
    return doc


def check_connectors(system, connectors: Dict[str, Dict], where: str) -> None:
    """Declared connectors must exist in the FMU with a matching causality and type."""
    for inst, conns in connectors.items():
        model = system.components[inst].model
        for name, (kind, vtype) in conns.items():
            entry = f"{where}: Component {inst}: Connector {name}"
            var = model.variables.get(name)
            if var is None:
                raise BadInput(f"{entry}: no such variable in {model.path.name}")
            if kind != var.causality:
                raise BadInput(f"{entry}: kind {kind!r} but the FMU variable is {var.causality!r}")
            if vtype is not None and vtype != var.type:
                raise BadInput(f"{entry}: type ssc:{vtype} but the FMU variable is {var.type}")
