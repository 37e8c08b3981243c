"""Read a run's results: ``read_csv(path)`` -> {column: numpy array}, ``read_run(dir)`` -> run.json."""
from __future__ import annotations

import json
from pathlib import Path
from typing import Dict

import numpy as np


def read_csv(path) -> Dict[str, np.ndarray]:
    """Columns of a results.csv by their full names (``time``, ``hull.x``, ...)."""
    path = Path(path)
    with open(path) as f:
        names = f.readline().strip().split(",")
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    if data.size == 0:
        data = np.zeros((0, len(names)))
    return {n: data[:, i] for i, n in enumerate(names)}


def read_run(out_dir) -> dict:
    """The run.json of a results folder."""
    return json.loads((Path(out_dir) / "run.json").read_text())
