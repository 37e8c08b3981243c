"""SSP 1.0 XML vocabulary shared by the SSP export and import: namespaces, names, value elements.

Other engines match *prefixed tag names* (libcosim reads the SSD with boost::property_tree, Ecos
likewise), so every element is written with the literal prefixes ``ssd:``, ``ssc:``, ``ssv:`` and
``osp:`` bound at the root (docs/fmi-tools.md section 3). Identifiers (system, component and connector names)
must match :data:`IDENTIFIER`.
"""
from __future__ import annotations

import math
import re
import xml.etree.ElementTree as ET
from typing import Any, Tuple

NS = {
    "ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
    "ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon",
    "ssv": "http://ssp-standard.org/SSP1/SystemStructureParameterValues",
    "osp": "http://opensimulationplatform.com/SSP/OSPAnnotations",
    # our own namespace: a URN, so that no web domain is claimed (read: the URN and the old placeholder)
    "orch": "urn:x-shipfmu:ssp-annotations:1",
}
#: annotation type read by libcosim (step size of its fixed-step algorithm)
OSP_ANNOTATION = "com.opensimulationplatform"
#: our own annotation type (the master's algorithm); other tools ignore it
ORCH_ANNOTATION = "org.shipfmu.orchestrator"
#: namespaces of our annotation that older exports used (still read)
OLD_ORCH_NS = ("https://example.org/shipfmu/ssp-annotations",)
SSD_NAME = "SystemStructure.ssd"
FMU_TYPE = "application/x-fmu-sharedlibrary"
IDENTIFIER = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*$")
SSP_VERSION = "1.0"
VERSION_PATTERN = re.compile(r"^1[.][0-9]+(-.*)?$")

for _prefix, _uri in NS.items():
    ET.register_namespace(_prefix, _uri)


def q(tag: str) -> str:
    """``"ssd:System"`` -> ``"{http://...}System"`` (ElementTree's qualified name)."""
    prefix, _, local = tag.partition(":")
    return f"{{{NS[prefix]}}}{local}"


def sub(parent: ET.Element, tag: str, **attrs: str) -> ET.Element:
    """Append child ``tag`` (prefixed name) with string attributes."""
    return ET.SubElement(parent, q(tag), {k: v for k, v in attrs.items() if v is not None})


def identifier(text: str) -> str:
    """``text`` made into an SSP identifier: invalid characters become ``_``."""
    out = re.sub(r"[^A-Za-z0-9_]", "_", text)
    return out if IDENTIFIER.match(out) else f"_{out}"


def fmt_real(x: float) -> str:
    """Shortest text that reads back as exactly ``x`` (repr of a finite float)."""
    x = float(x)
    if not math.isfinite(x):
        raise ValueError(f"{x!r} is not finite")
    return repr(x)


def value_element(value: Any) -> Tuple[str, str]:
    """(``ssv:`` type tag, value text) of a typed parameter value (bool, int, float, str)."""
    if isinstance(value, bool):
        return "Boolean", "true" if value else "false"
    if isinstance(value, int):
        return "Integer", str(value)
    if isinstance(value, float):
        return "Real", fmt_real(value)
    if isinstance(value, str):
        return "String", value
    raise TypeError(f"unsupported parameter value {value!r} ({type(value).__name__})")


def parse_value(vtype: str, text: str) -> Any:
    """Inverse of :func:`value_element`; raises ValueError on text that is not of ``vtype``."""
    if vtype == "Real":
        return float(text)
    if vtype == "Integer":
        return int(text)
    if vtype == "Boolean":
        low = text.strip().lower()
        if low not in ("true", "false", "1", "0"):
            raise ValueError(f"{text!r} is not a Boolean (true/false)")
        return low in ("true", "1")
    if vtype == "String":
        return text
    raise ValueError(f"unsupported value type {vtype}")


def to_bytes(root: ET.Element) -> bytes:
    """Serialized document with an XML declaration, indented."""
    ET.indent(root)
    return ET.tostring(root, encoding="UTF-8", xml_declaration=True)
