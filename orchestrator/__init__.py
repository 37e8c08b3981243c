"""fmpy-based co-simulation master for the ship FMUs (docs/orchestrator.md).

Public API: :func:`orchestrator.wiring.load_wiring`, :func:`orchestrator.runner.run`,
:func:`orchestrator.build.ensure_built`; errors in :mod:`orchestrator.errors`.

BLAS threads default to one (before numpy is imported): the FMUs' linear algebra is made of small
products for which a threaded BLAS costs more than it saves (measured on a shared 2-core machine:
the same 626 x 7 product took 6 to 250 us with threads), and campaigns run in parallel processes
instead. Set OPENBLAS_NUM_THREADS (or OMP_NUM_THREADS / MKL_NUM_THREADS) yourself to override.
"""
import os as _os

for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    _os.environ.setdefault(_var, "1")
