"""Session-wide test settings.

The test process loads many native libraries side by side: pythonfmu FMU libraries (a few left
loaded on purpose: after fmi2Fatal FMI 2 allows no freeInstance), fmpy, libcosim/Ecos bindings,
Dask's threads, scipy's libgfortran. In about one of fifteen full runs the interpreter's own
teardown then aborted *after* every test had passed and the summary was printed ("corrupted
double-linked list", exit 134) - a destructor-order problem at process exit, not a test result.
After the session the process therefore leaves with ``os._exit(exitstatus)``: the results and
their exit status are final by then, and nothing native is torn down. The co-simulation CLI does
not need this (20/20 clean exits measured); campaign workers and the engine runners load scipy
from the main thread instead (orchestrator/engines/native.py).
"""
import os
import sys

import pytest

_STATUS = {}


@pytest.hookimpl(trylast=True)
def pytest_sessionfinish(session, exitstatus):
    _STATUS["exit"] = int(exitstatus)


@pytest.hookimpl(trylast=True)
def pytest_unconfigure(config):
    if "exit" in _STATUS and not hasattr(config, "workerinput"):
        sys.stdout.flush()
        sys.stderr.flush()
        os._exit(_STATUS["exit"])
