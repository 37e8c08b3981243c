"""Validation helpers for frozen parameter dataclasses.

Every physics component bundles its parameters in a ``@dataclass(frozen=True)`` and validates
them in ``__post_init__`` with the helpers below. An error names the field, its value and the
allowed range, so the FMU wrappers can pass the message straight to the FMI logger, e.g.::

    ParameterError: Hs = -1.0 is out of range: must be >= 0 [m]

No FMI imports here (docs/interfaces.md "Source layout and shared pieces").
"""
from __future__ import annotations

import math
from typing import Any, Iterable, Optional


class ParameterError(ValueError):
    """A parameter value outside its allowed range (message names field, value and range)."""

    def __init__(self, field: str, value: Any, allowed: str):
        self.field = field
        self.value = value
        self.allowed = allowed
        super().__init__(f"{field} = {value!r} is out of range: {allowed}")


def _unit(unit: str) -> str:
    return f" [{unit}]" if unit else ""


def require_finite(field: str, value: float, unit: str = "") -> float:
    """Return ``float(value)`` or raise if it is NaN or infinite."""
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ParameterError(field, value, f"must be a finite number{_unit(unit)}") from None
    if not math.isfinite(v):
        raise ParameterError(field, value, f"must be a finite number{_unit(unit)}")
    return v


def require_range(field: str, value: float, lo: Optional[float] = None, hi: Optional[float] = None,
                  *, lo_open: bool = False, hi_open: bool = False, unit: str = "") -> float:
    """Check ``lo <= value <= hi`` (``<`` where open); either bound may be None.

    Returns the value as float. The message states the allowed interval, e.g.
    ``must be > 0 [m]`` or ``must be in [0, 1]``.
    """
    v = require_finite(field, value, unit)
    bad = (lo is not None and (v <= lo if lo_open else v < lo)) or \
          (hi is not None and (v >= hi if hi_open else v > hi))
    if bad:
        raise ParameterError(field, value, _describe(lo, hi, lo_open, hi_open) + _unit(unit))
    return v


def _describe(lo, hi, lo_open, hi_open) -> str:
    if lo is not None and hi is not None:
        return f"must be in {'(' if lo_open else '['}{lo:g}, {hi:g}{')' if hi_open else ']'}"
    if lo is not None:
        return f"must be {'>' if lo_open else '>='} {lo:g}"
    return f"must be {'<' if hi_open else '<='} {hi:g}"


def require_positive(field: str, value: float, unit: str = "") -> float:
    """Check ``value > 0``."""
    return require_range(field, value, 0.0, lo_open=True, unit=unit)


def require_nonnegative(field: str, value: float, unit: str = "") -> float:
    """Check ``value >= 0``."""
    return require_range(field, value, 0.0, unit=unit)


def require_int(field: str, value: Any, lo: Optional[int] = None, hi: Optional[int] = None) -> int:
    """Check that ``value`` is an integer (a float with an integral value is accepted) in range."""
    if isinstance(value, bool):
        raise ParameterError(field, value, "must be an integer")
    if isinstance(value, float):
        if not value.is_integer():
            raise ParameterError(field, value, "must be an integer")
        value = int(value)
    if not isinstance(value, int):
        try:
            import numpy as np
            if isinstance(value, np.integer):
                value = int(value)
            else:
                raise TypeError
        except TypeError:
            raise ParameterError(field, value, "must be an integer") from None
    if (lo is not None and value < lo) or (hi is not None and value > hi):
        raise ParameterError(field, value, _describe(lo, hi, False, False))
    return value


def require_choice(field: str, value: Any, choices: Iterable[str]) -> str:
    """Check that ``value`` is one of ``choices`` (strings)."""
    choices = tuple(choices)
    if value not in choices:
        raise ParameterError(field, value, "must be one of " + ", ".join(repr(c) for c in choices))
    return value
