"""fmpy-based co-simulation master for the ship FMUs (docs/orchestrator.md).

Public API: :func:`orchestrator.wiring.load_wiring`, :func:`orchestrator.runner.run`,
:func:`orchestrator.build.ensure_built`; errors in :mod:`orchestrator.errors`.
"""
