"""``python -m orchestrator build [--force]``: build every ``fmus/<name>/<name>_fmu.py``."""
from __future__ import annotations

import sys

from orchestrator.fmubuild.build import available, ensure_built


def add_arguments(parser) -> None:
    parser.add_argument("--force", action="store_true", help="rebuild even if up to date")
    parser.add_argument("names", nargs="*", help="FMU names (default: all under fmus/)")


def main(args) -> int:
    names = args.names or available()
    if not names:
        print("no FMU scripts found (fmus/<name>/<name>_fmu.py)", file=sys.stderr)
    for name in names:
        path = ensure_built(name, force=args.force)
        print(f"{name}: {path}")
    return 0
