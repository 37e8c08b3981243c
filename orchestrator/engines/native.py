"""Load the FMUs' native libraries in the process's main thread before FMUs run elsewhere.

pythonfmu FMUs import numpy and scipy inside the host process. When scipy's bundled libgfortran is
first loaded from a non-main thread (a Dask task thread, or one of libcosim's worker threads), the
process can abort at exit ("free(): corrupted unsorted chunks", SIGABRT in libgfortran's
close_units; measured in about half of the Dask worker exits). Importing them first from the main
thread avoids it. Used by the campaign workers (a worker plugin) and the libcosim/Ecos runners.
"""
from __future__ import annotations

import importlib
import threading

#: third-party modules with native libraries that the FMUs use
PRELOAD = ("numpy", "scipy.interpolate", "scipy.optimize", "scipy.linalg", "scipy.special", "fmpy.fmi2")


def preload() -> str:
    """Import :data:`PRELOAD` (call from the process's main thread); returns the thread's name."""
    for name in PRELOAD:
        try:
            importlib.import_module(name)
        except ImportError:
            pass
    return threading.current_thread().name
