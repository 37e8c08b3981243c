"""``summary.csv``: one row per run, appended and flushed as runs finish, rewritten sorted at the end.

Columns: ``case_id``, the varied parameters (as written in the campaign file), the metrics,
``status`` (ok | failed | interrupted), ``wall_time_s`` (the task on its worker: set-up, run and
metrics), ``cpu_time_s`` (CPU time of the task's thread, FMUs included: much less than the wall
time means the worker waited for a core), ``worker`` (host:pid of the worker process) and ``error``. Floats are written with ``repr`` (17 significant digits), so a value read
back is the value computed; an undefined metric (e.g. never converged) is an empty cell.
"""
from __future__ import annotations

import csv
import os
from pathlib import Path
from typing import Any, Dict, List, Optional, Sequence


def fmt(value: Any) -> str:
    if value is None:
        return ""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return repr(value)
    return str(value)


def read_summary(path) -> List[Dict[str, str]]:
    """Rows of an existing summary (empty list if there is none or it is unreadable)."""
    try:
        with open(path, newline="") as f:
            return list(csv.DictReader(f))
    except (OSError, csv.Error, UnicodeDecodeError):
        return []


def to_float(text: Optional[str]) -> Optional[float]:
    try:
        return float(text) if text not in (None, "") else None
    except ValueError:
        return None


class SummaryWriter:
    """Writes the header (and rows already known) at once; :meth:`add` appends and flushes."""

    def __init__(self, path: Path, params: Sequence[str], metrics: Sequence[str]):
        self.path = Path(path)
        self.columns = ["case_id", *params, *metrics, "status", "wall_time_s", "cpu_time_s", "worker", "error"]
        self.rows: Dict[str, Dict[str, str]] = {}
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self._file = open(self.path, "w", newline="")
        self._csv = csv.DictWriter(self._file, self.columns, extrasaction="ignore")
        self._csv.writeheader()
        self._file.flush()

    def add(self, row: Dict[str, Any]) -> None:
        text = {k: fmt(row.get(k)) for k in self.columns}
        self.rows[text["case_id"]] = text
        self._csv.writerow(text)
        self._file.flush()

    def close(self, order: Sequence[str]) -> None:
        """Rewrite the file with the rows in case order (atomically)."""
        self._file.close()
        tmp = self.path.with_name(f".{self.path.name}.{os.getpid()}.tmp")
        with open(tmp, "w", newline="") as f:
            w = csv.DictWriter(f, self.columns)
            w.writeheader()
            for cid in order:
                if cid in self.rows:
                    w.writerow(self.rows[cid])
        os.replace(tmp, self.path)
