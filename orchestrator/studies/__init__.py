"""Studies built on runs: the paper report (``report``), metrics and scenario metrics, plots, the
communication-step study, benchmarks (``bench`` collects every ``*bench*.py``: the master's, one per
FMU component, the scenarios'), the in-process reference loops (``inprocess``, ``closedloop``) and
analysis tools of the physics (``gz`` for the GZ curve, ``hull_convergence``, ``propeller_calibration``).
These are tools, not FMU code: they may import anything below them (core, formats, fmubuild,
session) and the ``fmus`` physics; no FMU imports them.
"""
