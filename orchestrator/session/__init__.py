"""A run as users start it: :func:`~orchestrator.session.loading.load_wiring` (JSON or SSP, FMUs
built by name as needed) and :func:`~orchestrator.session.runner.run` (command-line changes, the
master, progress, results folder). Imports the core, the formats and the FMU build.
"""
