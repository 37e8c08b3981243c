"""Checks of a wiring file's entries against the FMUs' variables (used by :mod:`orchestrator.formats.wiring`).

Messages start with ``<file>: <entry>`` (e.g. ``track.json: connections[3].to``).
"""
from __future__ import annotations

import fnmatch
import math
from typing import Any, Dict, List, Mapping, Optional, Tuple

from orchestrator.core.errors import BadInput
from orchestrator.core.model import ModelInfo
from orchestrator.core.system import Component, Connection
from orchestrator.core.values import coerce

DEG_SUFFIX = "_deg"


def typed_value(model: ModelInfo, key: str, value: Any, where: str) -> Tuple[str, Any]:
    """(variable, typed value) for a parameter/start entry; ``<var>_deg`` is converted to radians."""
    var = model.variables.get(key)
    if var is None and key.endswith(DEG_SUFFIX) and key[:-len(DEG_SUFFIX)] in model.variables:
        var = model.variables[key[:-len(DEG_SUFFIX)]]
        if var.type != "Real":
            raise BadInput(f"{where}: {key}: {var.name} is {var.type}; only Real takes degrees")
        value = math.radians(coerce(var, value, where))
    if var is None:
        raise BadInput(f"{where}: unknown variable {key!r} of {model.path.name}")
    if not var.settable:
        raise BadInput(f"{where}: {var.name} is an {var.causality} of {model.path.name}, "
                       "not a settable parameter or input")
    return var.name, coerce(var, value, where)


def component_parameters(inst: str, spec: Mapping[str, Any], sets: Mapping[str, Mapping[str, Any]],
                         model: ModelInfo, where: str) -> Dict[str, Any]:
    """Parameter sets in listed order, then the component's own parameters (which win)."""
    values: Dict[str, Any] = {}
    for name in spec.get("parameter_sets", ()):
        if name not in sets:
            raise BadInput(f"{where}: components.{inst}.parameter_sets: unknown parameter set {name!r}")
        for key, value in sets[name].items():
            var, v = typed_value(model, key, value, f"{where}: parameter_sets.{name}.{key} (for {inst})")
            values[var] = v
    for key, value in spec.get("parameters", {}).items():
        var, v = typed_value(model, key, value, f"{where}: components.{inst}.parameters.{key}")
        values[var] = v
    return values


def _endpoint(text: str, components: Mapping[str, Component], where: str):
    inst, _, var = text.partition(".")
    if inst not in components:
        raise BadInput(f"{where}: unknown instance {inst!r} (known: {', '.join(components)})")
    model = components[inst].model
    if var not in model.variables:
        raise BadInput(f"{where}: unknown variable {var!r} of instance {inst} ({model.path.name})")
    return inst, model.variables[var]


def connections(items: List[Mapping[str, Any]], components: Mapping[str, Component],
                where: str, skip_sources=()) -> List[Connection]:
    """Output -> input connections of equal type; each input connected at most once. Items whose
    ``from`` names one of ``skip_sources`` (signal tables) are left to
    :func:`orchestrator.formats.wiring_drive.feeds`."""
    out: List[Connection] = []
    seen: Dict[Tuple[str, str], int] = {}
    for i, item in enumerate(items):
        if item["from"].partition(".")[0] in skip_sources:
            continue
        entry = f"{where}: connections[{i}]"
        src, sv = _endpoint(item["from"], components, f"{entry}.from")
        dst, dv = _endpoint(item["to"], components, f"{entry}.to")
        for end, var, want in (("from", sv, "output"), ("to", dv, "input")):
            if var.causality in ("parameter", "calculatedParameter"):
                raise BadInput(f"{entry}.{end}: {item[end]} is a parameter; parameters cannot be "
                               "connected (set them under parameters)")
            if var.causality != want:
                raise BadInput(f"{entry}.{end}: {item[end]} is an {var.causality}, must be an {want} "
                               f"({sv.causality} -> {dv.causality} is not allowed)")
        if sv.type != dv.type or sv.type == "String":
            raise BadInput(f"{entry}: cannot connect {sv.type} {item['from']} to {dv.type} {item['to']}")
        factor, offset = float(item.get("factor", 1.0)), float(item.get("offset", 0.0))
        if sv.type == "Boolean" and (factor, offset) != (1.0, 0.0):
            raise BadInput(f"{entry}: factor/offset apply to Real and Integer connections only")
        key = (dst, dv.name)
        if key in seen:
            raise BadInput(f"{entry}.to: input {item['to']} is already connected by connections[{seen[key]}]")
        seen[key] = i
        out.append(Connection(src, sv.name, dst, dv.name, factor, offset))
    return out


def record(patterns: Optional[List[str]], components: Mapping[str, Component],
           where: str) -> List[Tuple[str, str]]:
    """(instance, variable) columns: outputs matching any fnmatch pattern (default: all outputs).

    A pattern without wildcards may also name an input. Strings are never recorded.
    """
    outputs = [(i, v.name) for i, c in components.items() for v in c.model.of_causality("output")
               if v.type != "String"]
    if patterns is None:
        return outputs
    chosen: List[Tuple[str, str]] = []
    for k, pat in enumerate(patterns):
        hits = [iv for iv in outputs if fnmatch.fnmatchcase(f"{iv[0]}.{iv[1]}", pat)]
        if not hits and not any(ch in pat for ch in "*?["):
            inst, var = _endpoint(pat, components, f"{where}: record[{k}]")
            if var.causality != "input" or var.type == "String":
                raise BadInput(f"{where}: record[{k}]: {pat} is an {var.causality}; "
                               "only outputs and inputs can be recorded")
            hits = [(inst, var.name)]
        if not hits:
            raise BadInput(f"{where}: record[{k}]: pattern {pat!r} matches no output")
        chosen.extend(h for h in hits if h not in chosen)
    return chosen
