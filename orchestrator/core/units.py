"""Units for modelDescription.xml: parse a description's trailing ``[unit]`` into FMI 2 units.

pythonfmu 0.7 writes no ``unit`` attributes, so the project's convention (docs/interfaces.md) is a
description ending in the unit in brackets, e.g. ``"surge velocity [m/s]"``. :func:`unit_of`
extracts it ("-" and "1" mean dimensionless: no unit); :func:`base_unit` gives the SI exponents
(kg, m, s, A, K, mol, cd, rad) and factor of the FMI 2 ``<BaseUnit>`` element, or None when a
symbol is not known (the unit is then declared without a BaseUnit, which FMI 2 allows).
"""
from __future__ import annotations

import math
import re
from typing import Dict, Optional, Tuple

_BRACKET = re.compile(r"\[([^\[\]]+)\]\s*$")
_DIMENSIONLESS = {"-", "1", ""}
BASE = ("kg", "m", "s", "A", "K", "mol", "cd", "rad")

# symbol -> (factor, exponents over BASE)
_SYMBOLS: Dict[str, Tuple[float, Tuple[int, ...]]] = {
    "kg": (1.0, (1, 0, 0, 0, 0, 0, 0, 0)),
    "g": (1e-3, (1, 0, 0, 0, 0, 0, 0, 0)),
    "t": (1e3, (1, 0, 0, 0, 0, 0, 0, 0)),
    "m": (1.0, (0, 1, 0, 0, 0, 0, 0, 0)),
    "km": (1e3, (0, 1, 0, 0, 0, 0, 0, 0)),
    "s": (1.0, (0, 0, 1, 0, 0, 0, 0, 0)),
    "min": (60.0, (0, 0, 1, 0, 0, 0, 0, 0)),
    "h": (3600.0, (0, 0, 1, 0, 0, 0, 0, 0)),
    "A": (1.0, (0, 0, 0, 1, 0, 0, 0, 0)),
    "K": (1.0, (0, 0, 0, 0, 1, 0, 0, 0)),
    "mol": (1.0, (0, 0, 0, 0, 0, 1, 0, 0)),
    "cd": (1.0, (0, 0, 0, 0, 0, 0, 1, 0)),
    "rad": (1.0, (0, 0, 0, 0, 0, 0, 0, 1)),
    "deg": (math.pi / 180.0, (0, 0, 0, 0, 0, 0, 0, 1)),
    "N": (1.0, (1, 1, -2, 0, 0, 0, 0, 0)),
    "kN": (1e3, (1, 1, -2, 0, 0, 0, 0, 0)),
    "MN": (1e6, (1, 1, -2, 0, 0, 0, 0, 0)),
    "J": (1.0, (1, 2, -2, 0, 0, 0, 0, 0)),
    "W": (1.0, (1, 2, -3, 0, 0, 0, 0, 0)),
    "kW": (1e3, (1, 2, -3, 0, 0, 0, 0, 0)),
    "Pa": (1.0, (1, -1, -2, 0, 0, 0, 0, 0)),
    "Hz": (1.0, (0, 0, -1, 0, 0, 0, 0, 0)),
}
_TOKEN = re.compile(r"^([A-Za-z]+)(?:\^?(-?\d+))?$")


def unit_of(description: Optional[str]) -> Optional[str]:
    """The unit named at the end of ``description`` in brackets, or None (also for "-"/"1")."""
    if not description:
        return None
    m = _BRACKET.search(description)
    if not m:
        return None
    unit = m.group(1).strip()
    return None if unit in _DIMENSIONLESS else unit


def base_unit(unit: str) -> Optional[Tuple[float, Dict[str, int]]]:
    """(factor, {base: exponent}) for ``unit`` such as ``"N m"``, ``"kg m^2"``, ``"rad/s^2"``, ``"1/s"``.

    Tokens are separated by spaces, ``*`` or ``.``; one ``/`` divides by everything after it.
    Returns None when a symbol is unknown.
    """
    num, _, den = unit.partition("/")
    factor = 1.0
    exps = [0] * len(BASE)
    for part, sign in ((num, 1), (den, -1)):
        for tok in re.split(r"[\s*.·]+", part.strip()):
            if tok in ("", "1"):
                continue
            m = _TOKEN.match(tok)
            if not m or m.group(1) not in _SYMBOLS:
                return None
            power = sign * int(m.group(2) or 1)
            f, e = _SYMBOLS[m.group(1)]
            factor *= f ** power
            exps = [a + power * b for a, b in zip(exps, e)]
    return factor, {b: e for b, e in zip(BASE, exps) if e}
