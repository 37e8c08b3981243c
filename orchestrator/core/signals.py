"""Prescribed input signals: time tables feeding FMU inputs like connections do (ssp/README.md).

A :class:`SignalTable` is a ``time`` column [s] and named columns of values (SI; a column whose
name ends in ``_deg`` was converted to radians when the wiring file was read). Between rows the
value is interpolated ``previous`` (the last row at or before t: a staircase) or ``linear``;
before the first row it is the first row's value, after the last the last row's. The master
samples a signal at each communication point t_k = t0 + k h and holds it over the step from t_k
(zero-order hold, as every transferred value), so a signal is a source that needs no FMU.

:class:`SignalFeed` is one ``table.column -> instance.input`` entry (with the connection's
``factor``/``offset``). :class:`SignalSampler` gives the values of all fed columns at steps
k..k+B-1 in one vectorized evaluation per block (the master writes one row per step).
No FMI imports.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Dict, Sequence, Tuple

import numpy as np

INTERPOLATIONS = ("previous", "linear")
_BLOCK = 1024     #: steps sampled at once [-]


@dataclass(frozen=True)
class SignalTable:
    name: str
    time: Tuple[float, ...]                       # strictly increasing [s]
    columns: Dict[str, Tuple[float, ...]]         # column as written -> values (SI, radians)
    interpolation: str = "linear"                 # previous | linear
    source: str = "inline"                        # "inline" or the CSV file's path

    def values(self, column: str, t) -> np.ndarray:
        """The column's value at the times ``t`` [s] (array), constant outside the table."""
        return sample(np.asarray(self.time), np.asarray(self.columns[column]), t, self.interpolation)

    def is_constant(self, column: str) -> bool:
        v = self.columns[column]
        return all(x == v[0] for x in v)


@dataclass(frozen=True)
class SignalFeed:
    table: str
    column: str
    dst: str                     # instance
    dst_var: str
    factor: float = 1.0
    offset: float = 0.0

    @property
    def label(self) -> str:
        return f"{self.table}.{self.column} -> {self.dst}.{self.dst_var}"


def sample(time: np.ndarray, values: np.ndarray, t, interpolation: str) -> np.ndarray:
    """Interpolate ``values`` given at ``time`` at ``t``; constant before the first and after the
    last row. ``previous`` takes the last row at or before t, with a relative tolerance of 1e-9
    so that a row at 100 s is reached by t = t0 + k h even when k h rounds just below it."""
    t = np.asarray(t, dtype=float)
    if interpolation == "linear":
        return np.interp(t, time, values)
    tol = 1e-9 * np.maximum(1.0, np.abs(t))
    idx = np.searchsorted(time, t + tol, side="right") - 1
    return values[np.clip(idx, 0, len(values) - 1)]


class SignalSampler:
    """Values of the fed columns at communication points, sampled a block of steps at a time."""

    def __init__(self, tables: Dict[str, SignalTable], columns: Sequence[Tuple[str, str]],
                 t0: float, h: float):
        self.tables, self.columns = tables, list(columns)
        self.t0, self.h = t0, h
        self._k0 = -1
        self._rows = np.zeros((0, len(self.columns)))

    def row(self, k: int) -> np.ndarray:
        """Values of every column at t0 + k h (a view valid until the next call)."""
        if not (0 <= k - self._k0 < len(self._rows)):
            self._k0 = k
            t = self.t0 + np.arange(k, k + _BLOCK) * self.h
            self._rows = np.empty((_BLOCK, len(self.columns)))
            for j, (table, col) in enumerate(self.columns):
                self._rows[:, j] = self.tables[table].values(col, t)
        return self._rows[k - self._k0]
